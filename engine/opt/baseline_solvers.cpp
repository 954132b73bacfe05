#include "engine/opt/baseline_solvers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <vector>

#include "engine/gp/latin_hypercube.hpp"
#include "engine/io/error.hpp"
#include "engine/opt/nlopt_search.hpp"

namespace egompc::engine {

// ---------------------------------------------------------------- options

namespace {

// Every baseline's budget: `evaluations` (0: EGO's) and `time_budget_ms`.
template <class O>
void add_budget_fields(OptionFields<O>& f) {
  f.insert(f.begin(), {"evaluations", &O::evaluations, {2, 1e7, false, false, "EGO's budget, 10 d + 10"},
                       "objective evaluations per step"});
  f.push_back({"time_budget_ms", &O::time_budget_ms, {0, 3.6e6}, "> 0: stop after this wall time with the best plan so far"});
}

template <class O>
OptionFields<O> with_budget(OptionFields<O> f) {
  add_budget_fields(f);
  return f;
}

template <class O>
O options_from_json(const Json& j, const std::string& path, const O& base, const OptionFields<O>& fields) {
  O o = base;
  ObjectReader r(j, path);
  read_option_fields(r, o, fields);
  r.finish();
  o.validate(path);
  return o;
}

}  // namespace

const OptionFields<MppiOptions>& mppi_option_fields() {
  using O = MppiOptions;
  static const OptionFields<O> fields = with_budget<O>({
      {"rounds", &O::rounds, {1, 1e4}, "sampling rounds per step (the nominal plan is updated after each)"},
      {"temperature", &O::temperature, {0, kInf, true}, "lambda, as a fraction of the round's cost spread (spread)"},
      {"spread", &O::spread, {},
       "lambda's unit: the round's mean or median cost above its minimum, or absolute (the cost's own units)",
       {"mean", "median", "absolute"}},
      {"noise", &O::noise, {0, 10, true}, "sampling standard deviation, as a fraction of each half-range"},
      {"nominal_sample", &O::nominal_sample, {}, "each round's first sample is the nominal plan itself, unperturbed"},
  });
  return fields;
}

const OptionFields<CemOptions>& cem_option_fields() {
  using O = CemOptions;
  static const OptionFields<O> fields = with_budget<O>({
      {"rounds", &O::rounds, {1, 1e4}, "rounds of sampling and refitting per step"},
      {"elite_fraction", &O::elite_fraction, {0, 1, true}, "the share of each round's samples refitted to"},
      {"initial_std", &O::initial_std, {0, 10, true}, "first standard deviation, as a fraction of each half-range"},
      {"min_std", &O::min_std, {0, 10, true}, "floor of the refitted standard deviation (same units), <= initial_std"},
      {"smoothing", &O::smoothing, {0, 1, false, true}, "new mean and std = (1 - smoothing) fit + smoothing old"},
  });
  return fields;
}

const OptionFields<GradientOptions>& gradient_option_fields() {
  using O = GradientOptions;
  static const OptionFields<O> fields = with_budget<O>({
      {"algorithm", &O::algorithm, {}, "NLopt's LD_SLSQP or LD_LBFGS", {"slsqp", "lbfgs"}},
      {"step", &O::step, {0, 0.1, true}, "forward-difference step, as a fraction of each range (d evaluations a gradient)"},
      {"xtol_rel", &O::xtol_rel, {0, kInf, true}, "stop when steps shrink below this (relative)"},
  });
  return fields;
}

const OptionFields<SubplexOptions>& subplex_option_fields() {
  using O = SubplexOptions;
  static const OptionFields<O> fields = with_budget<O>({
      {"algorithm", &O::algorithm, {},
       "NLopt's LN_SBPLX (Subplex, Rowan 1990) or LN_BOBYQA (quadratic models in a trust region, Powell 2009)",
       {"subplex", "bobyqa"}},
      {"starts", &O::starts, {1, 1e4}, "the nominal plan, then Latin-hypercube points, sharing the budget"},
      {"xtol_rel", &O::xtol_rel, {0, kInf, true}, "stop when steps shrink below this (relative)"},
  });
  return fields;
}

void MppiOptions::validate(const std::string& path) const { validate_option_fields(*this, mppi_option_fields(), path); }

void CemOptions::validate(const std::string& path) const {
  validate_option_fields(*this, cem_option_fields(), path);
  require_at_most(min_std, initial_std, path + ".min_std");
}

void GradientOptions::validate(const std::string& path) const {
  validate_option_fields(*this, gradient_option_fields(), path);
}

void SubplexOptions::validate(const std::string& path) const {
  validate_option_fields(*this, subplex_option_fields(), path);
}

Json to_json(const MppiOptions& o) { return option_fields_to_json(o, mppi_option_fields()); }
Json to_json(const CemOptions& o) { return option_fields_to_json(o, cem_option_fields()); }
Json to_json(const GradientOptions& o) { return option_fields_to_json(o, gradient_option_fields()); }
Json to_json(const SubplexOptions& o) { return option_fields_to_json(o, subplex_option_fields()); }

MppiOptions mppi_options_from_json(const Json& j, const std::string& path, const MppiOptions& base) {
  return options_from_json(j, path, base, mppi_option_fields());
}
CemOptions cem_options_from_json(const Json& j, const std::string& path, const CemOptions& base) {
  return options_from_json(j, path, base, cem_option_fields());
}
GradientOptions gradient_options_from_json(const Json& j, const std::string& path, const GradientOptions& base) {
  return options_from_json(j, path, base, gradient_option_fields());
}
SubplexOptions subplex_options_from_json(const Json& j, const std::string& path, const SubplexOptions& base) {
  return options_from_json(j, path, base, subplex_option_fields());
}

// ---------------------------------------------------------------- the budget and the record

namespace {

using Clock = std::chrono::steady_clock;

// Every evaluation of a solve: counted against the budget, recorded with its origin, and
// refused (returns false from can()) once the budget or the time budget is spent.
class Budget {
public:
  Budget(const Objective& f, const Box& box, int budget, double time_budget_ms, std::string solver)
      : f_(f), budget_(budget), time_ms_(time_budget_ms), t0_(Clock::now()) {
    if (budget < 2) throw InputError(solver + ".evaluations", "must be >= 2, got " + std::to_string(budget));
    check_box(box);
    // The history is kept whole (the trace records it): budget x d numbers, bounded.
    if (static_cast<double>(budget) * box.dim() > kMaxHistoryNumbers)
      throw InputError(solver + ".evaluations", "the history of evaluations x d = " + std::to_string(budget) + " x " +
                                                    std::to_string(box.dim()) + " numbers must be at most " +
                                                    format_number(kMaxHistoryNumbers));
    r_.solver = std::move(solver);
    X_.resize(budget, box.dim());
    y_.resize(budget);
    r_.origin.reserve(static_cast<std::size_t>(budget));
  }
  int used() const { return n_; }
  int left() const { return budget_ - n_; }
  bool out_of_time() const {
    return time_ms_ > 0.0 && std::chrono::duration<double, std::milli>(Clock::now() - t0_).count() >= time_ms_;
  }
  // Room for k more evaluations (and time for them)? The time budget never stops the first
  // evaluations: a solve always has a plan to return.
  bool can(int k = 1) {
    if (n_ + k > budget_) return false;
    if (n_ > 0 && out_of_time()) {
      r_.hit_time_budget = true;
      r_.status = SolveStatus::TimeBudget;
      return false;
    }
    return true;
  }
  double operator()(const Eigen::VectorXd& x, int origin) {
    if (n_ >= budget_) throw SystemError(r_.solver + ": an evaluation beyond the budget was asked for (a bug)");
    const double v = f_(x);
    if (!std::isfinite(v))
      throw InputError("objective", "returned " + format_number(v) + " in " + r_.solver +
                                        "; the objective must be finite everywhere in the box");
    X_.row(n_) = x.transpose();
    y_[n_] = v;
    r_.origin.push_back(origin);
    ++n_;
    return v;
  }
  // The best evaluated point, or `chosen` (an evaluated row) when the method returns another.
  SolveResult finish(int chosen = -1) {
    if (n_ == 0) throw SystemError(r_.solver + ": finished without an evaluation (a bug)");
    r_.X = X_.topRows(n_);
    r_.y = y_.head(n_);
    r_.evaluations = n_;
    Eigen::Index best = chosen;
    if (chosen < 0) r_.y.minCoeff(&best);
    r_.x_best = r_.X.row(best).transpose();
    r_.y_best = r_.y[best];
    r_.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0_).count();
    return std::move(r_);
  }
  double value(int i) const { return y_[i]; }
  const double* values() const { return y_.data(); }
  Eigen::VectorXd point(int i) const { return X_.row(i).transpose(); }
  auto row(int i) const { return X_.row(i); }

private:
  static void check_box(const Box& b) { b.validate("box"); }
  const Objective& f_;
  int budget_;
  double time_ms_;
  Clock::time_point t0_;
  SolveResult r_;
  Eigen::MatrixXd X_;
  Eigen::VectorXd y_;
  int n_ = 0;
};

Eigen::VectorXd nominal_plan(const Box& box, const WarmStart& warm) {
  if (warm.points.rows() > 0) {
    if (warm.points.cols() != box.dim())
      throw InputError("warm_start.points", "have dimension " + std::to_string(warm.points.cols()) + ", the box has " +
                                                std::to_string(box.dim()));
    return box.clamp(warm.points.row(0).transpose());
  }
  return box.center();
}

// n samples in `rounds` rounds: round r gets n / rounds, the first n % rounds one more.
int round_size(int n, int rounds, int r) { return n / rounds + (r < n % rounds ? 1 : 0); }

}  // namespace

