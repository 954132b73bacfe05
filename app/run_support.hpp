// Pieces of `egompc run` that other commands (bench, figures) reuse.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "engine/io/json_io.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::app {

engine::Json summary_json(const engine::Trace&);
void print_summary(const engine::Trace&, std::FILE* out);
// --solver NAME: ego, ego-paper, ego-ml, random, grid, multistart, reference.
void apply_solver_flag(engine::Scene&, const std::string& name);
// Creates the folder if needed; InputError naming `flag` if it cannot be created or written.
void prepare_output_folder(const std::string& dir, const std::string& flag);
// The same checks without creating anything: the folder, or its nearest existing ancestor, must
// be a writable folder (InputError naming `flag`).
void check_output_folder(const std::string& dir, const std::string& flag);
// A scene name as a folder name: letters, digits, '_', '-', '.' kept, the rest '_', never ".." (at most 100).
std::string folder_name(const std::string& name);

// The paper's Table 1 as published (C++, 2.2 GHz Intel CPU, 2012): h, delta and the mean and
// std of the time per NMPC step, in ms.
struct PaperTable1Row {
  int h, delta_ms;
  double mean_ms, std_ms;
};
const std::vector<PaperTable1Row>& paper_table1();

// One row of the paper's Table 1, measured here (egompc bench table1).
struct Table1Row {
  int h = 0, delta_ms = 0, runs = 0;
  int ei_evaluations = 0;               // the EI search's evaluations an EGO iteration, the most the counted steps spent
  std::vector<double> step_ms;
  double mean_ms = 0, std_ms = 0, median_ms = 0, paper_mean_ms = 0, paper_std_ms = 0, speedup = 0;
  double speedup_median = 0;  // the paper's mean / our median
  double cost_ratio = 0, time_to_goal_median_s = 0;
  int reached = 0;                      // runs that reached the goal
  double closest_approach_median_m = 0; // least distance to the goal over each run's flown path
};
// Runs the ten table1_* scenes of `dir` until `steps` steps each; with_reference adds cost_ratio.
// adjust, when given, changes each scene before its runs (bench table1's --paper-options).
std::vector<Table1Row> compute_table1(const std::string& dir, int steps, bool with_reference,
                                      const std::function<void(engine::Scene&)>& adjust = {});
engine::Json to_json(const Table1Row&);
engine::Scene scene_from_folder(const std::string& dir, const std::string& name);
engine::Trace run_once(engine::Scene s, std::uint64_t seed);
// The reference-solver MPC of the same scene (seed 1, no warm start): the best plan of each step.
engine::Trace run_reference(engine::Scene s);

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
