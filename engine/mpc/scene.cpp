#include "engine/mpc/scene.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "engine/io/error.hpp"

namespace egompc::engine {

EgoOptions ego_preset(const std::string& mode) {
  if (mode == "paper") return paper_ego_options();
  if (mode == "ml") return ml_ego_options();
  throw InputError("solver.mode", "expected \"paper\" or \"ml\", got \"" + mode + "\"");
}

Scene default_scene() {
  Scene s;
  s.name = "default";
  s.start.resize(3);
  s.start << 2.0, 3.0, 1.0;
  s.controls = Box::cube(1, -1.0, 1.0);
  s.horizon.h = 2;
  s.horizon.delta = 0.5;
  s.solver.ego = paper_ego_options();
  return s;
}

std::unique_ptr<Model> Scene::make_model() const {
  if (const auto kind = model.kind()) switch (*kind) {
      case ModelKind::Unicycle: return std::make_unique<Unicycle>(model.speed);
      case ModelKind::VariableSpeedUnicycle: return std::make_unique<VariableSpeedUnicycle>();
    }
  std::string names;
  for (const auto& [k, n] : model_kinds()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
  throw InputError("model.type", "\"" + model.type + "\" is not a built-in model (" + names +
                                     "): a model of your own is built by your program, through the library (README, "
                                     "\"Your own problem\")");
}

Problem make_problem(const Scene& s) {
  s.validate();
  Problem p;
  p.name = s.name.empty() ? "run" : s.name;
  p.description = s.description;
  p.model = s.make_model();
  p.cost = std::make_shared<GoalCost>(s.goal, s.cost, s.zones, s.controls.dim(), s.horizon.check_substeps);
  p.controls = s.controls;
  p.horizon = s.horizon;
  p.solver = s.make_solver();
  p.start = s.start;
  p.zones = s.zones;
  p.stop.max_steps = s.stop.max_steps;
  p.stop.goal = s.goal;
  p.stop.goal_tolerance = s.goal_tolerance();
  p.stop.stop_on_zone = s.stop.stop_on_zone;
  p.warm_start = s.solver.warm_start;
  p.evaluation_ms = s.evaluation_ms;
  return p;
}

Scene describe_problem(const Problem& p, std::uint64_t seed) {
  Scene s;
  s.name = p.name;
  s.description = p.description;
  s.model.type = p.model->name();
  s.start = p.start;
  s.has_goal = p.stop.goal.has_value();
  if (p.stop.goal) s.goal = *p.stop.goal;
  s.controls = p.controls;
  s.horizon = p.horizon;
  s.zones = p.zones;
  s.solver.warm_start = p.warm_start;
  s.evaluation_ms = p.evaluation_ms;
  if (const auto* ego = dynamic_cast<const EgoSolver*>(p.solver.get())) {
    s.solver.type = "ego";
    s.solver.ego = ego->options();
    s.solver.mode = s.solver.ego.kriging.length_scale_mode == LengthScaleMode::MaximumLikelihood ? "ml" : "paper";
  } else {
    s.solver.type = p.solver->name();
  }
  s.seed = seed;
  s.stop.goal_tolerance = p.stop.goal ? p.stop.goal_tolerance : 0.0;
  s.stop.max_steps = p.stop.max_steps;
  s.stop.stop_on_zone = p.stop.stop_on_zone;
  return s;
}

Box Scene::decision_box() const { return repeat_box(controls, horizon.h); }

double Scene::turning_radius() const {
  const double omega = std::max(std::abs(controls.lo[0]), std::abs(controls.hi[0]));
  // The slowest speed the model can fly: the unicycle's one, or the speed input's smallest magnitude
  // (0 when its range holds 0: a vehicle that can stop turns on the spot).
  const double vmin = model.kind() == ModelKind::Unicycle                     ? model.speed
                      : controls.lo[1] <= 0.0 && controls.hi[1] >= 0.0 ? 0.0
                                                                   : std::min(std::abs(controls.lo[1]), std::abs(controls.hi[1]));
  if (vmin == 0.0) return 0.0;
  return omega > 0.0 ? vmin / omega : std::numeric_limits<double>::infinity();  // bounds hold lower < upper: omega > 0
}

double Scene::goal_tolerance() const {
  if (stop.goal_tolerance > 0.0 || !builtin_model()) return stop.goal_tolerance;
  const double vmax = model.kind() == ModelKind::Unicycle ? model.speed : std::max(std::abs(controls.lo[1]), std::abs(controls.hi[1]));
  const double step = vmax * horizon.delta;  // ours (README, "Scenes"): at constant speed the vehicle cannot stop
  return stop.tolerance_rule == "turning_radius" ? std::max(step, turning_radius()) : step;
}

std::unique_ptr<Solver> Scene::make_solver() const { return engine::make_solver(solver); }

const std::vector<std::pair<ModelKind, std::string>>& model_kinds() {
  static const std::vector<std::pair<ModelKind, std::string>> kinds{
      {ModelKind::Unicycle, "unicycle"}, {ModelKind::VariableSpeedUnicycle, "variable_speed_unicycle"}};
  return kinds;
}

const std::vector<std::pair<SolverKind, std::string>>& solver_kinds() {
  static const std::vector<std::pair<SolverKind, std::string>> kinds{
      {SolverKind::Ego, "ego"},       {SolverKind::Random, "random"},         {SolverKind::Mppi, "mppi"},
      {SolverKind::Cem, "cem"},       {SolverKind::Gradient, "gradient"},     {SolverKind::Subplex, "subplex"},
      {SolverKind::Grid, "grid"},     {SolverKind::Multistart, "multistart"}, {SolverKind::Reference, "reference"}};
  return kinds;
}

namespace {
template <class K>
std::optional<K> kind_of(const std::vector<std::pair<K, std::string>>& table, const std::string& name) {
  for (const auto& [k, n] : table)
    if (n == name) return k;
  return std::nullopt;
}
template <class K>
std::string name_of(const std::vector<std::pair<K, std::string>>& table, K kind) {
  for (const auto& [k, n] : table)
    if (k == kind) return n;
  return "";
}
}  // namespace

std::optional<ModelKind> model_kind(const std::string& type) { return kind_of(model_kinds(), type); }
std::optional<SolverKind> solver_kind(const std::string& type) { return kind_of(solver_kinds(), type); }
std::string to_string(ModelKind k) { return name_of(model_kinds(), k); }
std::string to_string(SolverKind k) { return name_of(solver_kinds(), k); }

const std::vector<std::string>& solver_types() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> t;
    for (const auto& [k, n] : solver_kinds()) t.push_back(n);
    return t;
  }();
  return types;
}

