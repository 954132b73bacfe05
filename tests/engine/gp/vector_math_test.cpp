#include "engine/gp/vector_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace egompc::engine;

TEST(VectorMath, ExpOfNonPositiveArgumentsIsWithinTwoUlpOfStdExp) {
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (int i = 0; i <= 2000000; i += 8) {
    Vec8d x;
    for (int k = 0; k < 8; ++k) x[k] = -708.0 * std::min(i + k, 2000000) / 2000000.0;
    const Vec8d y = exp_nonpositive(x);
    for (int k = 0; k < 8; ++k) {
      const double r = std::exp(x[k]);
      worst = std::max(worst, std::abs(y[k] - r) / r);
    }
  }
  EXPECT_LT(worst, 2.0 * eps) << "max relative error " << worst / eps << " ulp";
}

TEST(VectorMath, ExpIsExactAtZeroAndPowersOfTwoAndFlooredFarOut) {
  const double xs[8] = {0.0, -0.0, -std::log(2.0), -10.0 * std::log(2.0), -1e-300, -708.0, -750.0, -1e6};
  const Vec8d x = load8(xs);
  const Vec8d y = exp_nonpositive(x);
  EXPECT_EQ(y[0], 1.0);
  EXPECT_EQ(y[1], 1.0);
  EXPECT_NEAR(y[2], 0.5, 1e-16);
  EXPECT_NEAR(y[3], 1.0 / 1024.0, 1e-18);
  EXPECT_EQ(y[4], 1.0);
  EXPECT_NEAR(y[5], std::exp(-708.0), 2e-16 * std::exp(-708.0));
  // below -708 the result stays at exp(-708), a normal number, not a denormal or garbage
  EXPECT_EQ(y[6], y[5]);
  EXPECT_EQ(y[7], y[5]);
}
