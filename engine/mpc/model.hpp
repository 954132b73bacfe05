// Public header. The vehicle (or plant) model of the NMPC loop, paper section 3.1: a user's own
// model is a class derived from Model. It says its state and control dimensions, the name and
// unit of each component (the trace records them and the views label their axes with them),
// which state components are the planar position and the heading that the map draws, and its
// dynamics: continuous x' = f(x, u), integrated by fourth-order Runge-Kutta as in the paper,
// or a discrete step of its own (override advance()). The paper's unicycle (eq. 15) and our
// two-input variant are two implementations.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace egompc::engine {

// The largest state and control dimension a model may have (checked by validate_model).
constexpr int kMaxStateDim = 32;
constexpr int kMaxControlDim = 32;
// Small vectors with a fixed maximum size: no heap allocation in the integrator's hot loop.
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStateDim, 1>;
using ControlVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxControlDim, 1>;

// One component of the state or the control: "x" in "m", "omega" in "rad/s".
struct Variable {
  std::string name;
  std::string unit;  // "" when dimensionless
};

// Where the map finds the vehicle in a state vector.
struct PlanarIndices {
  int x = 0, y = 1;  // the planar position (m), indices into the state
  int heading = 2;   // the heading (rad), or -1 when the model has none
};

class Model {
public:
  virtual ~Model() = default;
  virtual std::string name() const = 0;
  virtual int state_dim() const = 0;    // 1..kMaxStateDim
  virtual int control_dim() const = 0;  // 1..kMaxControlDim
  virtual std::vector<Variable> states() const = 0;    // state_dim() of them
  virtual std::vector<Variable> controls() const = 0;  // control_dim() of them
  virtual PlanarIndices planar() const { return {}; }
  // dx = f(x, u); dx must have state_dim() entries on return (rk4_step checks it at every call and
  // throws InputError naming derivative()). Unused when advance() is overridden.
  virtual void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const = 0;
  // The state after holding u for dt seconds, with `substeps` RK4 sub-steps; each sub-step's
  // state is appended to `path` when it is non-null (for zone checks between prediction
  // points). Override for a discrete-time model (see DiscreteModel).
  virtual StateVector advance(const StateVector& x, const ControlVector& u, double dt, int substeps,
                              std::vector<StateVector>* path) const;

  std::vector<std::string> state_names() const;
  std::vector<std::string> control_names() const;
};

// A model given by its own discrete step x+ = F(x, u, dt) instead of a derivative: advance()
// calls step() once per control step and ignores `substeps`.
class DiscreteModel : public Model {
public:
  // next = F(x, u, dt), of state_dim() entries (checked at every call, as derivative()'s dx).
  virtual void step(const StateVector& x, const ControlVector& u, double dt, StateVector& next) const = 0;
  void derivative(const StateVector&, const ControlVector&, StateVector& dx) const final { dx.setZero(state_dim()); }
  StateVector advance(const StateVector& x, const ControlVector& u, double dt, int substeps,
                      std::vector<StateVector>* path) const final;
};

// eq. 15: x' = v0 cos(theta), y' = v0 sin(theta), theta' = omega; control [omega] (rad/s).
class Unicycle final : public Model {
public:
  explicit Unicycle(double v0 = 2.5) : v0_(v0) {}  // v0: m/s
  std::string name() const override { return "unicycle"; }
  int state_dim() const override { return 3; }
  int control_dim() const override { return 1; }
  std::vector<Variable> states() const override { return {{"x", "m"}, {"y", "m"}, {"theta", "rad"}}; }
  std::vector<Variable> controls() const override { return {{"omega", "rad/s"}}; }
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override;
  double speed() const { return v0_; }

private:
  double v0_;
};

// Two inputs, so that the decision vector has m*h > h: x' = v cos(theta), y' = v sin(theta),
// theta' = omega; control [omega (rad/s), v (m/s)], speed bounded by the scene's control box.
class VariableSpeedUnicycle final : public Model {
public:
  std::string name() const override { return "variable_speed_unicycle"; }
  int state_dim() const override { return 3; }
  int control_dim() const override { return 2; }
  std::vector<Variable> states() const override { return {{"x", "m"}, {"y", "m"}, {"theta", "rad"}}; }
  std::vector<Variable> controls() const override { return {{"omega", "rad/s"}, {"v", "m/s"}}; }
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override;
};

// One control step of duration dt (s, > 0) with `substeps` (>= 1) RK4 sub-steps of f; the
// control is held constant over the step. If `path` is non-null, the state after each
// sub-step is appended to it.
StateVector rk4_step(const Model& model, const StateVector& x, const ControlVector& u, double dt, int substeps,
                     std::vector<StateVector>* path = nullptr);

// Throws InputError (path "model") unless state_dim() and control_dim() are in range and
// states() and controls() name that many components.
void validate_model_dimensions(const Model& model);
// Throws InputError (path "model") unless the model's dimensions are in range, its names
// match its dimensions, its planar indices lie inside the state, and advance() from `x0`
// under `u` gives finite values of the right size. `x0` and `u` are checked against the
// dimensions first ("start", "controls").
void validate_model(const Model& model, const StateVector& x0, const ControlVector& u, double dt);

}  // namespace egompc::engine
