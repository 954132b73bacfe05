// The egompc command as a user meets it: exit codes, one-line errors, files written or not.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <map>
#include <vector>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/cli.hpp"
#include "tests/support/trace_lines.hpp"

namespace fs = std::filesystem;
using namespace cli_support;

namespace {

const std::string kScenes = std::string(EGOMPC_SOURCE_DIR) + "/scenes/";

std::string readme_text() { return slurp(fs::path(EGOMPC_SOURCE_DIR) / "README.md"); }

// The body of the first fenced code block (``` ... ```) that opens at or after `from` in `text`;
// "" when there is none.
std::string code_block_after(const std::string& text, std::size_t from) {
  const auto fence = text.find("```", from);
  if (fence == std::string::npos) return "";
  const auto body = text.find('\n', fence);
  const auto close = text.find("```", body);
  return body == std::string::npos || close == std::string::npos ? "" : text.substr(body + 1, close - body - 1);
}

// The lines of `text`, each occurrence of `from` (when not empty) replaced by `to`.
std::vector<std::string> lines_of(const std::string& text, const std::string& from = "", const std::string& to = "") {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!from.empty())
      for (auto at = l.find(from); at != std::string::npos; at = l.find(from, at + to.size())) l.replace(at, from.size(), to);
    out.push_back(l);
  }
  return out;
}

}  // namespace

