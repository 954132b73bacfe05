#include "engine/gp/expected_improvement.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/rng.hpp"

using namespace egompc::engine;

TEST(ExpectedImprovement, ClosedFormEqualsMonteCarlo) {
  Rng rng(17);
  const int samples = 400000;
  struct Case {
    double mean, sd, y_min;
  };
  for (const Case c : {Case{1.0, 0.5, 1.2}, Case{3.0, 2.0, 1.0}, Case{-1.0, 0.1, -1.05}, Case{10.0, 4.0, 10.0}}) {
    double sum = 0.0, sum2 = 0.0;
    for (int s = 0; s < samples; ++s) {
      const double imp = std::max(c.y_min - (c.mean + c.sd * rng.normal()), 0.0);
      sum += imp;
      sum2 += imp * imp;
    }
    const double mc = sum / samples;
    const double se = std::sqrt((sum2 / samples - mc * mc) / samples);
    Eigen::ArrayXd m(1), s(1);
    m << c.mean;
    s << c.sd;
    const double ei = expected_improvement(m, s, c.y_min)[0];
    EXPECT_NEAR(ei, mc, 4.0 * se + 1e-12) << "mean " << c.mean << " sd " << c.sd;
  }
}

TEST(ExpectedImprovement, ZeroVarianceLimitIsThePlainImprovement) {
  Eigen::ArrayXd m(3), s = Eigen::ArrayXd::Zero(3);
  m << 1.0, 2.0, 3.0;
  const Eigen::ArrayXd ei = expected_improvement(m, s, 2.5);
  EXPECT_DOUBLE_EQ(ei[0], 1.5);
  EXPECT_DOUBLE_EQ(ei[1], 0.5);
  EXPECT_DOUBLE_EQ(ei[2], 0.0);
  // ... and the closed form tends to it as the variance vanishes.
  Eigen::ArrayXd tiny = Eigen::ArrayXd::Constant(3, 1e-9);
  EXPECT_NEAR(expected_improvement(m, tiny, 2.5)[0], 1.5, 1e-9);
  EXPECT_NEAR(expected_improvement(m, tiny, 2.5)[2], 0.0, 1e-12);
  const Eigen::ArrayXd lei = log_expected_improvement(m, s, 2.5);
  EXPECT_DOUBLE_EQ(lei[0], std::log(1.5));
  EXPECT_EQ(lei[2], -std::numeric_limits<double>::infinity());
}

TEST(ExpectedImprovement, StrictlyDecreasingInThePredictedMean) {
  Eigen::ArrayXd m = Eigen::ArrayXd::LinSpaced(200, -5.0, 15.0);
  const Eigen::ArrayXd s = Eigen::ArrayXd::Constant(200, 1.3);
  const Eigen::ArrayXd ei = expected_improvement(m, s, 2.0);
  const Eigen::ArrayXd lei = log_expected_improvement(m, s, 2.0);
  for (int i = 1; i < 200; ++i) {
    EXPECT_LT(ei[i], ei[i - 1]) << i;
    EXPECT_LT(lei[i], lei[i - 1]) << i;
  }
}

TEST(ExpectedImprovement, LogEiMatchesLogOfEiAndStaysFiniteInTheFarTail) {
  // Where h(w) is representable, log_ei_h equals log(h) on both sides of the w = -5 switch.
  for (double w = -30.0; w <= 5.0; w += 0.25) EXPECT_NEAR(log_ei_h(w), std::log(ei_h(w)), 1e-9 * (1 + std::abs(std::log(ei_h(w))))) << w;
  // Far out, h underflows to 0 but its log keeps the order: log h ~ -w^2/2 - 2 log|w|.
  EXPECT_EQ(ei_h(-40.0), 0.0);
  EXPECT_TRUE(std::isfinite(log_ei_h(-40.0)));
  EXPECT_LT(log_ei_h(-41.0), log_ei_h(-40.0));
  const double w = -1e3;
  EXPECT_NEAR(log_ei_h(w), -0.5 * w * w - std::log(std::sqrt(2 * M_PI)) - 2.0 * std::log(-w), 1e-5);
}

TEST(ExpectedImprovement, IsNeverNegativeWhereItsTermsCancel) {
  // Between w = -38 and -39 the two terms of h(w) = w Phi(w) + phi(w) are denormal and cancel to a
  // tiny negative number (measured: from w = -38.29 on); EI clamps it to 0, and no cell of a
  // slice, no Python array and no CSV holds a negative EI.
  bool h_negative = false;
  Eigen::ArrayXd m(4001), s = Eigen::ArrayXd::Ones(4001);
  for (int i = 0; i <= 4000; ++i) {
    const double w = -38.0 - 2.0 * i / 4000.0;
    h_negative |= ei_h(w) < 0.0;
    m[i] = -w;  // y_min 0: imp / sd = w
  }
  const Eigen::ArrayXd ei = expected_improvement(m, s, 0.0);
  EXPECT_GE(ei.minCoeff(), 0.0);
  for (int i = 0; i <= 4000; ++i) EXPECT_EQ(ei[i], std::max(0.0, ei_h(-m[i]))) << i;
  EXPECT_TRUE(h_negative) << "h(w) < 0 somewhere on [-40, -38] (from w = -38.29 on: the engine's own normal_cdf, the same on every CPU)";
}
