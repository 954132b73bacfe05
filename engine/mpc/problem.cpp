#include "engine/mpc/problem.hpp"

#include <cmath>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"

namespace egompc::engine {

void validate_horizon(const HorizonSpec& horizon, int control_dim) {
  require_in_range(horizon.h, 1, kMaxHorizon, "horizon.h");
  if (horizon.h * control_dim > kMaxDecisionDim)
    throw InputError("horizon.h", "the decision vector has m*h = " + std::to_string(horizon.h * control_dim) +
                                      " coordinates; at most " + std::to_string(kMaxDecisionDim) + " are supported");
  require_positive(horizon.delta, "horizon.delta");
  require_at_most(horizon.delta, 3600.0, "horizon.delta");
  require_in_range(horizon.substeps, 1, kMaxSubsteps, "horizon.substeps");
}

Box Problem::decision_box() const { return repeat_box(controls, horizon.h); }

void Problem::validate() const {
  if (!model) throw InputError("model", "is required (a Model of your own, or Unicycle)");
  if (!cost) throw InputError("cost", "is required (a Cost of your own, or GoalCost)");
  if (!solver) throw InputError("solver", "is required (for example EgoSolver(ml_ego_options()))");
  validate_model_dimensions(*model);  // before any state or control vector of its size is made
  require_nonnegative(evaluation_ms, "evaluation_ms");
  require_at_most(evaluation_ms, 60000.0, "evaluation_ms");
  controls.validate("controls");
  if (controls.dim() != model->control_dim())
    throw InputError("controls", "the model \"" + model->name() + "\" has " + std::to_string(model->control_dim()) +
                                     " control input(s), the bounds have " + std::to_string(controls.dim()));
  validate_horizon(horizon, controls.dim());
  require_in_range(stop.max_steps, 1, kMaxSteps, "stop.max_steps");
  if (stop.goal) {
    if (!stop.goal->allFinite()) throw InputError("stop.goal", "must be finite");
    require_positive(stop.goal_tolerance, "stop.goal_tolerance");
    require_finite(stop.goal_tolerance, "stop.goal_tolerance");
  }
  validate_zones(zones);
  const ControlVector mid = controls.center();
  validate_model(*model, start, mid, horizon.delta);
  const auto names = cost->term_names();
  if (names.empty()) throw InputError("cost", "cost \"" + cost->name() + "\": term_names() is empty");
  if (names.size() > kMaxCostTerms)
    throw InputError("cost", "cost \"" + cost->name() + "\": term_names() names " + std::to_string(names.size()) +
                                 " terms, at most " + std::to_string(kMaxCostTerms));
  // One evaluation of the cost at the middle of the box, from the start.
  const HorizonCost y(*model, *cost, start, 0.0, horizon);
  const Eigen::VectorXd u_mid = decision_box().center();
  const CostTerms t = y.terms(u_mid);
  if (t.values.size() != names.size())
    throw InputError("cost", "cost \"" + cost->name() + "\" returned " + std::to_string(t.values.size()) +
                                 " term values for " + std::to_string(names.size()) + " term names");
  for (std::size_t i = 0; i < t.values.size(); ++i)
    if (!std::isfinite(t.values[i]))
      throw InputError("cost", "cost \"" + cost->name() + "\": term \"" + names[i] +
                                   "\" is not finite at the middle of the control box from the start state");
}

}  // namespace egompc::engine