namespace {
// The names that set a solver type and some of its options at once, each listed after its type.
struct SolverAlias {
  std::string name;
  std::string type;
  void (*set)(SolverSpec&);            // the type is set first
  bool (*is)(const SolverSpec&);       // a spec of that type that runs report by this name
};
const std::vector<SolverAlias>& solver_aliases() {
  static const std::vector<SolverAlias> aliases{
      {"ego-paper", "ego", [](SolverSpec& s) { s.mode = "paper", s.ego = ego_preset("paper"); },
       [](const SolverSpec& s) { return s.mode == "paper"; }},
      {"ego-ml", "ego", [](SolverSpec& s) { s.mode = "ml", s.ego = ego_preset("ml"); },
       [](const SolverSpec& s) { return s.mode == "ml"; }},
      {"bobyqa", "subplex", [](SolverSpec& s) { s.subplex.algorithm = "bobyqa"; },
       [](const SolverSpec& s) { return s.subplex.algorithm == "bobyqa"; }},
  };
  return aliases;
}
}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> out;
  for (const auto& t : solver_types()) {
    out.push_back(t);
    for (const SolverAlias& a : solver_aliases())
      if (a.type == t) out.push_back(a.name);
  }
  return out;
}

std::string solver_names_text() {
  const std::vector<std::string> names = solver_names();
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

void set_solver_by_name(Scene& scene, const std::string& name, const std::string& field) {
  for (const SolverAlias& a : solver_aliases())
    if (a.name == name) {
      scene.solver.type = a.type;
      a.set(scene.solver);
      return;
    }
  const auto& types = solver_types();
  if (std::find(types.begin(), types.end(), name) != types.end()) {
    scene.solver.type = name;
    return;
  }
  std::string all;
  for (const auto& n : solver_names()) all += (all.empty() ? "" : ", ") + n;
  throw InputError(field, "expected one of " + all + "; got \"" + name + "\"");
}

std::string solver_label(const SolverSpec& s) {
  for (const SolverAlias& a : solver_aliases())
    if (a.type == s.type && a.is(s)) return a.name;
  return s.type;
}

std::unique_ptr<Solver> make_solver(const SolverSpec& solver) {
  const auto kind = solver.kind();
  if (!kind) throw InputError("solver.type", "unknown solver \"" + solver.type + "\"");
  switch (*kind) {
    case SolverKind::Ego: return std::make_unique<EgoSolver>(solver.ego);
    case SolverKind::Random: return std::make_unique<RandomSearchSolver>(solver.ego);
    case SolverKind::Mppi: return make_mppi_solver(solver.mppi, solver.ego);
    case SolverKind::Cem: return make_cem_solver(solver.cem, solver.ego);
    case SolverKind::Gradient: return make_gradient_solver(solver.gradient, solver.ego);
    case SolverKind::Subplex: return make_subplex_solver(solver.subplex, solver.ego);
    case SolverKind::Grid: return std::make_unique<ReferenceSolver>(solver.reference, ReferenceSolver::Kind::Grid);
    case SolverKind::Multistart:
      return std::make_unique<ReferenceSolver>(solver.reference, ReferenceSolver::Kind::Multistart);
    case SolverKind::Reference: return std::make_unique<ReferenceSolver>(solver.reference, ReferenceSolver::Kind::Auto);
  }
  throw InputError("solver.type", "unknown solver \"" + solver.type + "\"");
}

void Scene::validate() const {
  if (!builtin_model()) {
    validate_description();
    return;
  }
  if (model.kind() == ModelKind::Unicycle) {
    require_positive(model.speed, "model.speed");
    require_at_most(model.speed, 1000.0, "model.speed");
  }
  const auto m = make_model();
  if (start.size() != m->state_dim())
    throw InputError("start", "expected " + std::to_string(m->state_dim()) + " values [x, y, theta], got " +
                                  std::to_string(start.size()));
  for (Eigen::Index i = 0; i < start.size(); ++i)
    require_finite(start[i], "start[" + std::to_string(i) + "]");
  require_finite(goal.x(), "goal[0]");
  require_finite(goal.y(), "goal[1]");
  if (controls.dim() != m->control_dim())
    throw InputError("controls.lower", "the " + m->name() + " model has " + std::to_string(m->control_dim()) +
                                           " control input(s), got " + std::to_string(controls.dim()) + " bound(s)");
  controls.validate("controls");
  if (model.kind() == ModelKind::VariableSpeedUnicycle && !(controls.lo[1] >= 0.0))
    throw InputError("controls.lower[1]", "the speed bound must be >= 0, got " + format_number(controls.lo[1]));
  validate_horizon(horizon, m->control_dim());
  require_nonnegative(cost.distance, "cost.distance_weight");
  require_finite(cost.distance, "cost.distance_weight");
  if (cost.control.size() != 0 && cost.control.size() != m->control_dim())
    throw InputError("cost.control_weights", "expected " + std::to_string(m->control_dim()) + " value(s), got " +
                                                 std::to_string(cost.control.size()));
  for (Eigen::Index i = 0; i < cost.control.size(); ++i)
    require_nonnegative(cost.control[i], "cost.control_weights[" + std::to_string(i) + "]");
  require_nonnegative(cost.terminal, "cost.terminal_weight");
  require_finite(cost.terminal, "cost.terminal_weight");
  require_nonnegative(cost.zone, "cost.zone_weight");
  require_finite(cost.zone, "cost.zone_weight");
  require_nonnegative(cost.zone_margin, "cost.zone_margin");
  require_finite(cost.zone_margin, "cost.zone_margin");
  require_nonnegative(cost.geodesic_clearance, "cost.geodesic_clearance");
  require_finite(cost.geodesic_clearance, "cost.geodesic_clearance");
  validate_zones(zones);
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const std::string p = "zones[" + std::to_string(i) + "]";
    if (zones[i].contains(Eigen::Vector2d(start[0], start[1])))
      throw InputError(p, "contains the start position [" + format_number(start[0]) + ", " + format_number(start[1]) + "]");
    if (zones[i].contains(goal))
      throw InputError(p, "contains the goal [" + format_number(goal.x()) + ", " + format_number(goal.y()) + "]");
  }
  if (cost.metric == CostWeights::Metric::Geodesic)
    GeodesicField::check_size(goal, zones, cost.zone_margin + cost.geodesic_clearance, cost.geodesic_cell);
  const auto& types = solver_types();
  if (std::find(types.begin(), types.end(), solver.type) == types.end()) {
    std::string all;
    for (const auto& t : types) all += (all.empty() ? "\"" : ", \"") + t + "\"";
    throw InputError("solver.type", "expected one of " + all + ", got \"" + solver.type + "\"");
  }
  if (solver.mode != "paper" && solver.mode != "ml")
    throw InputError("solver.mode", "expected \"paper\" or \"ml\", got \"" + solver.mode + "\"");
  solver.ego.validate("solver.ego");
  validate_ego_size(solver.ego, decision_dim(), 0, "solver.ego");
  solver.reference.validate("solver.reference");
  solver.mppi.validate("solver.mppi");
  solver.cem.validate("solver.cem");
  solver.gradient.validate("solver.gradient");
  solver.subplex.validate("solver.subplex");
  // The baselines keep their whole history (the trace records it): evaluations x d numbers.
  for (const auto& [name, evaluations] : {std::pair<const char*, int>{"mppi", solver.mppi.evaluations},
                                          {"cem", solver.cem.evaluations},
                                          {"gradient", solver.gradient.evaluations},
                                          {"subplex", solver.subplex.evaluations}})
    if (static_cast<double>(evaluations) * decision_dim() > kMaxHistoryNumbers)
      throw InputError(std::string("solver.") + name + ".evaluations",
                       "the history of evaluations x d = " + std::to_string(evaluations) + " x " +
                           std::to_string(decision_dim()) + " numbers must be at most " + format_number(kMaxHistoryNumbers));
  if (solver.kind() == SolverKind::Grid && decision_dim() > 3)
    throw InputError("solver.type", "a dense grid is for m*h <= 3, this scene has m*h = " + std::to_string(decision_dim()));
  require_nonnegative(stop.goal_tolerance, "stop.goal_tolerance");
  require_finite(stop.goal_tolerance, "stop.goal_tolerance");
  if (stop.tolerance_rule != "step" && stop.tolerance_rule != "turning_radius")
    throw InputError("stop.tolerance_rule", "expected \"step\" or \"turning_radius\", got \"" + stop.tolerance_rule + "\"");
  if (stop.tolerance_rule == "turning_radius" && stop.goal_tolerance == 0.0 && !builtin_model())
    throw InputError("stop.tolerance_rule", "\"turning_radius\" is for the built-in models; give a user's model a stop.goal_tolerance");
  require_in_range(stop.max_steps, 1, kMaxSteps, "stop.max_steps");
  require_nonnegative(evaluation_ms, "evaluation_ms");
  require_at_most(evaluation_ms, 60000.0, "evaluation_ms");
  if (solver.kind() == SolverKind::Grid || solver.kind() == SolverKind::Reference) {
    const int d = decision_dim();
    const double per_axis = solver.reference.grid_points > 0 ? solver.reference.grid_points
                            : d == 1                        ? 2001
                            : d == 2                        ? 201
                                                            : 41;
    if (d <= 3 && std::pow(per_axis, d) > 1e8)
      throw InputError("solver.reference.grid_points", "the grid would have " + format_number(std::pow(per_axis, d)) +
                                                           " points at m*h = " + std::to_string(d) + "; at most 1e8");
  }
  // The run stops within the tolerance of the goal: one that already covers the start flies nothing.
  const double tol = goal_tolerance();
  const double dist = (Eigen::Vector2d(start[0], start[1]) - goal).norm();
  if (tol >= dist)
    throw InputError(stop.goal_tolerance > 0.0               ? "stop.goal_tolerance"
                     : stop.tolerance_rule == "turning_radius" ? "stop.tolerance_rule"
                                                               : "horizon.delta",
                     "the stop radius around the goal (" + format_number(tol) + " m" +
                         (stop.goal_tolerance > 0.0               ? std::string()
                          : stop.tolerance_rule == "turning_radius" ? ", the larger of speed x delta and the turning radius"
                                                                    : ", speed x delta by default") +
                         ") reaches the start, " + format_number(dist) + " m away: the run would end before it begins");
}

