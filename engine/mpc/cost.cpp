#include "engine/mpc/cost.hpp"

#include <cmath>

#include "engine/io/error.hpp"

namespace egompc::engine {

namespace {
double square(double v) { return v * v; }
}  // namespace

Eigen::Vector2d Prediction::position(int k) const {
  const PlanarIndices ix = model->planar();
  const StateVector& x = states[static_cast<std::size_t>(k)];
  return {x[ix.x], x[ix.y]};
}

double CostTerms::total() const {
  double s = 0.0;
  for (double v : values) s += v;
  return s;
}

double Cost::applied_step_cost(const Model& model, const StateVector& x, const ControlVector& u,
                               const StateVector& x_next, double time, double delta, bool) const {
  Prediction p;
  p.model = &model;
  p.time = time;
  p.delta = delta;
  p.h = 1;
  p.m = static_cast<int>(u.size());
  const Eigen::VectorXd uh = u;
  p.u_h = &uh;
  p.states = {x, x_next};
  CostTerms t;
  evaluate(p, t);
  return t.total();
}

bool zone_hit(const std::vector<Zone>& zones, const Prediction& p, int k, double margin) {
  if (zones.empty()) return false;
  if (within_margin(zones, p.position(k + 1), margin)) return true;
  if (p.substates.empty()) return false;
  const PlanarIndices ix = p.model->planar();
  for (const auto& s : p.substates[static_cast<std::size_t>(k)])
    if (within_margin(zones, {s[ix.x], s[ix.y]}, margin)) return true;
  return false;
}

GoalCost::GoalCost(const Eigen::Vector2d& goal, const CostWeights& weights, std::vector<Zone> zones, int control_dim,
                   bool check_substeps)
    : goal_(goal), weights_(weights), zones_(std::move(zones)), check_substeps_(check_substeps) {
  if (weights_.control.size() == 0) weights_.control = Eigen::VectorXd::Ones(control_dim);
  if (weights_.control.size() != control_dim)
    throw InputError("cost.control_weights", "expected " + std::to_string(control_dim) + " values, got " +
                                                 std::to_string(weights_.control.size()));
  if (weights_.metric == CostWeights::Metric::Geodesic) {
    if (!(weights_.geodesic_clearance >= 0.0) || !std::isfinite(weights_.geodesic_clearance))
      throw InputError("cost.geodesic_clearance", "must be finite and >= 0, got " +
                                                      format_number(weights_.geodesic_clearance));
    field_ = shared_geodesic_field(goal_, zones_, weights_.zone_margin + weights_.geodesic_clearance,
                                   weights_.geodesic_cell);
  }
}

std::string to_string(CostWeights::Metric m) { return m == CostWeights::Metric::Geodesic ? "geodesic" : "euclidean"; }

double GoalCost::goal_distance(const Eigen::Vector2d& p) const {
  return field_ ? field_->distance(p) : (p - goal_).norm();
}

void GoalCost::evaluate(const Prediction& p, CostTerms& t) const {
  double distance = 0.0, control = 0.0, terminal = 0.0, zone = 0.0;
  t.zone_steps = 0;
  for (int k = 0; k < p.h; ++k) {
    const Eigen::Vector2d pk = p.position(k + 1);
    const double dist2 = field_ ? square(field_->distance(pk)) : (pk - goal_).squaredNorm();
    distance += weights_.distance * dist2;
    control += (weights_.control.array() * p.control(k).array().square()).sum();
    if (zone_hit(zones_, p, k, weights_.zone_margin)) {
      ++t.zone_steps;
      zone += weights_.zone;  // eq. 17: o(k) = 1 inside S
    }
    if (k + 1 == p.h) terminal = weights_.terminal * dist2;
  }
  t.values = {distance, control, terminal, zone};
}

double GoalCost::applied_step_cost(const Model& model, const StateVector&, const ControlVector& u,
                                   const StateVector& x_next, double, double, bool entered_zone) const {
  const PlanarIndices ix = model.planar();
  const Eigen::Vector2d p(x_next[ix.x], x_next[ix.y]);
  const double dist2 = field_ ? square(field_->distance(p)) : (p - goal_).squaredNorm();
  return weights_.distance * dist2 + (weights_.control.array() * u.array().square()).sum() +
         (entered_zone ? weights_.zone : 0.0);
}

HorizonCost::HorizonCost(const Model& model, const Cost& cost, const StateVector& x0, double time,
                         const HorizonSpec& spec)
    : HorizonCost(model, std::shared_ptr<const Cost>(), &cost, x0, time, spec) {}

HorizonCost::HorizonCost(const Model& model, std::shared_ptr<const Cost> owned, const Cost* cost, const StateVector& x0,
                         double time, const HorizonSpec& spec)
    : model_(model), owned_(std::move(owned)), cost_(cost ? cost : owned_.get()), x0_(x0), time_(time), spec_(spec),
      substeps_(cost_->needs_substeps()) {
  if (x0_.size() != model.state_dim())
    throw InputError("start", "expected " + std::to_string(model.state_dim()) + " state values, got " +
                                  std::to_string(x0_.size()));
}

HorizonCost::HorizonCost(const Model& model, const StateVector& x0, const Eigen::Vector2d& goal,
                         const HorizonSpec& spec, const CostWeights& weights, const std::vector<Zone>& zones)
    : HorizonCost(model, std::make_shared<GoalCost>(goal, weights, zones, model.control_dim(), spec.check_substeps),
                  nullptr, x0, 0.0, spec) {}

void HorizonCost::rollout(const Eigen::VectorXd& u_h, Prediction& p, bool with_substeps) const {
  const int m = model_.control_dim();
  p.model = &model_;
  p.time = time_;
  p.delta = spec_.delta;
  p.h = spec_.h;
  p.m = m;
  p.u_h = &u_h;
  p.states.clear();
  p.states.reserve(static_cast<std::size_t>(spec_.h) + 1);
  p.states.push_back(x0_);
  if (with_substeps) p.substates.assign(static_cast<std::size_t>(spec_.h), {});
  ControlVector u(m);
  for (int k = 0; k < spec_.h; ++k) {
    u = u_h.segment(k * m, m);
    auto* sub = with_substeps ? &p.substates[static_cast<std::size_t>(k)] : nullptr;
    p.states.push_back(model_.advance(p.states.back(), u, spec_.delta, spec_.substeps, sub));
  }
}

CostTerms HorizonCost::terms(const Eigen::VectorXd& u_h) const {
  Prediction p;
  rollout(u_h, p, substeps_);
  CostTerms t;
  cost_->evaluate(p, t);
  return t;
}

double HorizonCost::operator()(const Eigen::VectorXd& u_h) const { return terms(u_h).total(); }

std::vector<StateVector> HorizonCost::predict(const Eigen::VectorXd& u_h) const {
  Prediction p;
  rollout(u_h, p, false);
  return p.states;
}

}  // namespace egompc::engine
