#include "engine/io/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace egompc::engine;

TEST(Rng, TheSameSeedGivesTheSameStreamAndAnotherSeedAnother) {
  Rng a(42), b(42), c(43);
  int same_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    same_c += x == c.normal();
    ASSERT_EQ(a.uniform(), b.uniform());
    c.uniform();
  }
  EXPECT_EQ(same_c, 0);
  a.reseed(7);
  b.reseed(7);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(Rng, UniformStaysInTheUnitIntervalWithTheRightMoments) {
  Rng rng(3);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - std::pow(sum / n, 2), 1.0 / 12.0, 0.002);
}

TEST(Rng, NormalSamplesFollowTheStandardNormalLaw) {
  // Ziggurat: moments, the Kolmogorov-Smirnov distance to Phi, and the tail beyond the
  // ziggurat's base strip (|x| > 3.4426), which is drawn by a separate algorithm.
  Rng rng(2026);
  const int n = 400000;
  std::vector<double> x(n);
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  int tail = 0, positive = 0;
  for (int i = 0; i < n; ++i) {
    const double v = rng.normal();
    ASSERT_TRUE(std::isfinite(v));
    x[static_cast<std::size_t>(i)] = v;
    m1 += v;
    m2 += v * v;
    m3 += v * v * v;
    m4 += v * v * v * v;
    tail += std::abs(v) > 3.442619855899;
    positive += v > 0.0;
  }
  EXPECT_NEAR(m1 / n, 0.0, 0.006);  // about 4 standard errors
  EXPECT_NEAR(m2 / n, 1.0, 0.01);
  EXPECT_NEAR(m3 / n, 0.0, 0.03);
  EXPECT_NEAR(m4 / n, 3.0, 0.06);
  EXPECT_NEAR(static_cast<double>(positive) / n, 0.5, 0.004);
  // P(|X| > 3.4426) = 5.76e-4: about 230 of 400000, standard deviation about 15.
  EXPECT_GT(tail, 170);
  EXPECT_LT(tail, 290);
  std::sort(x.begin(), x.end());
  double ks = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = 0.5 * std::erfc(-x[static_cast<std::size_t>(i)] / std::sqrt(2.0));
    ks = std::max({ks, std::abs(phi - static_cast<double>(i) / n), std::abs(phi - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(n));  // the 1% critical value
}

TEST(Rng, FillingABufferDrawsTheSameNormalsAsOneAtATime) {
  // ARS draws a batch's noise with fill_normal; it must be the stream normal() gives, and
  // leave the generator where the same number of normal() calls would.
  Rng a(9), b(9);
  std::vector<double> buf(1000);
  a.fill_normal(buf.data(), buf.size());
  for (const double x : buf) ASSERT_EQ(x, b.normal());
  EXPECT_EQ(a.next_u64(), b.next_u64());
  a.fill_normal(buf.data(), 0);  // nothing drawn
  EXPECT_EQ(a.next_u64(), b.next_u64());
}
