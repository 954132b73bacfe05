// The receding-horizon loop of paper section 2.1: at each step build y(u_h) from the measured
// state, solve, apply the first control for delta, record, repeat, until the goal is within
// reach, the step budget is spent, or the vehicle enters a zone.
#pragma once

#include <atomic>
#include <functional>

#include "engine/rng.hpp"
#include "engine/scene.hpp"
#include "engine/trace.hpp"

namespace egompc::engine {

struct SimulateHooks {
  std::function<void(const Trace&)> on_step;   // after each step (progress, live views)
  const std::atomic<bool>* cancel = nullptr;   // set to stop after the current step (status Cancelled)
};

// Validates the scene, then runs it. The same scene and Rng state give the same trace.
Trace simulate(const Scene& scene, Rng& rng, const SimulateHooks& hooks = {});

}  // namespace egompc::engine
