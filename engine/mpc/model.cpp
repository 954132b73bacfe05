#include "engine/mpc/model.hpp"

#include <cmath>

#include "engine/io/error.hpp"

namespace egompc::engine {

std::vector<std::string> Model::state_names() const {
  std::vector<std::string> out;
  for (const auto& v : states()) out.push_back(v.name);
  return out;
}

std::vector<std::string> Model::control_names() const {
  std::vector<std::string> out;
  for (const auto& v : controls()) out.push_back(v.name);
  return out;
}

StateVector Model::advance(const StateVector& x, const ControlVector& u, double dt, int substeps,
                           std::vector<StateVector>* path) const {
  return rk4_step(*this, x, u, dt, substeps, path);
}

namespace {

// A user's callback returned `got` state values where the model has `n`: the error that names it.
[[noreturn]] void wrong_size(const Model& model, const char* callback, Eigen::Index got, int n) {
  throw InputError("model", "model \"" + model.name() + "\": " + callback + " returned " + std::to_string(got) +
                                " state values, expected " + std::to_string(n) + " (state_dim())");
}

}  // namespace

StateVector DiscreteModel::advance(const StateVector& x, const ControlVector& u, double dt, int,
                                   std::vector<StateVector>* path) const {
  StateVector next(state_dim());
  step(x, u, dt, next);
  if (next.size() != state_dim()) wrong_size(*this, "step()", next.size(), state_dim());
  if (path) path->push_back(next);
  return next;
}

void Unicycle::derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const {
  dx.resize(3);
  dx[0] = v0_ * std::cos(x[2]);
  dx[1] = v0_ * std::sin(x[2]);
  dx[2] = u[0];
}

void VariableSpeedUnicycle::derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const {
  dx.resize(3);
  dx[0] = u[1] * std::cos(x[2]);
  dx[1] = u[1] * std::sin(x[2]);
  dx[2] = u[0];
}

StateVector rk4_step(const Model& model, const StateVector& x0, const ControlVector& u, double dt, int substeps,
                     std::vector<StateVector>* path) {
  const double h = dt / substeps;
  const Eigen::Index n = x0.size();
  StateVector x = x0, k1, k2, k3, k4, tmp;
  // The size of each dx is checked before it is used: a model's mistake is an error, not memory
  // read past the state.
  auto f = [&](const StateVector& at, StateVector& dx) {
    model.derivative(at, u, dx);
    if (dx.size() != n) wrong_size(model, "derivative()", dx.size(), static_cast<int>(n));
  };
  for (int s = 0; s < substeps; ++s) {
    f(x, k1);
    tmp = x + (0.5 * h) * k1;
    f(tmp, k2);
    tmp = x + (0.5 * h) * k2;
    f(tmp, k3);
    tmp = x + h * k3;
    f(tmp, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (path) path->push_back(x);
  }
  return x;
}

void validate_model_dimensions(const Model& model) {
  const std::string who = "model \"" + model.name() + "\"";
  const int n = model.state_dim(), m = model.control_dim();
  if (n < 1 || n > kMaxStateDim)
    throw InputError("model", who + ": state_dim() must be in [1, " + std::to_string(kMaxStateDim) + "], got " +
                                  std::to_string(n));
  if (m < 1 || m > kMaxControlDim)
    throw InputError("model", who + ": control_dim() must be in [1, " + std::to_string(kMaxControlDim) + "], got " +
                                  std::to_string(m));
  if (static_cast<int>(model.states().size()) != n)
    throw InputError("model", who + ": states() names " + std::to_string(model.states().size()) +
                                  " components, state_dim() is " + std::to_string(n));
  if (static_cast<int>(model.controls().size()) != m)
    throw InputError("model", who + ": controls() names " + std::to_string(model.controls().size()) +
                                  " components, control_dim() is " + std::to_string(m));
}

void validate_model(const Model& model, const StateVector& x0, const ControlVector& u, double dt) {
  validate_model_dimensions(model);
  const std::string who = "model \"" + model.name() + "\"";
  const int n = model.state_dim(), m = model.control_dim();
  const PlanarIndices p = model.planar();
  auto in_state = [&](int i) { return i >= 0 && i < n; };
  if (!in_state(p.x) || !in_state(p.y) || p.x == p.y)
    throw InputError("model", who + ": planar() position indices must be two different state indices in [0, " +
                                  std::to_string(n - 1) + "], got x = " + std::to_string(p.x) + ", y = " +
                                  std::to_string(p.y));
  if (p.heading != -1 && !in_state(p.heading))
    throw InputError("model", who + ": planar() heading must be -1 or a state index in [0, " + std::to_string(n - 1) +
                                  "], got " + std::to_string(p.heading));
  if (x0.size() != n)
    throw InputError("start", "expected " + std::to_string(n) + " state values for " + who + ", got " +
                                  std::to_string(x0.size()));
  if (u.size() != m)
    throw InputError("controls", "expected " + std::to_string(m) + " control inputs for " + who + ", got " +
                                     std::to_string(u.size()));
  if (!x0.allFinite()) throw InputError("start", "must be finite");
  const StateVector next = model.advance(x0, u, dt, 1, nullptr);
  if (next.size() != n)
    throw InputError("model", who + ": a step returned " + std::to_string(next.size()) + " state values, expected " +
                                  std::to_string(n));
  if (!next.allFinite())
    throw InputError("model", who + ": a step from the start state under the mid-box control returned a non-finite "
                                    "state (NaN or infinity)");
}

}  // namespace egompc::engine
