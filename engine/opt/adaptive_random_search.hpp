// Adaptive random search (Pronzato, Walter, Venot & Lebruchec 1984), the global optimizer the
// paper uses to maximize EI (Algorithm 1, step 7) on a fixed budget of evaluations. It walks
// from the best point with Gaussian steps of five radii, keeps the radius whose walk did best,
// exploits it, and restarts from a uniform draw when the walk stalls. Candidates are evaluated
// in batches, so a Kriging criterion costs one matrix product per batch. It never leaves the box.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>

#include "engine/opt/box.hpp"
#include "engine/io/json_io.hpp"
#include "engine/io/options.hpp"
#include "engine/io/rng.hpp"

namespace egompc::engine {

// Values at the rows of X (m x d), written into f (size m). Minimized.
using BatchObjective = std::function<void(const Eigen::MatrixXd& X, Eigen::ArrayXd& f)>;

struct ArsOptions {
  int evaluations = 1000;          // total budget, the start points included (paper: fixed per EGO iteration)
  int radii = 5;                   // sigma_i = (hi - lo) * 10^-(i-1), i = 1..radii
  int selection_trials = 20;       // trials per radius in each selection phase
  int exploitation_trials = 100;   // trials with the chosen radius in each exploitation phase
  int restart_after = 2;           // restart when the smallest radius wins this many cycles in a row
  int initial_draws = 20;          // uniform draws added to the given start points
  int restart_draws = 10;          // uniform draws a restart picks its best from
  int batch = 20;                  // candidates per batch (the selection walks share one batch)

  void validate(const std::string& path = "ars") const;
};
Json to_json(const ArsOptions&);
ArsOptions ars_options_from_json(const Json&, const std::string& path = "ars", const ArsOptions& base = {});
// The options' one field list: keys, members, ranges, help (engine/io/options.hpp).
const OptionFields<ArsOptions>& ars_option_fields();

struct ArsResult {
  Eigen::VectorXd x;     // best point found
  double f = 0.0;        // its value
  int evaluations = 0;   // evaluations spent (== options.evaluations unless the box is trivial)
  int cycles = 0;        // selection + exploitation cycles
  int restarts = 0;
};

// starts: rows are points to begin from (may be empty); the best of them and of
// options.initial_draws uniform draws is where the first walk begins.
ArsResult adaptive_random_search(const BatchObjective& f, const Box& box, const Eigen::MatrixXd& starts,
                                 const ArsOptions& options, Rng& rng);

}  // namespace egompc::engine