// ---------------------------------------------------------------- MPPI

SolveResult mppi_minimize(const Objective& f, const Box& box, const MppiOptions& o, int budget, Rng& rng,
                          const WarmStart& warm) {
  o.validate();
  Budget b(f, box, budget, o.time_budget_ms, "mppi");
  const int d = box.dim();
  const Eigen::VectorXd sigma = o.noise * 0.5 * box.width();
  Eigen::VectorXd u = nominal_plan(box, warm);
  const int samples = budget - 1;  // the last evaluation is the weighted mean's
  const int rounds = std::min(o.rounds, samples);
  const int spread = o.spread == "absolute" ? 0 : o.spread == "mean" ? 1 : 2;
  // Buffers for the whole solve: a step allocates nothing per sample.
  std::vector<double> weight, w, sorted;
  weight.reserve(static_cast<std::size_t>(budget));
  Eigen::VectorXd eps(d), x(d), mean(d);
  for (int r = 0; r < rounds; ++r) {
    const int k_round = round_size(samples, rounds, r);
    const int first = b.used();
    for (int k = 0; k < k_round && b.can(2); ++k) {  // keep one evaluation for the mean
      if (k == 0 && o.nominal_sample) {
        b(u, r);  // the nominal plan itself (Williams et al. 2017 keep it among the samples)
        continue;
      }
      rng.fill_normal(eps.data(), static_cast<std::size_t>(d));
      x = (u + sigma.cwiseProduct(eps)).cwiseMax(box.lo).cwiseMin(box.hi);
      b(x, r);
    }
    const int n = b.used() - first;
    if (n == 0) break;
    // Weights exp(-(S - S_min) / lambda), lambda = temperature x the round's spread (mean or
    // median S - S_min: scale-free), or temperature itself.
    double smin = std::numeric_limits<double>::infinity(), smean = 0.0;
    for (int k = 0; k < n; ++k) {
      smin = std::min(smin, b.value(first + k));
      smean += b.value(first + k);
    }
    smean /= n;
    double scale = 1.0;
    if (spread == 1) {
      scale = smean - smin;
    } else if (spread == 2) {
      sorted.assign(b.values() + first, b.values() + first + n);
      std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
      scale = sorted[static_cast<std::size_t>(n / 2)] - smin;
    }
    const double lambda = o.temperature * std::max(scale, 1e-300);
    w.resize(static_cast<std::size_t>(n));
    double wsum = 0.0;
    for (int k = 0; k < n; ++k) wsum += (w[static_cast<std::size_t>(k)] = std::exp(-(b.value(first + k) - smin) / lambda));
    mean.setZero();
    for (int k = 0; k < n; ++k) {
      const double wk = w[static_cast<std::size_t>(k)] / wsum;
      mean += wk * b.row(first + k).transpose();
      weight.push_back(wk);
    }
    u = mean.cwiseMax(box.lo).cwiseMin(box.hi);
  }
  // The plan MPPI applies is the weighted mean: its cost is the last evaluation.
  b(u, rounds);
  weight.push_back(0.0);  // the mean itself carries no sample weight
  SolveResult res = b.finish(b.used() - 1);
  res.weight = Eigen::Map<const Eigen::VectorXd>(weight.data(), static_cast<Eigen::Index>(weight.size()));
  return res;
}

