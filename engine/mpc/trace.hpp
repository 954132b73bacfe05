// What a closed-loop run produced: per step the time, measured state, applied control, the
// chosen u_h* and its predicted cost, the predicted horizon trajectory, and the solver's whole
// history, enough to rebuild that step's Kriging model exactly (ego_model_at). A trace holds its
// scene, so a saved trace is all the renderer needs. Wall-clock times are kept in memory but
// never serialized: the same scene and seed give the same trace file, byte for byte.
//
// On disk (format version 3) a trace is JSON Lines, written and read a step at a time, so
// neither a run nor a render holds more than a step's solver history:
//   {"format": "egompc-trace", "version": 3, "software": ..., "problem": ..., "scene": ...}
//   {"step": {"index": 0, "time", "state", "control", "u_h", "cost", "cost_terms", "predicted",
//             "clearance", "solve", "flown": [the states at each RK4 sub-step of the step]}}
//   ... one line per step ...
//   {"end": {"summary": ..., "final_state": ...}}
// Versions 1 and 2 (one JSON document, the layout of to_json) still read.
#pragma once

#include <Eigen/Dense>
#include <fstream>
#include <string>
#include <vector>

#include "engine/opt/ego.hpp"
#include "engine/io/json_io.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/model.hpp"
#include "engine/mpc/scene.hpp"

