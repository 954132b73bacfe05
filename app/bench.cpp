// `egompc bench ...`: benchmarks, printed as tables (or JSON), each figure a median over
// seeds or repetitions, never a single timing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sys/stat.h>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include <stb_image.h>
#include <stb_image_write.h>

#include "app/cli.hpp"
#include "app/render_support.hpp"
#include "app/commands.hpp"
#include "app/crossover.hpp"
#include "app/run_support.hpp"
#include "engine/io/json_io.hpp"
#include "app/table.hpp"
#include "engine/gp/kernels.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/ego.hpp"
#include "engine/mpc/simulate.hpp"
#include "engine/io/statistics.hpp"
#include "engine/opt/test_problems.hpp"
#include "render/canvas.hpp"
#include "render/charts.hpp"
#include "render/image.hpp"
#include "render/video.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

namespace egompc::app {

using namespace egompc::engine;

// Debian's libstb defines it; its header declares it only inside the implementation.
extern "C" unsigned char* stbi_write_png_to_mem(const unsigned char* pixels, int stride_bytes, int x, int y, int n,
                                                int* out_len);

// "machine: CPU (family F, model M), N CPUs, Kriging kernels COPY": printed under every timing
// table, since a time means little without the CPU it was taken on and the kernel copy that
// ran (engine/gp/kernels.hpp; the README's "Measured" has one solve 1.4 to 2.7 x slower on a
// Zen 2 without AVX-512 than on a Zen 4 with it).
namespace {

// The first CPU's name, family and model from /proc/cpuinfo: read once, they do not change.
const std::string& cpu_name() {
  static const std::string name = [] {
    std::string model = "unknown CPU", family, number;
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) {
        if (line.empty() && model != "unknown CPU") break;  // the first processor's block is enough
        continue;
      }
      std::string key = line.substr(0, colon), value = colon + 2 <= line.size() ? line.substr(colon + 2) : "";
      while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
      if (key == "model name" && !value.empty()) model = value;
      else if (key == "cpu family") family = value;
      else if (key == "model") number = value;
    }
    if (!family.empty() && !number.empty()) model += " (family " + family + ", model " + number + ")";
    return model;
  }();
  return name;
}

// The load averages over 1, 5 and 15 minutes, now; empty without /proc/loadavg.
std::vector<double> load_average() {
  std::ifstream avg("/proc/loadavg");
  double l1 = 0, l5 = 0, l15 = 0;
  if (avg >> l1 >> l5 >> l15) return {l1, l5, l15};
  return {};
}

// "CPU, N CPUs, Kriging kernels COPY[, load average L1 L5 L15]".
std::string machine_text(const std::vector<double>& load) {
  std::string text = cpu_name() + ", " + std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                     " CPUs, Kriging kernels " + engine::kernels::active().name;
  if (load.size() == 3) {
    char b[64];
    std::snprintf(b, sizeof b, ", load average %.2f %.2f %.2f", load[0], load[1], load[2]);
    text += b;
  }
  return text;
}

}  // namespace

// A flag whose value is a JSON text (--paper-options, --ml-options): parsed, or a usage error.
Json json_flag(const Args& args, const char* flag) {
  try {
    return Json::parse(args.value(flag));
  } catch (const std::exception& e) {
    throw UsageError(flag, std::string("is not JSON: ") + e.what());
  }
}

// --figure FILE: a .png, .pdf or .svg file in a folder that can be written (made if needed).
std::string figure_flag(const Args& args) {
  const std::string figure = args.value("--figure", "");
  if (figure.empty()) return figure;
  const std::string ext = std::filesystem::path(figure).extension().string();
  if (ext != ".png" && ext != ".pdf" && ext != ".svg")
    throw UsageError("--figure", "expected a file ending in .png, .pdf or .svg, got \"" + figure + "\"");
  const std::string folder = std::filesystem::path(figure).parent_path().string();
  check_output_folder(folder.empty() ? "." : folder, "--figure");
  prepare_output_folder(folder.empty() ? "." : folder, "--figure");
  return figure;
}

std::string machine_line() { return "machine: " + machine_text(load_average()); }

Json machine_json() {
  const std::vector<double> load = load_average();
  Json j{{"line", machine_text(load)},
         {"cpus", std::max(1u, std::thread::hardware_concurrency())},
         {"kernels", engine::kernels::active().name}};
  if (!load.empty()) j["load_average"] = load;
  return j;
}