// ---------------------------------------------------------------- CEM

SolveResult cem_minimize(const Objective& f, const Box& box, const CemOptions& o, int budget, Rng& rng,
                         const WarmStart& warm) {
  o.validate();
  Budget b(f, box, budget, o.time_budget_ms, "cem");
  const int d = box.dim();
  const Eigen::VectorXd half = 0.5 * box.width();
  Eigen::VectorXd mu = nominal_plan(box, warm);
  Eigen::VectorXd sd = o.initial_std * half;
  const int rounds = std::min(o.rounds, budget);
  Eigen::VectorXd z(d);
  for (int r = 0; r < rounds; ++r) {
    const int first = b.used();
    const int n_round = round_size(budget, rounds, r);
    for (int k = 0; k < n_round && b.can(); ++k) {
      rng.fill_normal(z.data(), static_cast<std::size_t>(d));
      b(box.clamp(mu + sd.cwiseProduct(z)), r);
    }
    const int n = b.used() - first;
    if (n == 0) break;
    // Refit to this round's elites (ties by order of evaluation, so the result is deterministic).
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), first);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int c) { return b.value(a) < b.value(c); });
    const int elites = std::max(1, static_cast<int>(std::ceil(o.elite_fraction * n)));
    Eigen::VectorXd m = Eigen::VectorXd::Zero(d), v = Eigen::VectorXd::Zero(d);
    for (int e = 0; e < elites; ++e) m += b.point(idx[static_cast<std::size_t>(e)]);
    m /= elites;
    for (int e = 0; e < elites; ++e) v += (b.point(idx[static_cast<std::size_t>(e)]) - m).array().square().matrix();
    v /= elites;
    const Eigen::VectorXd s_new = v.cwiseSqrt().cwiseMax(o.min_std * half);
    mu = (1.0 - o.smoothing) * m + o.smoothing * mu;
    sd = (1.0 - o.smoothing) * s_new + o.smoothing * sd;
  }
  return b.finish();
}

