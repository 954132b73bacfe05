// Expected improvement (paper eq. 13-14), the criterion EGO maximizes to pick its next point,
// batched over many candidates. Also its logarithm computed without underflow: EI is exactly 0
// in double precision over much of the box, which leaves a random search with no slope to
// follow; log EI keeps the ordering there.
//
//   w  = (y_min - mean) / s
//   EI = s * (w * Phi(w) + phi(w))        (the paper prints Phi(w) + w phi(w), a typo)
//   EI = max(y_min - mean, 0)             where s = 0
#pragma once

#include <Eigen/Dense>

#include "engine/gp/kriging.hpp"

namespace egompc::engine {

// EI from a predicted mean and standard deviation (both arrays of the same size).
Eigen::ArrayXd expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min);
// log EI, finite wherever sd > 0 (down to w of about -1e150); -inf where EI is exactly 0.
Eigen::ArrayXd log_expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min);
void log_expected_improvement(const Eigen::ArrayXd& mean, const Eigen::ArrayXd& sd, double y_min, Eigen::ArrayXd& out);

// Scalar pieces, exposed for tests: h(w) = w Phi(w) + phi(w) and log h(w).
double ei_h(double w);
double log_ei_h(double w);
double log_ei_h(double w, double scale);  // log(scale * h(w)), scale > 0, with a single log

// Batched EI (or log EI) of a Kriging model at the rows of Xq, with y_min = min of model.y.
class ExpectedImprovement {
public:
  explicit ExpectedImprovement(const KrigingModel& model) : model_(model), y_min_(model.y.minCoeff()) {}
  double y_min() const { return y_min_; }
  Eigen::ArrayXd operator()(const Eigen::MatrixXd& Xq);      // EI
  Eigen::ArrayXd log_ei(const Eigen::MatrixXd& Xq);          // log EI
  void log_ei(const Eigen::MatrixXd& Xq, Eigen::ArrayXd& out);  // the same, into out (no allocation)

private:
  const KrigingModel& model_;
  double y_min_;
  PredictWorkspace ws_;
  Eigen::VectorXd mean_, var_;
  Eigen::ArrayXd sd_;
};

}  // namespace egompc::engine
