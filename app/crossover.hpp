// Where EGO pays off (`egompc bench quality --figure`): for each scene, the time per step each
// solver needs to meet a quality target, as a function of what one evaluation of the cost costs.
//
// A solver at budget k (a multiple of EGO's B) spends per step its own overhead o_k plus e_k
// evaluations at c ms each: o_k + e_k c. It meets the target at k when its success rate is at
// least `success` and its median closed-loop cost ratio to the reference is at most `cost_ratio`.
// Its time at c is the least o_k + e_k c over the budgets that meet the target (a solver picks
// the cheapest budget that works at that evaluation cost), and the fastest solver at c is the one
// with the least time. EGO spends milliseconds per step on its model but may meet the target at a
// smaller budget: where its line crosses below a baseline's is the crossover.
#pragma once

#include <string>
#include <vector>

#include "engine/io/json_io.hpp"

namespace egompc::app {

// What the crossover needs of one `bench quality --json` row.
struct QualityRow {
  std::string scene, solver;
  bool warm_start = false;
  double budget_factor = 0, success_rate = 0, cost_ratio_median = 0, evaluations_per_step = 0, overhead_ms = 0;
  int seeds = 0;
};
// The rows of `bench quality --json` (an array of objects), each checked: InputError naming
// `file`, the row and the field. `ratio_key`: the cost ratio the target is measured by,
// "cost_ratio_median" (to the yardstick) or "cost_ratio_reference_median" (to the per-step reference).
std::vector<QualityRow> quality_rows_from_json(const engine::Json& rows, const std::string& file,
                                               const std::string& ratio_key = "cost_ratio_median");

struct QualityTarget {
  double success = 0.9;     // at least this share of the seeds reaches the goal without entering a zone
  double cost_ratio = 1.05; // and the median closed-loop cost is at most this multiple of the reference's
};

// One solver's line on one scene: the budgets that meet the target, each (overhead, evaluations).
struct SolverLine {
  std::string solver;                       // with " (warm)" when the rows hold warm and cold runs
  std::vector<double> budgets, overhead_ms, evaluations;
  double time_ms(double c) const;           // least overhead + evaluations * c; +inf when none meets the target
};
// An interval of evaluation costs [from_ms, to_ms) over which one solver is the fastest.
struct FastestSpan {
  double from_ms = 0, to_ms = 0;            // to_ms may be +inf
  std::string solver;
};
struct SceneCrossover {
  std::string scene;
  int seeds = 0;
  std::vector<SolverLine> lines;            // the solvers that meet the target at some budget
  std::vector<std::string> never;           // those that meet it at no budget measured
  std::vector<FastestSpan> fastest;         // over c in [0, +inf), in order; empty when no solver qualifies
};
// Per scene, in the order of the rows. Rows repeated for several evaluation costs count once
// (overhead and evaluations do not depend on it).
std::vector<SceneCrossover> compute_crossover(const std::vector<QualityRow>&, const QualityTarget&);

// The fastest spans as text, a line per scene: "fig8: random below 0.083 ms per evaluation, ego-paper from 0.083 ms".
std::string describe_crossover(const std::vector<SceneCrossover>&, const QualityTarget&);
// A panel per scene (log-log: ms per step against ms per evaluation, 0.001 to 100), PNG, PDF or SVG.
// `against`: what the cost ratio is to, for the caption ("the yardstick's").
void draw_crossover_figure(const std::vector<SceneCrossover>&, const QualityTarget&, const std::string& file,
                           const std::string& against = "the yardstick's");

}  // namespace egompc::app
