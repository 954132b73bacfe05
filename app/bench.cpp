// `egompc bench ...`: benchmarks, printed as tables (or JSON), each figure a median over
// seeds or repetitions, never a single timing.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/table.hpp"
#include "engine/ego.hpp"
#include "engine/statistics.hpp"
#include "engine/test_problems.hpp"

namespace egompc::app {

using namespace egompc::engine;

namespace {

std::vector<std::string> all_problem_names() {
  return {"branin", "hartmann6", "uav1", "uav2", "uav3", "uav4", "uav5", "uav6", "uav7"};
}

TestProblem problem_by_name(const std::string& name) {
  if (name == "branin") return branin_problem();
  if (name == "hartmann6") return hartmann6_problem();
  if (name.size() == 4 && name.rfind("uav", 0) == 0 && name[3] >= '1' && name[3] <= '7') return uav_problem(name[3] - '0');
  std::string list;
  for (const auto& n : all_problem_names()) list += (list.empty() ? "" : ", ") + n;
  throw UsageError("--problems", "unknown problem \"" + name + "\"; expected some of " + list);
}

int bench_ego(int argc, char** argv, int first) {
  Args args("egompc bench ego [flags]",
            "Times full EGO solves and measures their quality: for each problem and mode, over\n"
            "several seeds, the median and spread of the wall time per solve and of the gap between\n"
            "the best value found and the known minimum. Problems: Branin, Hartmann-6, and the\n"
            "first NMPC step of the paper's UAV problem (eq. 16) for d = 1..7.\n"
            "Modes: paper (SE, unit length-scale, simple Kriging) and ml (ours: Matern 5/2,\n"
            "ordinary Kriging, ML length-scales); random is random search with EGO's budget.",
            {{"--seeds", "N", "seeds per problem and mode (default 20)"},
             {"--problems", "LIST", "comma-separated, default all: branin,hartmann6,uav1,...,uav7"},
             {"--modes", "LIST", "comma-separated among paper,ml,random (default paper,ml)"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const int seeds = static_cast<int>(args.integer("--seeds", 20, 1, 100000));
  const std::vector<std::string> problems =
      args.has("--problems") ? split_list(args.value("--problems")) : all_problem_names();
  const std::vector<std::string> modes = split_list(args.value("--modes", "paper,ml"));
  for (const auto& m : modes)
    if (m != "paper" && m != "ml" && m != "random")
      throw UsageError("--modes", "unknown mode \"" + m + "\"; expected some of paper, ml, random");
  std::vector<TestProblem> resolved;
  for (const auto& p : problems) resolved.push_back(problem_by_name(p));  // validate all before any work

  Json rows = Json::array();
  Table table({"problem", "d", "mode", "seeds", "evals", "median_ms", "p10_ms", "p90_ms", "fit_ms", "search_ms",
               "objective_ms", "median_gap", "p10_gap", "p90_gap"});
  for (const TestProblem& p : resolved) {
    for (const auto& mode : modes) {
      const EgoOptions o = mode == "paper" ? paper_ego_options() : ml_ego_options();
      std::vector<double> ms, gap, fit, search, obj, evals;
      for (int s = 1; s <= seeds; ++s) {
        Rng rng(static_cast<std::uint64_t>(s));
        const SolveResult r = mode == "random" ? RandomSearchSolver(o).minimize(p.f, p.box, rng, {})
                                               : EgoSolver(o).minimize(p.f, p.box, rng, {});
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
                "objective = cost evaluations); gap = best value found - known minimum; %d seeds.\n", seeds);
  }
  return 0;
}

}  // namespace

int bench_command(int argc, char** argv, int first) {
  const std::string help =
      "usage: egompc bench WHAT [flags]\n\n"
      "Benchmarks, printed as tables; each figure is a median over seeds or repetitions.\n\n"
      "  ego       full EGO solves on test problems and the UAV cost: time and gap to the optimum\n\n"
      "Run 'egompc bench WHAT --help' for the flags of each.\n";
  if (first >= argc) throw UsageError("bench", "expects what to benchmark (ego); see 'egompc bench --help'");
  const std::string what = argv[first];
  if (what == "--help" || what == "-h") {
    std::fputs(help.c_str(), stdout);
    return 0;
  }
  if (what == "ego") return bench_ego(argc, argv, first + 1);
  throw UsageError("bench", "unknown benchmark \"" + what + "\"; expected ego");
}

}  // namespace egompc::app
