#include "engine/mpc/cost.hpp"

#include <gtest/gtest.h>

#include "engine/opt/test_problems.hpp"

using namespace egompc::engine;

namespace {
StateVector start_state() {
  StateVector x(3);
  x << 2.0, 3.0, 1.0;
  return x;
}
}  // namespace

TEST(HorizonCost, MatchesEquation16ByHand) {
  // h = 2 with u = 0: straight flight, so p(k) = p0 + 2.5 k delta [cos 1, sin 1].
  const Unicycle car(2.5);
  const std::vector<Zone> none;
  HorizonSpec spec;
  spec.h = 2;
  spec.delta = 0.5;
  const HorizonCost cost(car, start_state(), {15, 25}, spec, {}, none);
  double expected = 0.0;
  for (int k = 1; k <= 2; ++k) {
    const Eigen::Vector2d p = Eigen::Vector2d(2, 3) + 2.5 * 0.5 * k * Eigen::Vector2d(std::cos(1.0), std::sin(1.0));
    expected += (p - Eigen::Vector2d(15, 25)).squaredNorm();
  }
  EXPECT_NEAR(cost(Eigen::VectorXd::Zero(2)), expected, 1e-9);
  // Controls add sum_k u(k)^2 (weight 1), and turning moves the predicted positions.
  Eigen::VectorXd u(2);
  u << 0.3, -0.4;
  const CostTerms t = cost.terms(u);
  EXPECT_NEAR(t.values[1], 0.25, 1e-12);  // "control"
  EXPECT_NEAR(t.total(), cost(u), 1e-12);
  EXPECT_GT(std::abs(t.values[0] - expected), 1e-3);  // "distance"
}

TEST(HorizonCost, ReproducesTheReferenceOptimumOfTheOneStepProblem) {
  const TestProblem p = uav_problem(1);
  Eigen::VectorXd u(1);
  double best = 1e300;
  for (int i = 0; i <= 20000; ++i) {
    u[0] = -1.0 + 2.0 * i / 20000;
    best = std::min(best, p.f(u));
  }
  EXPECT_NEAR(best, 590.697606, 1e-6);
}

TEST(HorizonCost, ZonePenaltyCountsStepsInsideAndSubStepChecksCatchAThinZone) {
  const Unicycle car(2.5);
  // A thin wall across the straight path between the end of step 1 and 2: end-of-step checks miss it.
  Zone wall;
  wall.shape = Zone::Shape::Box;
  const Eigen::Vector2d dir(std::cos(1.0), std::sin(1.0));
  const Eigen::Vector2d mid = Eigen::Vector2d(2, 3) + 2.5 * 0.75 * dir;  // halfway through step 2
  wall.lo = mid - Eigen::Vector2d(2.0, 0.05);
  wall.hi = mid + Eigen::Vector2d(2.0, 0.05);
  const std::vector<Zone> zones{wall};
  CostWeights w;
  w.zone = 1000.0;
  HorizonSpec spec;
  spec.h = 3;
  spec.delta = 0.5;
  spec.substeps = 8;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(3);
  const HorizonCost coarse(car, start_state(), {15, 25}, spec, w, zones);
  EXPECT_EQ(coarse.terms(u).zone_steps, 0);
  spec.check_substeps = true;
  const HorizonCost fine(car, start_state(), {15, 25}, spec, w, zones);
  EXPECT_EQ(fine.terms(u).zone_steps, 1);
  EXPECT_NEAR(fine(u) - coarse(u), 1000.0, 1e-9);
  // A margin makes the end-of-step checks see it: p(1) and p(2) are 0.625 m from its middle.
  w.zone_margin = 0.7;
  spec.check_substeps = false;
  const HorizonCost margin(car, start_state(), {15, 25}, spec, w, zones);
  EXPECT_EQ(margin.terms(u).zone_steps, 2);
}