TEST(Cli, HelpListsTheCommandsAndUnknownInputExitsWith2) {
  const Result help = egompc("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("run"), std::string::npos);
  EXPECT_NE(help.out.find("bench"), std::string::npos);
  const Result run_help = egompc("run --help");
  EXPECT_EQ(run_help.code, 0);
  EXPECT_NE(run_help.out.find("--seed"), std::string::npos);
  for (const char* bad : {"frobnicate", "run --sed 3 x.json", "bench nothing", "bench ego --seeds many", "run"}) {
    const Result r = egompc(bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line for: " << bad << "\n" << r.out;
  }
  EXPECT_NE(egompc("run --sed 3 x.json").out.find("did you mean --seed?"), std::string::npos);
}

TEST(Cli, MalformedScenesExitWith2AndWriteNothing) {
  const fs::path dir = fs::path(EGOMPC_SOURCE_DIR) / "tests" / "data" / "bad_scenes";
  const fs::path out = fresh_dir("bad");
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() == "expected_messages.json") continue;
    const Result r = egompc("run " + e.path().string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << e.path() << ": " << r.out;
    EXPECT_NE(r.out.find("egompc: error: "), std::string::npos);
    ++n;
  }
  EXPECT_GE(n, 15);
  EXPECT_FALSE(fs::exists(out)) << "a bad scene must not create the output folder";
}

TEST(Cli, RunWritesTraceAndStepsAndIsByteIdenticalForTheSameSeed) {
  const fs::path a = fresh_dir("a"), b = fresh_dir("b");
  const Result ra = egompc("run " + kScenes + "fig8.json --seed 5 --json --out " + a.string());
  const Result rb = egompc("run " + kScenes + "fig8.json --seed 5 --json --out " + b.string());
  ASSERT_EQ(ra.code, 0) << ra.out;
  ASSERT_EQ(rb.code, 0) << rb.out;
  EXPECT_EQ(slurp(a / "trace.jsonl"), slurp(b / "trace.jsonl"));
  const auto summary = nlohmann::json::parse(ra.stdout_);
  for (const char* key : {"status", "steps", "closed_loop_cost", "min_clearance", "step_ms_mean", "step_ms_median"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["status"], "goal_reached");
  // steps.csv: a header and one row per step
  const std::string csv = slurp(a / "steps.csv");
  EXPECT_EQ(csv.rfind("step,t,x,y,theta,omega,cost,step_ms,jitter,evaluations,solver_status\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), summary["steps"].get<int>() + 1);
  // no temporary files left behind
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(a)) ++files;
  EXPECT_EQ(files, 2);
}

TEST(Cli, AnUnusableOutputFolderIsRefusedBeforeRunning) {
  const fs::path f = fresh_dir("file");
  fs::create_directories(f);
  std::ofstream(f / "plain").put('x');
  const Result r = egompc("run " + kScenes + "fig2_500ms.json --out " + (f / "plain" / "sub").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--out: cannot create folder"), std::string::npos) << r.out;
  const Result s = egompc("run " + kScenes + "fig2_500ms.json --solver bfgs");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.out.find("--solver: expected one of"), std::string::npos) << s.out;
}

TEST(Cli, BenchEgoPrintsJsonRowsWithTheDocumentedKeys) {
  const Result r = egompc("bench ego --seeds 2 --problems branin,uav2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.stdout_);
  ASSERT_EQ(rows.size(), 4u);  // 2 problems x 2 modes
  for (const auto& row : rows)
    for (const char* key : {"problem", "d", "mode", "median_ms", "median_gap", "seeds"}) EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_EQ(rows[0]["problem"], "branin");
  EXPECT_EQ(rows[0]["mode"], "paper");
  EXPECT_EQ(rows[3]["mode"], "ml");
}

// --paper-options changes paper mode's preset as a scene's solver.ego object would, and only
// paper mode's: three EI iterations give Branin (d = 2) a budget of 20 + 3, ml mode keeps 30.
TEST(Cli, BenchEgoPaperOptionsChangePaperModeOnly) {
  const Result r = egompc("bench ego --seeds 2 --problems branin --paper-options '{\"iterations\": 3}' --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.stdout_);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["mode"], "paper");
  EXPECT_EQ(rows[0]["evaluations_median"], 23) << rows[0].dump();
  EXPECT_EQ(rows[1]["mode"], "ml");
  // (ml mode skips an EI point that repeats a design point: a few fewer than its 30.)
  EXPECT_GT(rows[1]["evaluations_median"].get<double>(), 25) << rows[1].dump();
  EXPECT_LE(rows[1]["evaluations_median"].get<double>(), 30) << rows[1].dump();
  const Result bad = egompc("bench ego --seeds 1 --problems branin --paper-options '{\"iterationz\": 3}'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--paper-options.iterationz: unknown key"), std::string::npos) << bad.out;
}

TEST(Cli, BenchQualityComparesSolversAtBudgetsAndModelledEvaluationCosts) {
  const Result r = egompc("bench quality --seeds 1 --scenes " + kScenes + " --only fig2_500ms --solvers mppi,cem "
                          "--budgets 0.5,1 --evaluation-ms 0,5 --warm yes --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.stdout_);
  ASSERT_EQ(rows.size(), 8u);  // 2 solvers x 2 budgets x 2 evaluation costs
  for (const auto& row : rows)
    for (const char* key : {"scene", "solver", "budget", "budget_factor", "evaluation_ms", "success_rate",
                            "cost_ratio_median", "evaluations_per_step_median", "overhead_ms_median", "step_ms_median"})
      EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_EQ(rows[0]["budget"], 15) << "half of EGO's 10 d + 10 at d = 2";
  EXPECT_EQ(rows[2]["budget"], 30);
  // The modelled time is the overhead plus the evaluations at 5 ms each.
  EXPECT_NEAR(rows[1]["step_ms_median"].get<double>(),
              rows[1]["overhead_ms_median"].get<double>() + 5.0 * rows[1]["evaluations_per_step_median"].get<double>(), 0.5);
  EXPECT_EQ(egompc("bench quality --solvers bfgs").code, 2);
  EXPECT_EQ(egompc("bench quality --budgets 0").code, 2);
  EXPECT_EQ(egompc("bench quality --warm sometimes").code, 2);
}

// ml mode caps its design at 80 points and gives the rest of 10 d + 10 to EI iterations: at
// d = 10 its budget, and every other solver's, is still 110, and 55 at half of it.
// Table 1's ten rows, each from the first --steps steps of its scene's runs, beside the paper's
// figures: the speed-ups are the paper's mean over ours, of the mean and of the median step.
TEST(Cli, BenchTable1GivesTenRowsWithBothSpeedUps) {
  const Result r = egompc("bench table1 --steps 3 --no-reference --scenes " + kScenes + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.stdout_);
  ASSERT_EQ(rows.size(), 10u);
  EXPECT_EQ(rows[6]["h"], 5);
  EXPECT_EQ(rows[6]["delta_ms"], 200);
  EXPECT_EQ(rows[6]["paper_mean_ms"], 92.0);
  for (const auto& row : rows) {
    EXPECT_EQ(row["steps"], 3) << row.dump();
    EXPECT_EQ(row["runs"], 1) << row.dump();  // every run is longer than three steps
    const double mean = row["mean_ms"], median = row["median_ms"], paper = row["paper_mean_ms"];
    ASSERT_GT(mean, 0.0) << row.dump();
    ASSERT_GT(median, 0.0) << row.dump();
    EXPECT_DOUBLE_EQ(row["speedup"].get<double>(), paper / mean) << row.dump();
    EXPECT_DOUBLE_EQ(row["speedup_median"].get<double>(), paper / median) << row.dump();
    EXPECT_TRUE(row["cost_ratio"].is_null()) << row.dump();
  }
}

// Each row says how many log-EI evaluations its runs spent an EI iteration: the scenes' 70 d,
// and with --paper-options, as a scene's solver.ego object would set it, the default 200 d (at
// most 1000), which changes the runs, not only the number printed.
TEST(Cli, BenchTable1ReportsTheEiSearchItRanAndPaperOptionsChangeIt) {
  const Result r = egompc("bench table1 --steps 2 --no-reference --scenes " + kScenes + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.stdout_);
  const Result w = egompc("bench table1 --steps 2 --no-reference --scenes " + kScenes +
                          " --paper-options '{\"ei_evaluations_per_dimension\": 200}' --json");
  ASSERT_EQ(w.code, 0) << w.out;
  const auto wide = nlohmann::json::parse(w.stdout_);
  ASSERT_EQ(rows.size(), 10u);
  ASSERT_EQ(wide.size(), 10u);
  int moved = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const int h = rows[k]["h"];
    EXPECT_EQ(rows[k]["ei_evaluations"], 70 * h) << rows[k].dump();
    EXPECT_EQ(wide[k]["ei_evaluations"], std::min(1000, 200 * h)) << wide[k].dump();
    if (rows[k]["closest_approach_median_m"] != wide[k]["closest_approach_median_m"]) ++moved;
  }
  EXPECT_GT(moved, 0) << "a different EI search flies a different path";
  EXPECT_NE(r.stdout_, w.stdout_);
  const Result table = egompc("bench table1 --steps 1 --no-reference --scenes " + kScenes);
  ASSERT_EQ(table.code, 0) << table.out;
  EXPECT_NE(table.stdout_.find("ei_evals"), std::string::npos) << table.stdout_;
  const Result bad = egompc("bench table1 --steps 1 --no-reference --scenes " + kScenes +
                            " --paper-options '{\"ei_evaluations_per_dimensio\": 200}'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--paper-options.ei_evaluations_per_dimensio: unknown key"), std::string::npos) << bad.out;
  const Result not_json = egompc("bench table1 --steps 1 --no-reference --paper-options '{'");
  EXPECT_EQ(not_json.code, 2);
  EXPECT_NE(not_json.out.find("--paper-options: is not JSON"), std::string::npos) << not_json.out;
}

namespace {

// bench quality --json on a copy of the stock scene NAME cut to two steps, one seed, cold, at
// half and all of the budget B; the rows it prints (ASSERTs need a void function, hence the out
// parameter).
void quality_rows_of_two_steps(const std::string& name, const std::string& solvers, nlohmann::json& rows) {
  const fs::path d = fresh_dir("quality_" + name);
  fs::create_directories(d);
  nlohmann::json scene = nlohmann::json::parse(slurp(fs::path(kScenes) / (name + ".json")));
  scene["stop"]["max_steps"] = 2;
  std::ofstream(d / (name + ".json")) << scene.dump(1);
  const Result r = egompc("bench quality --seeds 1 --scenes " + d.string() + " --only " + name + " --solvers " + solvers +
                          " --budgets 0.5,1 --warm no --json");
  fs::remove_all(d);
  ASSERT_EQ(r.code, 0) << r.out;
  rows = nlohmann::json::parse(r.stdout_);
}

}  // namespace

TEST(Cli, BenchQualityKeepsTheBudgetOfAnMlSolveWhoseDesignIsCapped) {
  nlohmann::json rows;
  ASSERT_NO_FATAL_FAILURE(quality_rows_of_two_steps("long_h10", "ego-ml,random", rows));
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    const int budget = row["budget_factor"] == 1.0 ? 110 : 55;
    EXPECT_EQ(row["budget"], budget) << row.dump();
    if (row["solver"] == "random") {
      EXPECT_EQ(row["evaluations_per_step_median"], budget) << row.dump();
    }
    // EGO skips an EI point that repeats a design point: a few evaluations fewer, never more.
    if (row["solver"] == "ego-ml") {
      EXPECT_GE(row["evaluations_per_step_median"].get<double>(), budget - 5) << row.dump();
    }
    EXPECT_LE(row["evaluations_per_step_median"].get<double>(), budget) << row.dump();
  }
}

// A scene whose EGO ends in a local search (polish_evaluations) counts it in the budget B that
// every solver gets: at k = 1 EGO's design, EI iterations and local search are the scene's own,
// and at k = 1/2 each part is halved, so EGO, random search and CEM spend the same budget.
TEST(Cli, BenchQualityCountsALocalSearchOnceInEverySolversBudget) {
  const nlohmann::json scene = nlohmann::json::parse(slurp(fs::path(kScenes) / "long_h10_zone.json"));
  ASSERT_EQ(scene["solver"]["ego"]["polish_evaluations"], 300);
  nlohmann::json rows;
  ASSERT_NO_FATAL_FAILURE(quality_rows_of_two_steps("long_h10_zone", "ego,random,cem", rows));
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& row : rows) {
    const int budget = row["budget_factor"] == 1.0 ? 410 : 205;  // 10 d + 10 + 300 at d = 10
    EXPECT_EQ(row["budget"], budget) << row.dump();
    EXPECT_LE(row["evaluations_per_step_median"].get<double>(), budget) << row.dump();
    if (row["solver"] != "ego") {
      EXPECT_EQ(row["evaluations_per_step_median"], budget) << row.dump();
    }
  }
}

TEST(Cli, BenchQualityFindsWhereEachSolverIsFastestFromSavedRowsAndDrawsTheCrossover) {
  const fs::path d = fresh_dir("crossover");
  fs::create_directories(d);
  // Rows as bench quality --json prints them: on scene a, EGO meets the target at B (40 evaluations,
  // 10 ms of its own a step) and random search only at 4 B (160 evaluations, 0.1 ms); they cost the
  // same where 10 + 40 c = 0.1 + 160 c, at c = 0.0825 ms per evaluation.
  nlohmann::json rows = nlohmann::json::array();
  auto row = [&](const char* scene, const char* solver, double k, double success, double ratio, double evals, double ms) {
    rows.push_back({{"scene", scene}, {"d", 3}, {"solver", solver}, {"warm_start", true}, {"budget_factor", k},
                    {"budget", 40 * k}, {"evaluation_ms", 0}, {"seeds", 10}, {"success_rate", success},
                    {"cost_ratio_median", ratio}, {"cost_ratio_p90", ratio}, {"reached", 10 * success},
                    {"time_to_goal_median_s", nullptr}, {"closest_approach_median_m", 0.5},
                    {"evaluations_per_step_median", evals}, {"overhead_ms_median", ms}, {"step_ms_median", ms},
                    {"step_ms_p90", ms}});
  };
  row("a", "ego-paper", 1, 1.0, 1.01, 40, 10.0);
  row("a", "ego-paper", 4, 1.0, 1.0, 160, 50.0);
  row("a", "random", 1, 0.5, 1.3, 40, 0.1);
  row("a", "random", 4, 1.0, 1.02, 160, 0.1);
  row("a", "gradient", 4, 0.0, 3.0, 160, 0.1);
  row("b", "random", 1, 1.0, 1.0, 40, 0.1);
  row("b", "ego-paper", 1, 1.0, 1.0, 40, 10.0);
  const fs::path file = d / "rows.json";
  std::ofstream(file) << rows.dump();
  const std::string svg = (d / "crossover.svg").string();
  const Result r = egompc("bench quality --from " + file.string() + " --figure " + svg);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("a: random below 0.0825 ms, ego-paper from 0.0825 ms; never meet it: gradient"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b: random at every cost"), std::string::npos) << r.out;
  const std::string text = slurp(svg);
  EXPECT_NE(text.find(">a: fastest random, then ego-paper from 0.0825 ms</text>"), std::string::npos);
  EXPECT_NE(text.find(">gradient: never meets the target</text>"), std::string::npos);
  // A laxer target lets random search meet it at B too, where it is always the faster.
  const Result lax = egompc("bench quality --from " + file.string() + " --target-success 0.5 --target-cost-ratio 1.5");
  ASSERT_EQ(lax.code, 0) << lax.out;
  EXPECT_NE(lax.out.find("a: random at every cost; never meet it: gradient"), std::string::npos) << lax.out;
  // Bad rows and flags: one line naming the field, exit 2.
  rows[1].erase("overhead_ms_median");
  std::ofstream(file) << rows.dump();
  const Result missing = egompc("bench quality --from " + file.string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("[1].overhead_ms_median: is required"), std::string::npos) << missing.out;
  rows[1]["overhead_ms_median"] = 50.0;
  rows[2]["success_rate"] = 1.5;
  std::ofstream(file) << rows.dump();
  const Result range = egompc("bench quality --from " + file.string());
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.out.find("[2].success_rate: expected a number in [0, 1], got 1.5"), std::string::npos) << range.out;
  EXPECT_EQ(egompc("bench quality --from " + file.string() + " --seeds 3").code, 2);
  EXPECT_EQ(egompc("bench quality --from " + (d / "none.json").string()).code, 2);
  EXPECT_EQ(egompc("bench quality --from " + file.string() + " --target-success 2").code, 2);
  // A real run's rows read back give the same table.
  const Result run = egompc("bench quality --seeds 1 --scenes " + kScenes + " --only fig2_500ms --solvers ego-paper,random "
                            "--budgets 0.5,1 --warm yes --json");
  ASSERT_EQ(run.code, 0) << run.out;
  std::ofstream(file) << run.stdout_;
  const Result again = egompc("bench quality --from " + file.string() + " --json");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(nlohmann::json::parse(again.stdout_), nlohmann::json::parse(run.stdout_));
  const Result table = egompc("bench quality --from " + file.string() + " --target-success 0 --target-cost-ratio 1000000");
  ASSERT_EQ(table.code, 0) << table.out;
  EXPECT_NE(table.out.find("fig2_500ms: "), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find("never meet"), std::string::npos) << "every solver meets a target of 0 " << table.out;
  fs::remove_all(d);
}

namespace {
// A small trace to render, made once.
const fs::path& small_trace() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("trace");
    const Result r = egompc("run " + kScenes + "fig2_500ms.json --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  static const fs::path file = dir / "trace.jsonl";
  return file;
}
bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " > /dev/null 2>&1").c_str()) == 0; }
}  // namespace

