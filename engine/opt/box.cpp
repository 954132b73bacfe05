#include "engine/opt/box.hpp"

#include <cmath>
#include <sstream>

#include "engine/io/error.hpp"

namespace egompc::engine {

void Box::validate(const std::string& name) const {
  if (lo.size() != hi.size()) {
    std::ostringstream m;
    m << "lower and upper bounds must have the same size, got " << lo.size() << " and " << hi.size();
    throw InputError(name, m.str());
  }
  if (lo.size() == 0) throw InputError(name, "dimension must be >= 1, got 0");
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i])) {
      std::ostringstream m;
      m << "bound " << i << " must be finite, got [" << lo[i] << ", " << hi[i] << "]";
      throw InputError(name, m.str());
    }
    if (!(lo[i] < hi[i])) {
      std::ostringstream m;
      m << "bound " << i << " must have lower < upper, got [" << lo[i] << ", " << hi[i] << "]";
      throw InputError(name, m.str());
    }
    if (!(hi[i] - lo[i] >= kMinBoxWidth)) {  // the map to [-1, 1] divides by the width
      std::ostringstream m;
      m << "bound " << i << " must be at least " << kMinBoxWidth << " wide, got [" << lo[i] << ", " << hi[i] << "]";
      throw InputError(name, m.str());
    }
  }
}

Eigen::MatrixXd Box::to_scaled(const Eigen::MatrixXd& X) const {
  const Eigen::RowVectorXd inv_half_width = (2.0 / (hi - lo).array()).matrix().transpose();
  return ((X.rowwise() - lo.transpose()).array().rowwise() * inv_half_width.array()) - 1.0;
}

Eigen::MatrixXd Box::from_scaled(const Eigen::MatrixXd& S) const {
  const Eigen::RowVectorXd half_width = (0.5 * (hi - lo)).transpose();
  return ((S.array() + 1.0).rowwise() * half_width.array()).rowwise() + lo.transpose().array();
}

Box repeat_box(const Box& per_step, int times) {
  const int m = per_step.dim();
  Box b(Eigen::VectorXd(times * m), Eigen::VectorXd(times * m));
  for (int k = 0; k < times; ++k) {
    b.lo.segment(k * m, m) = per_step.lo;
    b.hi.segment(k * m, m) = per_step.hi;
  }
  return b;
}

}  // namespace egompc::engine
