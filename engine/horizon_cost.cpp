#include "engine/horizon_cost.hpp"

#include "engine/error.hpp"

namespace egompc::engine {

HorizonCost::HorizonCost(const DynamicsModel& model, const StateVector& x0, const Eigen::Vector2d& goal,
                         const HorizonSpec& spec, const CostWeights& weights, const std::vector<Zone>& zones)
    : model_(model), x0_(x0), goal_(goal), spec_(spec), weights_(weights), zones_(zones) {
  if (weights_.control.size() == 0) weights_.control = Eigen::VectorXd::Ones(model.control_dim());
  if (weights_.control.size() != model.control_dim())
    throw InputError("cost.control_weights", "expected " + std::to_string(model.control_dim()) + " values, got " +
                                                 std::to_string(weights_.control.size()));
  if (x0_.size() != model.state_dim())
    throw InputError("start", "expected " + std::to_string(model.state_dim()) + " state values, got " +
                                  std::to_string(x0_.size()));
}

HorizonCost::Terms HorizonCost::terms(const Eigen::VectorXd& u_h) const {
  const int m = model_.control_dim();
  Terms t;
  StateVector x = x0_;
  ControlVector u(m);
  std::vector<StateVector> path;
  std::vector<StateVector>* sub = (spec_.check_substeps && !zones_.empty()) ? &path : nullptr;
  for (int k = 0; k < spec_.h; ++k) {
    u = u_h.segment(k * m, m);
    path.clear();
    x = rk4_step(model_, x, u, spec_.delta, spec_.substeps, sub);
    const Eigen::Vector2d p(x[0], x[1]);
    const double dist2 = (p - goal_).squaredNorm();
    t.distance += weights_.distance * dist2;
    t.control += (weights_.control.array() * u.array().square()).sum();
    if (!zones_.empty()) {
      const double margin = weights_.zone_margin;
      bool hit = clearance(zones_, p) <= margin;
      for (std::size_t s = 0; sub && !hit && s < path.size(); ++s) hit = clearance(zones_, {path[s][0], path[s][1]}) <= margin;
      if (hit) {
        ++t.zone_steps;
        t.zone += weights_.zone;  // eq. 17: o(k) = 1 inside S
      }
    }
    if (k + 1 == spec_.h) t.terminal = weights_.terminal * dist2;
  }
  return t;
}

double HorizonCost::operator()(const Eigen::VectorXd& u_h) const { return terms(u_h).total(); }

std::vector<StateVector> HorizonCost::predict(const Eigen::VectorXd& u_h) const {
  const int m = model_.control_dim();
  std::vector<StateVector> xs{x0_};
  ControlVector u(m);
  for (int k = 0; k < spec_.h; ++k) {
    u = u_h.segment(k * m, m);
    xs.push_back(rk4_step(model_, xs.back(), u, spec_.delta, spec_.substeps));
  }
  return xs;
}

}  // namespace egompc::engine