namespace egompc::engine {

// What the views need to know of the problem behind a trace, beyond its scene: the model's and
// cost's names, the name and unit of every state and control component, where the planar
// position and heading sit in the state, and the names of the cost terms. Recorded by
// simulate(); derived from the scene when an older trace has none.
struct TraceInfo {
  std::string model = "unicycle";
  std::string cost = "goal";
  std::vector<Variable> states, controls;
  PlanarIndices planar;
  std::vector<std::string> cost_terms{"distance", "control", "terminal", "zone"};
  bool builtin = true;   // model and cost are egompc's own: the objective can be rebuilt from the scene
};
TraceInfo trace_info(const Model& model, const Cost& cost, bool builtin);

// What made a trace or a figure: the version of egompc and, built from a checkout, its commit.
struct SoftwareInfo {
  std::string version;
  std::string commit;    // "" when unknown
  std::string kernels;   // the Kriging kernel copy that ran (engine/gp/kernels.hpp)
};
SoftwareInfo this_software();          // this build's
std::string version_string();          // "egompc 0.2.0 (commit abc1234)"

enum class RunStatus { GoalReached, MaxSteps, ZoneEntered, Cancelled };
std::string to_string(RunStatus);

// The Kriging hyper-parameters of one EGO iteration (length-scales in scaled inputs, sigma^2 of
// the standardized output, nugget, jitter): what the views plot over iterations and steps.
struct HyperRecord {
  bool present = false;            // false: the step's solver built no Kriging model
  Eigen::VectorXd length_scales;
  double sigma2 = 0.0, nugget = 0.0, jitter = 0.0;
};
HyperRecord hyper_of(const EgoIteration&);

struct TraceStep {
  int index = 0;                        // k, from 0
  double time = 0.0;                    // s, k * delta
  Eigen::VectorXd state;                // measured state at the start of the step
  Eigen::VectorXd control;              // u(t) applied over [t, t + delta]
  Eigen::VectorXd u_h;                  // the solver's u_h*
  double cost = 0.0;                    // y(u_h*), predicted
  CostTerms cost_terms;                 // its parts, named by TraceInfo::cost_terms
  std::vector<Eigen::VectorXd> predicted;  // h + 1 predicted states from `state` under u_h*
  double clearance = 0.0;               // m, signed distance from the position to the nearest zone (+inf: none)
  SolveResult solve;                    // the solver's history (design, values, origins, iterations)
  double step_ms = 0.0;                 // wall time of the step (not serialized)
  HyperRecord last_hyper;              // of the last EGO iteration, kept when a TraceFile drops the
                                        // history (not serialized; see step_hyper)
};
// A step's last EGO iteration's hyper-parameters: from its history when loaded, else as kept.
HyperRecord step_hyper(const TraceStep&);

struct RunSummary {
  RunStatus status = RunStatus::MaxSteps;
  int steps = 0;
  double time_to_goal = -1.0;           // s; < 0 when the goal was not reached
  double closed_loop_cost = 0.0;        // sum over applied steps of the stage cost of eq. 16/17
  double control_energy = 0.0;          // sum of ||u||^2 delta
  double min_clearance = 0.0;           // m, over the flown path (sub-steps included); +inf without zones
  double final_distance = 0.0;          // m, to the goal
  double closest_approach = 0.0;        // m, the least distance to the goal over the flown path (sub-steps
                                        // included): a run that circles the goal shows it, one that reaches it too
  int evaluations = 0;                  // objective evaluations, all steps
  double step_ms_mean = 0.0, step_ms_std = 0.0, step_ms_median = 0.0, step_ms_max = 0.0;  // not serialized
  double modelled_step_ms_median = 0.0;  // of step_ms + evaluations x the problem's evaluation_ms; not serialized
};

struct Trace {
  Scene scene;                          // the built-in problem, or a description of a user's (model.type its name)
  TraceInfo info;
  SoftwareInfo software;
  std::vector<TraceStep> steps;
  std::vector<Eigen::VectorXd> path;    // flown states at every RK4 sub-step, from the start
  Eigen::VectorXd final_state;
  RunSummary summary;
};

// The whole trace as one JSON document (version 2), and back (versions 1 and 2).
Json to_json(const Trace&);
Trace trace_from_json(const Json&);
// Any version, every step's history in memory.
Trace load_trace(const std::string& filename);
// As version 3 through a TraceWriter.
void save_trace(const Trace&, const std::string& filename);
// Whether a JSON file is a trace of any version (a version-3 header on its first line, or one
// document with "format") rather than some other JSON, such as a scene; reads the first line,
// and the whole file only when that line is not a JSON value of its own. InputError when the
// file cannot be read, or is not JSON.
bool is_trace_file(const std::string& filename);

// The longest line a version-3 trace may have: one step, whose solver history holds at most
// kMaxHistoryNumbers numbers (about 40 MB of text; a step of EGO at d = 20 takes about 0.1 MB).
// A reader holds about 3.5 x a line's size while it parses it (measured: render of a trace whose
// step line is 45 MB peaks at 208 MB), so the bound keeps a reader near 300 MB.
constexpr std::size_t kMaxTraceLineBytes = std::size_t{64} << 20;

// Writes a version-3 trace a step at a time, under a temporary name renamed into place by
// finish(): a run killed or failed before finish() leaves no trace file (and its temporary
// one is removed by the next write into the folder).
class TraceWriter {
public:
  TraceWriter(const std::string& filename, const Trace& header);  // its scene, info and software
  void step(const TraceStep&, const std::vector<Eigen::VectorXd>& flown);
  void finish(const RunSummary&, const Eigen::VectorXd& final_state);
  int steps() const { return steps_; }

private:
  AtomicFile file_;
  TraceInfo info_;
  int steps_ = 0;
};

// A trace for drawing. From a version-3 file, every step's time, state, control, plan, cost
// and flown path are held (the timeline the views draw), but a step's solver history
// (TraceStep::solve: its design, values and iterations, the bulk of a trace) and predicted
// states only once focus() asks for them, read again from the file; the previous focus is
// dropped. Memory: the scene, about 1 KB per step, and one step's history. Older traces are
// read whole. Errors name the file and the line or field (InputError).
class TraceFile {
public:
  explicit TraceFile(const std::string& filename, bool keep_histories = false);
  explicit TraceFile(Trace trace);                 // in memory, every history present
  const Trace& trace() const { return trace_; }
  Trace take() { return std::move(trace_); }  // the trace moved out (this TraceFile is then empty)
  int steps() const { return static_cast<int>(trace_.steps.size()); }
  // Loads step k's solver history into trace().steps[k].solve.
  void focus(int step);
  // EGO iterations of step k (known without loading its history).
  int iterations(int step) const { return iterations_[static_cast<std::size_t>(step)]; }

private:
  static void lighten(TraceStep&);  // drops the history and the predicted states
  std::string filename_;
  std::ifstream in_;
  Trace trace_;
  std::vector<int> iterations_;
  std::vector<std::streampos> offsets_;
  bool streamed_ = false;
  int focused_ = -1;
};

// The summary's timing figures, from the steps' wall times.
void fill_step_timing(RunSummary&, const std::vector<TraceStep>&);
void fill_step_timing(RunSummary&, const std::vector<double>& step_ms);

}  // namespace egompc::engine
