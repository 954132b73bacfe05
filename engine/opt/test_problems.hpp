// Standard test functions for global optimizers, with their known minima: shared by the tests
// and by `egompc bench ego`.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "engine/opt/box.hpp"
#include "engine/opt/ego.hpp"

namespace egompc::engine {

struct TestProblem {
  std::string name;
  Box box;
  Objective f;
  double minimum;       // known global minimum value
};

// Branin-Hoo on [-5, 10] x [0, 15]; minimum 0.397887 at three points.
TestProblem branin_problem();
// Hartmann-6 on [0, 1]^6; minimum -3.32237.
TestProblem hartmann6_problem();
// Shifted sphere sum (x_i - c_i)^2 on [-5, 5]^d, c_i = 1.5 - 0.7 i / d; minimum 0.
TestProblem shifted_sphere_problem(int d);
// Rosenbrock on [-2, 2]^d; minimum 0 at (1, ..., 1).
TestProblem rosenbrock_problem(int d);
constexpr int kMaxUavDim = 20;
// The first NMPC step of the paper's Fig. 2 problem as one function of u_h (eq. 16): unicycle,
// v0 = 2.5 m/s, start [2, 3], heading 1 rad, goal [15, 25], delta = 0.5 s, omega in [-1, 1],
// one RK4 step per control step, h = d in [1, 20]. "uavD".
TestProblem uav_problem(int d);
// The same with the two-input model (turn rate omega in [-1, 1] rad/s and speed v in [1, 3] m/s,
// control weights 1 and 0.1): d = 2h, even, in [2, 20]. "uav2-D".
TestProblem uav2_problem(int d);
// The procedure behind the stored minima, one seed of it: adaptive random search with
// `evaluations` evaluations from uniform draws, then projected BFGS on central finite
// differences (one-sided at a bound) from its best point; the lower of the two values.
double search_minimum(const TestProblem& p, int evaluations, std::uint64_t seed);
// The stored reference minimum of the UAV problem with `inputs` (1 or 2) inputs and dimension
// d (engine/opt/uav_minima.inc, made by `egompc bench reference`); NaN if none.
double uav_reference_minimum(int inputs, int d);

}  // namespace egompc::engine
