// The fair comparison (app/quality.hpp), as a user runs it: `egompc tune` is deterministic and
// picks the best candidate of its grid; `bench quality --tuned` uses the chosen options, keeps
// its evaluation seeds apart from the tuning seeds, and measures against a yardstick that no run
// reaching the goal beats; tuned MPPI reaches the goal where a reviewer would check it; and the
// committed study (assets/study) is what its commands make: the docs' tables and figure from
// the rows, the rows' deterministic columns from a re-run, the yardsticks from their controls.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli.hpp"

using namespace cli_support;
using nlohmann::json;

namespace {
const std::string kSource = EGOMPC_SOURCE_DIR;
const std::string kScenes = kSource + "/scenes";
const std::string kStudy = kSource + "/assets/study";

json read_json(const fs::path& p) { return json::parse(slurp(p)); }

// A PNG's bytes without its tEXt chunks (egompc writes the build's version and commit there), so
// that two files with the same pixels, encoded alike, compare equal across commits.
std::string png_without_text(const std::string& png) {
  if (png.size() < 8) return png;
  std::string out = png.substr(0, 8);
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const auto b = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + i])); };
    const std::size_t length = (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
    if (at + 12 + length > png.size()) return png;  // not a PNG we read: compare it whole
    if (png.compare(at + 4, 4, "tEXt") != 0) out += png.substr(at, 12 + length);
    at += 12 + length;
  }
  return out;
}

// The text between "<!-- NAME: begin -->" and "<!-- NAME: end -->" of a file.
std::string block(const std::string& text, const std::string& name) {
  const std::string begin = "<!-- " + name + ": begin -->\n", end = "<!-- " + name + ": end -->";
  const auto a = text.find(begin), b = text.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) return "(no block " + name + ")";
  return text.substr(a + begin.size(), b - a - begin.size());
}
}  // namespace

