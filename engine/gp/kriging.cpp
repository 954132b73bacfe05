#include "engine/gp/kriging.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/opt/bounded_bfgs.hpp"
#include "engine/io/error.hpp"
#include "engine/gp/vector_math.hpp"

namespace egompc::engine {

// ---------------------------------------------------------------- options and JSON

std::string to_string(Correlation c) { return c == Correlation::SquaredExponential ? "squared_exponential" : "matern52"; }
std::string to_string(Trend t) { return t == Trend::Zero ? "zero" : "constant"; }
std::string to_string(LengthScaleMode m) { return m == LengthScaleMode::Fixed ? "fixed" : "ml"; }

void KrigingOptions::validate(const std::string& path) const {
  require_positive(length_scale, path + ".length_scale");
  require_finite(length_scale, path + ".length_scale");
  require_positive(min_length_scale, path + ".min_length_scale");
  require_finite(max_length_scale, path + ".max_length_scale");
  if (!(max_length_scale > min_length_scale))
    throw InputError(path + ".max_length_scale", "must be > min_length_scale (" + format_number(min_length_scale) +
                                                     "), got " + format_number(max_length_scale));
  require_at_least(ml_starts, 1, path + ".ml_starts");
  require_at_least(ml_max_evaluations, 2, path + ".ml_max_evaluations");
  require_nonnegative(nugget, path + ".nugget");
  require_finite(nugget, path + ".nugget");
  require_positive(min_nugget, path + ".min_nugget");
  require_finite(max_nugget, path + ".max_nugget");
  if (!(max_nugget > min_nugget))
    throw InputError(path + ".max_nugget", "must be > min_nugget (" + format_number(min_nugget) + "), got " +
                                               format_number(max_nugget));
  require_positive(initial_jitter, path + ".initial_jitter");
  require_finite(max_jitter, path + ".max_jitter");
  if (!(max_jitter >= initial_jitter))
    throw InputError(path + ".max_jitter", "must be >= initial_jitter (" + format_number(initial_jitter) + "), got " +
                                               format_number(max_jitter));
}

Json to_json(const KrigingOptions& o) {
  return Json{{"correlation", to_string(o.correlation)},
              {"trend", to_string(o.trend)},
              {"length_scale_mode", to_string(o.length_scale_mode)},
              {"length_scale", o.length_scale},
              {"min_length_scale", o.min_length_scale},
              {"max_length_scale", o.max_length_scale},
              {"ml_starts", o.ml_starts},
              {"ml_max_evaluations", o.ml_max_evaluations},
              {"nugget", o.nugget},
              {"estimate_nugget", o.estimate_nugget},
              {"min_nugget", o.min_nugget},
              {"max_nugget", o.max_nugget},
              {"initial_jitter", o.initial_jitter},
              {"max_jitter", o.max_jitter}};
}

KrigingOptions kriging_options_from_json(const Json& j, const std::string& path, const KrigingOptions& base) {
  KrigingOptions o = base;
  ObjectReader r(j, path);
  std::string s = to_string(o.correlation);
  r.read_choice("correlation", s, {"squared_exponential", "matern52"});
  o.correlation = s == "matern52" ? Correlation::Matern52 : Correlation::SquaredExponential;
  s = to_string(o.trend);
  r.read_choice("trend", s, {"zero", "constant"});
  o.trend = s == "constant" ? Trend::Constant : Trend::Zero;
  s = to_string(o.length_scale_mode);
  r.read_choice("length_scale_mode", s, {"fixed", "ml"});
  o.length_scale_mode = s == "ml" ? LengthScaleMode::MaximumLikelihood : LengthScaleMode::Fixed;
  r.read("length_scale", o.length_scale);
  r.read("min_length_scale", o.min_length_scale);
  r.read("max_length_scale", o.max_length_scale);
  r.read("ml_starts", o.ml_starts);
  r.read("ml_max_evaluations", o.ml_max_evaluations);
  r.read("nugget", o.nugget);
  r.read("estimate_nugget", o.estimate_nugget);
  r.read("min_nugget", o.min_nugget);
  r.read("max_nugget", o.max_nugget);
  r.read("initial_jitter", o.initial_jitter);
  r.read("max_jitter", o.max_jitter);
  r.finish();
  o.validate(path);
  return o;
}

// ---------------------------------------------------------------- correlation

double correlation_of_sqdist(Correlation c, double q) {
  q = std::max(q, 0.0);
  if (c == Correlation::SquaredExponential) return std::exp(-0.5 * q);  // eq. 9
  const double r = std::sqrt(5.0 * q);                                 // Matern 5/2
  return (1.0 + r + r * r / 3.0) * std::exp(-r);
}

namespace {

// In place: squared scaled distances -> correlations.
void apply_correlation(Correlation c, Eigen::MatrixXd& Q) {
  if (c == Correlation::SquaredExponential) {
    Q = (-0.5 * Q.array().max(0.0)).exp();
  } else {
    const Eigen::ArrayXXd r = (5.0 * Q.array().max(0.0)).sqrt();
    Q = ((1.0 + r + r.square() / 3.0) * (-r).exp()).matrix();
  }
}

// For the likelihood gradient: dk/d(log l_k) = C_ij * (z_ik - z_jk)^2, with C = R for the
// squared exponential and C = 5/3 (1 + r) exp(-r), r = sqrt(5 q), for Matern 5/2.
void gradient_factor(Correlation c, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, Eigen::MatrixXd& C) {
  if (c == Correlation::SquaredExponential) {
    C = R;
  } else {
    const Eigen::ArrayXXd r = (5.0 * Q.array().max(0.0)).sqrt();
    C = ((5.0 / 3.0) * (1.0 + r) * (-r).exp()).matrix();
  }
}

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

void standardize(const Eigen::VectorXd& y, double& mean, double& std_dev) {
  mean = y.mean();
  std_dev = std::sqrt((y.array() - mean).square().mean());
  if (!(std_dev > 0.0) || !std::isfinite(std_dev)) std_dev = 1.0;  // constant data: nothing to scale
}

Eigen::MatrixXd scaled_over_length(const Box& domain, const Eigen::MatrixXd& X, const Eigen::VectorXd& ls) {
  return (domain.to_scaled(X).array().rowwise() / ls.transpose().array()).matrix();
}

// Squared distances between the rows of Z (n x n), exact zeros on the diagonal.
Eigen::MatrixXd pairwise_sqdist(const Eigen::MatrixXd& Z, const Eigen::VectorXd& sq) {
  Eigen::MatrixXd Q = -2.0 * (Z * Z.transpose());
  Q.colwise() += sq;
  Q.rowwise() += sq.transpose();
  Q = Q.cwiseMax(0.0);
  Q.diagonal().setZero();
  return Q;
}

// Cholesky of R + (nugget + jitter) I (the caller escalates the jitter x10 on failure). The
// smallest eigenvalue is at least `added`, so every squared pivot must be too; we demand half
// of it, and never less than the rounding level 8 n eps (below it a pivot is noise).
bool try_cholesky(const Eigen::MatrixXd& R, double added, Eigen::MatrixXd& L) {
  Eigen::MatrixXd A = R;
  A.diagonal().array() += added;
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success) return false;
  L = llt.matrixL();
  const double floor = std::max(0.5 * added, 8.0 * static_cast<double>(R.rows()) * std::numeric_limits<double>::epsilon());
  return (L.diagonal().array().square() > floor).all();
}

double factor_with_jitter(const Eigen::MatrixXd& R, const KrigingOptions& o, double nugget, double requested_jitter,
                          Eigen::MatrixXd& L) {
  if (requested_jitter >= 0.0) {
    if (!try_cholesky(R, nugget + requested_jitter, L))
      throw InputError("kriging", "Cholesky failed at the recorded jitter " + format_number(requested_jitter));
    return requested_jitter;
  }
  for (double j = o.initial_jitter; j <= o.max_jitter * (1.0 + 1e-12); j *= 10.0) {
    if (try_cholesky(R, nugget + j, L)) return j;
  }
  throw InputError("kriging", "correlation matrix not positive definite even with jitter " + format_number(o.max_jitter) +
                                  " (duplicated points with different values, or length-scales far too long?)");
}

// z = (2 (x - lo) / (hi - lo) - 1) / l  as  x .* scale + offset.
void set_input_map(KrigingModel& m) {
  const Eigen::ArrayXd w = (m.domain.hi - m.domain.lo).array();
  const Eigen::ArrayXd l = m.length_scales.array();
  m.scale = (2.0 / (w * l)).matrix().transpose();
  m.offset = ((-2.0 * m.domain.lo.array() / w - 1.0) / l).matrix().transpose();
}

void invert_factor(KrigingModel& m) {
  m.L_inv.setIdentity(m.n(), m.n());
  m.L.triangularView<Eigen::Lower>().solveInPlace(m.L_inv);
}

// Fill beta, alpha, u_one, sigma2 and the log-likelihood from L and the standardized data.
void solve_for_weights(KrigingModel& m) {
  const int n = m.n();
  const Eigen::VectorXd ys = (m.y.array() - m.y_mean) / m.y_std;
  const auto Lt = m.L.triangularView<Eigen::Lower>();
  const Eigen::VectorXd w = Lt.solve(ys);  // L^-1 ys
  double beta = 0.0;
  Eigen::VectorXd wr = w;
  if (m.options.trend == Trend::Constant) {
    m.u_one = Lt.solve(Eigen::VectorXd::Ones(n));
    m.one_rinv_one = m.u_one.squaredNorm();
    beta = m.u_one.dot(w) / m.one_rinv_one;  // GLS: 1'R^-1 y / 1'R^-1 1
    wr = w - beta * m.u_one;                  // L^-1 (ys - beta)
  } else {
    m.u_one.resize(0);
    m.one_rinv_one = 0.0;
  }
  m.beta = beta;
  m.alpha = m.L.transpose().triangularView<Eigen::Upper>().solve(wr);  // R^-1 (ys - beta)
  m.sigma2 = wr.squaredNorm() / n;                                      // sigma_Y^2 = y'R^-1 y / n
  const double s2 = std::max(m.sigma2, std::numeric_limits<double>::min());
  m.log_likelihood = -0.5 * n * std::log(s2) - m.L.diagonal().array().log().sum() -
                     0.5 * n * (1.0 + std::log(2.0 * std::numbers::pi));
}

// Everything needed for one likelihood evaluation, allocated once per fit.
class LikelihoodEvaluator {
public:
  // with_nugget: theta carries log nugget after the d log length-scales; else `nugget` is fixed.
  LikelihoodEvaluator(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain, const KrigingOptions& o,
                      bool with_nugget, double nugget)
      : o_(o), S_(domain.to_scaled(X)), n_(static_cast<int>(X.rows())), d_(static_cast<int>(X.cols())),
        with_nugget_(with_nugget), nugget_(nugget) {
    double mean, sd;
    standardize(y, mean, sd);
    ys_ = (y.array() - mean) / sd;
  }

