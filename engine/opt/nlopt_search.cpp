#include "engine/opt/nlopt_search.hpp"

#include <nlopt.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace egompc::engine {

namespace {

nlopt_algorithm to_nlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::Subplex: return NLOPT_LN_SBPLX;
    case NloptAlgorithm::Bobyqa: return NLOPT_LN_BOBYQA;
    case NloptAlgorithm::NelderMead: return NLOPT_LN_NELDERMEAD;
    case NloptAlgorithm::Lbfgs: return NLOPT_LD_LBFGS;
    case NloptAlgorithm::Slsqp: return NLOPT_LD_SLSQP;
  }
  return NLOPT_LN_SBPLX;
}

struct Call {
  const NloptObjective* f;
  nlopt_opt opt;
  std::exception_ptr error;
};

double call(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Call*>(data);
  try {
    if (const std::optional<double> v = (*c->f)(Eigen::Map<const Eigen::VectorXd>(x, n), grad)) return *v;
  } catch (...) {
    c->error = std::current_exception();
  }
  nlopt_force_stop(c->opt);
  return std::numeric_limits<double>::infinity();
}

}  // namespace

void nlopt_search(NloptAlgorithm algorithm, const Box& box, const Eigen::VectorXd& x0, double initial_step_fraction,
                  int max_evaluations, double xtol_rel, const NloptObjective& f) {
  const unsigned d = static_cast<unsigned>(box.dim());
  const std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(to_nlopt(algorithm), d), &nlopt_destroy);
  if (!opt) throw std::runtime_error("NLopt could not create its optimizer");
  Call c{&f, opt.get(), nullptr};
  nlopt_set_lower_bounds(opt.get(), box.lo.data());
  nlopt_set_upper_bounds(opt.get(), box.hi.data());
  nlopt_set_min_objective(opt.get(), call, &c);
  nlopt_set_maxeval(opt.get(), std::max(1, max_evaluations));
  nlopt_set_xtol_rel(opt.get(), xtol_rel);
  if (initial_step_fraction > 0.0) {
    const Eigen::VectorXd steps = initial_step_fraction * box.width();
    nlopt_set_initial_step(opt.get(), steps.data());
  }
  std::vector<double> x(x0.data(), x0.data() + d);
  double fx = 0.0;
  nlopt_optimize(opt.get(), x.data(), &fx);  // its status is not needed: f's caller keeps every point
  if (c.error) std::rethrow_exception(c.error);
}

}  // namespace egompc::engine
