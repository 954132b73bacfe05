// The NMPC cost y(u_h) of one receding-horizon problem (paper eq. 6, 16, 17): integrate the
// model from the measured state over h steps of delta with the controls u_h, and sum the
// squared distance to the goal at the end of each step, the weighted squared controls, and a
// weighted penalty for every step whose predicted position is inside a forbidden zone.
//
//   y(u_h) = sum_k [ w_d ||p(k) - p_g||^2 + sum_j w_u,j u_j(k)^2 + w_o o(k) ] + w_T ||p(h) - p_g||^2
//   u_h = [u(t); u(t + delta); ...; u(t + T - delta)]              (eq. 5, m*h values)
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "engine/dynamics.hpp"
#include "engine/zones.hpp"

namespace egompc::engine {

struct CostWeights {
  double distance = 1.0;          // w_d (eq. 16: 1)
  Eigen::VectorXd control;        // w_u, one per control input (eq. 16: 1); empty means all 1
  double terminal = 0.0;          // w_T, extra weight on the last step (ours; V of eq. 3), >= 0
  double zone = 1.0;              // w_o (eq. 17: 1; see PAPER-NOTES for why scenes raise it)
  double zone_margin = 0.0;       // m, >= 0: a position closer than this to a zone counts as inside (ours)
};

struct HorizonSpec {
  int h = 1;                      // prediction steps, >= 1
  double delta = 0.5;             // s, > 0
  int substeps = 1;               // RK4 sub-steps per control step, >= 1
  bool check_substeps = false;    // test zones at every sub-step, not only at the end of each step
};

class HorizonCost {
public:
  // The model, goal and zones are referenced, not copied: they must outlive the cost.
  HorizonCost(const DynamicsModel& model, const StateVector& x0, const Eigen::Vector2d& goal, const HorizonSpec& spec,
              const CostWeights& weights, const std::vector<Zone>& zones);

  int dim() const { return spec_.h * model_.control_dim(); }
  double operator()(const Eigen::VectorXd& u_h) const;

  struct Terms {
    double distance = 0.0, control = 0.0, terminal = 0.0, zone = 0.0;
    int zone_steps = 0;           // prediction steps with o(k) = 1
    double total() const { return distance + control + terminal + zone; }
  };
  Terms terms(const Eigen::VectorXd& u_h) const;
  // The predicted states x(t), x(t + delta), ..., x(t + T): h + 1 of them.
  std::vector<StateVector> predict(const Eigen::VectorXd& u_h) const;

private:
  const DynamicsModel& model_;
  StateVector x0_;
  Eigen::Vector2d goal_;
  HorizonSpec spec_;
  CostWeights weights_;
  const std::vector<Zone>& zones_;
};

}  // namespace egompc::engine
