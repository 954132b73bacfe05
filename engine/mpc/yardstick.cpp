#include "engine/mpc/yardstick.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"
#include "engine/mpc/simulate.hpp"

namespace egompc::engine {

namespace {

constexpr double kNotReached = std::numeric_limits<double>::infinity();

// A flight with its states and running cost before each step, so that a change of control t
// is flown again from step t only (the same additions in the same order: the same bits).
struct Flight {
  FlownRun run;
  std::vector<StateVector> state;  // state[t]: before control t is applied (state[0] = start)
  std::vector<double> cost_before; // cost_before[t]: the sum of the step costs before t
};

// Flies rows first.. of `controls` from `flight`'s state at `first` (its prefix kept).
void fly_from(const Problem& p, const Eigen::MatrixXd& controls, int first, Flight& f, std::vector<StateVector>& sub) {
  const int rows = std::min(static_cast<int>(controls.rows()), p.stop.max_steps);
  f.state.resize(static_cast<std::size_t>(first) + 1);
  f.cost_before.resize(static_cast<std::size_t>(first) + 1);
  StateVector x = f.state[static_cast<std::size_t>(first)];
  double cost = f.cost_before[static_cast<std::size_t>(first)];
  f.run = FlownRun{};
  for (int k = first;; ++k) {
    const double t = k * p.horizon.delta;
    if (goal_reached(p, x, t)) {
      f.run.status = RunStatus::GoalReached;
      f.run.time_to_goal = t;
      f.run.steps = k;
      break;
    }
    if (k == rows) {
      f.run.status = RunStatus::MaxSteps;
      f.run.steps = k;
      break;
    }
    const ControlVector u = controls.row(k).transpose().cwiseMax(p.controls.lo).cwiseMin(p.controls.hi);
    const AppliedControl a = apply_control(p, x, u, k, t, sub);
    cost += a.cost;
    x = a.next;
    f.state.push_back(x);
    f.cost_before.push_back(cost);
    if (a.entered && p.stop.stop_on_zone) {
      f.run.status = RunStatus::ZoneEntered;
      f.run.steps = k + 1;
      break;
    }
  }
  f.run.cost = cost;
}

Flight fly(const Problem& p, const Eigen::MatrixXd& controls, std::vector<StateVector>& sub) {
  Flight f;
  f.state = {p.start};
  f.cost_before = {0.0};
  fly_from(p, controls, 0, f, sub);
  return f;
}

double score(const FlownRun& r) { return r.status == RunStatus::GoalReached ? r.cost : kNotReached; }

// A coordinate pattern search on the rows a run uses: each control of each step moved by
// +-s (clamped to the bounds), a move kept when the run still reaches the goal and costs less;
// s from half the range down to 1/1000 of it, each size until a pass keeps nothing.
void polish(const Problem& p, Eigen::MatrixXd& U, Flight& best, int budget, int& spent, std::vector<StateVector>& sub) {
  const int m = p.controls.dim();
  const Eigen::VectorXd range = p.controls.width();
  Flight trial;
  for (const double fraction : {0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001}) {
    for (int pass = 0; pass < 4; ++pass) {
      bool moved = false;
      for (int t = 0; t < best.run.steps && spent < budget; ++t)
        for (int j = 0; j < m && spent < budget; ++j)
          for (const double sign : {1.0, -1.0}) {
            if (spent >= budget) break;
            const double old = U(t, j);
            const double v = std::clamp(old + sign * fraction * range[j], p.controls.lo[j], p.controls.hi[j]);
            if (v == old) continue;
            U(t, j) = v;
            trial.state.assign(best.state.begin(), best.state.begin() + t + 1);
            trial.cost_before.assign(best.cost_before.begin(), best.cost_before.begin() + t + 1);
            fly_from(p, U, t, trial, sub);
            ++spent;
            if (score(trial.run) < score(best.run)) {
              std::swap(best, trial);
              moved = true;
              break;  // this control moved: on to the next
            }
            U(t, j) = old;
          }
      if (!moved || spent >= budget) break;
    }
  }
}

}  // namespace

void YardstickOptions::validate(const std::string& path) const {
  if (evaluations < 0 || evaluations > 10000000)
    throw InputError(path + ".evaluations", "expected 0 to 1e7, got " + std::to_string(evaluations));
  if (polish_starts < 1 || polish_starts > 1000)
    throw InputError(path + ".polish_starts", "expected 1 to 1000, got " + std::to_string(polish_starts));
  if (extra_steps < 0 || extra_steps > 10000)
    throw InputError(path + ".extra_steps", "expected 0 to 10000, got " + std::to_string(extra_steps));
}

FlownRun fly_controls(const Problem& p, const Eigen::MatrixXd& controls) {
  p.validate();
  if (controls.rows() > 0 && controls.cols() != p.controls.dim())
    throw InputError("controls", "expected " + std::to_string(p.controls.dim()) + " columns (one a control), got " +
                                     std::to_string(controls.cols()));
  std::vector<StateVector> sub;
  return fly(p, controls, sub).run;
}

Eigen::MatrixXd applied_controls(const Trace& t) {
  if (t.steps.empty()) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd U(static_cast<Eigen::Index>(t.steps.size()), t.steps.front().control.size());
  for (std::size_t k = 0; k < t.steps.size(); ++k) U.row(static_cast<Eigen::Index>(k)) = t.steps[k].control.transpose();
  return U;
}

Yardstick compute_yardstick(const Problem& p, const std::vector<YardstickStart>& starts, const YardstickOptions& o) {
  o.validate();
  p.validate();
  const int m = p.controls.dim();
  std::vector<StateVector> sub;
  // Every start flown as it is; the ones that reach the goal ranked by cost (ties: first given).
  struct Ranked {
    double cost;
    std::size_t index;
  };
  std::vector<Ranked> reached;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto& s = starts[i];
    if (s.controls.rows() == 0) continue;
    if (s.controls.cols() != m)
      throw InputError("yardstick.starts[" + std::to_string(i) + "]", "\"" + s.label + "\" has " +
                                                                          std::to_string(s.controls.cols()) +
                                                                          " controls a step, the problem " + std::to_string(m));
    const FlownRun r = fly(p, s.controls, sub).run;
    if (r.status == RunStatus::GoalReached) reached.push_back({r.cost, i});
  }
  if (reached.empty())
    throw InputError("yardstick", "none of the " + std::to_string(starts.size()) +
                                      " runs given reaches the goal; the yardstick needs one that does");
  std::stable_sort(reached.begin(), reached.end(), [](const Ranked& a, const Ranked& b) { return a.cost < b.cost; });
  // Distinct starts only (studies repeat runs: a deterministic solver flies the same run each seed).
  std::vector<Ranked> picked;
  for (const auto& r : reached) {
    if (static_cast<int>(picked.size()) == o.polish_starts) break;
    const bool same = std::any_of(picked.begin(), picked.end(), [&](const Ranked& q) {
      return q.cost == r.cost && starts[q.index].controls.rows() == starts[r.index].controls.rows();
    });
    if (!same) picked.push_back(r);
  }
  Yardstick best;
  best.cost = kNotReached;
  best.best_start_cost = reached.front().cost;
  int spent = 0;
  for (std::size_t s = 0; s < picked.size(); ++s) {
    const YardstickStart& start = starts[picked[s].index];
    // Rows to the start's last, then its last control repeated: room for a longer run.
    const Eigen::Index rows = std::min<Eigen::Index>(start.controls.rows() + o.extra_steps, p.stop.max_steps);
    Eigen::MatrixXd U(rows, m);
    for (Eigen::Index t = 0; t < rows; ++t)
      U.row(t) = start.controls.row(std::min(t, start.controls.rows() - 1)).cwiseMax(p.controls.lo.transpose())
                     .cwiseMin(p.controls.hi.transpose());
    Flight f = fly(p, U, sub);
    // The budget left shared among the starts left.
    const int share = spent + (o.evaluations - spent) / static_cast<int>(picked.size() - s);
    polish(p, U, f, share, spent, sub);
    if (score(f.run) < best.cost) {
      best.cost = f.run.cost;
      best.run = f.run;
      best.controls = U.topRows(f.run.steps);
      best.from = start.label;
      best.start_cost = picked[s].cost;
    }
  }
  best.evaluations = spent;
  return best;
}

}  // namespace egompc::engine
