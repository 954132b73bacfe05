#include "engine/opt/bounded_bfgs.hpp"

#include <cmath>
#include <limits>

#include "engine/gp/fixed_order.hpp"

namespace egompc::engine {

namespace {
// Products and norms in a fixed order (engine/gp/fixed_order.hpp), so that a fit takes the same
// path on every CPU and build: Eigen's sum in packets whose width follows the instruction set.
double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return fixed::dot(a.data(), b.data(), a.size()); }
double norm(const Eigen::VectorXd& a) { return std::sqrt(dot(a, a)); }
// H v, column by column (each output sums over ascending j).
Eigen::VectorXd times(const Eigen::MatrixXd& H, const Eigen::VectorXd& v) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(H.rows());
  for (Eigen::Index j = 0; j < H.cols(); ++j)
    for (Eigen::Index i = 0; i < H.rows(); ++i) out[i] += H(i, j) * v[j];
  return out;
}

// Which coordinates are free: not at a bound with the gradient pushing outward.
Eigen::ArrayXd free_mask(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi) {
  Eigen::ArrayXd m = Eigen::ArrayXd::Ones(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if ((x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0)) m[i] = 0.0;
  }
  return m;
}
}  // namespace

BfgsResult minimize_bounded_bfgs(const ValueAndGradient& fg, const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                                 const Eigen::VectorXd& hi, const BfgsOptions& options) {
  const Eigen::Index d = x0.size();
  BfgsResult res;
  res.x = x0.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd g(d), g_new(d);
  res.f = fg(res.x, g);
  res.evaluations = 1;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(d, d);
  bool h_is_identity = true;

  while (res.evaluations < options.max_evaluations) {
    const Eigen::ArrayXd mask = free_mask(res.x, g, lo, hi);
    const Eigen::VectorXd pg = (g.array() * mask).matrix();
    if (pg.lpNorm<Eigen::Infinity>() < options.gradient_tolerance) {
      res.converged = true;
      break;
    }
    // Quasi-Newton direction on the free variables; steepest descent if it is not downhill.
    Eigen::VectorXd p = -times(H, pg);
    p = (p.array() * mask).matrix();
    if (dot(p, pg) >= 0.0) {
      p = -pg;
      H.setIdentity();
      h_is_identity = true;
    }
    // Armijo backtracking along the projected path x(t) = clamp(x + t p).
    double t = 1.0;
    bool accepted = false;
    Eigen::VectorXd x_new;
    double f_new = 0.0;
    while (res.evaluations < options.max_evaluations) {
      x_new = (res.x + t * p).cwiseMax(lo).cwiseMin(hi);
      f_new = fg(x_new, g_new);
      ++res.evaluations;
      if (std::isfinite(f_new) && f_new <= res.f + 1e-4 * dot(g, x_new - res.x)) {
        accepted = true;
        break;
      }
      t *= 0.5;
      if (t < 1e-10) break;
    }
    if (!accepted) {
      if (h_is_identity) break;  // steepest descent failed too: as good as it gets
      H.setIdentity();
      h_is_identity = true;
      continue;
    }
    const Eigen::VectorXd s = x_new - res.x;
    const Eigen::VectorXd yv = g_new - g;
    const double improvement = res.f - f_new;
    res.x = x_new;
    g = g_new;
    const double f_old = res.f;
    res.f = f_new;
    if (improvement <= options.relative_tolerance * (1.0 + std::abs(f_old))) {
      res.converged = true;
      break;
    }
    const double sy = dot(s, yv);
    if (sy > 1e-12 * norm(s) * norm(yv)) {
      // BFGS update of the inverse Hessian.
      const double rho = 1.0 / sy;
      const Eigen::VectorXd Hy = times(H, yv);
      const double c = (sy + dot(yv, Hy)) * rho * rho;
      for (Eigen::Index j = 0; j < d; ++j)
        for (Eigen::Index i = 0; i < d; ++i) H(i, j) += c * (s[i] * s[j]) - rho * (Hy[i] * s[j] + s[i] * Hy[j]);
      h_is_identity = false;
    }
  }
  return res;
}

}  // namespace egompc::engine
