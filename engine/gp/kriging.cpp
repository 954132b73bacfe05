#include "engine/gp/kriging.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/opt/bounded_bfgs.hpp"
#include "engine/io/error.hpp"
#include "engine/gp/fixed_order.hpp"
#include "engine/gp/kernels.hpp"

namespace egompc::engine {

// ---------------------------------------------------------------- options and JSON

std::string to_string(Correlation c) { return c == Correlation::SquaredExponential ? "squared_exponential" : "matern52"; }
std::string to_string(Trend t) { return t == Trend::Zero ? "zero" : "constant"; }
std::string to_string(LengthScaleMode m) { return m == LengthScaleMode::Fixed ? "fixed" : "ml"; }

const OptionFields<KrigingOptions>& kriging_option_fields() {
  using O = KrigingOptions;
  static const OptionFields<O> fields = {
      {"correlation",
       EnumOption<O>{{"squared_exponential", "matern52"},
                     [](const O& o) { return to_string(o.correlation); },
                     [](O& o, const std::string& v) {
                       o.correlation = v == "matern52" ? Correlation::Matern52 : Correlation::SquaredExponential;
                     }},
       {},
       "correlation function: eq. 9's squared exponential, or Matern 5/2"},
      {"trend",
       EnumOption<O>{{"zero", "constant"},
                     [](const O& o) { return to_string(o.trend); },
                     [](O& o, const std::string& v) { o.trend = v == "constant" ? Trend::Constant : Trend::Zero; }},
       {},
       "zero: simple Kriging, eq. 10's zero-mean process; constant: ordinary Kriging"},
      {"length_scale_mode",
       EnumOption<O>{{"fixed", "ml"},
                     [](const O& o) { return to_string(o.length_scale_mode); },
                     [](O& o, const std::string& v) {
                       o.length_scale_mode = v == "ml" ? LengthScaleMode::MaximumLikelihood : LengthScaleMode::Fixed;
                     }},
       {},
       "fixed length-scales, or anisotropic ones by maximum likelihood"},
      {"length_scale", &O::length_scale, {0, kInf, true}, "fixed mode's length-scale (scaled units; paper: 1); ml: the first guess"},
      {"min_length_scale", &O::min_length_scale, {0, kInf, true}, "ml: smallest length-scale (scaled units)"},
      {"max_length_scale", &O::max_length_scale, {0, kInf, true}, "ml: largest length-scale, > min_length_scale"},
      {"ml_starts", &O::ml_starts, {1, 100}, "ml: starting points of a cold fit (a warm fit starts once)"},
      {"ml_max_evaluations", &O::ml_max_evaluations, {2, 1e5}, "ml: likelihood evaluations per start"},
      {"ml_warm_evaluations", &O::ml_warm_evaluations, {2, 1e5}, "ml: likelihood evaluations of a fit warm-started from the last"},
      {"ml_relative_tolerance", &O::ml_relative_tolerance, {0, 0.1}, "ml: a start stops when -log L improves by less (relative)"},
      {"nugget", &O::nugget, {0, kInf}, "added to the correlation diagonal (fraction of the process variance)"},
      {"estimate_nugget", &O::estimate_nugget, {}, "ml: estimate the nugget too, in [min_nugget, max_nugget]"},
      {"min_nugget", &O::min_nugget, {0, kInf, true}, "estimate_nugget: smallest nugget"},
      {"max_nugget", &O::max_nugget, {0, kInf, true}, "estimate_nugget: largest nugget, > min_nugget"},
      {"initial_jitter", &O::initial_jitter, {0, kInf, true}, "first diagonal jitter tried; times 10 until the factorization succeeds"},
      {"max_jitter", &O::max_jitter, {0, kInf, true}, "give up (a numerical failure) past this jitter, >= initial_jitter"},
  };
  return fields;
}

void KrigingOptions::validate(const std::string& path) const {
  validate_option_fields(*this, kriging_option_fields(), path);
  if (!(max_length_scale > min_length_scale))
    throw InputError(path + ".max_length_scale", "must be > min_length_scale (" + format_number(min_length_scale) +
                                                     "), got " + format_number(max_length_scale));
  if (!(max_nugget > min_nugget))
    throw InputError(path + ".max_nugget", "must be > min_nugget (" + format_number(min_nugget) + "), got " +
                                               format_number(max_nugget));
  if (!(max_jitter >= initial_jitter))
    throw InputError(path + ".max_jitter", "must be >= initial_jitter (" + format_number(initial_jitter) + "), got " +
                                               format_number(max_jitter));
}

Json to_json(const KrigingOptions& o) { return option_fields_to_json(o, kriging_option_fields()); }

KrigingOptions kriging_options_from_json(const Json& j, const std::string& path, const KrigingOptions& base) {
  KrigingOptions o = base;
  ObjectReader r(j, path);
  read_option_fields(r, o, kriging_option_fields());
  r.finish();
  o.validate(path);
  return o;
}

// ---------------------------------------------------------------- correlation

double correlation_of_sqdist(Correlation c, double q) {
  fixed::correlate(&q, 1, c == Correlation::SquaredExponential);
  return q;
}

namespace {

void check_data(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain) {
  domain.validate("kriging.domain");
  if (X.rows() != y.size())
    throw InputError("kriging", "X has " + std::to_string(X.rows()) + " rows but y has " + std::to_string(y.size()) +
                                    " values");
  if (X.cols() != domain.dim())
    throw InputError("kriging", "X has " + std::to_string(X.cols()) + " columns but the domain has dimension " +
                                    std::to_string(domain.dim()));
  if (X.rows() < 2) throw InputError("kriging", "needs at least 2 points, got " + std::to_string(X.rows()));
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]))
      throw InputError("kriging.y[" + std::to_string(i) + "]", "must be finite, got " + format_number(y[i]));
    if (!X.row(i).allFinite()) throw InputError("kriging.X[" + std::to_string(i) + "]", "must be finite");
  }
}

