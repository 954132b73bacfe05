// Public header. The closed-loop yardstick: the best known cost of a whole run to the goal.
//
// The reference solver gives the best plan of each step, but a receding horizon is myopic: a
// run that is worse at one step can be cheaper over the whole flight, so the reference's
// closed-loop cost is no lower bound on another solver's. The yardstick optimizes the run
// itself: the whole control sequence u_0, u_1, ... to the goal, flown open loop through the
// closed loop's own rules (apply_control: the same dynamics, sub-steps, zone checks and
// applied step cost; the run stops where the closed loop would), from the control sequences
// of known runs (the reference MPC's, a longer-horizon MPC's, every run of a study), polished
// by a coordinate pattern search. It is never above the best of its starts, so a study that
// passes every run it measured as a start gets a yardstick that bounds each of those runs.
#pragma once

#include <string>
#include <vector>

#include "engine/mpc/problem.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::engine {

// A run flown from a control sequence (one row a step, m columns).
struct FlownRun {
  double cost = 0.0;              // the closed-loop cost: sum of applied step costs
  RunStatus status = RunStatus::MaxSteps;
  int steps = 0;                  // controls applied
  double time_to_goal = -1.0;     // -1: not reached
};
// Flies `controls` from the problem's start until the goal is reached, a zone is entered (when
// the problem stops there), max_steps or the last row. Controls outside the box are clamped.
FlownRun fly_controls(const Problem&, const Eigen::MatrixXd& controls);
// The controls a trace applied, one row a step.
Eigen::MatrixXd applied_controls(const Trace&);

struct YardstickOptions {
  int evaluations = 20000;        // flights of the pattern search, over all its starts
  int polish_starts = 3;          // the best this many distinct starts that reach the goal are polished
  int extra_steps = 10;           // rows added after a start's last (its last control repeated), so a
                                  // polished run may take longer than the start did (within max_steps)
  void validate(const std::string& path = "yardstick") const;
};

struct Yardstick {
  double cost = 0.0;              // the best known closed-loop cost of a run that reaches the goal
  Eigen::MatrixXd controls;       // its controls, one row a step
  FlownRun run;
  std::string from;               // the label of the start it was polished from
  double start_cost = 0.0;        // that start's own cost (cost <= start_cost)
  double best_start_cost = 0.0;   // the best start's cost
  int evaluations = 0;            // flights spent
};
struct YardstickStart {
  std::string label;
  Eigen::MatrixXd controls;
};
// The best run known from `starts` (at least one must reach the goal: InputError otherwise),
// polished. Deterministic: no random numbers.
Yardstick compute_yardstick(const Problem&, const std::vector<YardstickStart>& starts, const YardstickOptions& = {});

}  // namespace egompc::engine
