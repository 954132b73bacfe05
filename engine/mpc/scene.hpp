// A scene is everything that defines a closed-loop run: the vehicle model and its start, the
// goal, control bounds, horizon, cost weights, forbidden zones, solver and its options, seed
// and stop rule. One struct, one JSON schema with a lossless round-trip, and validate() whose
// errors name the JSON path, what was expected and what was found.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/opt/box.hpp"
#include "engine/mpc/model.hpp"
#include "engine/opt/ego.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/io/json_io.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/reference_solvers.hpp"
#include "engine/mpc/zones.hpp"

namespace egompc::engine {

// The built-in models and solvers, each kind with one name table: the scene reader and its
// messages, --help, the window's combo boxes and the factories (make_model, make_solver, by a
// switch over the kind) all read these. A scene stores the name, since a trace of a user's
// problem carries the name of a model or solver of the user's own, which has no kind.
enum class ModelKind { Unicycle, VariableSpeedUnicycle };
enum class SolverKind { Ego, Random, Mppi, Cem, Gradient, Subplex, Grid, Multistart, Reference };
const std::vector<std::pair<ModelKind, std::string>>& model_kinds();
const std::vector<std::pair<SolverKind, std::string>>& solver_kinds();
// The kind a name names; nullopt for a name of the user's own.
std::optional<ModelKind> model_kind(const std::string& type);
std::optional<SolverKind> solver_kind(const std::string& type);
std::string to_string(ModelKind);
std::string to_string(SolverKind);

struct ModelSpec {
  std::string type = "unicycle";   // "unicycle" (eq. 15) or "variable_speed_unicycle"; in a trace of a
                                   // user's problem, that model's name
  double speed = 2.5;              // unicycle: v0 (m/s, > 0)
  std::optional<ModelKind> kind() const { return model_kind(type); }
};

struct SolverSpec {
  std::string type = "ego";        // "ego", "random" (EGO's budget), "mppi", "cem", "gradient", "subplex",
                                   // "grid", "multistart", "reference"
  std::string mode = "paper";      // the EGO preset that `ego` overrides: "paper" or "ml"
  EgoOptions ego;                  // the full EGO options (the preset plus the scene's overrides)
  ReferenceOptions reference;      // for grid / multistart / reference
  MppiOptions mppi;                // the baselines (engine/opt/baseline_solvers.hpp), each on EGO's
  CemOptions cem;                  // budget unless its `evaluations` says otherwise
  GradientOptions gradient;
  SubplexOptions subplex;
  bool warm_start = false;         // ours: previous u_h* shifted joins the design; previous hyper-parameters seed ML
  std::optional<SolverKind> kind() const { return solver_kind(type); }
};

// Every solver type a scene may name (solver_kinds()' names), in the order --help and the window
// list them.
const std::vector<std::string>& solver_types();
// The names `--solver` and sweep specs take: "ego" (the scene's own mode), "ego-paper" and
// "ego-ml" (that preset), "bobyqa" (the subplex solver with algorithm "bobyqa"), or any other
// solver type.
std::vector<std::string> solver_names();
// The same, as text for --help: "ego, ego-paper, ego-ml, random, ... or reference".
std::string solver_names_text();
// Sets the scene's solver by one of solver_names(); a preset replaces the EGO options. InputError
// naming `field` for another name.
void set_solver_by_name(struct Scene&, const std::string& name, const std::string& field);
// The name a run's solver is reported by: "ego-paper", "ego-ml", "bobyqa" or the type.
std::string solver_label(const SolverSpec&);
// The solver a spec names (its options validated); InputError for an unknown type.
std::unique_ptr<Solver> make_solver(const SolverSpec&);
// A scene's "solver" block: {"type", "mode", "warm_start", "ego": {...}, "reference": {...}}, strict.
SolverSpec solver_spec_from_json(const Json&, const std::string& path = "solver", bool allow_custom_type = false);

struct StopSpec {
  double goal_tolerance = 0.0;     // m; 0 means the default that tolerance_rule names
  // The default stop radius: "step", the distance covered in one step at top speed (v0 * delta);
  // "turning_radius", the larger of that and the vehicle's tightest turning circle (slowest speed /
  // largest |omega|). At constant speed a vehicle cannot stop: a near-optimal horizon plan circles
  // the goal at about its turning radius, and a radius below that is met only by a plan that happens
  // to fly over the goal (README, "Scenes").
  std::string tolerance_rule = "step";
  int max_steps = 200;
  bool stop_on_zone = true;        // end the run (status zone_entered) when the vehicle enters a zone
};

struct Scene {
  std::string name;
  std::string description;         // what it reproduces, and which values are ours
  ModelSpec model;
  Eigen::VectorXd start;           // state: [x, y, theta] (m, m, rad)
  Eigen::Vector2d goal{15.0, 25.0};  // m
  bool has_goal = true;            // false only in a trace of a user's problem without a goal (JSON null)
  Box controls;                    // per control input, [lower, upper]
  HorizonSpec horizon;             // h, delta, RK4 sub-steps, zone checks at sub-steps
  CostWeights cost;
  std::vector<Zone> zones;
  SolverSpec solver;
  std::uint64_t seed = 1;
  StopSpec stop;
  double evaluation_ms = 0.0;      // a modelled cost of one evaluation (what a real plant model would take),
                                   // for reporting: the run's modelled time per step; 0 to 60000

  // Throws InputError naming the first problem found.
  void validate() const;
  // The checks that apply to the description of a user's problem (in its trace).
  void validate_description() const;
  bool builtin_model() const { return model.kind().has_value(); }
  // The built-in model; InputError for a user's model, which only the program that defined it can build.
  std::unique_ptr<Model> make_model() const;
  int decision_dim() const { return horizon.h * static_cast<int>(controls.dim()); }
  Box decision_box() const;        // the control bounds repeated h times (eq. 5)
  double goal_tolerance() const;   // stop.goal_tolerance, or the default of stop.tolerance_rule
  double turning_radius() const;   // m, a built-in model's tightest turning circle (slowest speed / largest |omega|)
  std::unique_ptr<Solver> make_solver() const;
};

// A scene with the paper's common values: unicycle at 2.5 m/s from [2, 3] heading 1 rad,
// omega in [-1, 1], goal [15, 25], h = 2, delta = 0.5 s, EGO in paper mode.
Scene default_scene();

Json to_json(const Scene&);
// Strict: unknown keys are rejected with the nearest valid key, types checked, then validate().
// allow_custom_model: accept a model.type that is not built in (a trace of a user's problem).
Scene scene_from_json(const Json&, bool allow_custom_model = false);
Scene load_scene(const std::string& filename);

// The built-in problem a scene describes: its model, GoalCost (eq. 16, 17), solver and stop rule.
// Validates the scene first.
Problem make_problem(const Scene&);
// A scene that describes a user's problem for its trace: model.type is the model's name, the
// solver spec is the solver's name (and its options when it is an EgoSolver).
Scene describe_problem(const Problem&, std::uint64_t seed);

// The named EGO preset.
EgoOptions ego_preset(const std::string& mode);

}  // namespace egompc::engine