// Mean and (population) standard deviation, summed in index order (fixed_order.hpp).
void standardize(const Eigen::VectorXd& y, double& mean, double& std_dev) {
  const long n = y.size();
  mean = fixed::sum(y.data(), n) / static_cast<double>(n);
  double ss = 0.0;
  for (long i = 0; i < n; ++i) ss += (y[i] - mean) * (y[i] - mean);
  std_dev = std::sqrt(ss / static_cast<double>(n));
  if (!(std_dev > 0.0) || !std::isfinite(std_dev)) std_dev = 1.0;  // constant data: nothing to scale
}

Eigen::MatrixXd scaled_over_length(const Box& domain, const Eigen::MatrixXd& X, const Eigen::VectorXd& ls) {
  return (domain.to_scaled(X).array().rowwise() / ls.transpose().array()).matrix();
}

double squared_norm(const double* x, long n, long stride) {
  double s = 0.0;
  for (long i = 0; i < n; ++i) s += x[i * stride] * x[i * stride];
  return s;
}

// The correlation matrix of the rows of Z (lower triangle; the strict upper one is zero).
Eigen::MatrixXd correlation_matrix(Correlation c, const Eigen::MatrixXd& Z) {
  const long n = Z.rows();
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  fixed::sqdist_lower(Z.data(), n, Z.cols(), R.data());
  for (long j = 0; j < n; ++j) fixed::correlate(R.data() + j * n + j, n - j, c == Correlation::SquaredExponential);
  return R;
}

// Cholesky of R + (nugget + jitter) I (the caller escalates the jitter x10 on failure). The
// smallest eigenvalue is at least `added`, so every squared pivot must be too; we demand half
// of it, and never less than the rounding level 8 n eps (below it a pivot is noise).
double pivot_floor(double added, long n) {
  return std::max(0.5 * added, 8.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon());
}

