#include "engine/mpc/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace egompc::engine;

TEST(Dynamics, Rk4FollowsTheClosedFormCircularArcOfConstantTurnRate) {
  // Constant omega: x(t) = x0 + v/omega (sin(th0 + omega t) - sin th0), y likewise with -cos.
  const Unicycle car(2.5);
  StateVector x0(3);
  x0 << 2.0, 3.0, 1.0;
  ControlVector u(1);
  u << 0.7;
  const double T = 3.0;
  auto exact = [&](double t) {
    Eigen::Vector3d e;
    e << x0[0] + 2.5 / 0.7 * (std::sin(1.0 + 0.7 * t) - std::sin(1.0)),
        x0[1] - 2.5 / 0.7 * (std::cos(1.0 + 0.7 * t) - std::cos(1.0)), 1.0 + 0.7 * t;
    return e;
  };
  double err_prev = 0.0;
  for (int substeps : {1, 2, 4, 8}) {
    const StateVector x = rk4_step(car, x0, u, T, substeps);
    const double err = (Eigen::Vector3d(x[0], x[1], x[2]) - exact(T)).norm();
    EXPECT_LT(err, 5e-2 / std::pow(substeps, 4)) << substeps;
    if (err_prev > 0) {
      EXPECT_GT(err_prev / err, 12.0) << "fourth order: halving h divides the error by ~16";
    }
    err_prev = err;
  }
  // The heading integrates exactly; the recorded sub-step path ends where the step ends.
  std::vector<StateVector> path;
  const StateVector x = rk4_step(car, x0, u, T, 5, &path);
  ASSERT_EQ(path.size(), 5u);
  EXPECT_TRUE(path.back() == x);
  EXPECT_NEAR(x[2], 1.0 + 0.7 * T, 1e-12);
}

TEST(Dynamics, VariableSpeedUnicycleMovesStraightAtItsCommandedSpeed) {
  const VariableSpeedUnicycle car;
  EXPECT_EQ(car.control_dim(), 2);
  StateVector x0(3);
  x0 << 0.0, 0.0, M_PI / 2;
  ControlVector u(2);
  u << 0.0, 1.5;
  const StateVector x = rk4_step(car, x0, u, 2.0, 1);
  EXPECT_NEAR(x[0], 0.0, 1e-12);
  EXPECT_NEAR(x[1], 3.0, 1e-12);
}
