// The smallest complete program on egompc: your own model (a double integrator in the plane),
// the stock goal cost, EGO as the solver, a closed loop, and its trace.
#include <cstdio>
#include <egompc/egompc.hpp>

using namespace egompc::engine;

// State [px, py, vx, vy] (m, m/s), control [ax, ay] (m/s^2).
class DoubleIntegrator : public Model {
public:
  std::string name() const override { return "double_integrator"; }
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<Variable> states() const override { return {{"px", "m"}, {"py", "m"}, {"vx", "m/s"}, {"vy", "m/s"}}; }
  std::vector<Variable> controls() const override { return {{"ax", "m/s^2"}, {"ay", "m/s^2"}}; }
  PlanarIndices planar() const override { return {0, 1, -1}; }  // position at 0 and 1, no heading
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override {
    dx.resize(4);
    dx << x[2], x[3], u[0], u[1];
  }
};

int main() {
  Problem p;
  p.model = std::make_shared<DoubleIntegrator>();
  p.controls = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  p.cost = std::make_shared<GoalCost>(Eigen::Vector2d(5, 3), CostWeights{}, std::vector<Zone>{}, 2, false);
  p.horizon.h = 3;        // m*h = 6 decision variables
  p.horizon.delta = 0.5;  // s
  p.solver = std::make_shared<EgoSolver>(paper_ego_options());
  p.start = StateVector::Zero(4);
  p.stop.goal = Eigen::Vector2d(5, 3);
  p.stop.goal_tolerance = 0.5;  // m
  p.stop.max_steps = 40;
  Rng rng(1);
  const Trace trace = simulate(p, rng);
  save_trace(trace, "hello_trace.jsonl");  // `egompc render hello_trace.jsonl` draws it
  std::printf("%s after %d steps, final distance %.3f m\n", to_string(trace.summary.status).c_str(),
              trace.summary.steps, trace.summary.final_distance);
  return trace.summary.status == RunStatus::GoalReached ? 0 : 1;
}