bool try_cholesky(const Eigen::MatrixXd& R, double added, Eigen::MatrixXd& L) {
  const long n = R.rows();
  L.resize(n, n);
  return fixed::cholesky(R.data(), n, added, pivot_floor(added, n), L.data());
}

double factor_with_jitter(const Eigen::MatrixXd& R, const KrigingOptions& o, double nugget, double requested_jitter,
                          Eigen::MatrixXd& L) {
  if (requested_jitter >= 0.0) {
    if (!try_cholesky(R, nugget + requested_jitter, L))
      // Only a model rebuilt from a record (a trace) asks for a jitter: the record is the input.
      throw InputError("kriging", "Cholesky failed at the recorded jitter " + format_number(requested_jitter) +
                                      " (a record that was edited, or that does not match its points?)");
    return requested_jitter;
  }
  for (double j = o.initial_jitter; j <= o.max_jitter * (1.0 + 1e-12); j *= 10.0) {
    if (try_cholesky(R, nugget + j, L)) return j;
  }
  throw NumericalError("kriging", "correlation matrix not positive definite even with jitter " + format_number(o.max_jitter) +
                                  " (duplicated points with different values, or length-scales far too long?)");
}

// z = (2 (x - lo) / (hi - lo) - 1) / l  as  x .* scale + offset.
void set_input_map(KrigingModel& m) {
  const Eigen::ArrayXd w = (m.domain.hi - m.domain.lo).array();
  const Eigen::ArrayXd l = m.length_scales.array();
  m.scale = (2.0 / (w * l)).matrix().transpose();
  m.offset = ((-2.0 * m.domain.lo.array() / w - 1.0) / l).matrix().transpose();
}

// Fill beta, alpha, u_one, sigma2 and the log-likelihood from L and the standardized data.
void solve_for_weights(KrigingModel& m) {
  const long n = m.n();
  const double* L = m.L.data();
  Eigen::VectorXd wr = (m.y.array() - m.y_mean) / m.y_std;
  fixed::forward_solve(L, n, wr.data());  // L^-1 ys
  double beta = 0.0;
  if (m.options.trend == Trend::Constant) {
    m.u_one = Eigen::VectorXd::Ones(n);
    fixed::forward_solve(L, n, m.u_one.data());
    m.one_rinv_one = fixed::dot(m.u_one.data(), m.u_one.data(), n);
    beta = fixed::dot(m.u_one.data(), wr.data(), n) / m.one_rinv_one;  // GLS: 1'R^-1 y / 1'R^-1 1
    for (long i = 0; i < n; ++i) wr[i] -= beta * m.u_one[i];            // L^-1 (ys - beta)
  } else {
    m.u_one.resize(0);
    m.one_rinv_one = 0.0;
  }
  m.beta = beta;
  m.alpha = wr;
  fixed::backward_solve_transposed(L, n, m.alpha.data());  // R^-1 (ys - beta)
  m.sigma2 = fixed::dot(wr.data(), wr.data(), n) / static_cast<double>(n);  // sigma_Y^2 = y'R^-1 y / n
  const double s2 = std::max(m.sigma2, std::numeric_limits<double>::min());
  double log_det = 0.0;
  for (long i = 0; i < n; ++i) log_det += fixed::log_positive(m.L(i, i));
  m.log_likelihood = -0.5 * static_cast<double>(n) * fixed::log_positive(s2) - log_det -
                     0.5 * static_cast<double>(n) * (1.0 + std::log(2.0 * std::numbers::pi));
}

