// A small quasi-Newton minimizer on a box, for smooth functions with an analytic gradient:
// the maximum-likelihood fit of the Kriging length-scales (a handful of variables, tens of
// evaluations). Projected BFGS: the inverse-Hessian step restricted to the variables not
// held at a bound, an Armijo backtracking line search along the projected path.
#pragma once

#include <Eigen/Dense>
#include <functional>

namespace egompc::engine {

// Returns f(x) and writes its gradient into g (same size as x).
using ValueAndGradient = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& g)>;

struct BfgsOptions {
  int max_evaluations = 100;     // function evaluations, line-search trials included
  double gradient_tolerance = 1e-5;   // stop when the projected gradient's max norm is below
  double relative_tolerance = 1e-9;   // stop when an iteration improves f by less than this (relative)
};

struct BfgsResult {
  Eigen::VectorXd x;
  double f = 0.0;
  int evaluations = 0;
  bool converged = false;   // a tolerance was met (false: evaluation budget spent)
};

BfgsResult minimize_bounded_bfgs(const ValueAndGradient& fg, const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                                 const Eigen::VectorXd& hi, const BfgsOptions& options = {});

}  // namespace egompc::engine
