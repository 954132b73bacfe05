#include "engine/gp/latin_hypercube.hpp"

#include <gtest/gtest.h>

#include <set>

#include "engine/io/error.hpp"

using namespace egompc::engine;

TEST(LatinHypercube, OnePointPerStratumInEveryDimension) {
  Rng rng(1);
  Eigen::VectorXd lo(3), hi(3);
  lo << -1.0, 0.0, 100.0;
  hi << 1.0, 0.1, 300.0;
  const Box box(lo, hi);
  for (int n : {1, 2, 7, 50}) {
    const Eigen::MatrixXd X = latin_hypercube(n, box, rng);
    ASSERT_EQ(X.rows(), n);
    for (int j = 0; j < 3; ++j) {
      std::set<int> strata;
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(X(i, j), lo[j]);
        ASSERT_LE(X(i, j), hi[j]);
        strata.insert(std::min(n - 1, static_cast<int>((X(i, j) - lo[j]) / (hi[j] - lo[j]) * n)));
      }
      EXPECT_EQ(static_cast<int>(strata.size()), n) << "dimension " << j << ", n = " << n;
    }
  }
}

TEST(LatinHypercube, ReproducibleFromASeedAndDifferentAcrossSeeds) {
  const Box box = Box::cube(4, 0.0, 1.0);
  Rng a(42), b(42), c(43);
  const Eigen::MatrixXd A = latin_hypercube(20, box, a);
  EXPECT_TRUE(A == latin_hypercube(20, box, b));
  EXPECT_FALSE(A == latin_hypercube(20, box, c));
}

TEST(LatinHypercube, MaximinSpreadsPointsAtLeastAsWellAsOneDraw) {
  const Box box = Box::cube(2, 0.0, 1.0);
  double plain = 0.0, best = 0.0;
  for (int s = 0; s < 20; ++s) {
    Rng r1(s), r2(s);
    plain += min_pairwise_distance(latin_hypercube(12, box, r1), box);
    // maximin's first candidate is the same draw, so it can only be as good or better
    const double m = min_pairwise_distance(maximin_latin_hypercube(12, box, 30, r2), box);
    Rng r3(s);
    EXPECT_GE(m, min_pairwise_distance(latin_hypercube(12, box, r3), box));
    best += m;
  }
  EXPECT_GT(best, 1.3 * plain);
}

TEST(LatinHypercube, RejectsBadInput) {
  Rng rng(1);
  EXPECT_THROW(latin_hypercube(0, Box::cube(2, 0.0, 1.0), rng), InputError);
  EXPECT_THROW(latin_hypercube(5, Box::cube(2, 1.0, 0.0), rng), InputError);
  EXPECT_THROW(latin_hypercube(5, Box(Eigen::VectorXd(0), Eigen::VectorXd(0)), rng), InputError);
}
