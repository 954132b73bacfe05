// The search domain of every optimizer here: an axis-aligned box [lo, hi] in R^d. The Kriging
// model works in the box scaled to [-1, 1]^d, so the scaling lives with the box.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "engine/io/rng.hpp"

namespace egompc::engine {

// The narrowest range a coordinate may have: the map to [-1, 1] divides by the width, and a
// width of 1e-308 makes that infinite.
constexpr double kMinBoxWidth = 1e-100;

struct Box {
  Eigen::VectorXd lo;
  Eigen::VectorXd hi;

  Box() = default;
  Box(Eigen::VectorXd lower, Eigen::VectorXd upper) : lo(std::move(lower)), hi(std::move(upper)) {}
  // The cube [lo, hi]^d.
  static Box cube(int d, double lower, double upper) {
    return Box(Eigen::VectorXd::Constant(d, lower), Eigen::VectorXd::Constant(d, upper));
  }

  int dim() const { return static_cast<int>(lo.size()); }
  Eigen::VectorXd width() const { return hi - lo; }
  Eigen::VectorXd center() const { return 0.5 * (lo + hi); }

  // Throws InputError (path `name`) unless d >= 1, lo and hi have the same size, every bound is
  // finite and lo < hi in every coordinate.
  void validate(const std::string& name = "bounds") const;

  bool contains(const Eigen::VectorXd& x) const {
    return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
  }
  // Points are the rows of X (n x d). Scaled coordinates: s = 2 (x - lo) / (hi - lo) - 1.
  Eigen::MatrixXd to_scaled(const Eigen::MatrixXd& X) const;
  Eigen::MatrixXd from_scaled(const Eigen::MatrixXd& S) const;
  Eigen::VectorXd clamp(const Eigen::VectorXd& x) const { return x.cwiseMax(lo).cwiseMin(hi); }
  // x (resized to d) drawn uniformly from the box, one draw of `rng` per coordinate in order.
  void draw_uniform(Rng& rng, Eigen::VectorXd& x) const {
    x.resize(dim());
    for (int j = 0; j < dim(); ++j) x[j] = rng.uniform(lo[j], hi[j]);
  }
};

// The box of a horizon: `per_step` repeated `times` times (eq. 5: u_h = [u(t); ...; u(t + T - delta)]).
Box repeat_box(const Box& per_step, int times);

}  // namespace egompc::engine
