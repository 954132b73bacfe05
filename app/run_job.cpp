#include "app/run_job.hpp"

#include "engine/mpc/simulate.hpp"

namespace egompc::app {

using namespace egompc::engine;

RunJob::~RunJob() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

bool RunJob::start(const Scene& scene) {
  if (running_) return false;
  if (worker_.joinable()) worker_.join();
  running_ = true;
  cancel_ = false;
  progress_ = 0;
  worker_ = std::thread([this, scene] {
    Outcome out;
    try {
      Rng rng(scene.seed);
      SimulateHooks hooks;
      hooks.cancel = &cancel_;
      hooks.on_step = [this](const Trace& t) { progress_ = static_cast<int>(t.steps.size()); };
      out.trace = simulate(scene, rng, hooks);
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      outcome_ = std::move(out);
    }
    running_ = false;
  });
  return true;
}

std::optional<RunJob::Outcome> RunJob::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Outcome> o = std::move(outcome_);
  outcome_.reset();
  return o;
}

bool RunJob::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_.has_value();
}

}  // namespace egompc::app
