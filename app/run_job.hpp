// The window's background run: a scene's closed loop on a worker thread, with progress and
// Cancel. The window polls it once a frame; a finished run (or a cancelled one, with the steps
// it made) is handed over once, and an error message instead when the run failed.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "engine/mpc/scene.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::app {

class RunJob {
public:
  RunJob() = default;
  ~RunJob();  // cancels and joins
  RunJob(const RunJob&) = delete;
  RunJob& operator=(const RunJob&) = delete;

  // Starts `scene` (its seed) unless a run is going: returns false then.
  bool start(const engine::Scene& scene);
  void cancel() { cancel_ = true; }
  bool running() const { return running_; }
  // Steps done by the run in progress.
  int progress() const { return progress_; }

  struct Outcome {
    std::optional<engine::Trace> trace;  // the run, also when cancelled (its status says so)
    std::string error;                   // else why it failed
  };
  // The outcome of a run that ended since the last call, once.
  std::optional<Outcome> take();
  // A run ended whose outcome was not taken yet.
  bool pending() const;

private:
  std::thread worker_;
  std::atomic<bool> running_{false}, cancel_{false};
  std::atomic<int> progress_{0};
  mutable std::mutex mutex_;
  std::optional<Outcome> outcome_;
};

}  // namespace egompc::app
