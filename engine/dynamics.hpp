// Vehicle models for the NMPC loop (paper section 3.1), behind one small interface, and the
// fourth-order Runge-Kutta integrator the paper uses. By convention the first two state
// components are the planar position (m) and the third the heading (rad).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace egompc::engine {

constexpr int kMaxStateDim = 8;
// Small vectors with a fixed maximum size: no heap allocation in the integrator's hot loop.
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStateDim, 1>;
using ControlVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStateDim, 1>;

class DynamicsModel {
public:
  virtual ~DynamicsModel() = default;
  virtual std::string name() const = 0;
  virtual int state_dim() const = 0;
  virtual int control_dim() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  virtual std::vector<std::string> control_names() const = 0;
  // dx = f(x, u)
  virtual void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const = 0;
};

// eq. 15: x' = v0 cos(theta), y' = v0 sin(theta), theta' = omega; control [omega] (rad/s).
class Unicycle final : public DynamicsModel {
public:
  explicit Unicycle(double v0 = 2.5) : v0_(v0) {}  // v0: m/s
  std::string name() const override { return "unicycle"; }
  int state_dim() const override { return 3; }
  int control_dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x", "y", "theta"}; }
  std::vector<std::string> control_names() const override { return {"omega"}; }
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override;
  double speed() const { return v0_; }

private:
  double v0_;
};

// Two inputs, so that the decision vector has m*h > h: x' = v cos(theta), y' = v sin(theta),
// theta' = omega; control [omega (rad/s), v (m/s)], speed bounded by the scene's control box.
class VariableSpeedUnicycle final : public DynamicsModel {
public:
  std::string name() const override { return "variable_speed_unicycle"; }
  int state_dim() const override { return 3; }
  int control_dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "y", "theta"}; }
  std::vector<std::string> control_names() const override { return {"omega", "v"}; }
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override;
};

// One control step of duration dt (s, > 0) with `substeps` (>= 1) RK4 sub-steps; the control
// is held constant over the step. If `path` is non-null, the state after each sub-step is
// appended to it (for zone checks between prediction points).
StateVector rk4_step(const DynamicsModel& model, const StateVector& x, const ControlVector& u, double dt, int substeps,
                     std::vector<StateVector>* path = nullptr);

}  // namespace egompc::engine
