// A scene is everything that defines a closed-loop run: the vehicle model and its start, the
// goal, control bounds, horizon, cost weights, forbidden zones, solver and its options, seed
// and stop rule. One struct, one JSON schema with a lossless round-trip, and validate() whose
// errors name the JSON path, what was expected and what was found.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/dynamics.hpp"
#include "engine/ego.hpp"
#include "engine/horizon_cost.hpp"
#include "engine/json_io.hpp"
#include "engine/reference_solvers.hpp"
#include "engine/zones.hpp"

namespace egompc::engine {

struct ModelSpec {
  std::string type = "unicycle";   // "unicycle" (eq. 15) or "variable_speed_unicycle"
  double speed = 2.5;              // unicycle: v0 (m/s, > 0)
};

struct SolverSpec {
  std::string type = "ego";        // "ego", "random" (EGO's budget), "grid", "multistart", "reference"
  std::string mode = "paper";      // the EGO preset that `ego` overrides: "paper" or "ml"
  EgoOptions ego;                  // the full EGO options (the preset plus the scene's overrides)
  ReferenceOptions reference;      // for grid / multistart / reference
  bool warm_start = false;         // ours: previous u_h* shifted joins the design; previous hyper-parameters seed ML
};

struct StopSpec {
  double goal_tolerance = 0.0;     // m; 0 means the distance covered in one step at top speed (v0 * delta)
  int max_steps = 200;
  bool stop_on_zone = true;        // end the run (status zone_entered) when the vehicle enters a zone
};

struct Scene {
  std::string name;
  std::string description;         // what it reproduces, and which values are ours
  ModelSpec model;
  Eigen::VectorXd start;           // state: [x, y, theta] (m, m, rad)
  Eigen::Vector2d goal{15.0, 25.0};  // m
  Box controls;                    // per control input, [lower, upper]
  HorizonSpec horizon;             // h, delta, RK4 sub-steps, zone checks at sub-steps
  CostWeights cost;
  std::vector<Zone> zones;
  SolverSpec solver;
  std::uint64_t seed = 1;
  StopSpec stop;

  // Throws InputError naming the first problem found.
  void validate() const;
  std::unique_ptr<DynamicsModel> make_model() const;
  int decision_dim() const { return horizon.h * static_cast<int>(controls.dim()); }
  Box decision_box() const;        // the control bounds repeated h times (eq. 5)
  double goal_tolerance() const;   // stop.goal_tolerance, or its default
  std::unique_ptr<Solver> make_solver() const;
};

// A scene with the paper's common values: unicycle at 2.5 m/s from [2, 3] heading 1 rad,
// omega in [-1, 1], goal [15, 25], h = 2, delta = 0.5 s, EGO in paper mode.
Scene default_scene();

Json to_json(const Scene&);
// Strict: unknown keys are rejected with the nearest valid key, types checked, then validate().
Scene scene_from_json(const Json&);
Scene load_scene(const std::string& filename);

// The named EGO preset.
EgoOptions ego_preset(const std::string& mode);

}  // namespace egompc::engine
