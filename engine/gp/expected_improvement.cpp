#include "engine/gp/expected_improvement.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/gp/fixed_order.hpp"
#include "engine/gp/kernels.hpp"

namespace egompc::engine {

namespace {
constexpr double kInvSqrt2Pi = 0.3989422804014327;  // 1 / sqrt(2 pi)
constexpr double kLogSqrt2Pi = 0.9189385332046728;  // log sqrt(2 pi)

double normal_pdf(double w) { return kInvSqrt2Pi * std::exp(-0.5 * w * w); }
double normal_cdf(double w) { return 0.5 * std::erfc(-w / std::numbers::sqrt2); }
}  // namespace

double ei_h(double w) { return w * normal_cdf(w) + normal_pdf(w); }

double log_ei_h(double w) { return log_ei_h(w, 1.0); }

double log_ei_h(double w, double scale) {
  if (w > -5.0) return std::log(scale * ei_h(w));  // no cancellation worth the name here
  // For w = -x, x >= 5: h = phi(x) (1 - x M(x)), M(x) = Phi(-x)/phi(x) the Mills ratio.
  // With M(x) = 1/(x + c), c = 1/(x + 2/(x + 3/(x + ...))), 1 - x M = c / (x + c): no cancellation.
  const double x = -w;
  // Backward evaluation of the continued fraction. Depth for 1e-14 relative accuracy in log h,
  // measured against depth 400: 20 terms at x = 5, 10 at x = 10, 6 at x = 20; 8 + 400/x^2 covers it.
  const int depth = 8 + static_cast<int>(400.0 / (x * x));
  double c = 0.0;
  for (int k = depth; k >= 2; --k) c = k / (x + c);
  c = 1.0 / (x + c);
  // Our log, as the batched kernel (kernels_impl.inc) uses, so the two agree to the bit here.
  const double arg = scale * c / (x + c);
  return -0.5 * x * x - kLogSqrt2Pi + (arg > 0.0 ? fixed::log_positive(arg) : -std::numeric_limits<double>::infinity());
}

Eigen::ArrayXd expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min) {
  Eigen::ArrayXd ei(mean.size());
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    const double imp = y_min - mean[i];
    if (!(sd[i] > 0.0)) {
      ei[i] = std::max(imp, 0.0);  // zero-variance limit
    } else {
      // eq. 13-14; at very negative z the terms of h cancel to a tiny negative number, and EI
      // is never negative (grids, Python and CSV read this).
      ei[i] = std::max(0.0, sd[i] * ei_h(imp / sd[i]));
    }
  }
  return ei;
}

void log_expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min, Eigen::ArrayXd& out) {
  // Eight candidates at a time in the kernel copy for this CPU (kernels.hpp), with our exp and
  // our log (fixed_order.hpp), so that the value of a candidate depends neither on the CPU nor
  // on its place in the batch.
  out.resize(mean.size());
  kernels::active().log_ei(mean.data(), sd.data(), mean.size(), y_min, out.data());
}

Eigen::ArrayXd log_expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min) {
  Eigen::ArrayXd out;
  log_expected_improvement(mean, sd, y_min, out);
  return out;
}

Eigen::ArrayXd ExpectedImprovement::operator()(const Eigen::MatrixXd& Xq) {
  predict(model_, Xq, mean_, var_, ws_);
  return expected_improvement(mean_.array(), var_.array().sqrt(), y_min_);
}

Eigen::ArrayXd ExpectedImprovement::log_ei(const Eigen::MatrixXd& Xq) {
  Eigen::ArrayXd out;
  log_ei(Xq, out);
  return out;
}

void ExpectedImprovement::log_ei(const Eigen::MatrixXd& Xq, Eigen::ArrayXd& out) {
  predict(model_, Xq, mean_, var_, ws_);
  sd_ = var_.array().sqrt();
  log_expected_improvement(mean_.array(), sd_, y_min_, out);
}

}  // namespace egompc::engine