  // -log L at theta, and its gradient.
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
    ++evaluations;
    const Eigen::VectorXd ls = theta.head(d_).array().exp();
    const double nugget = with_nugget_ ? std::exp(theta[d_]) : nugget_;
    Z_ = (S_.array().rowwise() / ls.transpose().array()).matrix();
    sq_ = Z_.rowwise().squaredNorm();
    Q_ = pairwise_sqdist(Z_, sq_);
    R_ = Q_;
    apply_correlation(o_.correlation, R_);
    bool ok = false;
    for (double j = o_.initial_jitter; j <= o_.max_jitter * (1.0 + 1e-12); j *= 10.0) {
      if (try_cholesky(R_, nugget + j, L_)) {
        ok = true;
        break;
      }
    }
    if (!ok) {
      grad.setZero(theta.size());
      return std::numeric_limits<double>::infinity();
    }
    const auto Lt = L_.triangularView<Eigen::Lower>();
    Eigen::VectorXd w = Lt.solve(ys_);
    if (o_.trend == Trend::Constant) {
      const Eigen::VectorXd u = Lt.solve(Eigen::VectorXd::Ones(n_));
      w -= (u.dot(w) / u.squaredNorm()) * u;
    }
    const double sigma2 = std::max(w.squaredNorm() / n_, std::numeric_limits<double>::min());
    const double nll = 0.5 * n_ * std::log(sigma2) + L_.diagonal().array().log().sum();
    // Gradient: dl/dlog l_k = 1/2 sum_ij W_ij C_ij (z_ik - z_jk)^2,  W = a a'/sigma2 - R^-1.
    const Eigen::VectorXd a = L_.transpose().triangularView<Eigen::Upper>().solve(w);
    Linv_.setIdentity(n_, n_);
    Lt.solveInPlace(Linv_);
    W_.noalias() = -Linv_.transpose() * Linv_;
    W_.noalias() += (a / sigma2) * a.transpose();
    gradient_factor(o_.correlation, Q_, R_, C_);
    M_ = W_.cwiseProduct(C_);
    const Eigen::VectorXd m1 = M_.rowwise().sum();
    MZ_.noalias() = M_ * Z_;
    // sum_ij M_ij (z_ik - z_jk)^2 = 2 sum_i z_ik^2 (M 1)_i - 2 z_k' M z_k
    const Eigen::VectorXd dl = Z_.array().square().matrix().transpose() * m1 -
                               (Z_.array() * MZ_.array()).colwise().sum().matrix().transpose();
    grad.resize(theta.size());
    grad.head(d_) = -dl;  // minimize -l
    // dl/dlog(nugget) = 1/2 tr(W dR), dR = nugget I
    if (with_nugget_) grad[d_] = -0.5 * nugget * W_.trace();
    return nll;
  }