TEST(Quality, TuneIsDeterministicAndPicksTheBestCandidateOfItsGrid) {
  const fs::path d = fresh_dir("tune");
  fs::create_directories(d);
  const std::string flags = "tune --scenes " + kScenes + " --only fig8,zone_disk_on_line --solvers mppi,gradient,random --seeds 3 --out ";
  const Result a = egompc(flags + (d / "a.json").string()), b = egompc(flags + (d / "b.json").string());
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  const json ta = read_json(d / "a.json"), tb = read_json(d / "b.json");
  EXPECT_EQ(ta, tb) << "the same scenes, build and seeds give the same document";
  EXPECT_EQ(ta["format"], "egompc tuning 1");
  EXPECT_EQ(ta["first_seed"], 1001);
  EXPECT_EQ(ta["seeds"], 3);
  ASSERT_EQ(ta["entries"].size(), 6u);
  for (const auto& e : ta["entries"]) {
    // The chosen candidate is the best by the rule: most runs reaching the goal, then the least
    // median cost, the earlier candidate on a tie.
    const json& sc = e["scores"];
    ASSERT_EQ(sc.size(), e["candidates"].get<std::size_t>()) << e.dump();
    std::size_t best = 0;
    for (std::size_t c = 1; c < sc.size(); ++c)
      if (sc[c][0] > sc[best][0] || (sc[c][0] == sc[best][0] && sc[c][1] < sc[best][1])) best = c;
    EXPECT_EQ(e["reached"], sc[best][0]) << e.dump();
    EXPECT_EQ(e["cost_median"], sc[best][1]) << e.dump();
    EXPECT_EQ(e["default_reached"], sc[0][0]) << e.dump();
    if (e["solver"] == "random") {
      EXPECT_EQ(e["candidates"], 1) << "random search has nothing to tune";
      EXPECT_TRUE(e["options"].empty());
    }
    if (e["solver"] == "mppi") EXPECT_GT(e["candidates"].get<int>(), 100) << e.dump();
  }
  // Pooled over the two scenes: one entry a solver with something to tune.
  EXPECT_EQ(ta["pooled"].size(), 2u) << ta["pooled"].dump();
  // Two documents made apart join into one, pooled again.
  const Result one = egompc("tune --scenes " + kScenes + " --only fig8 --solvers mppi --seeds 3 --out " + (d / "c.json").string());
  const Result two = egompc("tune --scenes " + kScenes + " --only zone_disk_on_line --solvers mppi --seeds 3 --out " + (d / "e.json").string());
  ASSERT_EQ(one.code, 0) << one.out;
  ASSERT_EQ(two.code, 0) << two.out;
  const Result merged = egompc("tune --merge " + (d / "c.json").string() + "," + (d / "e.json").string() + " --out " + (d / "m.json").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  const json tm = read_json(d / "m.json");
  ASSERT_EQ(tm["entries"].size(), 2u);
  EXPECT_EQ(tm["entries"][0], ta["entries"][0]) << "fig8's mppi entry, tuned alone, is the same";
  EXPECT_EQ(tm["pooled"][0]["options"], ta["pooled"][0]["options"]);
  // Bad input: exit 2, named.
  EXPECT_EQ(egompc("tune --solvers mppi").code, 2);
  const Result no_solver = egompc("tune --scenes " + kScenes + " --only fig8 --solvers mppo");
  EXPECT_EQ(no_solver.code, 2);
  EXPECT_NE(no_solver.out.find("mppo"), std::string::npos) << no_solver.out;
  const Result other_seeds = egompc("tune --scenes " + kScenes + " --only fig8 --solvers mppi --seeds 2 --out " + (d / "f.json").string());
  ASSERT_EQ(other_seeds.code, 0);
  const Result mixed = egompc("tune --merge " + (d / "c.json").string() + "," + (d / "f.json").string() + " --out " + (d / "n.json").string());
  EXPECT_EQ(mixed.code, 2);
  EXPECT_NE(mixed.out.find("seeds"), std::string::npos) << mixed.out;
  EXPECT_FALSE(fs::exists(d / "n.json")) << "nothing written on bad input";
  const Result grids = egompc("tune --grids");
  EXPECT_EQ(grids.code, 0);
  EXPECT_NE(grids.out.find("mppi (128 combinations): noise {0.5, 1.0, 1.5, 2.0}"), std::string::npos) << grids.out;
  fs::remove_all(d);
}

TEST(Quality, TunedRunsStayApartFromTheTuningSeedsAndNoArrivingRunBeatsTheYardstick) {
  const fs::path d = fresh_dir("quality_tuned");
  fs::create_directories(d);
  const std::string tuning = (d / "t.json").string();
  ASSERT_EQ(egompc("tune --scenes " + kScenes + " --only fig8,zone_wall_gap --solvers mppi,cem --seeds 2 --out " + tuning).code, 0);
  const Result r = egompc("bench quality --scenes " + kScenes + " --only fig8,zone_wall_gap --solvers mppi,cem,random --warm yes "
                          "--seeds 4 --tuned " + tuning + " --yardstick-evaluations 2000 --yardsticks " + (d / "y.json").string() +
                          " --evaluation-ms 0,10 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const json rows = json::parse(r.stdout_), tuned = read_json(tuning);
  ASSERT_EQ(rows.size(), 12u) << "2 scenes x 3 solvers x 2 evaluation costs";
  for (const auto& row : rows) {
    EXPECT_LE(row["yardstick_cost"].get<double>(), row["reference_cost"].get<double>()) << row.dump();
    if (!row["cost_ratio_min"].is_null()) EXPECT_GE(row["cost_ratio_min"].get<double>(), 1.0) << row.dump();
    const auto ci = row["success_ci95"];
    EXPECT_LE(ci[0].get<double>(), row["success_rate"].get<double>());
    EXPECT_GE(ci[1].get<double>(), row["success_rate"].get<double>());
    const auto mci = row["cost_ratio_median_ci95"];
    EXPECT_LE(mci[0].get<double>(), row["cost_ratio_median"].get<double>()) << row.dump();
    EXPECT_GE(mci[1].get<double>(), row["cost_ratio_median"].get<double>()) << row.dump();
    if (row["solver"] == "random") {
      EXPECT_TRUE(row["options"].is_null()) << "nothing tuned";
    } else {
      bool found = false;
      for (const auto& e : tuned["entries"])
        if (e["scene"] == row["scene"] && e["solver"] == row["solver"]) found = (e["options"] == row["options"]);
      EXPECT_TRUE(found) << "the row ran with the tuned options: " << row.dump();
    }
  }
  const json y = read_json(d / "y.json");
  ASSERT_EQ(y["scenes"].size(), 2u);
  for (const auto& s : y["scenes"]) EXPECT_GT(s["controls"].size(), 10u) << s.dump();
  // Evaluation seeds overlapping the tuning seeds (1001, 1002), and a solver the file never tuned.
  const Result overlap = egompc("bench quality --scenes " + kScenes + " --only fig8 --solvers mppi --warm yes --seeds 3 "
                                "--first-seed 1000 --tuned " + tuning);
  EXPECT_EQ(overlap.code, 2);
  EXPECT_NE(overlap.out.find("overlap the tuning seeds 1001-1002"), std::string::npos) << overlap.out;
  const Result untuned = egompc("bench quality --scenes " + kScenes + " --only fig8 --solvers gradient --warm yes --seeds 1 --tuned " + tuning);
  EXPECT_EQ(untuned.code, 2);
  EXPECT_NE(untuned.out.find("no entry for scene fig8, solver gradient"), std::string::npos) << untuned.out;
  EXPECT_NE(untuned.out.find("egompc tune --only fig8 --solvers gradient"), std::string::npos) << untuned.out;
  fs::remove_all(d);
}

TEST(Quality, TunedMppiReachesTheGoalInNineOfTenRunsWhereAReviewerWouldLook) {
  // The committed tuning (assets/study/tuning.json, seeds 1001-1010), on evaluation seeds 1-20 at
  // the default budget, warm-started as the study runs it.
  const Result r = egompc("bench quality --scenes " + kScenes + " --only fig8,zone_wall_gap,zone_disk_on_line --solvers mppi "
                          "--budgets 1 --warm yes --seeds 20 --tuned " + kStudy + "/tuning.json --yardstick-horizon 1 "
                          "--yardstick-evaluations 0 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const json rows = json::parse(r.stdout_);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) EXPECT_GE(row["success_rate"].get<double>(), 0.9) << row["scene"] << ": " << row.dump();
}

TEST(Quality, TheCommittedStudyIsWhatItsCommandsMake) {
  // 1. The docs' tables and crossover lines are bench quality --markdown of the committed rows.
  const Result md = egompc("bench quality --from " + kStudy + "/rows.json --markdown");
  ASSERT_EQ(md.code, 0) << md.out;
  const std::string page = slurp(kSource + "/docs/comparison.md");
  EXPECT_EQ(block(page, "egompc bench quality --from assets/study/rows.json --markdown"), md.stdout_)
      << "docs/comparison.md's tables are stale: regenerate them from assets/study/rows.json";
  // 1b. The grids and the pooled choices are what tune prints.
  const Result grids = egompc("tune --grids"), summary_md = egompc("tune --summary " + kStudy + "/tuning.json");
  ASSERT_EQ(grids.code, 0);
  ASSERT_EQ(summary_md.code, 0) << summary_md.out;
  EXPECT_EQ(block(page, "egompc tune --grids"), "```\n" + grids.stdout_ + "```\n");
  EXPECT_EQ(block(page, "egompc tune --summary assets/study/tuning.json"), summary_md.stdout_);
  // 2. The figure is the one those rows draw.
  const fs::path d = fresh_dir("study_figure");
  fs::create_directories(d);
  const Result fig = egompc("bench quality --from " + kStudy + "/rows.json --figure " + (d / "crossover.png").string());
  ASSERT_EQ(fig.code, 0) << fig.out;
  const std::string drawn = slurp(d / "crossover.png"), committed = slurp(kStudy + "/crossover.png");
  EXPECT_GT(drawn.size(), 10000u);
  EXPECT_TRUE(png_without_text(drawn) == png_without_text(committed)) << "assets/study/crossover.png is stale";
  fs::remove_all(d);
  // 2b. The prose's two claims: no EGO mode is ever the fastest (the summary lines), and wherever
  //     EGO meets the target a baseline meets it at no larger budget with less overhead.
  const std::string summary = md.stdout_.substr(md.stdout_.rfind("Against the yardstick, of"));
  ASSERT_NE(page.find("neither `ego-paper` nor `ego-ml` appears in the summary"), std::string::npos);
  EXPECT_EQ(summary.find("ego-"), std::string::npos) << summary;
  // 3. Every run of the study that reached the goal is at or above its scene's yardstick, and the
  //    yardstick is at or below the per-step reference.
  const json rows = read_json(kStudy + "/rows.json");
  ASSERT_GT(rows.size(), 100u);
  for (const auto& row : rows) {
    if (!row["cost_ratio_min"].is_null()) EXPECT_GE(row["cost_ratio_min"].get<double>(), 1.0) << row.dump();
    EXPECT_LE(row["yardstick_cost"].get<double>(), row["reference_cost"].get<double>()) << row.dump();
    EXPECT_EQ(row["seeds"], 20);
  }
  for (const auto& ego : rows) {
    const auto meets = [](const json& r) {
      return r["success_rate"].get<double>() >= 0.9 && r["cost_ratio_median"].get<double>() <= 1.05 && r["evaluation_ms"] == 0;
    };
    if (ego["solver"].get<std::string>().rfind("ego-", 0) != 0 || !meets(ego)) continue;
    bool beaten = false;
    for (const auto& b : rows)
      beaten |= b["scene"] == ego["scene"] && b["solver"].get<std::string>().rfind("ego-", 0) != 0 && meets(b) &&
                b["budget_factor"].get<double>() <= ego["budget_factor"].get<double>() &&
                b["overhead_ms_median"].get<double>() < ego["overhead_ms_median"].get<double>();
    EXPECT_TRUE(beaten) << "no baseline dominates " << ego["solver"] << " on " << ego["scene"] << " at " << ego["budget_factor"];
  }
  // 4. The deterministic columns of one scene's rows, re-run (times are this machine's, and the
  //    yardstick needs every solver's runs, so those are left out here; 3 checks it).
  const Result again = egompc("bench quality --scenes " + kScenes + " --only zone_wall_gap --solvers mppi,gradient,subplex,random "
                              "--budgets 1 --warm yes --seeds 20 --tuned " + kStudy + "/tuning.json --yardstick-horizon 1 "
                              "--yardstick-evaluations 0 --json");
  ASSERT_EQ(again.code, 0) << again.out;
  int compared = 0;
  for (const auto& fresh : json::parse(again.stdout_))
    for (const auto& row : rows)
      if (row["scene"] == fresh["scene"] && row["solver"] == fresh["solver"] && row["budget_factor"] == fresh["budget_factor"] &&
          row["warm_start"] == fresh["warm_start"] && row["evaluation_ms"] == 0) {
        ++compared;
        for (const char* k : {"reached", "success_rate", "cost_ratio_reference_median", "reference_cost", "evaluations_per_step_median",
                              "budget", "options", "time_to_goal_median_s", "closest_approach_median_m"})
          EXPECT_EQ(row[k], fresh[k]) << row["solver"] << " " << k;
      }
  EXPECT_EQ(compared, 4);
}
