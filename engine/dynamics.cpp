#include "engine/dynamics.hpp"

#include <cmath>

namespace egompc::engine {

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

StateVector rk4_step(const DynamicsModel& model, const StateVector& x0, const ControlVector& u, double dt, int substeps,
                     std::vector<StateVector>* path) {
  const double h = dt / substeps;
  StateVector x = x0, k1, k2, k3, k4, tmp;
  for (int s = 0; s < substeps; ++s) {
    model.derivative(x, u, k1);
    tmp = x + (0.5 * h) * k1;
    model.derivative(tmp, u, k2);
    tmp = x + (0.5 * h) * k2;
    model.derivative(tmp, u, k3);
    tmp = x + h * k3;
    model.derivative(tmp, u, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (path) path->push_back(x);
  }
  return x;
}

}  // namespace egompc::engine