  int evaluations = 0;

private:
  const KrigingOptions& o_;
  Eigen::MatrixXd S_;
  Eigen::VectorXd ys_;
  int n_, d_;
  bool with_nugget_;
  double nugget_;
  Eigen::MatrixXd Z_, Q_, R_, L_, Linv_, W_, C_, M_, MZ_;
  Eigen::VectorXd sq_;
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
  m.z_sqnorm = m.Z.rowwise().squaredNorm();
  Eigen::MatrixXd R = pairwise_sqdist(m.Z, m.z_sqnorm);
  apply_correlation(options.correlation, R);
  m.jitter = factor_with_jitter(R, options, m.nugget, hyper.jitter, m.L);
  invert_factor(m);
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
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(p, std::log(options.min_length_scale));
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(p, std::log(options.max_length_scale));
  double nugget0 = std::clamp(options.nugget, options.min_nugget, options.max_nugget);
  if (with_nugget) {
    lo[d] = std::log(options.min_nugget);
    hi[d] = std::log(options.max_nugget);
    if (warm.nugget > 0.0) nugget0 = std::clamp(warm.nugget, options.min_nugget, options.max_nugget);
  }
  std::vector<Eigen::VectorXd> starts;
  auto start_at = [&](const Eigen::VectorXd& log_ls) {
    Eigen::VectorXd t(p);
    t.head(d) = log_ls;
    if (with_nugget) t[d] = std::log(nugget0);
    starts.push_back(t);
  };
  if (warm.length_scales.size() == d && (warm.length_scales.array() > 0.0).all()) {
    start_at(warm.length_scales.array().log().matrix());
  } else {
    // Isotropic starts: the configured guess, then spread geometrically across the bounds.
    start_at(Eigen::VectorXd::Constant(d, std::log(options.length_scale)));
    for (int s = 1; s < options.ml_starts; ++s) {
      const double t = (s - 0.5) / (options.ml_starts - 1);
      start_at(Eigen::VectorXd::Constant(d, lo[0] + t * (hi[0] - lo[0])));
    }
  }
  LikelihoodEvaluator nll(X, y, domain, options, with_nugget, options.nugget);
  BfgsOptions bo;
  bo.max_evaluations = options.ml_max_evaluations;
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
  h.length_scales = best_theta.head(d).array().exp();
  h.nugget = with_nugget ? std::exp(best_theta[d]) : options.nugget;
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
  theta.head(length_scales.size()) = length_scales.array().log();
  if (with_nugget) theta[length_scales.size()] = std::log(nugget);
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
  Eigen::MatrixXd q = ((m.Z.rowwise() - z).rowwise().squaredNorm()).transpose();
  apply_correlation(m.options.correlation, q);
  Eigen::VectorXd l = q.transpose();
  m.L.triangularView<Eigen::Lower>().solveInPlace(l);
  const double added = m.nugget + m.jitter;
  const double d2 = 1.0 + added - l.squaredNorm();