void Scene::validate_description() const {
  if (model.type.empty()) throw InputError("model.type", "must name the model");
  for (Eigen::Index i = 0; i < start.size(); ++i) require_finite(start[i], "start[" + std::to_string(i) + "]");
  if (start.size() < 2 || start.size() > kMaxStateDim)
    throw InputError("start", "expected 2 to " + std::to_string(kMaxStateDim) + " state values, got " +
                                  std::to_string(start.size()));
  controls.validate("controls");
  if (controls.dim() > kMaxControlDim)
    throw InputError("controls.lower", "at most " + std::to_string(kMaxControlDim) + " control inputs, got " +
                                           std::to_string(controls.dim()));
  validate_horizon(horizon, controls.dim());
  validate_zones(zones);
  solver.ego.validate("solver.ego");
}

Json to_json(const Scene& s) {
  Json zones = Json::array();
  for (const auto& z : s.zones) zones.push_back(to_json(z));
  Json cost{{"distance_weight", s.cost.distance},
            {"terminal_weight", s.cost.terminal},
            {"zone_weight", s.cost.zone},
            {"zone_margin", s.cost.zone_margin}};
  if (s.cost.control.size() > 0) cost["control_weights"] = vector_to_json(s.cost.control);
  if (s.cost.metric == CostWeights::Metric::Geodesic) {
    cost["distance_metric"] = to_string(s.cost.metric);
    cost["geodesic_cell"] = s.cost.geodesic_cell;
    cost["geodesic_clearance"] = s.cost.geodesic_clearance;
  }
  Json model{{"type", s.model.type}};
  if (s.model.kind() == ModelKind::Unicycle) model["speed"] = s.model.speed;
  return Json{{"name", s.name},
              {"description", s.description},
              {"model", model},
              {"start", vector_to_json(s.start)},
              {"goal", s.has_goal ? Json{s.goal.x(), s.goal.y()} : Json(nullptr)},
              {"controls", {{"lower", vector_to_json(s.controls.lo)}, {"upper", vector_to_json(s.controls.hi)}}},
              {"horizon",
               {{"h", s.horizon.h},
                {"delta", s.horizon.delta},
                {"substeps", s.horizon.substeps},
                {"check_substeps", s.horizon.check_substeps}}},
              {"cost", cost},
              {"zones", zones},
              {"solver",
               {{"type", s.solver.type},
                {"mode", s.solver.mode},
                {"warm_start", s.solver.warm_start},
                {"ego", to_json(s.solver.ego)},
                {"mppi", to_json(s.solver.mppi)},
                {"cem", to_json(s.solver.cem)},
                {"gradient", to_json(s.solver.gradient)},
                {"subplex", to_json(s.solver.subplex)},
                {"reference", to_json(s.solver.reference)}}},
              {"seed", s.seed},
              {"evaluation_ms", s.evaluation_ms},
              {"stop",
               {{"goal_tolerance", s.stop.goal_tolerance},
                {"tolerance_rule", s.stop.tolerance_rule},
                {"max_steps", s.stop.max_steps},
                {"stop_on_zone", s.stop.stop_on_zone}}}};
}

