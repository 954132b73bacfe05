#include "engine/simulate.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace egompc::engine {

namespace {
using Clock = std::chrono::steady_clock;

Eigen::Vector2d position(const StateVector& x) { return {x[0], x[1]}; }

// Warm start (ours): u_h* shifted by one step, its last control repeated, and the last
// Kriging hyper-parameters.
WarmStart shifted_warm_start(const SolveResult& r, int m) {
  WarmStart w;
  const Eigen::Index d = r.x_best.size();
  Eigen::VectorXd s(d);
  s.head(d - m) = r.x_best.tail(d - m);
  s.tail(m) = r.x_best.tail(m);
  w.points = s.transpose();
  if (!r.iterations.empty()) {
    const EgoIteration& last = r.iterations.back();
    w.hyper = {last.length_scales, last.nugget, -1.0};
  }
  return w;
}
}  // namespace

Trace simulate(const Scene& scene, Rng& rng, const SimulateHooks& hooks) {
  scene.validate();
  Trace tr;
  tr.scene = scene;
  const auto model = scene.make_model();
  const auto solver = scene.make_solver();
  const Box box = scene.decision_box();
  const int m = scene.controls.dim();
  const double tol = scene.goal_tolerance();
  const double delta = scene.horizon.delta;
  CostWeights weights = scene.cost;
  if (weights.control.size() == 0) weights.control = Eigen::VectorXd::Ones(m);

  StateVector x = scene.start;
  tr.path.push_back(scene.start);
  RunSummary& sum = tr.summary;
  sum.min_clearance = clearance(scene.zones, position(x));
  WarmStart warm;
  std::vector<StateVector> sub;
  for (int k = 0;; ++k) {
    if ((position(x) - scene.goal).norm() < tol) {
      sum.status = RunStatus::GoalReached;
      sum.time_to_goal = k * delta;
      break;
    }
    if (k == scene.stop.max_steps) {
      sum.status = RunStatus::MaxSteps;
      break;
    }
    if (hooks.cancel && hooks.cancel->load()) {
      sum.status = RunStatus::Cancelled;
      break;
    }
    TraceStep st;
    st.index = k;
    st.time = k * delta;
    st.state = x;
    st.clearance = clearance(scene.zones, position(x));

    // Solve the horizon problem from the measured state.
    const auto t0 = Clock::now();
    const HorizonCost cost(*model, x, scene.goal, scene.horizon, weights, scene.zones);
    st.solve = solver->minimize(cost, box, rng, warm);
    st.step_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    st.u_h = st.solve.x_best;
    st.cost = st.solve.y_best;
    st.cost_terms = cost.terms(st.u_h);
    for (const auto& p : cost.predict(st.u_h)) st.predicted.emplace_back(p);
    st.control = st.u_h.head(m);

    // Apply the first control for delta; the flown path is checked at every sub-step.
    sub.clear();
    const ControlVector u = st.control;
    const StateVector next = rk4_step(*model, x, u, delta, scene.horizon.substeps, &sub);
    // Between sub-steps the flown path is checked along the chord every centimetre.
    bool entered = false;
    Eigen::Vector2d a = position(x);
    for (const auto& s : sub) {
      tr.path.emplace_back(s);
      if (!scene.zones.empty()) {
        const Eigen::Vector2d b = position(s);
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
        for (int i = 1; i <= n; ++i) {
          const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i) / n);
          const double c = clearance(scene.zones, q);
          sum.min_clearance = std::min(sum.min_clearance, c);
          entered |= c < 0.0 || inside_any(scene.zones, q);
        }
        a = b;
      }
    }
    sum.closed_loop_cost += weights.distance * (position(next) - scene.goal).squaredNorm() +
                            (weights.control.array() * st.control.array().square()).sum() +
                            (entered ? weights.zone : 0.0);
    sum.control_energy += st.control.squaredNorm() * delta;
    sum.evaluations += st.solve.evaluations;
    if (scene.solver.warm_start) warm = shifted_warm_start(st.solve, m);
    x = next;
    tr.steps.push_back(std::move(st));
    sum.steps = static_cast<int>(tr.steps.size());
    if (hooks.on_step) hooks.on_step(tr);
    if (entered && scene.stop.stop_on_zone) {
      sum.status = RunStatus::ZoneEntered;
      break;
    }
  }
  tr.final_state = x;
  sum.steps = static_cast<int>(tr.steps.size());
  sum.final_distance = (position(x) - scene.goal).norm();
  fill_step_timing(sum, tr.steps);
  return tr;
}

}  // namespace egompc::engine