// ---------------------------------------------------------------- NLopt-driven local searches

namespace {

// f and, when NLopt asks for it, the forward-difference gradient: 1 + d evaluations, all in
// the budget; when they do not fit, the search stops and the best point so far stands.
void nlopt_run(NloptAlgorithm alg, Budget& b, const Box& box, const Eigen::VectorXd& x0, int maxeval, double xtol,
               double step, int origin) {
  // Subplex: a twentieth of each range. BOBYQA: its first trust-region radius, a quarter of each
  // range (its first 2 d + 1 points lie that far from the start along each axis). The gradient
  // methods: NLopt's own first step.
  const double fraction = alg == NloptAlgorithm::Subplex ? 0.05 : alg == NloptAlgorithm::Bobyqa ? 0.25 : 0.0;
  nlopt_search(alg, box, x0, fraction, maxeval, xtol,
               [&](const Eigen::Map<const Eigen::VectorXd>& xv, double* grad) -> std::optional<double> {
                 const Eigen::Index n = xv.size();
                 if (!b.can(grad ? 1 + static_cast<int>(n) : 1)) return std::nullopt;
                 const double f0 = b(xv, origin);
                 if (grad) {
                   Eigen::VectorXd xp = xv;
                   for (Eigen::Index i = 0; i < n; ++i) {
                     const double range = box.hi[i] - box.lo[i];
                     double h = step * range;
                     if (xv[i] + h > box.hi[i]) h = -h;  // stay inside the box at the upper bound
                     xp[i] = xv[i] + h;
                     grad[i] = (b(xp, origin) - f0) / h;
                     xp[i] = xv[i];
                   }
                 }
                 return f0;
               });
}

}  // namespace

