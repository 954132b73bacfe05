// Public header. The receding-horizon loop of paper section 2.1: at each step build y(u_h) from the measured
// state, solve, apply the first control for delta, record, repeat, until the goal is within
// reach, the step budget is spent, or the vehicle enters a zone.
#pragma once

#include <atomic>
#include <functional>
#include <limits>

#include "engine/io/rng.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::engine {

struct SimulateHooks {
  std::function<void(const Trace&)> on_start;  // once, before the first step: the trace's scene, info, software
  std::function<void(const Trace&)> on_step;   // after each step (live views): the trace so far
  // After each step: the step and the states it flew at each sub-step (a TraceWriter's input).
  std::function<void(const TraceStep&, const std::vector<Eigen::VectorXd>& flown)> on_step_done;
  // false: the returned trace keeps no steps and no path (they went to on_step_done), so a
  // run's memory is one step's, however long it runs; its summary and final state are kept.
  bool keep_steps = true;
  const std::atomic<bool>* cancel = nullptr;   // set to stop after the current step (status Cancelled)
};

// The closed loop's own rules, shared with whatever flies a control sequence open loop (the
// yardstick, engine/mpc/yardstick.hpp): the stop test before a step, and one applied control.
bool goal_reached(const Problem&, const StateVector& x, double t);
struct AppliedControl {
  StateVector next;                  // the state delta later
  bool entered = false;              // the flown path (every sub-step, along each chord every cm) entered a zone
  double cost = 0.0;                 // the cost's applied_step_cost: what the step adds to closed_loop_cost
  double min_clearance = std::numeric_limits<double>::infinity();      // over the chord points
  double closest_approach = std::numeric_limits<double>::infinity();   // to the goal, over the sub-steps
};
// `sub` receives the sub-step states. InputError when the model returns a non-finite state.
AppliedControl apply_control(const Problem&, const StateVector& x, const ControlVector& u, int step, double t,
                             std::vector<StateVector>& sub);

// Validates the problem, then runs it: the same problem and Rng state give the same trace. The
// trace's scene describes the problem (describe_problem) with the seed given here, and its info
// names the model, the cost and their variables, so the stock views can draw it.
Trace simulate(const Problem& problem, Rng& rng, const SimulateHooks& hooks = {}, std::uint64_t seed = 0);
// A built-in problem from its scene (make_problem); the trace keeps the scene as it was given.
Trace simulate(const Scene& scene, Rng& rng, const SimulateHooks& hooks = {});

}  // namespace egompc::engine
