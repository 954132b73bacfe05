// The fair comparison of solvers in closed loop: `egompc tune` (every solver's own options
// searched on tuning seeds) and `egompc bench quality` (success and cost over evaluation seeds,
// against the closed-loop yardstick, engine/mpc/yardstick.hpp, and where EGO pays off).
//
// The procedure, the same for every solver, EGO included:
//   1. tune: for each scene, solver, budget and warm start, every candidate of the solver's grid
//      (tuning_grid: the defaults first, then each combination of its axes) flies the closed
//      loop on the tuning seeds (default 1001-1010); the candidate that reaches the goal most
//      often wins, ties broken by the least median closed-loop cost, then by grid order.
//   2. bench quality --tuned FILE: every solver flies with its chosen options on evaluation seeds
//      (default 1-20) that the tuning seeds must not overlap.
#pragma once

#include <string>
#include <vector>

#include "engine/io/json_io.hpp"
#include "engine/mpc/scene.hpp"

namespace egompc::app {

class Args;

// The scene's solver at k times its default budget B (EGO's n0 + n_max + polish_evaluations at
// the scene's d): EGO and random search keep n0 : n_max : polish in proportion (n0 >= 2,
// n_max >= 1), the baselines get round(k B). At k = 1 every solver's budget is the scene's B.
void scale_budget(engine::Scene&, double k);

// The warm starts --warm asks for ("no", "yes" or "both"; `fallback` when absent): UsageError otherwise.
std::vector<bool> warm_list(const Args&, const std::string& fallback);
// A tuning document (what 'egompc tune --out' writes), read and checked: InputError naming the
// file and the field.
engine::Json read_tuning_document(const std::string& file);
// The tuning documents of a comma-separated list, each read as above, their entries joined into
// the first's (which must agree on first_seed and seeds: InputError naming the file otherwise).
engine::Json join_tuning_documents(const std::string& list);

// A budget factor as the docs write it: "B/4", "B", "2 B".
std::string budget_label(double k);

// One axis of a solver's tuning grid: an option of its group and the values tried.
struct TuningAxis {
  std::string key;
  std::vector<engine::Json> values;
};
struct TuningGrid {
  std::string group;  // the scene's solver group: "mppi", "cem", "gradient", "subplex", "ego"
  std::vector<TuningAxis> axes;
};
// Every grid, declared once (the README's tuning table is printed from it: `egompc tune --grids`).
const std::vector<TuningGrid>& tuning_grids();
// The candidates of a solver group: {} (its defaults), then every combination of its axes, the
// first axis slowest. A group without a grid (random, reference) has the defaults only.
std::vector<engine::Json> tuning_candidates(const std::string& group);
// The options `patch` (keys of solver.GROUP) applied to the scene, checked as a scene's are.
void apply_options_patch(engine::Scene&, const engine::Json& patch, const std::string& path);

// The tuned options of (scene, solver, budget factor, warm start) in a tuning document, or null
// when it has none.
const engine::Json* find_tuned(const engine::Json& tuning, const std::string& scene, const std::string& solver, double k,
                               bool warm);

// Two-sided 95 % intervals: Wilson's for a share of successes, and the order-statistic
// (distribution-free) interval for a median, [x_(j), x_(n+1-j)] with the largest j whose
// coverage is still >= 95 % ([min, max] when n < 6 leaves no such j).
std::pair<double, double> wilson_interval(int successes, int n);
std::pair<double, double> median_interval(std::vector<double> values);

}  // namespace egompc::app