SolveResult gradient_minimize(const Objective& f, const Box& box, const GradientOptions& o, int budget,
                              const WarmStart& warm) {
  o.validate();
  Budget b(f, box, budget, o.time_budget_ms, "gradient");
  const NloptAlgorithm alg = o.algorithm == "lbfgs" ? NloptAlgorithm::Lbfgs : NloptAlgorithm::Slsqp;
  nlopt_run(alg, b, box, nominal_plan(box, warm), budget, o.xtol_rel, o.step, 0);
  if (b.used() == 0) b(nominal_plan(box, warm), 0);
  return b.finish();
}

SolveResult subplex_minimize(const Objective& f, const Box& box, const SubplexOptions& o, int budget, Rng& rng,
                             const WarmStart& warm) {
  o.validate();
  Budget b(f, box, budget, o.time_budget_ms, "subplex");
  const int starts = std::min(o.starts, budget);
  const Eigen::MatrixXd lhs = starts > 1 ? latin_hypercube(starts - 1, box, rng) : Eigen::MatrixXd(0, box.dim());
  for (int s = 0; s < starts && b.can(); ++s) {
    const Eigen::VectorXd x0 = s == 0 ? nominal_plan(box, warm) : Eigen::VectorXd(lhs.row(s - 1).transpose());
    // The budget left is shared among the starts left.
    nlopt_run(o.algorithm == "bobyqa" ? NloptAlgorithm::Bobyqa : NloptAlgorithm::Subplex, b, box, x0, b.left() / (starts - s),
              o.xtol_rel, 0.0, s);
  }
  return b.finish();
}

// ---------------------------------------------------------------- as Solvers

std::unique_ptr<Solver> make_mppi_solver(const MppiOptions& o, const EgoOptions& budget_of) {
  return std::make_unique<BaselineSolver<MppiOptions>>("mppi", o, budget_of, &mppi_minimize);
}
std::unique_ptr<Solver> make_cem_solver(const CemOptions& o, const EgoOptions& budget_of) {
  return std::make_unique<BaselineSolver<CemOptions>>("cem", o, budget_of, &cem_minimize);
}
std::unique_ptr<Solver> make_gradient_solver(const GradientOptions& o, const EgoOptions& budget_of) {
  return std::make_unique<BaselineSolver<GradientOptions>>(
      "gradient", o, budget_of,
      [](const Objective& f, const Box& box, const GradientOptions& g, int budget, Rng&, const WarmStart& warm) {
        return gradient_minimize(f, box, g, budget, warm);
      });
}
std::unique_ptr<Solver> make_subplex_solver(const SubplexOptions& o, const EgoOptions& budget_of) {
  return std::make_unique<BaselineSolver<SubplexOptions>>("subplex", o, budget_of, &subplex_minimize);
}

}  // namespace egompc::engine