// bench render times the PNG encoder beside stb_image_write (its defaults and its best knobs)
// on the same frame, and checks that all three PNGs decode to the frame's pixels. Its frames
// and video go to folders of its own in TMPDIR, gone when it ends, and a killed bench's are
// removed by the next one.
TEST(Cli, BenchRenderTimesThePngEncoderBesideStbOnTheSameFrame) {
  const fs::path tmp = fresh_dir("bench_render_tmp");
  const fs::path stale = tmp / (".tmp.egompc_bench_png." + temp_host() + ".999999999");  // beyond any pid
  fs::create_directories(stale);
  std::ofstream(stale / "frame_0.png") << "left by a killed bench";
  const std::string bench = "bench render --frames 2 --repeats 1 --scenes " + kScenes + " --json";
  const Result r = egompc(bench, "TMPDIR=" + tmp.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Result missing = egompc(bench, "TMPDIR=" + (tmp / "missing").string());  // said, before any work
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_EQ(missing.out.rfind("egompc: error: TMPDIR: expected a folder", 0), 0u) << missing.out;
  EXPECT_TRUE(fs::is_empty(tmp)) << "left in TMPDIR: " << fs::directory_iterator(tmp)->path();
  const auto j = nlohmann::json::parse(r.stdout_);
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["png_same_pixels_as_stb"], true);
  for (const char* key : {"dashboard_fps_median", "png_encode_ms_median", "png_encode_stb_default_ms_median",
                          "png_encode_stb_tuned_ms_median", "png_frames_to_disk_fps_median"})
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  // A 1280 x 720 dashboard, compressed: far below its 3.7 MB of RGBA, far above a blank frame's.
  EXPECT_GT(j["png_bytes"].get<double>(), 50e3);
  EXPECT_LT(j["png_bytes"].get<double>(), 1280.0 * 720 * 4 / 2);
  fs::remove_all(tmp);
}

