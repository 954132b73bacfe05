// The fixed-order linear algebra (engine/gp/fixed_order.hpp) against Eigen and against an
// extended-precision rebuild: same results to rounding, and a prediction variance at least as
// accurate as a double-precision direct solve when the correlation matrix is nearly singular.
#include "engine/gp/fixed_order.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/gp/kriging.hpp"
#include "engine/io/rng.hpp"

using namespace egompc::engine;

namespace {

double ulps(double a, double b) { return std::abs(a - b) / std::numeric_limits<double>::epsilon() / std::abs(b); }

Eigen::MatrixXd random_spd(long n, Rng& rng) {
  Eigen::MatrixXd B(n, n);
  for (long i = 0; i < B.size(); ++i) B.data()[i] = rng.uniform(-1, 1);
  return B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

TEST(FixedOrder, LogIsWithinTwoUlpOfTheLibraryLog) {
  Rng rng(3);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = std::exp(rng.uniform(-740, 709));
    worst = std::max(worst, ulps(fixed::log_positive(x), std::log(x)));
  }
  for (double x : {0.5, 0.70710678118654752, 0.7071067811865476, 1.0 + 1e-15, 2.0, 1e-310, 4.9e-324, 1.7e308})
    worst = std::max(worst, std::log(x) == 0 ? 0 : ulps(fixed::log_positive(x), std::log(x)));
  EXPECT_EQ(fixed::log_positive(1.0), 0.0);
  EXPECT_LE(worst, 2.0);
}

TEST(FixedOrder, EightLaneLogGivesTheScalarLogsBits) {
  Rng rng(8);
  std::vector<double> xs = {0.5, 0.70710678118654752, 0.7071067811865476, 1.0, 1.0 + 1e-15, 2.0, 1e-310, 4.9e-324,
                            2.2250738585072014e-308, 1.7e308};
  for (int i = 0; i < 40000; ++i) xs.push_back(std::exp(rng.uniform(-740, 709)));
  while (xs.size() % 8 != 0) xs.push_back(3.0);
  long differ = 0;
  for (std::size_t i = 0; i < xs.size(); i += 8) {
    const Vec8d v = fixed::log_positive8(load8(xs.data() + i));
    for (int l = 0; l < 8; ++l) differ += v[l] != fixed::log_positive(xs[i + static_cast<std::size_t>(l)]);
  }
  EXPECT_EQ(differ, 0) << "of " << xs.size();
}

TEST(FixedOrder, ExpOfAnySignIsWithinTwoUlp) {
  for (double x : {-700.0, -20.0, -1.0, -1e-9, 0.0, 1e-9, 0.7, 3.9, 20.0, 700.0})
    EXPECT_LE(ulps(fixed::exp_any(x), std::exp(x)), 2.0) << x;
}

TEST(FixedOrder, CholeskySolvesAndInverseAgreeWithEigen) {
  Rng rng(8);
  for (long n : {1L, 2L, 7L, 33L}) {
    const Eigen::MatrixXd A = random_spd(n, rng);
    Eigen::MatrixXd L(n, n), T(n, n), Rinv = Eigen::MatrixXd::Zero(n, n);
    ASSERT_TRUE(fixed::cholesky(A.data(), n, 0.0, 1e-12, L.data()));
    const Eigen::MatrixXd Le = A.llt().matrixL();
    EXPECT_LT((L - Le).norm(), 1e-12 * Le.norm()) << n;
    EXPECT_TRUE(L.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0.0));
    Eigen::VectorXd b(n);
    for (long i = 0; i < n; ++i) b[i] = rng.uniform(-1, 1);
    Eigen::VectorXd x = b;
    fixed::forward_solve(L.data(), n, x.data());
    EXPECT_LT((Le * x - b).norm(), 1e-12 * (1 + b.norm())) << n;
    x = b;
    fixed::backward_solve_transposed(L.data(), n, x.data());
    EXPECT_LT((Le.transpose() * x - b).norm(), 1e-12 * (1 + b.norm())) << n;
    fixed::inverse_from_cholesky(L.data(), n, T.data(), Rinv.data());
    const Eigen::MatrixXd Linv = Le.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
    EXPECT_LT((T - Linv.transpose()).norm(), 1e-12 * Linv.norm()) << n;
    const Eigen::MatrixXd full = Rinv.selfadjointView<Eigen::Lower>();
    EXPECT_LT((full * A - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-10) << n;
    // The gradient's weighted sums against the plain double loop.
    Eigen::MatrixXd Z(n, 3), acc(8, 3);
    for (long i = 0; i < Z.size(); ++i) Z.data()[i] = rng.uniform(-1, 1);
    Eigen::Vector3d sums, expected = Eigen::Vector3d::Zero();
    fixed::weighted_sqdist_sums(full.data(), Z.data(), n, 3, acc.data(), sums.data());
    for (long c = 0; c < 3; ++c)
      for (long i = 0; i < n; ++i)
        for (long j = 0; j < n; ++j) expected[c] += 0.5 * full(i, j) * (Z(i, c) - Z(j, c)) * (Z(i, c) - Z(j, c));
    EXPECT_LT((sums - expected).norm(), 1e-10 * (1 + expected.norm())) << n;
  }
}

// The AVX-512 copy's Cholesky factor and inverse (several chunks side by side, the last chunk
// ending at n) give the same bits as the one-chunk forms, at every size around the chunk
// boundaries, here compiled for whatever this test binary targets.
TEST(FixedOrder, WideCholeskyAndInverseGiveTheNarrowOnesBits) {
  Rng rng(12);
  for (long n : {1L, 2L, 5L, 7L, 8L, 9L, 15L, 16L, 17L, 23L, 24L, 31L, 32L, 33L, 40L, 47L, 55L, 64L, 75L, 80L, 97L}) {
    const Eigen::MatrixXd A = random_spd(n, rng);
    std::vector<double> L1(n * n, 7.0), L2(n * n, -7.0), T1(n * n), T2(n * n), R1(n * n, 0.0), R2(n * n, 0.0);
    ASSERT_TRUE(fixed::cholesky_narrow(A.data(), n, 1e-9, 1e-12, L1.data())) << n;
    ASSERT_TRUE(fixed::cholesky_wide(A.data(), n, 1e-9, 1e-12, L2.data())) << n;
    EXPECT_EQ(std::memcmp(L1.data(), L2.data(), sizeof(double) * static_cast<std::size_t>(n * n)), 0) << "L, n = " << n;
    fixed::inverse_from_cholesky_narrow(L1.data(), n, T1.data(), R1.data());
    fixed::inverse_from_cholesky_wide(L1.data(), n, T2.data(), R2.data());
    EXPECT_EQ(std::memcmp(T1.data(), T2.data(), sizeof(double) * static_cast<std::size_t>(n * n)), 0) << "T, n = " << n;
    EXPECT_EQ(std::memcmp(R1.data(), R2.data(), sizeof(double) * static_cast<std::size_t>(n * n)), 0) << "R^-1, n = " << n;
    // and refuse the same pivots
    EXPECT_EQ(fixed::cholesky_narrow(A.data(), n, 0.0, 0.9, L1.data()), fixed::cholesky_wide(A.data(), n, 0.0, 0.9, L2.data()));
  }
}

TEST(FixedOrder, CholeskyRefusesAPivotAtOrBelowTheFloor) {
  const long n = 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Ones(n, n);  // rank 1
  Eigen::MatrixXd L(n, n);
  EXPECT_FALSE(fixed::cholesky(A.data(), n, 0.0, 1e-14, L.data()));
  EXPECT_TRUE(fixed::cholesky(A.data(), n, 1e-3, 1e-4, L.data()));
  EXPECT_FALSE(fixed::cholesky(A.data(), n, 1e-3, 2e-3, L.data()));  // the floor is above the added 1e-3
}

TEST(FixedOrder, SumsRunInIndexOrder) {
  // 1 + 1e-16 + ... rounds each addition: the sequential order gives exactly 1, pairwise would not.
  std::vector<double> x(9, 1e-16);
  x[0] = 1.0;
  EXPECT_EQ(fixed::sum(x.data(), 9), 1.0);
  std::vector<double> ones(9, 1.0);
  EXPECT_EQ(fixed::dot(x.data(), ones.data(), 9), 1.0);
}

// The prediction variance of a nearly singular model (paper mode, one input: the design and a
// tight cluster of EI points near the optimum) against a rebuild in long double: its error is
// within twice that of a double-precision direct solve r'(LL')^-1 r, and small in absolute terms.
TEST(FixedOrder, VarianceIsAsAccurateAsADirectSolveWhenRIsNearlySingular) {
  std::vector<double> xs;
  for (int i = 0; i < 10; ++i) xs.push_back(-0.95 + 0.2 * i);
  for (int i = 0; i < 10; ++i) xs.push_back(0.3 + 1e-3 * i);
  const long n = static_cast<long>(xs.size());
  Eigen::MatrixXd X(n, 1);
  Eigen::VectorXd y(n);
  for (long i = 0; i < n; ++i) {
    X(i, 0) = xs[static_cast<std::size_t>(i)];
    y[i] = std::sin(4 * X(i, 0)) + X(i, 0) * X(i, 0);
  }
  const Box box{Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  KrigingOptions o;  // fixed length-scale 1 on [-1, 1]: the paper's model
  const KrigingModel m = fit_kriging(X, y, box, o);
  ASSERT_GT(m.jitter, 0.0);
  const long q = 201;
  Eigen::MatrixXd Xq(q, 1);
  for (long i = 0; i < q; ++i) Xq(i, 0) = -1.0 + 2.0 * static_cast<double>(i) / (q - 1);
  Eigen::VectorXd mean, var;
  predict(m, Xq, mean, var);
  // Reference in long double, with the model's own jitter.
  using LD = long double;
  using MatL = Eigen::Matrix<LD, Eigen::Dynamic, Eigen::Dynamic>;
  using VecL = Eigen::Matrix<LD, Eigen::Dynamic, 1>;
  auto corr = [](LD a, LD b) { return std::exp(-0.5L * (a - b) * (a - b)); };  // scaled units = the inputs here
  MatL R(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j) R(i, j) = corr(X(i, 0), X(j, 0)) + (i == j ? LD(m.nugget + m.jitter) : 0.0L);
  const Eigen::LLT<MatL> llt(R);
  const Eigen::LLT<Eigen::MatrixXd> llt_double(R.cast<double>());
  // What an explicit inverse gives, for the record (egompc 0.2 predicted with ||L^-1 r||^2).
  const Eigen::MatrixXd Linv = m.L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  double err_ours = 0, err_direct = 0, err_inverse = 0, lo = 1e300, hi = -1e300;
  for (long k = 0; k < q; ++k) {
    VecL r(n);
    for (long i = 0; i < n; ++i) r[i] = corr(Xq(k, 0), X(i, 0));
    const double sd_ref = std::sqrt(static_cast<double>(std::max(0.0L, 1.0L - r.dot(llt.solve(r)))));
    const Eigen::VectorXd rd = r.cast<double>();
    const double sd_direct = std::sqrt(std::max(0.0, 1.0 - rd.dot(llt_double.solve(rd))));
    const double sd_ours = std::sqrt(var[k] / m.process_variance());
    const double sd_inverse = std::sqrt(std::max(0.0, 1.0 - (Linv * rd).squaredNorm()));
    err_inverse = std::max(err_inverse, std::abs(sd_inverse - sd_ref));
    err_ours = std::max(err_ours, std::abs(sd_ours - sd_ref));
    err_direct = std::max(err_direct, std::abs(sd_direct - sd_ref));
    lo = std::min(lo, sd_ref);
    hi = std::max(hi, sd_ref);
  }
  const double range = hi - lo;
  ASSERT_GT(range, 0.0);
  std::printf("sd error / range: ours %.3g, direct solve %.3g, explicit inverse %.3g (range %.3g)\n",
              err_ours / range, err_direct / range, err_inverse / range, range);
  RecordProperty("sd_error_over_range", std::to_string(err_ours / range));
  RecordProperty("direct_solve_error_over_range", std::to_string(err_direct / range));
  EXPECT_LE(err_ours, 2.0 * err_direct + 1e-12) << err_ours / range << " vs " << err_direct / range;
  EXPECT_LT(err_ours / range, 1e-4);
}
