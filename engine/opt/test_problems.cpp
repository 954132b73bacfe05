#include "engine/opt/test_problems.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "engine/mpc/cost.hpp"

namespace egompc::engine {

TestProblem branin_problem() {
  Eigen::VectorXd lo(2), hi(2);
  lo << -5.0, 0.0;
  hi << 10.0, 15.0;
  auto f = [](const Eigen::VectorXd& x) {
    const double pi = std::numbers::pi;
    const double a = 1.0, b = 5.1 / (4 * pi * pi), c = 5.0 / pi, r = 6.0, s = 10.0, t = 1.0 / (8 * pi);
    const double q = x[1] - b * x[0] * x[0] + c * x[0] - r;
    return a * q * q + s * (1 - t) * std::cos(x[0]) + s;
  };
  return {"branin", Box(lo, hi), f, 0.397887357729739};
}

TestProblem hartmann6_problem() {
  auto f = [](const Eigen::VectorXd& x) {
    static const double alpha[4] = {1.0, 1.2, 3.0, 3.2};
    static const double A[4][6] = {{10, 3, 17, 3.5, 1.7, 8},
                                   {0.05, 10, 17, 0.1, 8, 14},
                                   {3, 3.5, 1.7, 10, 17, 8},
                                   {17, 8, 0.05, 10, 0.1, 14}};
    static const double P[4][6] = {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
                                   {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
                                   {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
                                   {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}};
    double s = 0.0;
    for (int i = 0; i < 4; ++i) {
      double e = 0.0;
      for (int j = 0; j < 6; ++j) e += A[i][j] * (x[j] - P[i][j]) * (x[j] - P[i][j]);
      s += alpha[i] * std::exp(-e);
    }
    return -s;
  };
  return {"hartmann6", Box::cube(6, 0.0, 1.0), f, -3.32236801141551};
}

TestProblem shifted_sphere_problem(int d) {
  Eigen::VectorXd c(d);
  for (int i = 0; i < d; ++i) c[i] = 1.5 - 0.7 * i / d;
  return {"sphere" + std::to_string(d), Box::cube(d, -5.0, 5.0),
          [c](const Eigen::VectorXd& x) { return (x - c).squaredNorm(); }, 0.0};
}

TestProblem rosenbrock_problem(int d) {
  auto f = [](const Eigen::VectorXd& x) {
    double s = 0.0;
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
      s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
    return s;
  };
  return {"rosenbrock" + std::to_string(d), Box::cube(d, -2.0, 2.0), f, 0.0};
}

TestProblem uav_problem(int d) {
  // d = 1, 2, 3, 5, 7: the reference optima of the foundation issue. d = 4 and 6: ours, by
  // adaptive random search (4 x 300000 evaluations) polished by BFGS, the procedure that
  // reproduces the others to the sixth decimal.
  static const double kMinima[8] = {std::numeric_limits<double>::quiet_NaN(), 590.697606, 1122.190497, 1597.610206,
                                    2020.082018, 2392.730995, 2718.682159, 3001.060519};
  struct Holder {
    Unicycle model{2.5};
    std::vector<Zone> zones;
    std::unique_ptr<HorizonCost> cost;
  };
  auto holder = std::make_shared<Holder>();
  StateVector x0(3);
  x0 << 2.0, 3.0, 1.0;
  HorizonSpec spec;
  spec.h = d;
  spec.delta = 0.5;
  holder->cost = std::make_unique<HorizonCost>(holder->model, x0, Eigen::Vector2d(15.0, 25.0), spec, CostWeights{},
                                               holder->zones);
  const double minimum = (d >= 1 && d <= 7) ? kMinima[d] : std::numeric_limits<double>::quiet_NaN();
  return {"uav" + std::to_string(d), Box::cube(d, -1.0, 1.0),
          [holder](const Eigen::VectorXd& u) { return (*holder->cost)(u); }, minimum};
}

}  // namespace egompc::engine