  Eigen::MatrixXd X(n + 1, m.dim());
  X << m.X, x.transpose();
  Eigen::VectorXd Y(n + 1);
  Y << m.y, y;
  const double floor = std::max(0.5 * added, 8.0 * (n + 1) * std::numeric_limits<double>::epsilon());
  if (!(d2 > floor)) {  // lost definiteness: refit at these length-scales, escalating jitter
    const int evals = m.likelihood_evaluations;
    m = assemble_kriging(X, Y, m.domain, m.options, {m.length_scales, m.nugget});
    m.likelihood_evaluations = evals;
    return;
  }
  const double dnn = std::sqrt(d2);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n + 1, n + 1);
  L.topLeftCorner(n, n) = m.L;
  L.row(n).head(n) = l.transpose();
  L(n, n) = dnn;
  m.L = std::move(L);
  // [L 0; l' d]^-1 = [L^-1 0; -l' L^-1 / d, 1/d]
  Eigen::MatrixXd Li = Eigen::MatrixXd::Zero(n + 1, n + 1);
  Li.topLeftCorner(n, n) = m.L_inv;
  Li.row(n).head(n) = -(l.transpose() * m.L_inv.triangularView<Eigen::Lower>()) / dnn;
  Li(n, n) = 1.0 / dnn;
  m.L_inv = std::move(Li);
  m.X = std::move(X);
  m.y = std::move(Y);
  m.Z.conservativeResize(n + 1, Eigen::NoChange);
  m.Z.row(n) = z;
  m.z_sqnorm.conservativeResize(n + 1);
  m.z_sqnorm[n] = z.squaredNorm();
  standardize(m.y, m.y_mean, m.y_std);
  solve_for_weights(m);
}