TEST(Cli, RenderWritesAnMp4WithOneFramePerStep) {
  if (!have("ffmpeg") || !have("ffprobe")) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const fs::path out = fresh_dir("video");
  fs::create_directories(out);
  const Result r = egompc("render " + small_trace().string() + " --all --size 640x360 --video " + (out / "run.mp4").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto trace = read_trace_lines(small_trace().string());
  const Result probe{0, [&] {
                       const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                               "stream=nb_read_frames,codec_name,pix_fmt -of csv=p=0 " +
                                               (out / "run.mp4").string();
                       FILE* p = popen(cmd.c_str(), "r");
                       std::string s(256, '\0');
                       s.resize(std::fread(s.data(), 1, s.size(), p));
                       pclose(p);
                       return s;
                     }(), ""};
  EXPECT_EQ(probe.out, "h264,yuv420p," + std::to_string(trace["steps"].size()) + "\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 1) << "no temporary file left behind";
  const Result gif = egompc("render " + small_trace().string() + " --step 1 --iterations --size 400x300 --video " + (out / "it.gif").string());
  EXPECT_EQ(gif.code, 0) << gif.out;
  EXPECT_GT(fs::file_size(out / "it.gif"), 1000u);
}

TEST(Cli, RenderWithoutFfmpegSaysSoAndExitsWith2) {
  const fs::path out = fresh_dir("noffmpeg");
  fs::create_directories(out);
  const Result r = egompc("render " + small_trace().string() + " --video " + (out / "x.mp4").string(), "PATH=/nonexistent");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("ffmpeg was not found on PATH"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(Cli, RenderRefusesAnUnwritableFolderAndBadFlags) {
  const fs::path f = fresh_dir("render_file");
  fs::create_directories(f);
  std::ofstream(f / "plain").put('x');
  const Result r = egompc("render " + small_trace().string() + " --out " + (f / "plain" / "frames").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--out: cannot create folder"), std::string::npos) << r.out;
  EXPECT_EQ(egompc("render " + small_trace().string() + " --size 12x7").code, 2);
  EXPECT_EQ(egompc("render " + small_trace().string() + " --step 999").code, 2);
  EXPECT_EQ(egompc("render " + small_trace().string() + " --dims 0,0").code, 2);
  EXPECT_EQ(egompc("render " + small_trace().string() + " --gl vulkan").code, 2);
  EXPECT_EQ(egompc("render " + kScenes + "fig8.json").code, 2) << "a scene is not a trace";
  const Result lone = egompc("render " + small_trace().string() + " --per-frame-scale");
  EXPECT_EQ(lone.code, 2);
  EXPECT_NE(lone.out.find("--per-frame-scale: is for --iterations sequences"), std::string::npos) << lone.out;
}

TEST(Cli, RenderWritesPngFramesAndGridCsvs) {
  const fs::path out = fresh_dir("frames");
  const Result r = egompc("render " + small_trace().string() + " --step 2 --iterations --export-grids --resolution 16 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  int pngs = 0, csvs = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    pngs += e.path().extension() == ".png";
    csvs += e.path().extension() == ".csv";
  }
  EXPECT_EQ(pngs, 11) << "10 EGO iterations of step 2, then step 3";
  EXPECT_EQ(csvs, 11);
  const std::string png = slurp(out / "frame_00000.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // One colour scale for the step's frames by default; --per-frame-scale gives each its own, a
  // different picture (the grids, the data, are the same).
  const fs::path own = fresh_dir("frames_own");
  const Result r2 = egompc("render " + small_trace().string() + " --step 2 --iterations --per-frame-scale --export-grids --resolution 16 --out " + own.string());
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(slurp(own / "grid_step002_iter00.csv"), slurp(out / "grid_step002_iter00.csv"));
  EXPECT_NE(slurp(own / "frame_00000.png"), slurp(out / "frame_00000.png"));
  fs::remove_all(own);
}

TEST(Cli, RenderZoomDrawsTheSlicesOverTheStepsSamples) {
  // fig8 in ml mode with a warm start and a design round the last plan (a quarter of the box):
  // at step 1, --zoom's grids span the samples, and without it the whole box [-1, 1]^3.
  const fs::path d = fresh_dir("zoom");
  fs::create_directories(d);
  nlohmann::json scene = nlohmann::json::parse(slurp(kScenes + "fig8.json"));
  scene["solver"] = {{"type", "ego"}, {"mode", "ml"}, {"warm_start", true}, {"ego", {{"warm_design_region", 0.25}}}};
  scene["stop"] = {{"max_steps", 2}};
  std::ofstream(d / "zoom.json") << scene.dump();
  const Result run = egompc("run " + (d / "zoom.json").string() + " --out " + d.string());
  ASSERT_EQ(run.code, 0) << run.out;
  auto extent = [&](const std::string& flags, const std::string& sub) {
    const Result r = egompc("render " + (d / "trace.jsonl").string() + " --step 1 --resolution 8 --export-grids " + flags +
                            " --out " + (d / sub).string());
    EXPECT_EQ(r.code, 0) << r.out;
    std::array<double, 4> e{1e300, -1e300, 1e300, -1e300};  // u0 and u1, least and largest
    int csvs = 0;
    for (const auto& f : fs::directory_iterator(d / sub)) {
      if (f.path().extension() != ".csv") continue;
      ++csvs;
      std::istringstream in(slurp(f.path()));
      std::string line;
      std::getline(in, line);
      EXPECT_EQ(line.rfind("u0,u1,", 0), 0u) << line;
      while (std::getline(in, line)) {
        const double u0 = std::stod(line), u1 = std::stod(line.substr(line.find(',') + 1));
        e = {std::min(e[0], u0), std::max(e[1], u0), std::min(e[2], u1), std::max(e[3], u1)};
      }
    }
    EXPECT_EQ(csvs, 1);
    return e;
  };
  const auto whole = extent("", "whole"), zoom = extent("--zoom", "zoomed");
  EXPECT_EQ(whole, (std::array<double, 4>{-1, 1, -1, 1}));
  EXPECT_GE(zoom[0], -1.0);
  EXPECT_LE(zoom[1], 1.0);
  EXPECT_LT(zoom[1] - zoom[0], 1.5) << "the samples fill part of u0's range";
  EXPECT_LT(zoom[3] - zoom[2], 1.5) << "and of u1's";
  EXPECT_EQ(slurp(d / "zoomed" / "frame_00000.png").substr(1, 3), "PNG");
  fs::remove_all(d);
}

TEST(Cli, VersionNamesTheReleaseAndTheKernelsAndTracesRecordIt) {
  const Result v = egompc("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("egompc 0.", 0), 0u) << v.out;
  EXPECT_NE(v.out.find("Kriging kernels "), std::string::npos) << v.out;
  const fs::path d = fresh_dir("version");
  ASSERT_EQ(egompc("run " + kScenes + "fig2_500ms.json --out " + d.string()).code, 0);
  const auto t = read_trace_lines((d / "trace.jsonl").string());
  const std::string version = t["software"]["version"];
  EXPECT_NE(v.out.find("egompc " + version), std::string::npos) << v.out;
  EXPECT_EQ(t["problem"]["model"], "unicycle");
  EXPECT_EQ(t["problem"]["controls"][0]["unit"], "rad/s");
  ::setenv("EGOMPC_KERNELS", "avx9000", 1);
  const Result bad = egompc("--version");
  ::unsetenv("EGOMPC_KERNELS");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("EGOMPC_KERNELS: expected baseline, x86-64-v3 or x86-64-v4"), std::string::npos) << bad.out;
  fs::remove_all(d);
}

TEST(Cli, AVersionOneTraceOfAnEarlierReleaseStillRenders) {
  const fs::path d = fresh_dir("v1");
  const std::string trace = std::string(EGOMPC_SOURCE_DIR) + "/tests/data/traces/fig8_two_steps_v1.json";
  const Result r = egompc("render " + trace + " --all --size 480x320 --out " + d.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(d / "frame_00001.png"));
  fs::remove_all(d);
}

TEST(Cli, BadGuiScriptsAreOneLineAndExit2BeforeAnyWindow) {
  const fs::path d = fresh_dir("scripts");
  fs::create_directories(d);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([{"action": "set", "field": "goal", "value": []}])", "[0].value: expected [x, y], got an array of 0"},
      {R"([{"action": "set", "field": "goal", "value": [1]}])", "[0].value: expected [x, y], got an array of 1"},
      {R"([{"action": "set", "field": "dims", "value": [0]}])", "[0].value: expected [i, j]"},
      {R"([{"action": "drag_zone", "zone": 0, "to": [1]}])", "[0].to: expected [x, y], got an array of 1"},
      {R"([{"action": "drag_vertex", "zone": 0, "to": [1, 2]}])", "[0].vertex: is required by \"drag_vertex\""},
      {R"([{"action": "click_map", "x": 3}])", "[0].y: is required by \"click_map\" but missing"},
      {R"([{"action": "step", "value": "two"}])", "[0].value: expected an integer"},
      {R"([{"action": "set", "field": "goa", "value": [1, 2]}])", "unknown field \"goa\" (did you mean \"goal\"?)"},
      {R"([{"action": "screenshot"}])", "[0].file: is required by \"screenshot\""},
      {R"([{"action": "sleep", "seconds": 1e9}])", "[0].seconds: must be in [0, 600]"},
      {R"([3])", "[0]: expected an object, got a number 3"},
      {R"([{"action": "jum"}])", "unknown action \"jum\" (did you mean \"run\"?)"},
      {R"({"action": "run"})", "expected a JSON array of actions"},
      {R"([{"action": "set", "field": "solver", "value": "mpi"}])", "got \"mpi\" (did you mean \"mppi\"?)"},
      {R"([{"action": "set", "field": "mode", "value": "fast"}])", "[0].value: expected one of \"paper\", \"ml\", got \"fast\""},
      {R"([{"action": "set", "field": "iterations", "value": -1}])", "[0].value: expected an integer in [0, 10000], got -1"},
      // The solver options, from their field lists: the range and the nearest name.
      {R"([{"action": "set", "field": "solver.ego.trust_region", "value": -1}])",
       "[0].value: solver.ego.trust_region: must be >= 1e-06, or 0 (the whole box), got -1"},
      {R"([{"action": "set", "field": "solver.mppi.temperatur", "value": 1}])",
       "unknown field \"solver.mppi.temperatur\" (did you mean \"solver.mppi.temperature\"?)"},
      {R"([{"action": "set", "field": "solver.ego.kriging.correlation", "value": "gauss"}])",
       "solver.ego.kriging.correlation: expected one of \"squared_exponential\", \"matern52\", got \"gauss\""},
      {R"([{"action": "set_zone", "zone": 0, "definition": {"shape": "disk", "center": [1, 2]}}])", "[0].definition.radius"},
  };
  for (const auto& [script, message] : cases) {
    std::ofstream(d / "s.json") << script;
    const Result r = egompc("gui " + kScenes + "fig8.json --script " + (d / "s.json").string());
    EXPECT_EQ(r.code, 2) << script << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << script << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  fs::remove_all(d);
}

TEST(Cli, TempFilesOfKilledRunsGoNamesStayInsideOutAndTheInputIsNeverOverwritten) {
  const fs::path d = fresh_dir("files");
  fs::create_directories(d / "run");
  // A temp file left by a writer that no longer exists (PID 4194303 is above Linux's default
  // pid_max of 4194304 - 1 only when nothing runs there; checked), and one of a live process (us).
  ASSERT_NE(::kill(4194303, 0), 0);
  const std::string dead = ".tmp.trace.jsonl." + temp_host() + ".4194303", live = ".tmp.steps.csv." + temp_host() + "." + std::to_string(::getpid());
  std::ofstream(d / "run" / dead) << "partial";
  std::ofstream(d / "run" / live) << "in progress";
  std::ofstream(d / "run" / ".tmp.trace.jsonl.another-node.4194303") << "another machine's, on a shared folder";
  ASSERT_EQ(egompc("run " + kScenes + "fig2_500ms.json --out " + (d / "run").string()).code, 0);
  EXPECT_FALSE(fs::exists(d / "run" / dead)) << "a dead writer's temp file is removed";
  EXPECT_TRUE(fs::exists(d / "run" / live)) << "a live one is kept";
  EXPECT_TRUE(fs::exists(d / "run" / ".tmp.trace.jsonl.another-node.4194303")) << "another machine's is never touched";
  // A scene named "../../x" writes its default folder inside out/.
  auto s = nlohmann::json::parse(slurp(kScenes + "fig2_500ms.json"));
  s["name"] = "../../x";
  std::ofstream(d / "evil.json") << s.dump();
  const std::string cmd = "cd " + d.string() + " && " + std::string(EGOMPC_BINARY) + " run evil.json > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::exists(d / "out" / "_._.._x" / "trace.jsonl"));
  EXPECT_FALSE(fs::exists(d.parent_path() / "x"));
  // --out the scene's own folder, with the scene named trace.jsonl: refused, the scene kept.
  fs::create_directories(d / "same");
  fs::copy_file(kScenes + "fig2_500ms.json", d / "same" / "trace.jsonl");
  const std::string before = slurp(d / "same" / "trace.jsonl");
  const Result r = egompc("run " + (d / "same" / "trace.jsonl").string() + " --out " + (d / "same").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("would overwrite the scene file itself"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(d / "same" / "trace.jsonl"), before);
  // --video onto a folder: refused, no temp file.
  const Result v = egompc("render " + (d / "run" / "trace.jsonl").string() + " --video " + (d / "run").string());
  EXPECT_EQ(v.code, 2) << v.out;
  // Bad render flags that used to pass.
  for (const std::string flag : {"--dims 0x,1y", "--dims 0,1,", "--size +300x200", "--size 8192x8192", "--resolution 2048"}) {
    const Result f = egompc("render " + (d / "run" / "trace.jsonl").string() + " --step 1 " + flag + " --out " +
                            (d / "frames").string());
    EXPECT_EQ(f.code, 2) << flag << ": " << f.out;
  }
  EXPECT_FALSE(fs::exists(d / "frames")) << "nothing written for bad flags";
  // Control characters of the input are shown escaped, never sent raw to the terminal.
  std::ofstream(d / "esc.json") << "{\"controls\": {\"lower\": [-1], \"upper\": [1]}, \"horizon\": {\"h\": 1, \"delta\": 0.5}, "
                                   "\"a\\u001b[31mb\\nc\": 1}";
  const Result e = egompc("run " + (d / "esc.json").string());
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.out.find('\x1b'), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("a\\x1b[31mb\\nc: unknown key"), std::string::npos) << e.out;
  fs::remove_all(d);
}

namespace {
// Starts `egompc ARGS` in the background and kills it with SIGKILL after `seconds`.
void kill_after(const std::string& args, double seconds) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(EGOMPC_BINARY) + " " + args + " > /dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::usleep(static_cast<useconds_t>(seconds * 1e6));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}
int frames_in(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().rfind("frame_", 0) == 0;
  return n;
}
}  // namespace

TEST(Cli, FrameSetsAreReplacedWholeAndAKilledRenderLeavesNoFfmpegAndNoPartialFiles) {
  const fs::path d = fresh_dir("frame_sets");
  const std::string trace = small_trace().string();
  // A longer set, then a shorter one into the same folder: only the shorter one remains.
  ASSERT_EQ(egompc("render " + trace + " --all --size 320x200 --resolution 8 --out " + (d / "f").string()).code, 0);
  const int all = frames_in(d / "f");
  ASSERT_GT(all, 3);
  ASSERT_EQ(egompc("render " + trace + " --step 1 --size 320x200 --resolution 8 --out " + (d / "f").string()).code, 0);
  EXPECT_EQ(frames_in(d / "f"), 1) << "the stale frames of the longer set are gone";
  // Killed mid-way: the previous set stays as it was, nothing partial appears beside it. Full-size
  // frames, so that the 200 of them take several seconds however fast the machine draws and
  // encodes (small ones were all written within the 1.5 s once PNGs were encoded on threads).
  kill_after("render " + trace + " --all --iterations --size 1280x720 --resolution 128 --out " + (d / "f").string(), 1.5);
  EXPECT_EQ(frames_in(d / "f"), 1);
  bool staging_left = false;
  for (const auto& e : fs::directory_iterator(d / "f")) staging_left |= e.path().filename().string().rfind(".tmp.", 0) == 0;
  EXPECT_TRUE(staging_left) << "the killed render's staging folder (removed by the next render)";
  ASSERT_EQ(egompc("render " + trace + " --step 0 --size 320x200 --resolution 8 --out " + (d / "f").string()).code, 0);
  for (const auto& e : fs::directory_iterator(d / "f"))
    EXPECT_NE(e.path().filename().string().rfind(".tmp.", 0), 0u) << e.path();
  // A video render killed mid-way takes its ffmpeg with it; the next render removes its temp file.
  // Full-size frames here too: 200 small ones were sometimes drawn and encoded within the 1.5 s.
  if (have("ffmpeg")) {
    kill_after("render " + trace + " --all --iterations --size 1280x720 --resolution 128 --video " +
                   (d / "v.mp4").string(),
               1.5);
    ::usleep(300000);
    // ("[.]" so that the pattern does not match the shell that runs pgrep)
    EXPECT_NE(std::system(("pgrep -f '" + d.string() + "/[.]tmp[.]v[.]mp4' > /dev/null").c_str()), 0)
        << "an ffmpeg outlived egompc";
    EXPECT_FALSE(fs::exists(d / "v.mp4"));
    ASSERT_EQ(egompc("render " + trace + " --step 0 --size 320x200 --video " + (d / "v.mp4").string()).code, 0);
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_NE(e.path().filename().string().rfind(".tmp.", 0), 0u) << e.path();
  }
  fs::remove_all(d);
}

TEST(Cli, ANumericalFailureDuringTheRunExits1NamingItsSceneFieldAndStepAndLeavesNothing) {
  const fs::path d = fresh_dir("run_time");
  fs::create_directories(d);
  // Paper mode at d = 1 makes R nearly singular within a step; no jitter is allowed to fix it.
  // The scene is valid: the failure is of the numerics (exit 1), and the message says where.
  auto s = nlohmann::json::parse(slurp(kScenes + "table1_1x500.json"));
  s["solver"]["ego"]["kriging"] = {{"initial_jitter", 1e-16}, {"max_jitter", 1e-16}};
  std::ofstream(d / "scene.json") << s.dump();
  const Result r = egompc("run " + (d / "scene.json").string() + " --out " + (d / "out" / "run").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("egompc: numerical failure (of ours, not of the input): "
                       "solver.ego.kriging: correlation matrix not positive definite"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(at step 0, t = 0 s)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out")) << "the folders the run created are removed again";
  fs::remove_all(d);
}

TEST(Cli, ASceneMayDeclareAModelledEvaluationCostAndTheSummaryReportsTheModelledStepTime) {
  const fs::path d = fresh_dir("evaluation_ms");
  fs::create_directories(d);
  auto s = nlohmann::json::parse(slurp(kScenes + "fig2_500ms.json"));
  s["evaluation_ms"] = 5;
  std::ofstream(d / "scene.json") << s.dump();
  const Result r = egompc("run " + (d / "scene.json").string() + " --json --out " + (d / "run").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.stdout_);
  EXPECT_EQ(j["evaluation_ms"], 5.0);
  // 20 design points and up to 10 EI points a step at d = 2 (a duplicate EI point is skipped),
  // 5 ms each, plus the solver's own (sub-millisecond) time.
  EXPECT_GT(j["modelled_step_ms_median"].get<double>(), 100.0);
  EXPECT_LT(j["modelled_step_ms_median"].get<double>(), 150.0 + 10 * j["step_ms_median"].get<double>() + 1.0);
  s["evaluation_ms"] = -1;
  std::ofstream(d / "bad.json") << s.dump();
  const Result bad = egompc("run " + (d / "bad.json").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("evaluation_ms: must be >= 0"), std::string::npos) << bad.out;
  fs::remove_all(d);
}

// ---- egompc sweep ----

namespace {

const std::string kSweeps = std::string(EGOMPC_SOURCE_DIR) + "/tests/data/sweeps/";

// results.csv as rows of cells, the wall-clock columns (times) dropped: what two runs of one
// sweep must agree on exactly.
std::vector<std::vector<std::string>> results_without_times(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string c;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) cells.push_back(c), c.clear();
      else c += ch;
    }
    cells.push_back(c);
    if (keep.empty())
      for (const auto& h : cells)
        keep.push_back(h != "step_ms_median" && h != "step_ms_max" && h != "modelled_step_ms_median" && h != "wall_s");
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < cells.size() && i < keep.size(); ++i)
      if (keep[i]) kept.push_back(cells[i]);
    rows.push_back(kept);
  }
  return rows;
}

int count_files(const fs::path& dir, const std::string& prefix, const std::string& suffix) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) == 0 && f.size() >= suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0) ++n;
  }
  return n;
}

}  // namespace

