// Public header. The cost y(u_h) of one receding-horizon problem (paper eq. 6): the model is
// integrated from the measured state over h steps of delta under the controls u_h, and a Cost
// scores the predicted horizon. A user's own cost is a class derived from Cost: it names its
// terms (the trace records each, the views can show them) and adds them up from a Prediction.
// GoalCost is the paper's (eq. 16 and 17), the default of every scene:
//
//   y(u_h) = sum_k [ w_d ||p(k) - p_g||^2 + sum_j w_u,j u_j(k)^2 + w_o o(k) ] + w_T ||p(h) - p_g||^2
//   u_h = [u(t); u(t + delta); ...; u(t + T - delta)]              (eq. 5, m*h values)
//
// with o(k) = 1 when the predicted position of step k (or, with check_substeps, any RK4
// sub-step of it) is inside a zone or within zone_margin of one. The zone test is a free
// function, zone_hit(), for user costs to reuse.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "engine/mpc/geodesic.hpp"
#include "engine/mpc/model.hpp"
#include "engine/mpc/zones.hpp"

namespace egompc::engine {

struct HorizonSpec {
  int h = 1;                      // prediction steps, 1..kMaxHorizon
  double delta = 0.5;             // s, > 0
  int substeps = 1;               // RK4 sub-steps per control step, 1..kMaxSubsteps
  bool check_substeps = false;    // test zones at every sub-step, not only at the end of each step
};
constexpr int kMaxHorizon = 64;
constexpr int kMaxSubsteps = 1000;

// What a cost sees of one candidate u_h: the predicted states and the controls.
struct Prediction {
  const Model* model = nullptr;
  double time = 0.0;                            // s, time of states[0] (the measured state)
  double delta = 0.5;                           // s, one prediction step
  int h = 0, m = 0;                             // steps and control inputs
  const Eigen::VectorXd* u_h = nullptr;         // m*h values, step by step
  std::vector<StateVector> states;              // h + 1: x(t), x(t + delta), ..., x(t + T)
  std::vector<std::vector<StateVector>> substates;  // per step, its RK4 sub-step states (when the cost asks)

