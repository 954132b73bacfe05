// Public header. A closed-loop problem: everything simulate() needs, as objects rather than
// JSON, so a user's own Model, Cost and Solver go through the same loop, the same trace and
// the same views as the paper's UAV. A Scene (scenes/*.json) describes the built-in problems
// and make_problem() turns one into a Problem.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/mpc/cost.hpp"
#include "engine/mpc/model.hpp"
#include "engine/mpc/zones.hpp"
#include "engine/opt/box.hpp"
#include "engine/opt/ego.hpp"

namespace egompc::engine {

constexpr int kMaxDecisionDim = 20;    // m*h, the dimension EGO searches
constexpr int kMaxSteps = 1000000;     // closed-loop steps of one run

// Throws InputError ("horizon.h", "horizon.delta", "horizon.substeps") unless h is in
// [1, kMaxHorizon], m*h at most kMaxDecisionDim, delta in (0, 3600] s and substeps in
// [1, kMaxSubsteps]: the checks shared by problems, scenes and the scenes of users' traces.
void validate_horizon(const HorizonSpec& horizon, int control_dim);

struct StopRule {
  int max_steps = 200;                         // 1..kMaxSteps
  std::optional<Eigen::Vector2d> goal;         // stop when the planar position is within goal_tolerance of it
  double goal_tolerance = 0.0;                 // m, > 0 when goal is set
  bool stop_on_zone = true;                    // end the run (zone_entered) when the flown path enters a zone
  // Optional: the run ends (goal_reached) when it returns true for the measured state at time t.
  std::function<bool(const StateVector& x, double t)> reached;
};

struct Problem {
  std::string name = "problem";
  std::string description;
  std::shared_ptr<const Model> model;
  std::shared_ptr<const Cost> cost;
  Box controls;                                // bounds of one control input vector (m values each)
  HorizonSpec horizon;                         // h, delta, RK4 sub-steps
  std::shared_ptr<const Solver> solver;        // e.g. std::make_shared<EgoSolver>(ml_ego_options())
  StateVector start;                           // state_dim values
  std::vector<Zone> zones;                     // forbidden zones: flown-path checks, clearance, the map
  StopRule stop;
  bool warm_start = false;                     // previous u_h* shifted joins the next design (ours)
  double evaluation_ms = 0.0;                  // a modelled cost of one evaluation of the objective, for
                                               // reporting only (RunSummary::modelled_step_ms_median); 0 to 60000

  int decision_dim() const { return horizon.h * controls.dim(); }
  Box decision_box() const;                    // the control bounds repeated h times (eq. 5)
  // Throws InputError naming the first problem: missing parts, dimensions that do not agree
  // between model, start, bounds and cost weights, bounds out of range, a model whose step
  // from the start is not finite, a cost whose value there is not finite.
  void validate() const;
};

}  // namespace egompc::engine