// One likelihood evaluation at a time through the kernels (kernels.hpp), with a workspace
// allocated once per fit (allocating inside the likelihood cost ~45% of the fit time).
class LikelihoodEvaluator {
public:
  // with_nugget: theta carries log nugget after the d log length-scales; else `nugget` is fixed.
  LikelihoodEvaluator(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain, const KrigingOptions& o,
                      bool with_nugget, double nugget)
      : S_(domain.to_scaled(X)), kernels_(kernels::active()), p_(static_cast<int>(X.cols()) + (with_nugget ? 1 : 0)) {
    double mean, sd;
    standardize(y, mean, sd);
    ys_ = (y.array() - mean) / sd;
    kernels::LikelihoodData data;
    data.S = S_.data();
    data.ys = ys_.data();
    data.n = static_cast<int>(X.rows());
    data.d = static_cast<int>(X.cols());
    data.matern52 = o.correlation == Correlation::Matern52;
    data.constant_trend = o.trend == Trend::Constant;
    data.with_nugget = with_nugget;
    data.nugget = nugget;
    data.initial_jitter = o.initial_jitter;
    data.max_jitter = o.max_jitter;
    workspace_ = kernels_.likelihood_create(data);
  }
  ~LikelihoodEvaluator() { kernels_.likelihood_destroy(workspace_); }
  LikelihoodEvaluator(const LikelihoodEvaluator&) = delete;
  LikelihoodEvaluator& operator=(const LikelihoodEvaluator&) = delete;

  // -log L at theta, and its gradient.
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
    ++evaluations;
    grad.resize(p_);
    return kernels_.likelihood_eval(workspace_, theta.data(), grad.data());
  }

  int evaluations = 0;

private:
  Eigen::MatrixXd S_;
  Eigen::VectorXd ys_;
  const kernels::Table& kernels_;
  int p_;
  void* workspace_ = nullptr;
};

}  // namespace

// ---------------------------------------------------------------- fitting

KrigingModel assemble_kriging(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                              const KrigingOptions& options, const KrigingHyper& hyper) {
  check_data(X, y, domain);
  const Eigen::VectorXd& length_scales = hyper.length_scales;
  if (!(hyper.nugget >= 0.0) || !std::isfinite(hyper.nugget))
    throw InputError("kriging.nugget", "must be finite and >= 0, got " + format_number(hyper.nugget));
  if (length_scales.size() != X.cols())
    throw InputError("kriging.length_scales", "expected " + std::to_string(X.cols()) + " values, got " +
                                                  std::to_string(length_scales.size()));
  if (!(length_scales.array() > 0.0).all() || !length_scales.allFinite())
    throw InputError("kriging.length_scales", "must all be finite and > 0");
  KrigingModel m;
  m.options = options;
  m.domain = domain;
  m.X = X;
  m.y = y;
  m.length_scales = length_scales;
  m.nugget = hyper.nugget;
  standardize(y, m.y_mean, m.y_std);
  m.Z = scaled_over_length(domain, X, length_scales);
  m.z_sqnorm.resize(m.n());
  for (long i = 0; i < m.n(); ++i) m.z_sqnorm[i] = squared_norm(m.Z.data() + i, m.dim(), m.n());
  const Eigen::MatrixXd R = correlation_matrix(options.correlation, m.Z);
  m.jitter = factor_with_jitter(R, options, m.nugget, hyper.jitter, m.L);
  set_input_map(m);
  solve_for_weights(m);
  return m;
}