TEST(Cli, SweepBadInputExitsWith2InOneLineAndRunsNothing) {
  const fs::path d = fresh_dir("sweep_bad");
  fs::create_directories(d);
  auto spec = nlohmann::json::parse(slurp(kSweeps + "small.json"));
  spec["scenes"] = {kScenes + "fig8.json"};
  auto write = [&](const std::string& name, const nlohmann::json& j) {
    std::ofstream(d / name) << j.dump();
    return (d / name).string();
  };
  const std::string good = write("good.json", spec);
  auto bad_path = spec;
  bad_path["vary"][1] = {{"horizon.hh", {2, 3}}};
  auto zero = spec;
  zero["vary"][2] = {{"seed", nlohmann::json::array()}};
  std::ofstream(d / "a_file") << "x";
  const std::pair<std::string, std::string> cases[] = {
      {"sweep " + (d / "missing.json").string(), "missing.json"},
      {"sweep " + write("bad_path.json", bad_path) + " --out " + (d / "o").string(),
       "vary[1].horizon.hh: scene \"fig8\" has no \"horizon.hh\"; did you mean \"h\"?"},
      {"sweep " + write("zero.json", zero) + " --out " + (d / "o").string(), "vary[2].seed: expected at least one value, got an empty array"},
      {"sweep " + good + " --shard 5/4 --out " + (d / "o").string(), "--shard: expected K/N with 1 <= K <= N <= 100000, got \"5/4\""},
      {"sweep " + good + " --shard 1 --out " + (d / "o").string(), "--shard: expected K/N"},
      {"sweep " + good + " --jobs 0 --out " + (d / "o").string(), "--jobs"},
      {"sweep " + good + " --out " + (d / "a_file").string(), "--out: \"" + (d / "a_file").string() + "\" exists and is not a folder"},
      {"sweep merge " + (d / "nothing").string(), "not a folder"},
      {"sweep merge " + d.string(), "expected a sweep's results folder with sweep.json"},
  };
  for (const auto& [args, expect] : cases) {
    const Result r = egompc(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(d / "o")) << "nothing was run or written";
  fs::remove_all(d);
}

namespace {
// The small test sweep on one scene and solver with `vary`, no figures and a table by solver,
// written to DIR/spec.json and run into DIR/out.
Result sweep_small(const fs::path& d, const std::string& scene, const std::string& solver, const std::string& vary) {
  auto spec = nlohmann::json::parse(slurp(kSweeps + "small.json"));
  spec["scenes"] = {kScenes + scene};
  spec["solvers"] = {solver};
  spec["vary"] = nlohmann::json::parse(vary);
  spec["figures"] = nlohmann::json::array();
  spec["tables"][0]["group_by"] = {"solver"};
  std::ofstream(d / "spec.json") << spec.dump();
  return egompc("sweep " + (d / "spec.json").string() + " --out " + (d / "out").string());
}
}  // namespace

TEST(Cli, ASweepRecordsARunsNumericalFailureAsAFailedRunAndGoesOn) {
  const fs::path d = fresh_dir("sweep_numerical");
  fs::create_directories(d);
  // No jitter allowed: paper mode at d = 1 cannot factor its matrix (see the run test above).
  const Result r = sweep_small(d, "table1_1x500.json", "ego-paper",
                               R"([{"stop.max_steps": [3]}, {"solver.ego.kriging.initial_jitter": [1e-16, 1e-12]},
                                   {"solver.ego.kriging.max_jitter": [1e-16, 0.01]}, {"seed": [1]}])");
  ASSERT_EQ(r.code, 0) << r.out;
  // (1e-12, 1e-16) is refused as bad input (max_jitter below initial_jitter), (1e-16, 1e-16) fails
  // numerically, and the two that allow jitter run.
  EXPECT_NE(r.out.find("4 run now (2 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("numerical failure: solver.ego.kriging: correlation matrix not positive definite"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max_jitter: must be >= initial_jitter"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(Cli, ASweepRecordsARunThatFailsAndGoesOnAndTheMergeReportsIt) {
  const fs::path d = fresh_dir("sweep_failed");
  fs::create_directories(d);
  const Result r = sweep_small(d, "fig8.json", "mppi", R"([{"stop.max_steps": [4]}, {"horizon.delta": [0.5, -0.5]}, {"seed": [1, 2]}])");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 run now (2 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed runs      2:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("horizon.delta: must be > 0, got -0.5 (with horizon.delta = -0.5"), std::string::npos) << r.out;
  const auto rows = results_without_times(d / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 5u);
  int failed = 0;
  for (const auto& row : rows) failed += std::count(row.begin(), row.end(), "failed");
  EXPECT_EQ(failed, 2);
  const std::string table = slurp(d / "out" / "tables" / "by_solver.md");
  EXPECT_NE(table.find("| mppi | 4 (2 failed) | 0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("4 runs of sweep \"small\", 2 seeds."), std::string::npos) << table;
  fs::remove_all(d);
}

TEST(Cli, AKilledSweepRerunGivesTheResultsOfAnUninterruptedOneAndLeavesNoTemporaryFile) {
  const fs::path d = fresh_dir("sweep_kill");
  fs::create_directories(d);
  auto spec = nlohmann::json::parse(slurp(kSweeps + "slow.json"));
  spec["scenes"] = {kScenes + "fig8.json"};
  std::ofstream(d / "spec.json") << spec.dump();
  const std::string spec_file = (d / "spec.json").string();
  const fs::path killed = d / "killed", runs = killed / "runs";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = killed.string();
    std::freopen("/dev/null", "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    execl(EGOMPC_BINARY, EGOMPC_BINARY, "sweep", spec_file.c_str(), "--out", out.c_str(), "--no-figures", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Killed once two of the six runs have their record, with the third in flight.
  for (int i = 0; i < 600 && count_files(runs, "", ".json") < 2; ++i) ::usleep(50000);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int done_before = count_files(runs, "", ".json");
  ASSERT_GE(done_before, 2);
  ASSERT_LT(done_before, 6) << "the sweep finished before it could be killed; the test's runs are too short";
  EXPECT_FALSE(fs::exists(killed / "results.csv"));
  // A leftover of the killed writer, as if it had died mid-write: the next run removes it.
  std::ofstream(runs / (".tmp.0123456789abcdef.json." + temp_host() + "." + std::to_string(pid))) << "{\"id\": \"half";
  // Another machine's, on a shared folder: never touched.
  std::ofstream(runs / ".tmp.fedcba9876543210.json.another-node.1") << "{";
  const Result again = egompc("sweep " + spec_file + " --out " + killed.string() + " --no-figures");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find(std::to_string(6 - done_before) + " run now (0 failed)"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find(std::to_string(done_before) + " were done"), std::string::npos) << again.out;
  EXPECT_EQ(count_files(runs, ".tmp.", ""), 1);
  EXPECT_TRUE(fs::exists(runs / ".tmp.fedcba9876543210.json.another-node.1"));
  const Result whole = egompc("sweep " + spec_file + " --out " + (d / "whole").string() + " --no-figures");
  ASSERT_EQ(whole.code, 0) << whole.out;
  const auto a = results_without_times(killed / "results.csv"), b = results_without_times(d / "whole" / "results.csv");
  ASSERT_EQ(a.size(), 7u);
  EXPECT_EQ(a, b);
  // A third run has nothing left to do.
  const Result third = egompc("sweep " + spec_file + " --out " + killed.string() + " --no-figures");
  EXPECT_NE(third.out.find("0 run now (0 failed)"), std::string::npos) << third.out;
  // A record that is not whole (edited, or of the wrong shape) is a run to redo, not a crash.
  fs::path some;
  for (const auto& e : fs::directory_iterator(runs))
    if (e.path().extension() == ".json") some = e.path();
  const std::string id = some.stem().string();
  std::ofstream(some, std::ios::trunc) << "{\"id\": \"" << id << "\", \"outcome\": \"done\", \"params\": 3}";
  const Result fourth = egompc("sweep " + spec_file + " --out " + killed.string() + " --no-figures");
  ASSERT_EQ(fourth.code, 0) << fourth.out;
  EXPECT_NE(fourth.out.find("1 run now (0 failed)"), std::string::npos) << fourth.out;
  EXPECT_EQ(results_without_times(killed / "results.csv"), b);
  fs::remove_all(d);
}

TEST(Cli, SweepShardsAndThreadsGiveTheResultsOfOneProcessAndTheMergeRefusesAnotherSpec) {
  const fs::path d = fresh_dir("sweep_shards");
  fs::create_directories(d);
  auto spec = nlohmann::json::parse(slurp(kSweeps + "small.json"));
  spec["scenes"] = {kScenes + "fig8.json"};
  std::ofstream(d / "spec.json") << spec.dump();
  const std::string s = (d / "spec.json").string();
  ASSERT_EQ(egompc("sweep " + s + " --out " + (d / "one").string() + " --no-figures --quiet").code, 0);
  ASSERT_EQ(egompc("sweep " + s + " --out " + (d / "threads").string() + " --jobs 2 --no-figures --quiet").code, 0);
  EXPECT_EQ(results_without_times(d / "one" / "results.csv"), results_without_times(d / "threads" / "results.csv"));
  // Two shards in two folders: neither merges alone, the merge of both gives the same results.
  const Result first = egompc("sweep " + s + " --out " + (d / "a").string() + " --shard 1/2 --no-figures");
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_NE(first.out.find("not merged"), std::string::npos) << first.out;
  ASSERT_EQ(egompc("sweep " + s + " --out " + (d / "b").string() + " --shard 2/2 --no-figures --quiet").code, 0);
  EXPECT_FALSE(fs::exists(d / "a" / "results.csv"));
  const Result lone = egompc("sweep merge " + (d / "a").string() + " --no-figures");
  EXPECT_EQ(lone.code, 2) << lone.out;
  EXPECT_NE(lone.out.find("20 of 40 runs have no results yet"), std::string::npos) << lone.out;
  const Result partial = egompc("sweep merge " + (d / "a").string() + " --partial --no-figures --out " + (d / "p").string());
  EXPECT_EQ(partial.code, 0) << partial.out;
  EXPECT_NE(partial.out.find("merged           20 of 40 runs"), std::string::npos) << partial.out;
  const Result both = egompc("sweep merge " + (d / "a").string() + " " + (d / "b").string() + " --out " + (d / "ab").string());
  ASSERT_EQ(both.code, 0) << both.out;
  EXPECT_EQ(results_without_times(d / "one" / "results.csv"), results_without_times(d / "ab" / "results.csv"));
  for (const char* ext : {".png", ".pdf", ".svg"}) EXPECT_TRUE(fs::exists(d / "ab" / "figures" / (std::string("cost") + ext))) << ext;
  const std::string svg = slurp(d / "ab" / "figures" / "cost.svg");
  EXPECT_NE(svg.find(">prediction steps h [horizon.h]</text>"), std::string::npos) << "the axis label, as text";
  EXPECT_NE(svg.find("sweep &quot;small&quot;"), std::string::npos) << "the caption names the spec";
  // Another spec: refused by the merge and by a folder that holds this one's runs.
  spec["vary"][2] = nlohmann::json::parse(R"({"seed": {"from": 1, "to": 3}})");
  std::ofstream(d / "other.json") << spec.dump();
  ASSERT_EQ(egompc("sweep " + (d / "other.json").string() + " --out " + (d / "c").string() + " --no-figures --quiet").code, 0);
  const Result mixed = egompc("sweep merge " + (d / "a").string() + " " + (d / "c").string());
  EXPECT_EQ(mixed.code, 2);
  EXPECT_NE(mixed.out.find("holds shards of another sweep spec"), std::string::npos) << mixed.out;
  const Result reuse = egompc("sweep " + (d / "other.json").string() + " --out " + (d / "one").string());
  EXPECT_EQ(reuse.code, 2);
  EXPECT_NE(reuse.out.find("holds the runs of another sweep spec"), std::string::npos) << reuse.out;
  fs::remove_all(d);
}

TEST(Cli, FiguresAreWrittenInTheFormatsAskedForWithRealText) {
  const fs::path d = fresh_dir("figures_formats");
  const Result r = egompc("figures fig3 --formats svg,pdf --scenes " + kScenes + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "fig3.svg"));
  EXPECT_TRUE(fs::exists(d / "fig3.pdf"));
  EXPECT_FALSE(fs::exists(d / "fig3.png"));
  EXPECT_TRUE(fs::exists(d / "sweeps" / "fig3" / "results.csv")) << "the figure's runs, through the sweep machinery";
  EXPECT_NE(slurp(d / "fig3.svg").find(">Fig. 3: controls over time, T = 4 x 250 ms</text>"), std::string::npos);
  EXPECT_EQ(slurp(d / "fig3.pdf").rfind("%PDF-", 0), 0u);
  const Result bad = egompc("figures fig3 --formats png,eps --out " + d.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--formats: expected some of png, pdf, svg; got \"eps\""), std::string::npos) << bad.out;
  fs::remove_all(d);
}

// Table 1 as figures writes it: every row says the EI budget its scene ran (70 d), and the
// speed-up is the paper's mean over the mean step of the five runs.
TEST(Cli, FiguresTable1GivesEachRowsEiBudget) {
  const fs::path d = fresh_dir("figures_table1");
  const Result r = egompc("figures table1 --scenes " + kScenes + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string md = slurp(d / "table1.md"), csv = slurp(d / "table1.csv");
  EXPECT_NE(md.find("| h x delta | EI evaluations an iteration | runs |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 5 x 200 | 350 | 5 | 5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 x 500 | 70 | 5 | 5 |"), std::string::npos) << md;
  EXPECT_EQ(csv.rfind("h,delta_ms,ei_evaluations,runs,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n7,500,490,5,5,"), std::string::npos) << csv;
  fs::remove_all(d);
}

TEST(Cli, FiguresDrawsTheSliceMatrixExactAndAsPartialDependence) {
  const fs::path d = fresh_dir("figures_matrix");
  const Result r = egompc("figures matrix --formats svg --scenes " + kScenes + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string exact = slurp(d / "matrix.svg"), pd = slurp(d / "matrix_pd.svg");
  EXPECT_NE(exact.find("(the others at u"), std::string::npos) << "exact slices through u_h*";
  EXPECT_NE(pd.find("partial dependence, averaged over 64 samples of the others"), std::string::npos);
  EXPECT_NE(exact, pd);
  EXPECT_FALSE(fs::exists(d / "sweeps")) << "one closed loop, no sweep";
  fs::remove_all(d);
}

TEST(Cli, RenderTakesPartialDependenceWithinItsBound) {
  const fs::path d = fresh_dir("partial_dependence");
  ASSERT_EQ(egompc("run " + kScenes + "fig8.json --out " + (d / "run").string()).code, 0);
  const std::string trace = (d / "run" / "trace.jsonl").string();
  const Result r = egompc("render " + trace + " --layout matrix --step 2 --resolution 32 --partial-dependence 8 --export-grids --out " + (d / "pd").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "pd" / "frame_00000.png"));
  const Result bad = egompc("render " + trace + " --partial-dependence 5000 --out " + (d / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--partial-dependence"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("1024"), std::string::npos) << bad.out;
  fs::remove_all(d);
}

TEST(Cli, BenchReferenceReproducesAStoredMinimumAndWritesTheTable) {
  const fs::path d = fresh_dir("bench_reference");
  const std::string inc = (d / "minima.inc").string();
  const Result r = egompc("bench reference --problems uav3,uav2-4 --runs 2 --evaluations 20000 --write " + inc);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string table = slurp(inc);
  EXPECT_NE(table.find("{1, 3, 1597.610206},"), std::string::npos) << table;  // the stored uav3 minimum
  EXPECT_NE(table.find("{2, 4, "), std::string::npos) << table;
  EXPECT_NE(r.out.find("2/2"), std::string::npos) << "both runs agree: " << r.out;
  const Result bad = egompc("bench reference --problems uav21");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--problems: unknown problem \"uav21\""), std::string::npos) << bad.out;
  fs::remove_all(d);
}

TEST(Cli, BenchEgoDrawsTheScalingFigureAndTakesMlOptions) {
  const fs::path d = fresh_dir("bench_scaling");
  const std::string svg = (d / "scaling.svg").string();
  const Result r = egompc("bench ego --problems uav1,uav2,uav2-2 --seeds 2 --ml-options '{\"refit_every\": 3}' --figure " + svg);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string text = slurp(svg);
  EXPECT_NE(text.find(">Time per EGO solve</text>"), std::string::npos);
  EXPECT_NE(text.find(">ml mode, two inputs (uav2-D)</text>"), std::string::npos);
  // Both panels on one d axis: the gap panel's ticks (drawn after the time panel's legend,
  // before its own title) start at d = 1 too, where every gap is <= 0 and not drawn.
  const std::size_t time_legend_end = text.find(">ml mode, two inputs (uav2-D)</text>");
  const std::size_t gap_title = text.find(">Gap to the reference minimum</text>");
  ASSERT_NE(gap_title, std::string::npos);
  ASSERT_LT(time_legend_end, gap_title);
  EXPECT_NE(text.substr(time_legend_end, gap_title - time_legend_end).find(">1</text>"), std::string::npos) << text;
  // The gap axis spans under two decades here: faint unlabelled lines between its 1-2-5 ticks.
  EXPECT_NE(text.find("stroke=\"#f0f0f0\""), std::string::npos);
  // Under the timing table, the machine it ran on and the kernel copy that ran.
  EXPECT_NE(r.out.find("\nmachine: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" CPUs, Kriging kernels "), std::string::npos) << r.out;
  ::setenv("EGOMPC_KERNELS", "baseline", 1);
  const Result forced = egompc("bench ego --problems uav1 --seeds 1");
  ::unsetenv("EGOMPC_KERNELS");
  ASSERT_EQ(forced.code, 0) << forced.out;
  EXPECT_NE(forced.out.find(" CPUs, Kriging kernels baseline, load average "), std::string::npos) << forced.out;
  // The JSON rows carry the machine too: the CPU, its core count, the load average, the kernel copy.
  const Result json = egompc("bench ego --problems uav1 --seeds 1 --json");
  ASSERT_EQ(json.code, 0) << json.out;
  for (const auto& row : nlohmann::json::parse(json.stdout_)) {
    const auto& m = row.at("machine");
    EXPECT_GE(m.at("cpus").get<int>(), 1);
    EXPECT_EQ(m.at("load_average").size(), 3u);
    EXPECT_FALSE(m.at("kernels").get<std::string>().empty());
    EXPECT_NE(m.at("line").get<std::string>().find(" CPUs, Kriging kernels "), std::string::npos);
  }
  const Result bad = egompc("bench ego --problems uav1 --seeds 1 --ml-options '{\"refit_evry\": 3}'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("refit_evry"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("refit_every"), std::string::npos) << "the nearest key: " << bad.out;
  fs::remove_all(d);
}

TEST(Cli, RenderTakesTheEiScaleAndRefusesAnUnknownOne) {
  const fs::path d = fresh_dir("ei_scale");
  ASSERT_EQ(egompc("run " + kScenes + "table1_1x500.json --out " + (d / "run").string()).code, 0);
  for (const char* scale : {"auto", "linear", "log"}) {
    const Result r = egompc("render " + (d / "run" / "trace.jsonl").string() + " --step 5 --ei-scale " + scale + " --out " + (d / scale).string());
    EXPECT_EQ(r.code, 0) << scale << r.out;
    EXPECT_TRUE(fs::exists(d / scale / "frame_00000.png")) << scale;
  }
  const Result bad = egompc("render " + (d / "run" / "trace.jsonl").string() + " --ei-scale decibel --out " + (d / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--ei-scale: expected auto, linear or log, got \"decibel\""), std::string::npos) << bad.out;
  fs::remove_all(d);
}

// The README cannot go stale on the main job: its sample summary is what the command prints,
// the wall times aside (the step-time line is compared from its evaluation count on).
TEST(Cli, TheReadmesSampleOfTheMainJobIsWhatTheCommandPrints) {
  const std::string readme = readme_text();
  const auto intro = readme.find("prints a summary like this one");
  ASSERT_NE(intro, std::string::npos);
  const std::vector<std::string> sample = lines_of(code_block_after(readme, intro));
  const fs::path d = fresh_dir("readme_main_job");
  const Result r = egompc("run " + kScenes + "fig8.json --out " + (d / "out" / "fig8").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::string> printed = lines_of(r.stdout_, (d / "out").string(), "out");
  ASSERT_EQ(printed.size(), sample.size()) << r.stdout_;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    if (sample[i].rfind("step time", 0) == 0) {
      ASSERT_EQ(printed[i].rfind("step time", 0), 0u);
      EXPECT_EQ(printed[i].substr(printed[i].find('(')), sample[i].substr(sample[i].find('('))) << "the evaluation count";
      continue;
    }
    EXPECT_EQ(printed[i], sample[i]) << "README line " << i + 1 << " of the sample";
  }
  fs::remove_all(d);
}

// The README's option tables are what `egompc options` prints from the options' field lists.
// The README's text between `begin` and `end` is what `egompc ARGS` prints; returns what it printed.
static std::string expect_readme_section_printed_by(const std::string& begin, const std::string& end, const std::string& args) {
  const std::string readme = readme_text();
  const auto a = readme.find(begin), b = readme.find(end);
  EXPECT_NE(a, std::string::npos) << begin;
  EXPECT_NE(b, std::string::npos) << end;
  const Result r = egompc(args);
  EXPECT_EQ(r.code, 0) << r.out;
  if (a != std::string::npos && b != std::string::npos) {
    EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), r.stdout_)
        << "regenerate the README's section: build/release/app/egompc " << args;
  }
  return r.stdout_;
}

TEST(Cli, TheReadmesOptionTablesAreWhatEgompcOptionsPrints) {
  const Result r{0, "", expect_readme_section_printed_by("<!-- egompc options: begin -->\n", "\n<!-- egompc options: end -->", "options")};
  // Every option of every solver is in them, with its range.
  for (const char* row : {"| `trust_region` | 0 | 0.25 | >= 1e-06, or 0 (the whole box) |", "| `ml_starts` | 4 | 1 | 1 to 100 |",
                          "| `smoothing` | 0 | >= 0 and < 1 |", "| `algorithm` | \"lbfgs\" | `\"slsqp\"`, `\"lbfgs\"` |"})
    EXPECT_NE(r.stdout_.find(row), std::string::npos) << row;
}

// The README's smallest program is examples/hello/main.cpp (which CTest builds against the
// installed package and runs), its opening comment aside.
TEST(Cli, TheReadmesCppExampleIsTheOneTheTestsBuild) {
  const std::string readme = readme_text();
  const auto open = readme.find("```cpp\n");
  ASSERT_NE(open, std::string::npos);
  std::string program = slurp(fs::path(EGOMPC_SOURCE_DIR) / "examples" / "hello" / "main.cpp");
  while (program.rfind("//", 0) == 0) program.erase(0, program.find('\n') + 1);
  EXPECT_EQ(code_block_after(readme, open), program);
}

// Every flag the README's command synopses name is one the command takes: each line of a code
// block that starts "egompc COMMAND" (and "egompc bench KIND") is checked against that
// command's --help.
TEST(Cli, EveryFlagInTheReadmesSynopsesIsInTheCommandsHelp) {
  const std::string readme = readme_text();
  std::map<std::string, std::string> help;
  int checked = 0;
  bool in_block = false;
  std::istringstream lines(readme);
  std::string command;  // the synopsis a continuation line belongs to
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("```", 0) == 0) {
      in_block = !in_block;
      command.clear();
      continue;
    }
    if (!in_block) continue;
    const std::string text = l.substr(0, l.find('#'));
    std::istringstream words(text);
    std::string w0, w1, w2;
    words >> w0 >> w1 >> w2;
    if (w0 == "egompc" && !w1.empty() && w1[0] != '-' && w1 != "COMMAND") {
      command = w1 == "bench" || (w1 == "sweep" && w2 == "merge") ? w1 + " " + w2 : w1;
    } else if (!(w0.rfind("[", 0) == 0 && !command.empty())) {
      command.clear();
      continue;
    }
    if (!help.count(command)) {
      const Result r = egompc(command + " --help");
      ASSERT_EQ(r.code, 0) << command << ": " << r.out;
      help[command] = r.stdout_;
    }
    for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at + 2)) {
      std::size_t e = at + 2;
      while (e < text.size() && (std::isalnum(static_cast<unsigned char>(text[e])) || text[e] == '-')) ++e;
      const std::string flag = text.substr(at, e - at);
      if (flag == "--help") continue;
      EXPECT_NE(help[command].find("  " + flag + " "), std::string::npos) << "egompc " << command << ": " << flag;
      ++checked;
      at = e - 2;
    }
  }
  EXPECT_GT(checked, 40);
}

