#include "engine/mpc/simulate.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"
#include "engine/io/statistics.hpp"

namespace egompc::engine {

namespace {
using Clock = std::chrono::steady_clock;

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

// The objective of one step, with the name of the model and cost in its error: a user's cost
// that returns NaN is reported as theirs, at the step where it happened.
Objective step_objective(const HorizonCost& y, const Problem& p, int step) {
  return [&y, &p, step](const Eigen::VectorXd& u_h) {
    const double v = y(u_h);
    if (!std::isfinite(v))
      throw InputError("cost", "cost \"" + p.cost->name() + "\" with model \"" + p.model->name() + "\" returned " +
                                   format_number(v) + " at step " + std::to_string(step) +
                                   " (every plan in the control box must have a finite cost)");
    return v;
  };
}

// The loop itself; `described` and `info` are what the trace says of the problem.
Trace run_loop(const Problem& problem, Rng& rng, const SimulateHooks& hooks, Scene described, TraceInfo info) {
  Trace tr;
  tr.scene = std::move(described);
  tr.info = std::move(info);
  tr.software = this_software();
  const Model& model = *problem.model;
  const Cost& cost = *problem.cost;
  const Box box = problem.decision_box();
  const int m = problem.controls.dim();
  const double delta = problem.horizon.delta;
  const PlanarIndices ix = model.planar();
  auto position = [&](const StateVector& x) { return Eigen::Vector2d(x[ix.x], x[ix.y]); };
  const auto& zones = problem.zones;
  const auto& stop = problem.stop;

  if (hooks.on_start) hooks.on_start(tr);
  StateVector x = problem.start;
  if (hooks.keep_steps) tr.path.push_back(problem.start);
  std::vector<double> step_ms, modelled_ms;
  RunSummary& sum = tr.summary;
  sum.min_clearance = clearance(zones, position(x));
  sum.closest_approach = stop.goal ? (position(x) - *stop.goal).norm() : 0.0;
  WarmStart warm;
  std::vector<StateVector> sub;
  std::vector<Eigen::VectorXd> flown;
  for (int k = 0;; ++k) {
    const double t = k * delta;
    if (goal_reached(problem, x, t)) {
      sum.status = RunStatus::GoalReached;
      sum.time_to_goal = t;
      break;
    }
    if (k == stop.max_steps) {
      sum.status = RunStatus::MaxSteps;
      break;
    }
    if (hooks.cancel && hooks.cancel->load()) {
      sum.status = RunStatus::Cancelled;
      break;
    }
    TraceStep st;
    st.index = k;
    st.time = t;
    st.state = x;
    st.clearance = clearance(zones, position(x));

    // Solve the horizon problem from the measured state.
    const auto t0 = Clock::now();
    const HorizonCost y(model, cost, x, t, problem.horizon);
    try {
      st.solve = problem.solver->minimize(step_objective(y, problem, k), box, rng, warm);
    } catch (const InputError& e) {  // say when: a value the checks could not catch before the run
      throw InputError(e.path(), e.message() + " (at step " + std::to_string(k) + ", t = " + format_number(t) + " s)");
    } catch (const NumericalError& e) {
      throw NumericalError(e.where(), e.message() + " (at step " + std::to_string(k) + ", t = " + format_number(t) + " s)");
    }
    st.step_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    st.u_h = st.solve.x_best;
    st.cost = st.solve.y_best;
    st.cost_terms = y.terms(st.u_h);
    for (const auto& p : y.predict(st.u_h)) st.predicted.emplace_back(p);
    st.control = st.u_h.head(m);

    // Apply the first control for delta; the flown path is checked at every sub-step.
    const ControlVector u = st.control;
    const AppliedControl applied = apply_control(problem, x, u, k, t, sub);
    const StateVector& next = applied.next;
    const bool entered = applied.entered;
    if (hooks.keep_steps)
      for (const auto& s : sub) tr.path.emplace_back(s);
    if (stop.goal) sum.closest_approach = std::min(sum.closest_approach, applied.closest_approach);
    sum.min_clearance = std::min(sum.min_clearance, applied.min_clearance);
    sum.closed_loop_cost += applied.cost;
    sum.control_energy += st.control.squaredNorm() * delta;
    sum.evaluations += st.solve.evaluations;
    if (problem.warm_start) warm = shifted_warm_start(st.solve, m);
    x = next;
    step_ms.push_back(st.step_ms);
    modelled_ms.push_back(st.step_ms + st.solve.evaluations * problem.evaluation_ms);
    sum.steps = k + 1;
    if (hooks.on_step_done) {
      flown.assign(sub.begin(), sub.end());
      hooks.on_step_done(st, flown);
    }
    if (hooks.keep_steps) tr.steps.push_back(std::move(st));
    if (hooks.on_step) hooks.on_step(tr);
    if (entered && stop.stop_on_zone) {
      sum.status = RunStatus::ZoneEntered;
      break;
    }
  }
  tr.final_state = x;
  sum.steps = static_cast<int>(step_ms.size());
  sum.final_distance = stop.goal ? (position(x) - *stop.goal).norm() : 0.0;
  fill_step_timing(sum, step_ms);
  sum.modelled_step_ms_median = modelled_ms.empty() ? 0.0 : median(modelled_ms);
  return tr;
}

}  // namespace

bool goal_reached(const Problem& problem, const StateVector& x, double t) {
  const PlanarIndices ix = problem.model->planar();
  const auto& stop = problem.stop;
  return (stop.goal && (Eigen::Vector2d(x[ix.x], x[ix.y]) - *stop.goal).norm() < stop.goal_tolerance) ||
         (stop.reached && stop.reached(x, t));
}

AppliedControl apply_control(const Problem& problem, const StateVector& x, const ControlVector& u, int step, double t,
                             std::vector<StateVector>& sub) {
  const Model& model = *problem.model;
  const PlanarIndices ix = model.planar();
  auto position = [&](const StateVector& s) { return Eigen::Vector2d(s[ix.x], s[ix.y]); };
  const auto& zones = problem.zones;
  const auto& stop = problem.stop;
  const double delta = problem.horizon.delta;
  sub.clear();
  AppliedControl a;
  a.next = model.advance(x, u, delta, problem.horizon.substeps, &sub);
  if (!a.next.allFinite())
    throw InputError("model", "model \"" + model.name() + "\" returned a non-finite state at step " + std::to_string(step) +
                                  " (t = " + format_number(t) + " s)");
  // Between sub-steps the flown path is checked along the chord every centimetre.
  Eigen::Vector2d p = position(x);
  for (const auto& s : sub) {
    if (stop.goal) a.closest_approach = std::min(a.closest_approach, (position(s) - *stop.goal).norm());
    if (!zones.empty()) {
      const Eigen::Vector2d b = position(s);
      const int n = std::max(1, static_cast<int>(std::ceil((b - p).norm() / 0.01)));
      for (int i = 1; i <= n; ++i) {
        const Eigen::Vector2d q = p + (b - p) * (static_cast<double>(i) / n);
        const double c = clearance(zones, q);
        a.min_clearance = std::min(a.min_clearance, c);
        a.entered |= c < 0.0 || inside_any(zones, q);
      }
      p = b;
    }
  }
  a.cost = problem.cost->applied_step_cost(model, x, u, a.next, t, delta, a.entered);
  return a;
}

Trace simulate(const Problem& problem, Rng& rng, const SimulateHooks& hooks, std::uint64_t seed) {
  problem.validate();
  return run_loop(problem, rng, hooks, describe_problem(problem, seed), trace_info(*problem.model, *problem.cost, false));
}

Trace simulate(const Scene& scene, Rng& rng, const SimulateHooks& hooks) {
  const Problem problem = make_problem(scene);
  problem.validate();
  try {
    return run_loop(problem, rng, hooks, scene, trace_info(*problem.model, *problem.cost, true));
  } catch (const InputError& e) {
    // The solver's parts name their own options ("kriging", "ars"): say where they sit in the scene.
    const std::string& p = e.path();
    for (const char* part : {"kriging", "ars", "latin_hypercube"})
      if (p.rfind(part, 0) == 0) throw InputError("solver." + scene.solver.type + "." + p, e.message());
    throw;
  } catch (const NumericalError& e) {
    if (e.where().rfind("kriging", 0) == 0) throw NumericalError("solver." + scene.solver.type + "." + e.where(), e.message());
    throw;
  }
}

}  // namespace egompc::engine
