// A user's model for the tests: a point mass whose position sits at state indices 2 and 3, with
// no heading, so nothing can pass by assuming the unicycle's [x, y, theta]:
// state [vx, vy, px, py] (m/s, m), controls [ax, ay] (m/s^2).
#pragma once

#include "engine/mpc/model.hpp"

namespace egompc::test {

class PointMass : public engine::Model {
public:
  std::string name() const override { return "point_mass"; }
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<engine::Variable> states() const override {
    return {{"vx", "m/s"}, {"vy", "m/s"}, {"px", "m"}, {"py", "m"}};
  }
  std::vector<engine::Variable> controls() const override { return {{"ax", "m/s^2"}, {"ay", "m/s^2"}}; }
  engine::PlanarIndices planar() const override { return {2, 3, -1}; }
  void derivative(const engine::StateVector& x, const engine::ControlVector& u, engine::StateVector& dx) const override {
    dx.resize(4);
    dx << u[0], u[1], x[0], x[1];
  }
};

}  // namespace egompc::test
