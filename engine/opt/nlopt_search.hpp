#pragma once
// One NLopt search within a box, for every solver that runs one: the baselines' local searches
// (gradient NMPC, Subplex, BOBYQA), the reference solver's Subplex and EGO's polish. Its header
// does not include NLopt's: the algorithms are named here.

#include <Eigen/Dense>

#include <functional>
#include <optional>

#include "engine/opt/box.hpp"

namespace egompc::engine {

enum class NloptAlgorithm { Subplex, Bobyqa, NelderMead, Lbfgs, Slsqp };

// f(x, grad): the value at x and, when grad is not null (Lbfgs, Slsqp ask for it), the gradient
// there in grad[0..d); nullopt stops the search (a budget spent, a time limit). An exception f
// throws stops NLopt and is rethrown by nlopt_search, never unwinding through NLopt's C frames.
using NloptObjective = std::function<std::optional<double>(const Eigen::Map<const Eigen::VectorXd>& x, double* grad)>;

// From x0, at most max_evaluations calls of f (at least 1), stopping when the steps shrink below
// xtol_rel (relative); the first step along each coordinate is initial_step_fraction of its
// range (0: NLopt's own). Its result is not returned: callers keep the points f saw.
void nlopt_search(NloptAlgorithm algorithm, const Box& box, const Eigen::VectorXd& x0, double initial_step_fraction,
                  int max_evaluations, double xtol_rel, const NloptObjective& f);

}  // namespace egompc::engine
