#include "engine/gp/latin_hypercube.hpp"

#include <limits>
#include <numeric>
#include <vector>

#include "engine/io/error.hpp"

namespace egompc::engine {

Eigen::MatrixXd latin_hypercube(int n, const Box& box, Rng& rng) {
  box.validate("latin_hypercube.box");
  if (n < 1) throw InputError("latin_hypercube.n", "must be >= 1, got " + std::to_string(n));
  const int d = box.dim();
  Eigen::MatrixXd X(n, d);
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int j = 0; j < d; ++j) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(perm[static_cast<std::size_t>(i)], perm[rng.below(static_cast<std::uint64_t>(i) + 1)]);
    const double w = box.hi[j] - box.lo[j];
    for (int i = 0; i < n; ++i) {
      const double t = (perm[static_cast<std::size_t>(i)] + rng.uniform()) / n;
      X(i, j) = std::min(box.lo[j] + w * t, box.hi[j]);
    }
  }
  return X;
}

double min_pairwise_distance(const Eigen::MatrixXd& X, const Box& box) {
  const Eigen::MatrixXd S = box.to_scaled(X);
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    for (Eigen::Index k = i + 1; k < S.rows(); ++k) best = std::min(best, (S.row(i) - S.row(k)).squaredNorm());
  return std::sqrt(best);
}

Eigen::MatrixXd maximin_latin_hypercube(int n, const Box& box, int candidates, Rng& rng) {
  if (candidates < 1) throw InputError("latin_hypercube.candidates", "must be >= 1, got " + std::to_string(candidates));
  Eigen::MatrixXd best = latin_hypercube(n, box, rng);
  double best_d = min_pairwise_distance(best, box);
  for (int c = 1; c < candidates; ++c) {
    Eigen::MatrixXd X = latin_hypercube(n, box, rng);
    const double dmin = min_pairwise_distance(X, box);
    if (dmin > best_d) {
      best_d = dmin;
      best = std::move(X);
    }
  }
  return best;
}

}  // namespace egompc::engine