  // u(t + k delta), k in [0, h)
  Eigen::Map<const Eigen::VectorXd> control(int k) const { return {u_h->data() + k * m, m}; }
  // The planar position of states[k], k in [0, h], by the model's planar() indices.
  Eigen::Vector2d position(int k) const;
};

// The most terms a cost may name (Problem::validate checks term_names()).
constexpr std::size_t kMaxCostTerms = 64;

// A cost's parts, in the order of Cost::term_names(); the cost is their sum in that order.
struct CostTerms {
  std::vector<double> values;
  int zone_steps = 0;             // prediction steps that touched a zone (0 for costs without zones)
  double total() const;
};

class Cost {
public:
  virtual ~Cost() = default;
  virtual std::string name() const = 0;
  virtual std::vector<std::string> term_names() const = 0;  // at least one
  // Whether evaluate() reads Prediction::substates (they cost a little to record).
  virtual bool needs_substeps() const { return false; }
  // Fill `out.values` (term_names().size() finite values) for the predicted horizon.
  virtual void evaluate(const Prediction& p, CostTerms& out) const = 0;
  // The closed-loop figure's cost of one applied step from x to x_next under u, where
  // `entered_zone` says whether the flown path entered a zone. Default: evaluate() on the
  // one-step prediction {x, x_next} (which sees the zones only at x_next).
  virtual double applied_step_cost(const Model& model, const StateVector& x, const ControlVector& u,
                                   const StateVector& x_next, double time, double delta, bool entered_zone) const;
};

// Whether step k of the prediction (its end point, and its sub-steps when recorded) lies
// inside a zone or within `margin` (m) of one.
bool zone_hit(const std::vector<Zone>& zones, const Prediction& p, int k, double margin);

struct CostWeights {
  double distance = 1.0;          // w_d (eq. 16: 1)
  Eigen::VectorXd control;        // w_u, one per control input (eq. 16: 1); empty means all 1
  double terminal = 0.0;          // w_T, extra weight on the last step (ours; V of eq. 3), >= 0
  double zone = 1.0;              // w_o (eq. 17: 1; the README says why scenes raise it)
  double zone_margin = 0.0;       // m, >= 0: a position closer than this to a zone counts as inside (ours)
  // ||p - p_g|| in the distance and terminal terms: the straight line (eq. 16), or the shortest
  // path round the zones, kept zone_margin + geodesic_clearance m from them (ours; GeodesicField).
  enum class Metric { Euclidean, Geodesic };
  Metric metric = Metric::Euclidean;
  double geodesic_cell = 0.1;     // m, the geodesic grid's spacing, >= 1e-3 (GeodesicField's bounds)
  double geodesic_clearance = 0.0;  // m, >= 0
};
std::string to_string(CostWeights::Metric);

// eq. 16 and 17: terms "distance", "control", "terminal", "zone". With the geodesic metric,
// ||p - p_g|| is GeodesicField::distance (built once, in the constructor).
class GoalCost final : public Cost {
public:
  // weights.control empty: all 1 for `control_dim` inputs.
  GoalCost(const Eigen::Vector2d& goal, const CostWeights& weights, std::vector<Zone> zones, int control_dim,
           bool check_substeps);
  std::string name() const override { return "goal"; }
  std::vector<std::string> term_names() const override { return {"distance", "control", "terminal", "zone"}; }
  bool needs_substeps() const override { return check_substeps_ && !zones_.empty(); }
  void evaluate(const Prediction& p, CostTerms& out) const override;
  double applied_step_cost(const Model& model, const StateVector& x, const ControlVector& u, const StateVector& x_next,
                           double time, double delta, bool entered_zone) const override;
  const Eigen::Vector2d& goal() const { return goal_; }
  const CostWeights& weights() const { return weights_; }
  // The distance from p to the goal in the weights' metric.
  double goal_distance(const Eigen::Vector2d& p) const;
  // The geodesic field, when the metric is Geodesic (null otherwise).
  const GeodesicField* geodesic() const { return field_.get(); }

private:
  Eigen::Vector2d goal_;
  CostWeights weights_;
  std::shared_ptr<const GeodesicField> field_;
  std::vector<Zone> zones_;
  bool check_substeps_;
};

// The objective of one NMPC step: y(u_h) for a model and a cost from a measured state. The
// model and cost are referenced, not copied: they must outlive it.
class HorizonCost {
public:
  HorizonCost(const Model& model, const Cost& cost, const StateVector& x0, double time, const HorizonSpec& spec);
  // The paper's cost (GoalCost) with its own copy of the zones, for tests and benchmarks.
  HorizonCost(const Model& model, const StateVector& x0, const Eigen::Vector2d& goal, const HorizonSpec& spec,
              const CostWeights& weights, const std::vector<Zone>& zones);

  int dim() const { return spec_.h * model_.control_dim(); }
  double operator()(const Eigen::VectorXd& u_h) const;
  CostTerms terms(const Eigen::VectorXd& u_h) const;
  // The predicted states x(t), x(t + delta), ..., x(t + T): h + 1 of them.
  std::vector<StateVector> predict(const Eigen::VectorXd& u_h) const;
  const Cost& cost() const { return *cost_; }

private:
  HorizonCost(const Model& model, std::shared_ptr<const Cost> owned, const Cost* cost, const StateVector& x0, double time,
              const HorizonSpec& spec);
  void rollout(const Eigen::VectorXd& u_h, Prediction& p, bool with_substeps) const;
  const Model& model_;
  std::shared_ptr<const Cost> owned_;
  const Cost* cost_;
  StateVector x0_;
  double time_;
  HorizonSpec spec_;
  bool substeps_;
};

}  // namespace egompc::engine
