// What a closed-loop run produced: per step the time, measured state, applied control, the
// chosen u_h* and its predicted cost, the predicted horizon trajectory, and the solver's whole
// history, enough to rebuild that step's Kriging model exactly (ego_model_at). A trace holds its
// scene, so a saved trace.json is all the renderer needs. Wall-clock times are kept in memory
// but never serialized: the same scene and seed give the same trace.json, byte for byte.
#pragma once

#include <Eigen/Dense>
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
};

struct RunSummary {
  RunStatus status = RunStatus::MaxSteps;
  int steps = 0;
  double time_to_goal = -1.0;           // s; < 0 when the goal was not reached
  double closed_loop_cost = 0.0;        // sum over applied steps of the stage cost of eq. 16/17
  double control_energy = 0.0;          // sum of ||u||^2 delta
  double min_clearance = 0.0;           // m, over the flown path (sub-steps included); +inf without zones
  double final_distance = 0.0;          // m, to the goal
  int evaluations = 0;                  // objective evaluations, all steps
  double step_ms_mean = 0.0, step_ms_std = 0.0, step_ms_median = 0.0, step_ms_max = 0.0;  // not serialized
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

Json to_json(const Trace&);
Trace trace_from_json(const Json&);
Trace load_trace(const std::string& filename);
// Atomic: a temporary file in the same folder, then a rename.
void save_trace(const Trace&, const std::string& filename);

// The summary's timing figures, from the steps' wall times.
void fill_step_timing(RunSummary&, const std::vector<TraceStep>&);

}  // namespace egompc::engine