namespace {

std::vector<std::string> all_problem_names() {
  return {"branin", "hartmann6", "uav1", "uav2", "uav3", "uav4", "uav5", "uav6", "uav7"};
}

// "uavD" (one input, d = h in 1..20) and "uav2-D" (two inputs, d = 2h even in 2..20).
TestProblem problem_by_name(const std::string& name) {
  if (name == "branin") return branin_problem();
  if (name == "hartmann6") return hartmann6_problem();
  auto number = [](const std::string& s, int& d) {
    if (s.empty() || s.size() > 2 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
    d = std::stoi(s);
    return true;
  };
  int d = 0;
  if (name.rfind("uav2-", 0) == 0 && number(name.substr(5), d) && d >= 2 && d <= kMaxUavDim && d % 2 == 0) return uav2_problem(d);
  if (name.rfind("uav", 0) == 0 && number(name.substr(3), d) && d >= 1 && d <= kMaxUavDim) return uav_problem(d);
  throw UsageError("--problems", "unknown problem \"" + name +
                                     "\"; expected branin, hartmann6, uavD (one input, D = 1..20) or uav2-D (two inputs, D = 2, 4, ..., 20)");
}


// How time per solve and gap grow with d, log-log: a series per mode and UAV family (one input
// solid, two inputs dashed), medians with 10-90 % bands, from bench ego's rows.
void draw_scaling_figure(const Json& rows, const std::vector<std::string>& modes, int seeds, const std::string& file) {
  using namespace egompc::render;
  std::vector<BandSeries> time, gap;
  std::vector<bool> dashed;
  for (const std::string family : {"uav", "uav2-"})
    for (const auto& mode : modes) {
      BandSeries t, g;
      t.label = g.label = mode + (family == "uav" ? " mode, one input (uavD)" : " mode, two inputs (uav2-D)");
      if (mode == "random") t.label = g.label = std::string("random search") + (family == "uav" ? ", one input" : ", two inputs");
      if (mode == "bobyqa") t.label = g.label = std::string("BOBYQA") + (family == "uav" ? ", one input" : ", two inputs");
      for (const auto& r : rows) {
        const std::string name = r.at("problem").get<std::string>();
        const bool two = name.rfind("uav2-", 0) == 0, one = !two && name.rfind("uav", 0) == 0;
        if (r.at("mode") != mode || (family == "uav" ? !one : !two)) continue;
        const double d = r.at("d").get<double>();
        t.x.push_back(d), g.x.push_back(d);
        t.centre.push_back(r.at("median_ms")), t.lo.push_back(r.at("p10_ms")), t.hi.push_back(r.at("p90_ms"));
        g.centre.push_back(r.at("median_gap")), g.lo.push_back(r.at("p10_gap")), g.hi.push_back(r.at("p90_gap"));
      }
      if (t.x.empty()) continue;
      time.push_back(t), gap.push_back(g), dashed.push_back(family != "uav");
    }
  if (time.empty()) throw UsageError("--figure", "needs UAV problems among --problems (uavD, uav2-D)");
  // Both panels on the d range of every problem run, so that they read side by side (a gap of 0
  // at d = 1 would otherwise start the gap panel's axis further right).
  double d_lo = 1e300, d_hi = 0;
  for (const auto& s : time)
    for (double d : s.x) d_lo = std::min(d_lo, d), d_hi = std::max(d_hi, d);
  if (!(d_hi > d_lo)) d_lo = d_hi = 0;  // one d: each panel's own range
  const int w = 1400, h = 640;
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag("auto");
  Renderer r(*ctx);
  auto draw = [&](Canvas c) {
    c.AddRectFilled({0, 0}, {static_cast<float>(w), static_cast<float>(h)}, rgba(255, 255, 255));
    draw_loglog_chart(r, c, {0, 0, w / 2.0f, h - 24.0f}, time, "Time per EGO solve", "d (decision variables)", "ms per solve",
                      dashed, d_lo, d_hi);
    draw_loglog_chart(r, c, {w / 2.0f, 0, w / 2.0f, h - 24.0f}, gap, "Gap to the reference minimum", "d (decision variables)",
                      "best found - minimum", dashed, d_lo, d_hi);
    draw_caption(r, c, {0, 0, static_cast<float>(w), static_cast<float>(h)},
                 "egompc bench ego, " + engine::version_string() + ": medians and 10-90 % of " + std::to_string(seeds) +
                     " seeds per point; gaps <= 0 (the reference minimum reached, to its rounding) are not drawn (log scale).");
  };
  write_figure(r, file, w, h, draw);
  std::printf("wrote %s\n", file.c_str());
}

int bench_ego(int argc, char** argv, int first) {
  Args args("egompc bench ego [flags]",
            "Times full EGO solves and measures their quality: for each problem and mode, over\n"
            "several seeds, the median and spread of the wall time per solve and of the gap between\n"
            "the best value found and the known minimum. Problems: Branin, Hartmann-6, and the\n"
            "first NMPC step of the paper's UAV problem (eq. 16): uavD for one input and d = 1..20,\n"
            "uav2-D for two inputs (turn rate and speed) and d = 2, 4, ..., 20; their minima are\n"
            "recomputed by 'egompc bench reference'.\n"
            "Modes: paper (SE, unit length-scale, simple Kriging, EI over the whole box) and ml\n"
            "(ours: Matern 5/2, ordinary Kriging, ML length-scales and nugget, EI within a trust\n"
            "region of the best point that halves after three iterations without improvement,\n"
            "the last two iterations on the mean, a design of at most 80 points with the rest of\n"
            "the budget on EI iterations); random is random search with EGO's budget; bobyqa is\n"
            "NLopt's BOBYQA (Powell 2009: quadratic models in a trust region; the subplex solver\n"
            "with algorithm bobyqa) from one uniform draw, with EGO's budget.",
            {{"--seeds", "N", "seeds per problem and mode (default 20)"},
             {"--problems", "LIST", "comma-separated: branin, hartmann6, uavD (D = 1..20), uav2-D (D = 2, 4, ..., 20); default branin,hartmann6,uav1,...,uav7"},
             {"--modes", "LIST", "comma-separated among paper,ml,random,bobyqa (default paper,ml)"},
             {"--figure", "FILE", "also draw how time and gap grow with d over the UAV problems, log-log (.png, .pdf or .svg)"},
             {"--ml-options", "JSON", "ml mode's EGO options changed, as a scene's solver.ego object, e.g. '{\"refit_every\": 1}'"},
             {"--paper-options", "JSON", "paper mode's EGO options changed, likewise, e.g. '{\"ei_evaluations_per_dimension\": 80}'"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const std::string figure = figure_flag(args);
  const int seeds = static_cast<int>(args.integer("--seeds", 20, 1, 100000));
  // A mode's preset with the flag's changes, read as a scene's solver.ego object.
  const auto mode_options = [&](const char* flag, const EgoOptions& preset) {
    return args.has(flag) ? ego_options_from_json(json_flag(args, flag), flag, preset) : preset;
  };
  const EgoOptions ml = mode_options("--ml-options", ml_ego_options());
  const EgoOptions paper = mode_options("--paper-options", paper_ego_options());
  const std::vector<std::string> problems =
      args.has("--problems") ? split_list(args.value("--problems")) : all_problem_names();
  const std::vector<std::string> modes = split_list(args.value("--modes", "paper,ml"));
  for (const auto& m : modes)
    if (m != "paper" && m != "ml" && m != "random" && m != "bobyqa")
      throw UsageError("--modes", "unknown mode \"" + m + "\"; expected some of paper, ml, random, bobyqa");
  std::vector<TestProblem> resolved;
  for (const auto& p : problems) resolved.push_back(problem_by_name(p));  // validate all before any work

  Json rows = Json::array();
  Table table({"problem", "d", "mode", "seeds", "evals", "median_ms", "p10_ms", "p90_ms", "fit_ms", "search_ms",
               "objective_ms", "median_gap", "p10_gap", "p90_gap"});
  for (const TestProblem& p : resolved) {
    for (const auto& mode : modes) {
      const EgoOptions o = mode == "paper" ? paper : ml;
      std::vector<double> ms, gap, fit, search, obj, evals;
      for (int s = 1; s <= seeds; ++s) {
        Rng rng(static_cast<std::uint64_t>(s));
        SolveResult r;
        if (mode == "random") {
          r = RandomSearchSolver(o).minimize(p.f, p.box, rng, {});
        } else if (mode == "bobyqa") {
          // One start, drawn uniformly from the box by the seed: the local search's nominal plan.
          SubplexOptions local;
          local.algorithm = "bobyqa";
          local.starts = 1;
          Eigen::VectorXd x0;
          p.box.draw_uniform(rng, x0);
          WarmStart from;
          from.points = x0.transpose();
          r = subplex_minimize(p.f, p.box, local, o.evaluations_for(p.box.dim()), rng, from);
        } else {
          r = EgoSolver(o).minimize(p.f, p.box, rng, {});
        }
        ms.push_back(r.elapsed_ms);
        gap.push_back(r.y_best - p.minimum);
        fit.push_back(r.fit_ms);
        search.push_back(r.search_ms);
        obj.push_back(r.objective_ms);
        evals.push_back(r.evaluations);
      }
      Json row{{"problem", p.name},
               {"d", p.box.dim()},
               {"mode", mode},
               {"seeds", seeds},
               {"evaluations_median", median(evals)},
               {"median_ms", median(ms)},
               {"p10_ms", quantile(ms, 0.1)},
               {"p90_ms", quantile(ms, 0.9)},
               {"fit_ms_median", median(fit)},
               {"search_ms_median", median(search)},
               {"objective_ms_median", median(obj)},
               {"median_gap", median(gap)},
               {"p10_gap", quantile(gap, 0.1)},
               {"p90_gap", quantile(gap, 0.9)},
               {"minimum", p.minimum}};
      row["machine"] = machine_json();
      rows.push_back(row);
      table.add({p.name, std::to_string(p.box.dim()), mode, std::to_string(seeds), fixed(median(evals), 0),
                 fixed(median(ms), 2), fixed(quantile(ms, 0.1), 2), fixed(quantile(ms, 0.9), 2), fixed(median(fit), 2),
                 fixed(median(search), 2), fixed(median(obj), 3), fixed(median(gap), 4), fixed(quantile(gap, 0.1), 4),
                 fixed(quantile(gap, 0.9), 4)});
    }
  }
  if (args.has("--json")) {
    std::printf("%s\n", rows.dump(2).c_str());
  } else {
    table.print(stdout);
    std::printf("\ntimes: wall ms per full solve (fit = Kriging fits, search = EI maximization by ARS,\n"
                "objective = cost evaluations); gap = best value found - known minimum; %d seeds.\n%s\n", seeds,
                machine_line().c_str());
  }
  if (!figure.empty()) draw_scaling_figure(rows, modes, seeds, figure);
  return 0;
}

// The procedure behind the stored reference minima (engine/opt/uav_minima.inc): for each of
// `runs` seeds, adaptive random search with `evaluations` evaluations from uniform draws, then
// projected BFGS on central finite differences from its best point; the best of all runs.
struct ReferenceMinimum {
  double best = 0.0;
  int agreeing = 0;  // runs within 1e-6 (relative) of the best: how sure the number is
};
ReferenceMinimum reference_minimum(const TestProblem& p, int runs, int evaluations) {
  std::vector<double> values;
  for (int r = 1; r <= runs; ++r) values.push_back(search_minimum(p, evaluations, static_cast<std::uint64_t>(r)));
  ReferenceMinimum m;
  m.best = *std::min_element(values.begin(), values.end());
  for (const double v : values) m.agreeing += v - m.best <= 1e-6 * std::max(1.0, std::abs(m.best));
  return m;
}

int bench_reference(int argc, char** argv, int first) {
  Args args("egompc bench reference [flags]",
            "Recomputes the reference minima of the UAV problems that bench ego measures its gaps against\n"
            "(stored in engine/opt/uav_minima.inc): for each problem, the best of --runs seeds of adaptive\n"
            "random search with --evaluations evaluations, each polished by projected BFGS on central\n"
            "finite differences. Prints each minimum beside the stored one, and how many runs agree with\n"
            "it to 1e-6; --write FILE writes the table the engine compiles in.",
            {{"--problems", "LIST", "comma-separated uavD and uav2-D (default: uav1..uav20 and uav2-2..uav2-20)"},
             {"--runs", "N", "seeds per problem (default 8, at most 64)"},
             {"--evaluations", "N", "adaptive random search budget per run (default 300000, at most 10^7)"},
             {"--write", "FILE", "write the minima as engine/opt/uav_minima.inc (atomically)"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const int runs = static_cast<int>(args.integer("--runs", 8, 1, 64));
  const int evaluations = static_cast<int>(args.integer("--evaluations", 300000, 1000, 10000000));
  std::vector<std::string> names;
  if (args.has("--problems")) {
    names = split_list(args.value("--problems"));
  } else {
    for (int d = 1; d <= kMaxUavDim; ++d) names.push_back("uav" + std::to_string(d));
    for (int d = 2; d <= kMaxUavDim; d += 2) names.push_back("uav2-" + std::to_string(d));
  }
  std::vector<TestProblem> problems;
  for (const auto& n : names) {
    problems.push_back(problem_by_name(n));
    if (n.rfind("uav", 0) != 0) throw UsageError("--problems", "reference minima are for the UAV problems, got \"" + n + "\"");
  }
  Json rows = Json::array();
  Table table({"problem", "d", "minimum", "agreeing_runs", "stored", "minimum - stored"});
  std::ostringstream inc;
  inc << "// {inputs, d, minimum}: the UAV problems' reference minima (engine/opt/test_problems.hpp),\n"
      << "// written by `egompc bench reference --runs " << runs << " --evaluations " << evaluations << " --write FILE`:\n"
      << "// per problem, the best of " << runs << " seeds of adaptive random search (" << evaluations
      << " evaluations each) polished by\n// projected BFGS on central finite differences.\n";
  for (const TestProblem& p : problems) {
    const ReferenceMinimum m = reference_minimum(p, runs, evaluations);
    const int inputs = p.name.rfind("uav2-", 0) == 0 ? 2 : 1;
    const double stored = uav_reference_minimum(inputs, p.box.dim());
    rows.push_back({{"problem", p.name}, {"d", p.box.dim()}, {"inputs", inputs}, {"minimum", m.best},
                    {"agreeing_runs", m.agreeing}, {"runs", runs}, {"stored", std::isnan(stored) ? Json(nullptr) : Json(stored)}});
    table.add({p.name, std::to_string(p.box.dim()), fixed(m.best, 6), std::to_string(m.agreeing) + "/" + std::to_string(runs),
               std::isnan(stored) ? "-" : fixed(stored, 6), std::isnan(stored) ? "-" : fixed(m.best - stored, 6)});
    char line[96];
    std::snprintf(line, sizeof line, "{%d, %d, %.6f},\n", inputs, p.box.dim(), m.best);
    inc << line;
  }
  if (args.has("--json")) std::printf("%s\n", rows.dump(2).c_str());
  else table.print(stdout);
  if (args.has("--write")) {
    const std::string file = args.value("--write");
    const std::string folder = std::filesystem::path(file).parent_path().string();
    check_output_folder(folder.empty() ? "." : folder, "--write");
    prepare_output_folder(folder.empty() ? "." : folder, "--write");
    write_file_atomically(file, inc.str());
    std::printf("wrote %s\n", file.c_str());
  }
  return 0;
}

int bench_table1(int argc, char** argv, int first) {
  Args args("egompc bench table1 [flags]",
            "The ten configurations of the paper's Table 1 (guidance to [15, 25], omega in [-1, 1], EGO\n"
            "in paper mode): mean, standard deviation and median of the wall time per NMPC step over\n"
            "--steps steps (runs with seeds 1, 2, ... until that many steps are collected), beside the\n"
            "paper's figures and the speed-ups (the paper's mean over our mean, and over our median);\n"
            "and the closed-loop cost of those runs (median) as a ratio to the MPC that the reference\n"
            "solver's optimum of each step gives.",
            {{"--steps", "N", "NMPC steps per configuration (default 200, as in the paper)"},
             {"--scenes", "DIR", "folder of the table1_*.json scenes (default scenes)"},
             {"--no-reference", "", "skip the reference-solver runs (no cost_ratio)"},
             {"--paper-options", "JSON", "the scenes' EGO options changed, as a scene's solver.ego object, e.g. '{\"ei_evaluations_per_dimension\": 200}'"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const int want = static_cast<int>(args.integer("--steps", 200, 1, 1000000));
  std::function<void(Scene&)> adjust;
  if (args.has("--paper-options"))
    adjust = [changes = json_flag(args, "--paper-options")](Scene& s) {
      s.solver.ego = ego_options_from_json(changes, "--paper-options", s.solver.ego);
    };
  const std::vector<Table1Row> rows =
      compute_table1(args.value("--scenes", "scenes"), want, !args.has("--no-reference"), adjust);
  if (args.has("--json")) {
    Json j = Json::array();
    const Json machine = machine_json();
    for (const auto& r : rows) {
      Json row = to_json(r);
      row["machine"] = machine;
      j.push_back(std::move(row));
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  Table table({"h x delta", "d", "ei_evals", "steps", "runs", "mean_ms", "std_ms", "median_ms", "paper_mean", "paper_std", "speedup",
               "x_median", "cost_ratio", "time_to_goal_s", "reached", "closest_m"});
  for (const auto& r : rows)
    table.add({std::to_string(r.h) + " x " + std::to_string(r.delta_ms), std::to_string(r.h),
               std::to_string(r.ei_evaluations), std::to_string(r.step_ms.size()),
               std::to_string(r.runs), fixed(r.mean_ms, 3), fixed(r.std_ms, 3), fixed(r.median_ms, 3),
               fixed(r.paper_mean_ms, 0), fixed(r.paper_std_ms, 0), fixed(r.speedup, 1),
               fixed(r.speedup_median, 1), fixed(r.cost_ratio, 5),
               std::isfinite(r.time_to_goal_median_s) ? fixed(r.time_to_goal_median_s, 2) : "-",
               std::to_string(r.reached) + "/" + std::to_string(r.runs), fixed(r.closest_approach_median_m, 3)});
  table.print(stdout);
  std::printf("\nms per NMPC step (EGO, paper mode) on this machine; paper: C++ on a 2.2 GHz Intel CPU (2012).\n"
              "ei_evals: evaluations of log EI an EGO iteration (the scenes' ei_evaluations_per_dimension x d,\n"
              "at most ars.evaluations); the paper fixes this budget but does not give it.\n"
              "speedup: the paper's mean / our mean; x_median: the paper's mean / our median step.\n"
              "cost_ratio: median closed-loop cost of these runs / that of the reference-solver MPC; reached: runs\n"
              "that came within the stop radius; closest_m: median least distance to the goal over the flown path.\n"
              "%s\n", machine_line().c_str());
  return 0;
}

// A frame encoded by stb_image_write, the encoder `render` used before libpng (README,
// "PNG frames"): at its defaults (zlib level 8, the best of five filters per row) or at the
// knobs that made it fastest here (filter 2, "up", at level 4).
struct StbPng {
  std::vector<std::uint8_t> bytes;
  double ms = 0.0;
};
StbPng stb_encode_png(const egompc::render::Image& im, bool tuned) {
  const int level = stbi_write_png_compression_level, filter = stbi_write_force_png_filter;
  if (tuned) {
    stbi_write_png_compression_level = 4;
    stbi_write_force_png_filter = 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  int len = 0;
  unsigned char* p = stbi_write_png_to_mem(im.rgba.data(), im.width * 4, im.width, im.height, 4, &len);
  StbPng out;
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  stbi_write_png_compression_level = level;
  stbi_write_force_png_filter = filter;
  if (p == nullptr) throw SystemError("bench render: stb_image_write could not encode a frame");
  out.bytes.assign(p, p + len);
  std::free(p);
  return out;
}

// Whether a PNG decodes (stb_image) to exactly the image's RGBA.
bool decodes_to(const std::vector<std::uint8_t>& png, const egompc::render::Image& im) {
  int w = 0, h = 0, n = 0;
  unsigned char* p = stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &n, 4);
  const bool same = p != nullptr && w == im.width && h == im.height && std::equal(im.rgba.begin(), im.rgba.end(), p);
  stbi_image_free(p);
  return same;
}

int bench_render(int argc, char** argv, int first) {
  Args args("egompc bench render [flags]",
            "Frame rate of the default dashboard (1280 x 720, three 128 x 128 slices of a 3-D problem:\n"
            "Kriging mean, std and EI, plus map, controls and convergence), each frame rebuilt from the\n"
            "trace (slices, drawing, GL, read-back; PNG encoding timed apart, by libpng as render does\n"
            "and by stb_image_write on the same frame); and the wall time of a whole Fig. 8 run\n"
            "rendered to MP4.",
            {{"--frames", "N", "frames per measurement (default 60)"},
             {"--repeats", "N", "measurements, the median reported (default 5)"},
             {"--scenes", "DIR", "folder of fig8.json (default scenes)"},
             {"--gl", "osmesa|egl|auto", "offscreen OpenGL backend (default auto)"},
             {"--json", "", "print the results as one JSON object"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  using namespace egompc::render;
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const int frames = static_cast<int>(args.integer("--frames", 60, 1, 100000));
  const int repeats = static_cast<int>(args.integer("--repeats", 5, 1, 1000));
  const Scene scene = scene_from_folder(args.value("--scenes", "scenes"), "fig8");
  const BenchTempFolder png_folder("egompc_bench_png"), video_folder("egompc_bench_render");
  const Trace trace = run_once(scene, scene.seed);
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag(args.value("--gl", "auto"));
  Renderer r(*ctx);
  const Layout dashboard = layout_by_name_or_file("dashboard");
  const int nsteps = static_cast<int>(trace.steps.size());
  std::vector<double> fps, png_ms, stb_default_ms, stb_tuned_ms, video_s;
  bool same_pixels = true;
  std::size_t png_bytes = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = Clock::now();
    Image last;
    for (int f = 0; f < frames; ++f) {
      FrameSpec spec;
      spec.step = f % nsteps;
      last = render_frame(r, dashboard, trace, spec, 1280, 720);
    }
    fps.push_back(frames / std::chrono::duration<double>(Clock::now() - t0).count());
    const auto t1 = Clock::now();
    const auto png = encode_png(last);
    png_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
    // The same frame by stb_image_write, at its defaults and at its best knobs, in the same run.
    for (const bool tuned : {false, true}) {
      const StbPng stb = stb_encode_png(last, tuned);
      (tuned ? stb_tuned_ms : stb_default_ms).push_back(stb.ms);
      same_pixels = same_pixels && decodes_to(stb.bytes, last);
    }
    same_pixels = same_pixels && decodes_to(png, last);
    png_bytes = png.size();
  }
  // Frames to disk as `egompc render --all` writes them: drawn here, encoded and written by the
  // PNG writer's threads meanwhile.
  std::vector<double> disk_fps;
  {
    const fs::path& tmp = png_folder.path();
    for (int rep = 0; rep < repeats; ++rep) {
      const auto t0 = Clock::now();
      PngWriterPool pngs;
      for (int f = 0; f < frames; ++f) {
        FrameSpec spec;
        spec.step = f % nsteps;
        spec.slice_threads = 1;  // as render does while PNG workers run
        pngs.write(render_frame(r, dashboard, trace, spec, 1280, 720), (tmp / ("frame_" + std::to_string(f) + ".png")).string());
      }
      pngs.finish();
      disk_fps.push_back(frames / std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  const bool have_ffmpeg = !find_ffmpeg().empty();
  if (have_ffmpeg) {
    const fs::path& tmp = video_folder.path();
    for (int rep = 0; rep < std::min(repeats, 3); ++rep) {
      const auto t0 = Clock::now();
      const Trace t = run_once(scene, scene.seed);  // the whole run ...
      VideoWriter video((tmp / "fig8.mp4").string(), 1280, 720, 8);
      for (int k = 0; k < static_cast<int>(t.steps.size()); ++k) {  // ... and every step's dashboard
        FrameSpec spec;
        spec.step = k;
        video.add(render_frame(r, dashboard, t, spec, 1280, 720));
      }
      video.finish();
      video_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  Json j{{"gl", ctx->name()},
         {"renderer", ctx->renderer()},
         {"machine", machine_json()},
         {"frames", frames},
         {"repeats", repeats},
         {"dashboard_fps_median", median(fps)},
         {"dashboard_fps_min", *std::min_element(fps.begin(), fps.end())},
         {"png_encode_ms_median", median(png_ms)},
         {"png_encode_stb_default_ms_median", median(stb_default_ms)},
         {"png_encode_stb_tuned_ms_median", median(stb_tuned_ms)},
         {"png_bytes", png_bytes},
         {"png_same_pixels_as_stb", same_pixels},
         {"png_frames_to_disk_fps_median", median(disk_fps)},
         {"fig8_steps", nsteps},
         {"fig8_mp4_seconds_median", video_s.empty() ? Json(nullptr) : Json(median(video_s))}};
  if (args.has("--json")) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("GL: %s (%s)\n%s\n", ctx->name().c_str(), ctx->renderer().c_str(), machine_line().c_str());
    std::printf("dashboard 1280x720, 3 slices of 128x128: %.1f frames/s (median of %d x %d frames; min %.1f)\n",
                median(fps), repeats, frames, *std::min_element(fps.begin(), fps.end()));
    std::printf("PNG encoding of one frame: %.1f ms (median); stb_image_write on the same frame: %.1f ms at its defaults,\n"
                "%.1f ms at its best knobs (filter \"up\", level 4); %s\n",
                median(png_ms), median(stb_default_ms), median(stb_tuned_ms),
                same_pixels ? "all three decode to the frame's pixels" : "NOT THE SAME PIXELS");
    std::printf("dashboard frames drawn, encoded and written to PNG files (as render --all): %.1f frames/s (median)\n",
                median(disk_fps));
    if (video_s.empty()) std::printf("fig8 to MP4: skipped (no ffmpeg)\n");
    else std::printf("fig8 run (%d steps) simulated and rendered to MP4: %.2f s (median of %zu)\n", nsteps, median(video_s), video_s.size());
  }
  if (!same_pixels) {  // a lossless encoder that is not: our failure, after the figures are out
    std::fprintf(stderr, "egompc: failed: bench render: a PNG did not decode to the frame it was made from\n");
    return 1;
  }
  return 0;
}

}  // namespace

BenchTempFolder::BenchTempFolder(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::temp_directory_path(ec);
  if (ec) {
    const char* env = std::getenv("TMPDIR");
    throw InputError("TMPDIR", "expected a folder for the benchmark's files, got \"" +
                                   std::string(env != nullptr && *env != '\0' ? env : "/tmp") + "\"");
  }
  remove_stale_temp_files(base.string());
  require_creatable_in(base.string(), "TMPDIR");
  std::string path;
  if (!create_temp_folder_for((base / name).string(), path))
    throw SystemError("cannot create the folder \"" + path + "\": " + std::strerror(errno));
  path_ = path;
}

BenchTempFolder::~BenchTempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
  untrack_temp_path(path_.string());
}

int bench_command(int argc, char** argv, int first) {
  const std::string help =
      "usage: egompc bench WHAT [flags]\n\n"
      "Benchmarks, printed as tables; each figure is a median over seeds or repetitions.\n\n"
      "  ego       full EGO solves on test problems and the UAV cost: time and gap to the optimum\n"
      "  reference the UAV problems' reference minima that bench ego's gaps are measured against\n"
      "  table1    the paper's Table 1: ms per NMPC step for ten (h, delta), beside the paper's figures\n"
      "  quality   closed-loop success and cost of every solver against the yardstick, and where EGO pays off\n"
      "  render    dashboard frames per second, and a whole Fig. 8 run to MP4\n"
      "  memory    peak memory of render and sweep merge, and its growth per step and per run\n"
      "  baselines MPPI's step against a bare loop over the same rollouts: the price of its record\n\n"
      "Run 'egompc bench WHAT --help' for the flags of each.\n";
  if (first >= argc) throw UsageError("bench", "expects what to benchmark (ego, table1, quality); see 'egompc bench --help'");
  const std::string what = argv[first];
  if (what == "--help" || what == "-h") {
    std::fputs(help.c_str(), stdout);
    return 0;
  }
  if (what == "ego") return bench_ego(argc, argv, first + 1);
  if (what == "reference") return bench_reference(argc, argv, first + 1);
  if (what == "table1") return bench_table1(argc, argv, first + 1);
  if (what == "quality") return bench_quality(argc, argv, first + 1);
  if (what == "render") return bench_render(argc, argv, first + 1);
  if (what == "memory") return bench_memory(argc, argv, first + 1);
  if (what == "baselines") return bench_baselines(argc, argv, first + 1);
  throw UsageError("bench", "unknown benchmark \"" + what + "\"; expected ego, reference, table1, quality, render, memory or baselines");
}

}  // namespace egompc::app