// ---------------------------------------------------------------- prediction

void predict(const KrigingModel& m, const Eigen::MatrixXd& Xq, Eigen::VectorXd& mean, Eigen::VectorXd& variance) {
  PredictWorkspace ws;
  predict(m, Xq, mean, variance, ws);
}

namespace {

// A batch's prediction needs, for each query with cross-correlations c (a row of C), the
// mean's w = alpha' c and the variance's s = ||L^-1 c||^2 and, for ordinary Kriging,
// t = u' L^-1 c. Each query has its own lane, so its result does not depend on its batch.
// L^-1 is lower triangular, so the sums over j stop at the diagonal: half the work of a dense
// product, and no packing. Queries go in chunks of kChunk = 8 (Eigen fixed-size arrays, SIMD
// packets) and rows of L^-1 in blocks of kRows = 6, whose partial sums stay in registers while
// each chunk of a column of C is loaded once per block. Measured against Eigen's GEMM + norms
// (n = 20..80, batches of 20 and 100): 2.0 to 4.0x; 6 rows beat 4 and 8 by 10-15% at n = 55,
// chunks of 4 lose 40%. Plain loops with unroll pragmas were as fast for some shapes, 8x
// slower for others, and read past the end of L^-1 under GCC 12 -O3 -march=native: keep the
// packets.
constexpr Eigen::Index kChunk = 8;
constexpr Eigen::Index kRows = 6;
using Chunk = Eigen::Array<double, kChunk, 1>;

// Chunks [q0, q0 + kGroup * kChunk) of C (q x n, column-major, leading dimension ldc);
// Li: n x n. kGroup chunks share each load of a row block of Li.
template <int kGroup>
void batch_forms_group(const double* C, Eigen::Index ldc, Eigen::Index q0, const double* alpha, const double* Li,
                       Eigen::Index n, const double* u, double* w, double* s, double* t) {
  Chunk ww[kGroup], ss[kGroup], tt[kGroup];
  for (int g = 0; g < kGroup; ++g) {
    ww[g].setZero();
    ss[g].setZero();
    tt[g].setZero();
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (int g = 0; g < kGroup; ++g) ww[g] += alpha[j] * Eigen::Map<const Chunk>(C + j * ldc + q0 + g * kChunk);
  Eigen::Index i0 = 0;
  for (; i0 + kRows <= n; i0 += kRows) {
    Chunk a[kRows][kGroup];
    for (auto& row : a)
      for (Chunk& x : row) x.setZero();
    for (Eigen::Index j = 0; j < i0 + kRows; ++j) {  // Li(i0 + r, j) = 0 for j > i0 + r
      const double* l = Li + j * n + i0;
      for (int g = 0; g < kGroup; ++g) {
        const Eigen::Map<const Chunk> c(C + j * ldc + q0 + g * kChunk);
        for (Eigen::Index r = 0; r < kRows; ++r) a[r][g] += l[r] * c;
      }
    }
    for (Eigen::Index r = 0; r < kRows; ++r)
      for (int g = 0; g < kGroup; ++g) {
        ss[g] += a[r][g].square();
        tt[g] += u[i0 + r] * a[r][g];
      }
  }
  for (; i0 < n; ++i0) {  // the last n mod kRows rows
    for (int g = 0; g < kGroup; ++g) {
      Chunk a = Chunk::Zero();
      for (Eigen::Index j = 0; j <= i0; ++j) a += Li[j * n + i0] * Eigen::Map<const Chunk>(C + j * ldc + q0 + g * kChunk);
      ss[g] += a.square();
      tt[g] += u[i0] * a;
    }
  }
  for (int g = 0; g < kGroup; ++g) {
    Eigen::Map<Chunk>(w + q0 + g * kChunk) = ww[g];
    Eigen::Map<Chunk>(s + q0 + g * kChunk) = ss[g];
    Eigen::Map<Chunk>(t + q0 + g * kChunk) = tt[g];
  }
}

// q a multiple of kChunk: groups of 3 chunks (6 x 3 partial sums measured 10% faster than
// 6 x 1 at n = 55 and 24 queries, an ARS batch of 20 padded), then single chunks.
void batch_forms(const double* C, Eigen::Index ldc, Eigen::Index q, const double* alpha, const double* Li,
                 Eigen::Index n, const double* u, double* w, double* s, double* t) {
  Eigen::Index q0 = 0;
  for (; q0 + 3 * kChunk <= q; q0 += 3 * kChunk) batch_forms_group<3>(C, ldc, q0, alpha, Li, n, u, w, s, t);
  for (; q0 < q; q0 += kChunk) batch_forms_group<1>(C, ldc, q0, alpha, Li, n, u, w, s, t);
}

}  // namespace

void predict(const KrigingModel& m, const Eigen::MatrixXd& Xq, Eigen::VectorXd& mean, Eigen::VectorXd& variance,
             PredictWorkspace& ws) {
  const Eigen::Index q = Xq.rows(), n = m.n(), d = m.dim();
  const Eigen::Index qp = (q + kChunk - 1) / kChunk * kChunk;  // padded with zero queries
  ws.zq.resize(qp, d);
  ws.zq.topRows(q).noalias() = Xq * m.scale.asDiagonal();
  ws.zq.topRows(q).rowwise() += m.offset;
  ws.zq.bottomRows(qp - q).setZero();
  // r for the whole batch, one row a query point (qp x n): a chunk of squared distances is
  // summed over the dimensions and turned into correlations in registers, then stored once.
  ws.cross.resize(qp, n);
  const bool se = m.options.correlation == Correlation::SquaredExponential;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index q0 = 0; q0 < qp; q0 += kChunk) {
      Chunk acc = (Eigen::Map<const Chunk>(ws.zq.col(0).data() + q0) - m.Z(j, 0)).square();
      for (Eigen::Index k = 1; k < d; ++k) acc += (Eigen::Map<const Chunk>(ws.zq.col(k).data() + q0) - m.Z(j, k)).square();
      double* out = ws.cross.col(j).data() + q0;
      if (se) {
        store8(out, exp_nonpositive(-0.5 * load8(acc.data())));  // eq. 9
      } else {
        const Chunk r = (5.0 * acc).sqrt();  // Matern 5/2
        Chunk e;
        store8(e.data(), exp_nonpositive(-load8(r.data())));
        Eigen::Map<Chunk> result(out);
        result = (1.0 + r + r.square() / 3.0) * e;
      }
    }
  }
  // eq. 10: mean = beta + r' R^-1 (y - beta); eq. 12: s^2 = sigma^2 (1 - r'R^-1 r) with
  // r'R^-1 r = ||L^-1 r||^2
  ws.w.resize(qp);
  ws.s.resize(qp);
  ws.t.resize(qp);
  if (m.u_one.size() != n && ws.zero_u.size() != n) ws.zero_u.setZero(n);  // simple Kriging: t unused
  const double* u = m.u_one.size() == n ? m.u_one.data() : ws.zero_u.data();
  batch_forms(ws.cross.data(), qp, qp, m.alpha.data(), m.L_inv.data(), n, u, ws.w.data(), ws.s.data(), ws.t.data());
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
