#include "engine/opt/adaptive_random_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "engine/io/error.hpp"
#include "engine/opt/test_problems.hpp"

using namespace egompc::engine;

namespace {
BatchObjective batched(const Objective& f) {
  return [f](const Eigen::MatrixXd& X, Eigen::ArrayXd& out) {
    out.resize(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) out[i] = f(X.row(i).transpose());
  };
}
}  // namespace

TEST(AdaptiveRandomSearch, FindsTheShiftedSphereMinimumInTwoToFiveDimensions) {
  for (int d = 2; d <= 5; ++d) {
    const TestProblem p = shifted_sphere_problem(d);
    ArsOptions o;
    o.evaluations = 2000;
    Rng rng(d);
    const ArsResult r = adaptive_random_search(batched(p.f), p.box, Eigen::MatrixXd(0, d), o, rng);
    EXPECT_EQ(r.evaluations, 2000);
    EXPECT_LT(r.f, 1e-3) << "d = " << d;
  }
}

TEST(AdaptiveRandomSearch, FindsTheRosenbrockMinimumInTwoToFiveDimensions) {
  for (int d = 2; d <= 5; ++d) {
    const TestProblem p = rosenbrock_problem(d);
    // A curved narrow valley (and, from d = 4, a local minimum near x_1 = -1, where f is about
    // 3.7): isotropic random steps need a budget that grows with d. Along the valley f is flat,
    // so a single seed can stop 0.3 from the minimum with f < 0.1: the test takes medians over
    // 9 seeds, and asks every seed to have left the local minimum.
    ArsOptions o;
    o.evaluations = 50000 * d;
    std::vector<double> f, err;
    for (int s = 0; s < 9; ++s) {
      Rng rng(100 + d + 1000 * s);
      const ArsResult r = adaptive_random_search(batched(p.f), p.box, Eigen::MatrixXd(0, d), o, rng);
      EXPECT_LT(r.f, 0.1) << "d = " << d << ", seed " << s;
      f.push_back(r.f);
      err.push_back((r.x.array() - 1.0).abs().maxCoeff());
    }
    std::nth_element(f.begin(), f.begin() + 4, f.end());
    std::nth_element(err.begin(), err.begin() + 4, err.end());
    EXPECT_LT(f[4], 0.02) << "median best value, d = " << d;
    EXPECT_LT(err[4], 0.25) << "median distance to the minimum, d = " << d;
  }
}

TEST(AdaptiveRandomSearch, NeverLeavesTheBoxAndSpendsExactlyItsBudget) {
  Eigen::VectorXd lo(3), hi(3);
  lo << -1.0, 2.0, 0.0;
  hi << 1.0, 2.5, 100.0;
  const Box box(lo, hi);
  int seen = 0;
  bool outside = false;
  // The minimum sits outside the box, so the walk presses against the bounds.
  const BatchObjective f = [&](const Eigen::MatrixXd& X, Eigen::ArrayXd& out) {
    out.resize(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      outside |= !box.contains(X.row(i).transpose());
      out[i] = (X.row(i).transpose() - Eigen::Vector3d(5.0, -3.0, 200.0)).squaredNorm();
    }
    seen += static_cast<int>(X.rows());
  };
  ArsOptions o;
  o.evaluations = 777;
  Rng rng(4);
  const ArsResult r = adaptive_random_search(f, box, Eigen::MatrixXd(0, 3), o, rng);
  EXPECT_FALSE(outside);
  EXPECT_EQ(seen, 777);
  EXPECT_EQ(r.evaluations, 777);
  EXPECT_TRUE(box.contains(r.x));
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.x[1], 2.0, 1e-3);
}

TEST(AdaptiveRandomSearch, SameSeedSameResult) {
  const TestProblem p = rosenbrock_problem(3);
  ArsOptions o;
  Rng a(5), b(5);
  const ArsResult ra = adaptive_random_search(batched(p.f), p.box, Eigen::MatrixXd(0, 3), o, a);
  const ArsResult rb = adaptive_random_search(batched(p.f), p.box, Eigen::MatrixXd(0, 3), o, b);
  EXPECT_TRUE(ra.x == rb.x);
  EXPECT_EQ(ra.f, rb.f);
}

TEST(AdaptiveRandomSearch, RejectsNegativeBudgets) {
  const TestProblem p = shifted_sphere_problem(2);
  Rng rng(1);
  for (auto set : {+[](ArsOptions& o) { o.evaluations = -5; }, +[](ArsOptions& o) { o.batch = 0; },
                   +[](ArsOptions& o) { o.selection_trials = 0; }}) {
    ArsOptions o;
    set(o);
    EXPECT_THROW(adaptive_random_search(batched(p.f), p.box, Eigen::MatrixXd(0, 2), o, rng), InputError);
  }
}