KrigingModel fit_kriging(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                         const KrigingOptions& options, const KrigingHyper& warm) {
  options.validate();
  check_data(X, y, domain);
  const int d = static_cast<int>(X.cols());
  if (options.length_scale_mode == LengthScaleMode::Fixed)
    return assemble_kriging(X, y, domain, options, {Eigen::VectorXd::Constant(d, options.length_scale), options.nugget});

  // Maximum likelihood over theta = [log length-scales, (log nugget)] in a box.
  const bool with_nugget = options.estimate_nugget;
  const int p = d + (with_nugget ? 1 : 0);
  // Logarithms and exponentials here by fixed_order.hpp, like the likelihood's, so that the
  // fit is the same on every CPU.
  using fixed::log_positive;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(p, log_positive(options.min_length_scale));
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(p, log_positive(options.max_length_scale));
  double nugget0 = std::clamp(options.nugget, options.min_nugget, options.max_nugget);
  if (with_nugget) {
    lo[d] = log_positive(options.min_nugget);
    hi[d] = log_positive(options.max_nugget);
    if (warm.nugget > 0.0) nugget0 = std::clamp(warm.nugget, options.min_nugget, options.max_nugget);
  }
  std::vector<Eigen::VectorXd> starts;
  auto start_at = [&](const Eigen::VectorXd& log_ls) {
    Eigen::VectorXd t(p);
    t.head(d) = log_ls;
    if (with_nugget) t[d] = log_positive(nugget0);
    starts.push_back(t);
  };
  const bool warm_fit = warm.length_scales.size() == d && (warm.length_scales.array() > 0.0).all();
  if (warm_fit) {
    start_at(warm.length_scales.unaryExpr([](double l) { return log_positive(l); }));
  } else {
    // Isotropic starts: the configured guess, then spread geometrically across the bounds.
    start_at(Eigen::VectorXd::Constant(d, log_positive(options.length_scale)));
    for (int s = 1; s < options.ml_starts; ++s) {
      const double t = (s - 0.5) / (options.ml_starts - 1);
      start_at(Eigen::VectorXd::Constant(d, lo[0] + t * (hi[0] - lo[0])));
    }
  }
  LikelihoodEvaluator nll(X, y, domain, options, with_nugget, options.nugget);
  BfgsOptions bo;
  bo.max_evaluations = warm_fit ? options.ml_warm_evaluations : options.ml_max_evaluations;
  bo.relative_tolerance = options.ml_relative_tolerance;
  Eigen::VectorXd best_theta = starts.front().cwiseMax(lo).cwiseMin(hi);
  double best_f = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    const BfgsResult r = minimize_bounded_bfgs(
        [&](const Eigen::VectorXd& th, Eigen::VectorXd& g) { return nll(th, g); }, s, lo, hi, bo);
    if (r.f < best_f) {
      best_f = r.f;
      best_theta = r.x;
    }
  }
  KrigingHyper h;
  h.length_scales = best_theta.head(d).unaryExpr([](double t) { return fixed::exp_any(t); });
  h.nugget = with_nugget ? fixed::exp_any(best_theta[d]) : options.nugget;
  KrigingModel m = assemble_kriging(X, y, domain, options, h);
  m.likelihood_evaluations = nll.evaluations;
  return m;
}

double kriging_log_likelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                              const KrigingOptions& options, const Eigen::VectorXd& length_scales, double nugget,
                              Eigen::VectorXd* gradient, bool with_nugget) {
  check_data(X, y, domain);
  LikelihoodEvaluator nll(X, y, domain, options, with_nugget, nugget);
  Eigen::VectorXd theta(length_scales.size() + (with_nugget ? 1 : 0)), g;
  theta.head(length_scales.size()) = length_scales.unaryExpr([](double l) { return fixed::log_positive(l); });
  if (with_nugget) theta[length_scales.size()] = fixed::log_positive(nugget);
  const double f = nll(theta, g);
  if (gradient) *gradient = -g;
  return -f - 0.5 * X.rows() * (1.0 + std::log(2.0 * std::numbers::pi));
}