namespace {

Eigen::Vector2d read_point(const Json& j, const std::string& path) {
  const Eigen::VectorXd v = json_vector(j, path);
  if (v.size() != 2) throw InputError(path, "expected [x, y], got an array of " + std::to_string(v.size()));
  return {v[0], v[1]};
}

}  // namespace

SolverSpec solver_spec_from_json(const Json& j, const std::string& path, bool allow_custom_type) {
  SolverSpec spec;
  ObjectReader sr(j, path);
  if (allow_custom_type) sr.read("type", spec.type);
  else sr.read_choice("type", spec.type, solver_types());
  sr.read_choice("mode", spec.mode, {"paper", "ml"});
  sr.read("warm_start", spec.warm_start);
  spec.ego = ego_preset(spec.mode);
  if (const Json* e = sr.child("ego")) spec.ego = ego_options_from_json(*e, path + ".ego", spec.ego);
  if (const Json* m = sr.child("mppi")) spec.mppi = mppi_options_from_json(*m, path + ".mppi");
  if (const Json* c = sr.child("cem")) spec.cem = cem_options_from_json(*c, path + ".cem");
  if (const Json* g = sr.child("gradient")) spec.gradient = gradient_options_from_json(*g, path + ".gradient");
  if (const Json* x = sr.child("subplex")) spec.subplex = subplex_options_from_json(*x, path + ".subplex");
  if (const Json* rf = sr.child("reference")) spec.reference = reference_options_from_json(*rf, path + ".reference");
  sr.finish();
  return spec;
}

