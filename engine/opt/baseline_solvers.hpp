// The methods a reviewer will compare EGO with, behind the same Solver interface and on the same
// per-step budget of objective evaluations (by default EGO's: n0 + n_max at the step's d):
//
//   mppi      Model predictive path integral control (Williams et al. 2017): the nominal plan
//             itself and Gaussian perturbations of it, clamped to the bounds, averaged with
//             weights exp(-(S_k - S_min) / lambda), lambda relative to the round's cost spread;
//             the weighted mean is the plan returned (and its cost the last evaluation), even
//             where a sample was better.
//   cem       The cross-entropy method (Rubinstein 1999): Gaussian samples around a mean, refitted
//             to the best elite_fraction of each round; the best sample is returned.
//   gradient  Gradient NMPC: NLopt's SLSQP (or L-BFGS) from the nominal plan, with forward-
//             difference gradients whose d evaluations count against the budget.
//   subplex   Derivative-free local search (NLopt's Subplex, or with algorithm "bobyqa" Powell's
//             BOBYQA: quadratic models in a trust region) from the nominal plan and Latin-
//             hypercube starts, the budget split among them.
//
// The nominal plan is the warm start's first point (the previous u_h* shifted, when the scene
// asks for warm starts), else the centre of the box. Every evaluation is recorded in the result
// (X, y, origin = the round, or the start), the warm point included, and none beyond the budget
// is ever made; a time budget (> 0 ms) stops a solver early with the best plan so far.
#pragma once

#include <algorithm>
#include <memory>
#include <string>

#include "engine/opt/ego.hpp"

namespace egompc::engine {

struct MppiOptions {
  int evaluations = 0;             // per step; 0: EGO's budget at this d
  // The defaults are `egompc tune`'s choice pooled over the comparison scenes (README, "Fair
  // baselines"); before 0.4 they were 1 round, temperature 0.1, noise 0.3 and no nominal sample.
  int rounds = 3;                  // sampling rounds per step (the nominal is updated after each)
  double temperature = 0.03;       // lambda, as a fraction of the round's cost spread (see spread)
  std::string spread = "mean";     // the cost spread: "mean" or "median" cost above the minimum, or
                                   // "absolute" (lambda = temperature, in the cost's own units)
  double noise = 1.0;              // sampling standard deviation, as a fraction of each half-range
  bool nominal_sample = true;      // each round's first sample is the nominal plan, unperturbed
  double time_budget_ms = 0.0;
  void validate(const std::string& path = "mppi") const;
};

struct CemOptions {
  int evaluations = 0;
  // Defaults: `egompc tune`'s pooled choice (before 0.4: 4 rounds, elite 0.2, initial_std 0.5).
  int rounds = 2;
  double elite_fraction = 0.3;     // of each round's samples
  double initial_std = 1.0;        // as a fraction of each half-range
  double min_std = 1e-3;           // floor of the refitted standard deviation, same units
  double smoothing = 0.0;          // new mean/std = (1 - smoothing) fit + smoothing old
  double time_budget_ms = 0.0;
  void validate(const std::string& path = "cem") const;
};

struct GradientOptions {
  int evaluations = 0;
  // Defaults: `egompc tune`'s pooled choice (before 0.4: slsqp with a step of 1e-4, which
  // resolves no slope of the zone penalty's 0.25 m margin and reached the goal in no zone scene).
  std::string algorithm = "lbfgs";  // "slsqp" or "lbfgs" (NLopt LD_SLSQP, LD_LBFGS)
  double step = 0.025;             // forward-difference step, as a fraction of each range
  double xtol_rel = 1e-8;
  double time_budget_ms = 0.0;
  void validate(const std::string& path = "gradient") const;
};

struct SubplexOptions {
  int evaluations = 0;
  std::string algorithm = "subplex";  // "subplex" or "bobyqa" (NLopt LN_SBPLX; LN_BOBYQA, Powell 2009)
  int starts = 4;                  // the nominal plan, then Latin-hypercube points
  double xtol_rel = 1e-8;
  double time_budget_ms = 0.0;
  void validate(const std::string& path = "subplex") const;
};

Json to_json(const MppiOptions&);
Json to_json(const CemOptions&);
Json to_json(const GradientOptions&);
Json to_json(const SubplexOptions&);
MppiOptions mppi_options_from_json(const Json&, const std::string& path, const MppiOptions& base = {});
CemOptions cem_options_from_json(const Json&, const std::string& path, const CemOptions& base = {});
GradientOptions gradient_options_from_json(const Json&, const std::string& path, const GradientOptions& base = {});
SubplexOptions subplex_options_from_json(const Json&, const std::string& path, const SubplexOptions& base = {});
// Each options struct's one field list (engine/io/options.hpp).
const OptionFields<MppiOptions>& mppi_option_fields();
const OptionFields<CemOptions>& cem_option_fields();
const OptionFields<GradientOptions>& gradient_option_fields();
const OptionFields<SubplexOptions>& subplex_option_fields();

// Each with an explicit budget (>= 2 evaluations; MPPI needs one sample and its mean).
SolveResult mppi_minimize(const Objective&, const Box&, const MppiOptions&, int budget, Rng&, const WarmStart& = {});
SolveResult cem_minimize(const Objective&, const Box&, const CemOptions&, int budget, Rng&, const WarmStart& = {});
SolveResult gradient_minimize(const Objective&, const Box&, const GradientOptions&, int budget, const WarmStart& = {});
SolveResult subplex_minimize(const Objective&, const Box&, const SubplexOptions&, int budget, Rng&,
                             const WarmStart& = {});

// A baseline as a Solver: `minimize` with the options' budget, or by default `budget_of`'s
// (EGO's n0 + n_max at the step's d).
template <class Options>
class BaselineSolver : public Solver {
public:
  using Minimize = SolveResult (*)(const Objective&, const Box&, const Options&, int budget, Rng&, const WarmStart&);
  BaselineSolver(std::string name, Options o, EgoOptions budget_of, Minimize minimize)
      : name_(std::move(name)), o_(std::move(o)), budget_(std::move(budget_of)), minimize_(minimize) {
    o_.validate(name_);
    budget_.validate();
  }
  std::string name() const override { return name_; }
  int evaluations_for(int d) const override {
    return std::max(2, o_.evaluations > 0 ? o_.evaluations : budget_.evaluations_for(d));
  }
  SolveResult minimize(const Objective& f, const Box& box, Rng& rng, const WarmStart& warm) const override {
    return minimize_(f, box, o_, evaluations_for(box.dim()), rng, warm);
  }

private:
  std::string name_;
  Options o_;
  EgoOptions budget_;
  Minimize minimize_;
};

// The four, by name ("mppi", "cem", "gradient", "subplex").
std::unique_ptr<Solver> make_mppi_solver(const MppiOptions&, const EgoOptions& budget_of);
std::unique_ptr<Solver> make_cem_solver(const CemOptions&, const EgoOptions& budget_of);
std::unique_ptr<Solver> make_gradient_solver(const GradientOptions&, const EgoOptions& budget_of);
std::unique_ptr<Solver> make_subplex_solver(const SubplexOptions&, const EgoOptions& budget_of);

}  // namespace egompc::engine