void add_point(KrigingModel& m, const Eigen::VectorXd& x, double y) {
  if (x.size() != m.dim()) throw InputError("kriging.add_point", "point has dimension " + std::to_string(x.size()) +
                                                                     ", model has " + std::to_string(m.dim()));
  if (!std::isfinite(y)) throw InputError("kriging.add_point", "value must be finite, got " + format_number(y));
  const int n = m.n();
  const Eigen::RowVectorXd z = scaled_over_length(m.domain, x.transpose(), m.length_scales);
  // Cross-correlations with the existing points, then the new row of L: l = L^-1 r.
  Eigen::VectorXd l(n);
  for (long i = 0; i < n; ++i) {
    double q = 0.0;
    for (long k = 0; k < m.dim(); ++k) q += (m.Z(i, k) - z[k]) * (m.Z(i, k) - z[k]);
    l[i] = q;
  }
  fixed::correlate(l.data(), n, m.options.correlation == Correlation::SquaredExponential);
  fixed::forward_solve(m.L.data(), n, l.data());
  const double added = m.nugget + m.jitter;
  const double d2 = 1.0 + added - fixed::dot(l.data(), l.data(), n);

  Eigen::MatrixXd X(n + 1, m.dim());
  X << m.X, x.transpose();
  Eigen::VectorXd Y(n + 1);
  Y << m.y, y;
  if (!(d2 > pivot_floor(added, n + 1))) {  // lost definiteness: refit at these length-scales, escalating jitter
    const int evals = m.likelihood_evaluations;
    m = assemble_kriging(X, Y, m.domain, m.options, {m.length_scales, m.nugget});
    m.likelihood_evaluations = evals;
    return;
  }
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n + 1, n + 1);
  L.topLeftCorner(n, n) = m.L;
  L.row(n).head(n) = l.transpose();
  L(n, n) = std::sqrt(d2);
  m.L = std::move(L);
  m.X = std::move(X);
  m.y = std::move(Y);
  m.Z.conservativeResize(n + 1, Eigen::NoChange);
  m.Z.row(n) = z;
  m.z_sqnorm.conservativeResize(n + 1);
  m.z_sqnorm[n] = squared_norm(z.data(), m.dim(), 1);
  standardize(m.y, m.y_mean, m.y_std);
  solve_for_weights(m);
}

// ---------------------------------------------------------------- prediction

void predict(const KrigingModel& m, const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
             Eigen::VectorXd& variance) {
  PredictWorkspace ws;
  predict(m, Xq, mean, variance, ws);
}

void predict(const KrigingModel& m, const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
             Eigen::VectorXd& variance, PredictWorkspace& ws) {
  const Eigen::Index q = Xq.rows(), n = m.n(), d = m.dim();
  const kernels::Table& k = kernels::active();
  const Eigen::Index step = k.query_multiple;
  const Eigen::Index qp = (q + step - 1) / step * step;  // padded with zero queries
  ws.zq.resize(qp, d);
  ws.zq.topRows(q).noalias() = Xq * m.scale.asDiagonal();
  ws.zq.topRows(q).rowwise() += m.offset;
  ws.zq.bottomRows(qp - q).setZero();
  // r for the whole batch, one row a query point (qp x n): a chunk of squared distances is
  // summed over the dimensions and turned into correlations in registers, then stored once.
  ws.cross.resize(qp, n);
  k.cross(ws.zq.data(), qp, d, m.Z.data(), n, m.options.correlation == Correlation::SquaredExponential, ws.cross.data());
  // eq. 10: mean = beta + r' R^-1 (y - beta); eq. 12: s^2 = sigma^2 (1 - r'R^-1 r) with
  // r'R^-1 r = ||L^-1 r||^2
  ws.w.resize(qp);
  ws.s.resize(qp);
  ws.t.resize(qp);
  if (m.u_one.size() != n && ws.zero_u.size() != n) ws.zero_u.setZero(n);  // simple Kriging: t unused
  const double* u = m.u_one.size() == n ? m.u_one.data() : ws.zero_u.data();
  ws.scratch.resize(kernels::kFormsScratchPerPoint * n);
  k.forms(ws.cross.data(), qp, qp, m.alpha.data(), m.L.data(), n, u, ws.scratch.data(), ws.w.data(), ws.s.data(),
          ws.t.data());
  mean = (ws.w.head(q).array() + m.beta).matrix();
  variance = (1.0 - ws.s.head(q).array()).max(0.0).matrix();
  if (m.options.trend == Trend::Constant) {
    // ordinary Kriging adds (1 - 1'R^-1 r)^2 / 1'R^-1 1
    variance.array() += (1.0 - ws.t.head(q).array()).square() / m.one_rinv_one;
  }
  mean = (m.y_mean + m.y_std * mean.array()).matrix();
  variance *= m.sigma2 * m.y_std * m.y_std;
}

}  // namespace egompc::engine