Scene scene_from_json(const Json& j, bool allow_custom_model) {
  Scene s;
  ObjectReader r(j, "");
  r.read("name", s.name);
  r.read("description", s.description);
  if (const Json* m = r.child("model")) {
    ObjectReader mr(*m, "model");
    if (allow_custom_model) mr.read("type", s.model.type);
    else {
      std::vector<std::string> names;
      for (const auto& [k, n] : model_kinds()) names.push_back(n);
      mr.read_choice("type", s.model.type, names);
    }
    if (s.model.kind() == ModelKind::Unicycle) mr.read("speed", s.model.speed);
    mr.finish();
  }
  s.start = default_scene().start;
  r.read("start", s.start);
  if (const Json* g = r.child("goal")) {
    if (g->is_null() && allow_custom_model) s.has_goal = false;
    else s.goal = read_point(*g, "goal");
  }
  const Json* c = r.child("controls");
  if (!c) throw InputError("controls", "is required: {\"lower\": [...], \"upper\": [...]}" + r.misspelling_hint("controls"));
  {
    ObjectReader cr(*c, "controls");
    cr.required("lower", s.controls.lo);
    cr.required("upper", s.controls.hi);
    cr.finish();
  }
  const Json* h = r.child("horizon");
  if (!h) throw InputError("horizon", "is required: {\"h\": steps, \"delta\": seconds}" + r.misspelling_hint("horizon"));
  {
    ObjectReader hr(*h, "horizon");
    hr.required("h", s.horizon.h);
    hr.required("delta", s.horizon.delta);
    hr.read("substeps", s.horizon.substeps);
    hr.read("check_substeps", s.horizon.check_substeps);
    hr.finish();
  }
  if (const Json* cw = r.child("cost")) {
    ObjectReader cr(*cw, "cost");
    cr.read("distance_weight", s.cost.distance);
    cr.read("control_weights", s.cost.control);
    cr.read("terminal_weight", s.cost.terminal);
    cr.read("zone_weight", s.cost.zone);
    cr.read("zone_margin", s.cost.zone_margin);
    std::string metric = to_string(s.cost.metric);
    cr.read_choice("distance_metric", metric, {"euclidean", "geodesic"});
    s.cost.metric = metric == "geodesic" ? CostWeights::Metric::Geodesic : CostWeights::Metric::Euclidean;
    cr.read("geodesic_cell", s.cost.geodesic_cell);
    cr.read("geodesic_clearance", s.cost.geodesic_clearance);
    cr.finish();
  }
  if (const Json* zs = r.child("zones")) {
    if (!zs->is_array()) throw InputError("zones", "expected an array of zones, got " + describe_json(*zs));
    for (std::size_t i = 0; i < zs->size(); ++i) s.zones.push_back(zone_from_json((*zs)[i], "zones[" + std::to_string(i) + "]"));
  }
  if (const Json* so = r.child("solver")) s.solver = solver_spec_from_json(*so, "solver", allow_custom_model);
  else s.solver.ego = ego_preset(s.solver.mode);
  r.read("seed", s.seed);
  r.read("evaluation_ms", s.evaluation_ms);
  if (const Json* st = r.child("stop")) {
    ObjectReader sr(*st, "stop");
    sr.read("goal_tolerance", s.stop.goal_tolerance);
    sr.read("tolerance_rule", s.stop.tolerance_rule);
    sr.read("max_steps", s.stop.max_steps);
    sr.read("stop_on_zone", s.stop.stop_on_zone);
    sr.finish();
  }
  r.finish();
  s.validate();
  return s;
}

Scene load_scene(const std::string& filename) {
  const Json j = read_json_file(filename);
  try {
    return scene_from_json(j);
  } catch (const InputError& e) {
    throw in_file(filename, e);  // the one line says where: "scenes/x.json: horizon.delta: must be > 0, got -0.5"
  }
}

}  // namespace egompc::engine