// The README's sweep example: its spec is the file, the sweep prints what the README shows (the
// wall time aside; the list of files up to its "..."), and the README's table rows are rows of
// the table it writes, column by column.
TEST(Cli, TheReadmesSweepExampleIsTheSpecFileAndWhatTheSweepPrintsAndWrites) {
  const std::string readme = readme_text();
  const std::string spec = slurp(fs::path(EGOMPC_SOURCE_DIR) / "scenes" / "sweeps" / "solvers_zone.json");
  EXPECT_NE(readme.find("```json\n" + spec + "```\n"), std::string::npos) << "the README shows scenes/sweeps/solvers_zone.json";
  const auto cmd = readme.find("egompc sweep scenes/sweeps/solvers_zone.json --jobs 2");
  ASSERT_NE(cmd, std::string::npos);
  const auto close = readme.find("```\n", cmd) + 4;  // the end of the command's block; the output's is next
  const std::vector<std::string> sample = lines_of(code_block_after(readme, close));
  ASSERT_EQ(sample.size(), 3u);
  const fs::path d = fresh_dir("readme_sweep");
  const Result r = egompc("sweep " + kScenes + "sweeps/solvers_zone.json --jobs 2 --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::string> printed = lines_of(r.stdout_, (d / "out").string(), "out/sweeps/solvers_zone");
  ASSERT_EQ(printed.size(), 3u) << r.stdout_;
  const auto time_aside = [](const std::string& l) { return l.substr(0, l.find(" in ", l.find("failed"))) + l.substr(l.find(" s, ")); };
  EXPECT_EQ(time_aside(printed[0]), time_aside(sample[0]));
  EXPECT_EQ(printed[1], sample[1]);
  EXPECT_EQ(printed[2].substr(0, sample[2].find("...")), sample[2].substr(0, sample[2].find("...")));
  // The README's rows of tables/by_solver.md, in its columns.
  const auto cells = [](const std::string& row) {
    std::vector<std::string> c;
    std::istringstream in(row.substr(1));
    for (std::string x; std::getline(in, x, '|');) c.push_back(x.substr(1, x.size() - 2));
    return c;
  };
  const auto header_at = readme.find("| scene | solver | horizon.h | runs | reached |", close);
  ASSERT_NE(header_at, std::string::npos);
  std::istringstream rows(readme.substr(header_at));
  std::string header_line;
  std::getline(rows, header_line);
  const std::vector<std::string> header = cells(header_line);
  std::istringstream t(slurp(d / "out" / "tables" / "by_solver.md"));
  std::string table_header_line;
  std::getline(t, table_header_line);
  const std::vector<std::string> table_header = cells(table_header_line);
  std::getline(t, table_header_line);  // |---|
  std::map<std::string, std::vector<std::string>> table;  // by scene, solver, h
  for (std::string l; std::getline(t, l) && l.rfind("| ", 0) == 0;) {
    const auto c = cells(l);
    table[c[0] + "/" + c[1] + "/" + c[2]] = c;
  }
  int compared = 0;
  std::string l;
  std::getline(rows, l);  // |---|
  while (std::getline(rows, l) && l.rfind("| ", 0) == 0) {
    const auto c = cells(l);
    ASSERT_TRUE(table.count(c[0] + "/" + c[1] + "/" + c[2])) << l;
    const auto& full = table[c[0] + "/" + c[1] + "/" + c[2]];
    for (std::size_t k = 0; k < header.size(); ++k) {
      const auto col = std::find(table_header.begin(), table_header.end(), header[k]) - table_header.begin();
      ASSERT_LT(static_cast<std::size_t>(col), table_header.size()) << header[k];
      EXPECT_EQ(c[k], full[static_cast<std::size_t>(col)]) << l << " column " << header[k];
      ++compared;
    }
  }
  EXPECT_EQ(compared, 8 * 7);
  fs::remove_all(d);
}

// The README's scene by example is a scene: it reads, and every key of its solver object is one
// the options take.
TEST(Cli, TheReadmesSceneByExampleIsAValidScene) {
  const std::string readme = readme_text();
  const auto intro = readme.find("The schema, by example");
  ASSERT_NE(intro, std::string::npos);
  const fs::path d = fresh_dir("readme_scene");
  fs::create_directories(d);
  std::ofstream(d / "scene.json") << code_block_after(readme, intro);
  const Result r = egompc("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.stdout_.find("scene            fig8 (seed 1, solver ego-paper)"), std::string::npos) << r.stdout_;
  fs::remove_all(d);
}

// The README's table of the window's script actions is what `egompc gui --actions` prints from the
// one list the script checker reads.
TEST(Cli, TheReadmesTableOfWindowActionsIsWhatGuiActionsPrints) {
  const Result r{0, "", expect_readme_section_printed_by("<!-- egompc gui actions: begin -->\n",
                                                         "<!-- egompc gui actions: end -->", "gui --actions")};
  for (const char* row : {"| `drag_vertex` | `zone`, `vertex`, `to` | - |", "| `sleep` | - | `seconds` |"})
    EXPECT_NE(r.stdout_.find(row), std::string::npos) << row;
}
