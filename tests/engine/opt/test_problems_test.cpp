// The test problems of bench ego, and the stored reference minima their gaps are measured
// against: every UAV problem of d = 1..20 (one input) and d = 2..20 (two inputs) has one, and a
// cheaper run of the procedure, from seeds the table was not made with, reaches it and does not
// beat it.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/opt/test_problems.hpp"

using namespace egompc::engine;


TEST(TestProblems, EveryUavProblemHasAStoredMinimumThatASearchReachesButDoesNotBeat) {
  for (int d = 1; d <= kMaxUavDim; ++d) EXPECT_TRUE(std::isfinite(uav_problem(d).minimum)) << "uav" << d;
  for (int d = 2; d <= kMaxUavDim; d += 2) EXPECT_TRUE(std::isfinite(uav2_problem(d).minimum)) << "uav2-" << d;
  EXPECT_TRUE(std::isnan(uav_reference_minimum(2, 3))) << "two inputs: d is even";
  for (const TestProblem& p : {uav_problem(1), uav_problem(9), uav_problem(20), uav2_problem(2), uav2_problem(14)}) {
    for (std::uint64_t seed : {11u, 12u}) {  // seeds the stored table was not made with
      const double found = search_minimum(p, 20000, seed);
      EXPECT_GE(found, p.minimum - 1e-6 * std::abs(p.minimum)) << p.name << ": a search found below the reference minimum";
      EXPECT_LE(found, p.minimum + 1e-5 * std::abs(p.minimum)) << p.name << ": the stored minimum is not reached";
    }
  }
}

TEST(TestProblems, UavProblemsHaveTheirDimensionsBoxesAndNames) {
  const TestProblem one = uav_problem(15), two = uav2_problem(14);
  EXPECT_EQ(one.name, "uav15");
  EXPECT_EQ(one.box.dim(), 15);
  EXPECT_EQ(two.name, "uav2-14");
  ASSERT_EQ(two.box.dim(), 14);
  EXPECT_EQ(two.box.lo[0], -1.0);  // turn rate, then speed, step by step
  EXPECT_EQ(two.box.hi[1], 3.0);
  EXPECT_EQ(two.box.lo[13], 1.0);
  EXPECT_THROW(uav_problem(21), std::invalid_argument);
  EXPECT_THROW(uav2_problem(7), std::invalid_argument);
  // d = 1..7 keep the minima found before the table was generated to 20 (the foundation's).
  EXPECT_DOUBLE_EQ(uav_problem(1).minimum, 590.697606);
  EXPECT_DOUBLE_EQ(uav_problem(7).minimum, 3001.060519);
}
