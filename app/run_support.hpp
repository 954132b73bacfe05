// Pieces of `egompc run` that other commands (bench, figures) reuse.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "engine/json_io.hpp"
#include "engine/scene.hpp"
#include "engine/trace.hpp"

namespace egompc::app {

engine::Json summary_json(const engine::Trace&);
void print_summary(const engine::Trace&, std::FILE* out);
// --solver NAME: ego, ego-paper, ego-ml, random, grid, multistart, reference.
void apply_solver_flag(engine::Scene&, const std::string& name);
// Creates the folder if needed; InputError naming `flag` if it cannot be created or written.
void prepare_output_folder(const std::string& dir, const std::string& flag);

// A progress line on stderr, shown only once a command has run for more than a second.
class ProgressLine {
public:
  ProgressLine();
  void update(const std::string& text);
  void done();

private:
  std::chrono::steady_clock::time_point start_;
  double last_ = 0.0;
  bool tty_;
  bool shown_ = false;
};

}  // namespace egompc::app
