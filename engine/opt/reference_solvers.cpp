#include "engine/opt/reference_solvers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "engine/io/error.hpp"
#include "engine/gp/latin_hypercube.hpp"
#include "engine/opt/nlopt_search.hpp"

namespace egompc::engine {

const OptionFields<ReferenceOptions>& reference_option_fields() {
  using O = ReferenceOptions;
  static const OptionFields<O> fields = {
      {"grid_points", &O::grid_points, {2, 1e6, false, false, "2001, 201, 41 at d = 1, 2, 3"},
       "grid: points per dimension (the grid at most 1e8 points)"},
      {"starts", &O::starts, {1, 1e4}, "multistart: local searches, from the best points of the screen"},
      {"evaluations_per_start", &O::evaluations_per_start, {10, 1e7}, "evaluations of each local search (NLopt's Subplex)"},
      {"screen_points", &O::screen_points, {0, 1e7},
       "multistart: uniform draws screened, with piecewise-constant plans and the warm start"},
      {"xtol_rel", &O::xtol_rel, {0, kInf, true}, "a local search stops when steps shrink below this (relative)"},
  };
  return fields;
}

void ReferenceOptions::validate(const std::string& path) const {
  validate_option_fields(*this, reference_option_fields(), path);
}

Json to_json(const ReferenceOptions& o) { return option_fields_to_json(o, reference_option_fields()); }

ReferenceOptions reference_options_from_json(const Json& j, const std::string& path, const ReferenceOptions& base) {
  ReferenceOptions o = base;
  ObjectReader r(j, path);
  read_option_fields(r, o, reference_option_fields());
  r.finish();
  return o;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Tracker {
  explicit Tracker(const Objective& objective) : f(objective) {}
  const Objective& f;
  long evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  double operator()(const Eigen::VectorXd& x) {
    const double v = f(x);
    if (!std::isfinite(v)) throw InputError("objective", "returned a non-finite value during the reference search");
    ++evaluations;
    if (v < best) {
      best = v;
      best_x = x;
    }
    return v;
  }
};

// Subplex from x0 inside the box; improvements are recorded by the tracker.
void local_search(Tracker& t, const Box& box, const Eigen::VectorXd& x0, const ReferenceOptions& o) {
  nlopt_search(NloptAlgorithm::Subplex, box, x0, 0.05, o.evaluations_per_start, o.xtol_rel,
               [&](const Eigen::Map<const Eigen::VectorXd>& x, double*) -> std::optional<double> { return t(x); });
}

SolveResult finish(const Tracker& t, const std::string& name, Clock::time_point t0) {
  SolveResult r;
  r.solver = name;
  r.x_best = t.best_x;
  r.y_best = t.best;
  r.X = t.best_x.transpose();  // the full history of a reference search is not kept
  r.y = Eigen::VectorXd::Constant(1, t.best);
  r.origin = {0};
  r.evaluations = static_cast<int>(t.evaluations);
  r.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  r.objective_ms = r.elapsed_ms;
  return r;
}

}  // namespace

SolveResult grid_minimize(const Objective& f, const Box& box, const ReferenceOptions& o, const WarmStart& warm) {
  const auto t0 = Clock::now();
  box.validate("bounds");
  o.validate();
  const int d = box.dim();
  if (d > 3) throw InputError("solver.type", "a dense grid is for d <= 3, got d = " + std::to_string(d) + "; use multistart");
  const int n = o.grid_points > 0 ? o.grid_points : (d == 1 ? 2001 : d == 2 ? 201 : 41);
  Tracker t{f};
  Eigen::VectorXd x(d);
  std::vector<int> idx(static_cast<std::size_t>(d), 0);
  while (true) {
    for (int j = 0; j < d; ++j) x[j] = box.lo[j] + (box.hi[j] - box.lo[j]) * idx[static_cast<std::size_t>(j)] / (n - 1);
    t(x);
    int j = 0;
    while (j < d && ++idx[static_cast<std::size_t>(j)] == n) idx[static_cast<std::size_t>(j++)] = 0;
    if (j == d) break;
  }
  for (Eigen::Index i = 0; i < warm.points.rows(); ++i) t(box.clamp(warm.points.row(i).transpose()));
  local_search(t, box, t.best_x, o);
  return finish(t, "grid", t0);
}

namespace {

// The period m of a decision box built by repeating the control bounds h times (eq. 5): the
// smallest m dividing d whose bounds repeat; d for any other box.
int control_period(const Box& box) {
  const int d = box.dim();
  for (int m = 1; m < d; ++m) {
    if (d % m) continue;
    bool repeats = true;
    for (int i = m; i < d && repeats; ++i) repeats = box.lo[i] == box.lo[i - m] && box.hi[i] == box.hi[i - m];
    if (repeats) return m;
  }
  return d;
}

// Plans a closed loop flies well and random draws rarely hit: each control held at one of 11
// levels over the whole horizon, or switched once from one level to another (every step of the
// switch), per control component with the others at mid-range.
std::vector<Eigen::VectorXd> piecewise_constant_plans(const Box& box) {
  const int d = box.dim(), m = control_period(box), h = d / m;
  std::vector<Eigen::VectorXd> out;
  constexpr int kLevels = 11;
  auto level = [&](int j, int k) { return box.lo[j] + (box.hi[j] - box.lo[j]) * k / (kLevels - 1); };
  for (int j = 0; j < m; ++j)
    for (int a = 0; a < kLevels; ++a)
      for (int b = 0; b < kLevels; ++b)
        for (int sw = (a == b ? h : 1); sw <= h; ++sw) {  // switch after `sw` steps (h: never)
          Eigen::VectorXd x = box.center();
          for (int k = 0; k < h; ++k) x[k * m + j] = level(j, k < sw ? a : b);
          out.push_back(x);
        }
  return out;
}

}  // namespace

SolveResult multistart_minimize(const Objective& f, const Box& box, const ReferenceOptions& o, Rng& rng,
                                const WarmStart& warm) {
  const auto t0 = Clock::now();
  box.validate("bounds");
  o.validate();
  Tracker t{f};
  // A screen before the local searches: the warm-start points, piecewise-constant plans and
  // uniform draws, all through the objective (so plans into a zone score as such); the local
  // searches start from the `starts` best of them. Without it, 10 Latin-hypercube starts at
  // d = 7 settled in plans through a wall while plans of a twentieth of the cost existed.
  std::vector<std::pair<double, Eigen::VectorXd>> screened;
  auto screen = [&](const Eigen::VectorXd& x) { screened.emplace_back(t(x), x); };
  for (Eigen::Index i = 0; i < warm.points.rows(); ++i) screen(box.clamp(warm.points.row(i).transpose()));
  for (const auto& x : piecewise_constant_plans(box)) screen(x);
  Eigen::VectorXd x;
  for (int k = 0; k < o.screen_points; ++k) {
    box.draw_uniform(rng, x);
    screen(x);
  }
  const Eigen::MatrixXd S = latin_hypercube(o.starts, box, rng);
  for (Eigen::Index i = 0; i < S.rows(); ++i) screen(S.row(i).transpose());
  std::stable_sort(screened.begin(), screened.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const int starts = std::min<int>(o.starts, static_cast<int>(screened.size()));
  for (int i = 0; i < starts; ++i) local_search(t, box, screened[static_cast<std::size_t>(i)].second, o);
  return finish(t, "multistart", t0);
}

std::string ReferenceSolver::name() const {
  return kind_ == Kind::Grid ? "grid" : kind_ == Kind::Multistart ? "multistart" : "reference";
}

int ReferenceSolver::evaluations_for(int d) const {
  const bool grid = kind_ == Kind::Grid || (kind_ == Kind::Auto && d <= 3);
  if (grid) {
    const int n = options_.grid_points > 0 ? options_.grid_points : (d == 1 ? 2001 : d == 2 ? 201 : 41);
    return static_cast<int>(std::pow(n, d)) + options_.evaluations_per_start;
  }
  // at most: the screen (uniform draws, Latin-hypercube points, piecewise-constant plans) and the searches
  return options_.screen_points + options_.starts * (1 + options_.evaluations_per_start) + 121 * d;
}

SolveResult ReferenceSolver::minimize(const Objective& f, const Box& box, Rng& rng, const WarmStart& warm) const {
  const bool grid = kind_ == Kind::Grid || (kind_ == Kind::Auto && box.dim() <= 3);
  return grid ? grid_minimize(f, box, options_, warm) : multistart_minimize(f, box, options_, rng, warm);
}

}  // namespace egompc::engine
