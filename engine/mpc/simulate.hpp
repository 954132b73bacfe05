// Public header. The receding-horizon loop of paper section 2.1: at each step build y(u_h) from the measured
// state, solve, apply the first control for delta, record, repeat, until the goal is within
// reach, the step budget is spent, or the vehicle enters a zone.
#pragma once

#include <atomic>
#include <functional>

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

// Validates the problem, then runs it: the same problem and Rng state give the same trace. The
// trace's scene describes the problem (describe_problem) with the seed given here, and its info
// names the model, the cost and their variables, so the stock views can draw it.
Trace simulate(const Problem& problem, Rng& rng, const SimulateHooks& hooks = {}, std::uint64_t seed = 0);
// A built-in problem from its scene (make_problem); the trace keeps the scene as it was given.
Trace simulate(const Scene& scene, Rng& rng, const SimulateHooks& hooks = {});

}  // namespace egompc::engine
