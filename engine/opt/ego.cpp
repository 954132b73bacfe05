#include "engine/opt/ego.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "engine/io/error.hpp"
#include "engine/gp/expected_improvement.hpp"
#include "engine/gp/latin_hypercube.hpp"
#include "engine/opt/nlopt_search.hpp"

namespace egompc::engine {

// ---------------------------------------------------------------- options

const OptionFields<EgoOptions>& ego_option_fields() {
  using O = EgoOptions;
  static const OptionFields<O> fields = {
      {"initial_points", &O::initial_points, {2, 1e4, false, false, "10 d"}, "n0, the Latin-hypercube design (Jones et al. 1998; paper: 10 m h)"},
      {"max_initial_points", &O::max_initial_points, {2, 1e4, false, false, "no cap"},
       "> 0, with initial_points 0: the design is 10 d points but at most this many; the points saved go to EI iterations (ours)"},
      {"iterations", &O::iterations, {0, 1e4}, "n_max, EI iterations (paper: 10), plus any points max_initial_points saves"},
      {"maximin_candidates", &O::maximin_candidates, {1, 1000}, "> 1: the best of that many Latin hypercubes by maximin (ours)"},
      {"log_ei", &O::log_ei, {}, "ARS maximizes log EI: the same argmax as EI, without flat zeros (ours)"},
      {"ars_start_points", &O::ars_start_points, {1, 1000}, "ARS starts from this many best design points, and uniform draws"},
      {"ei_evaluations_per_dimension", &O::ei_evaluations_per_dimension, {0, 1e6},
       "ARS budget per iteration: min(ars.evaluations, this x d); 0: ars.evaluations (ours)"},
      {"exploit_last", &O::exploit_last, {0, 1e4}, "the last this many iterations minimize the Kriging mean instead of EI (ours)"},
      {"trust_region", &O::trust_region, {1e-6, kInf, false, false, "the whole box"},
       "> 0: each iteration searches within this many half-ranges of the best point; 0: the whole box (ours)"},
      {"duplicate_tolerance", &O::duplicate_tolerance, {0, kInf}, "an EI point this close (scaled units) to a design point is skipped"},
      {"incremental_update", &O::incremental_update, {}, "fixed length-scales: grow the Cholesky factor in O(n^2) per point"},
      {"refit_every", &O::refit_every, {1, 1e4, false, false, "max(2, n_max / 5)"},
       "ml: refit at iterations 1, 1 + k, ...; between, grow the factor (ours)"},
      {"trust_region_failures", &O::trust_region_failures, {1, 1e4, false, false, "fixed"},
       "> 0: after this many iterations in a row without improvement the trust region halves (TuRBO's rule; ours)"},
      {"trust_region_min", &O::trust_region_min, {1e-6, kInf}, "the smallest trust region halving reaches, half-ranges"},
      {"time_budget_ms", &O::time_budget_ms, {0, 3.6e6}, "> 0: anytime stop after this wall time with the best so far"},
      {"warm_start_hyper", &O::warm_start_hyper, {},
       "warm start: the first ML fit starts from the last step's hyper-parameters; false: a cold fit (ours)"},
      {"warm_design_region", &O::warm_design_region, {1e-6, kInf, false, false, "the whole box"},
       "> 0, warm start: part of the design lies within this many half-ranges of the last plan; 0: the whole box (ours)"},
      {"warm_design_fraction", &O::warm_design_fraction, {0, 1, true},
       "the share of the design warm_design_region draws round the last plan; the rest spans the box"},
      {"winsorize_quantile", &O::winsorize_quantile, {0, 1},
       "in (0, 1): the model sees the values above this quantile of those so far capped at it (Ax's Winsorize; ours)"},
      {"polish_evaluations", &O::polish_evaluations, {0, 1e6},
       "> 0: after the EI iterations, a Nelder-Mead search from the best point, this many evaluations of the budget (ours)"},
      {"polish_step", &O::polish_step, {0, 1, true}, "the Nelder-Mead search's first steps, a fraction of each range"},
  };
  return fields;
}

void EgoOptions::validate(const std::string& path) const {
  validate_option_fields(*this, ego_option_fields(), path);
  if (exploit_last > iterations)
    throw InputError(path + ".exploit_last", "must be <= iterations (" + std::to_string(iterations) + "), got " +
                                                 std::to_string(exploit_last));
  kriging.validate(path + ".kriging");
  ars.validate(path + ".ars");
}

// The totals the options' own ranges do not bound (README, "Bounds"): a Kriging model of n
// points holds an n x n factor, and the history n0 + n_max + polish rows of d numbers.
void validate_ego_size(const EgoOptions& o, int d, int warm_points, const std::string& path) {
  if (d > kMaxEgoDimension)
    throw InputError(path, "EGO takes at most " + std::to_string(kMaxEgoDimension) + " dimensions, got " +
                               std::to_string(d));
  const int n = std::max(1, o.initial_points_for(d) - warm_points) + warm_points + o.iterations_for(d);
  if (n > kMaxEgoModelPoints)
    throw InputError(path + ".initial_points", "the design, warm-start points and iterations together must be at most " +
                                                   std::to_string(kMaxEgoModelPoints) +
                                                   " points (the model's factor is n x n), got " + std::to_string(n));
  const double numbers = static_cast<double>(n + o.polish_evaluations) * d;
  if (numbers > kMaxEgoHistoryNumbers)
    throw InputError(path + ".polish_evaluations", "the history's (points + polish evaluations) x d numbers must be at most " +
                                                       format_number(kMaxEgoHistoryNumbers) + ", got " +
                                                       format_number(numbers));
}

Json to_json(const EgoOptions& o) {
  Json j = option_fields_to_json(o, ego_option_fields());
  j["kriging"] = to_json(o.kriging);
  j["ars"] = to_json(o.ars);
  return j;
}

EgoOptions ego_options_from_json(const Json& j, const std::string& path, const EgoOptions& base) {
  EgoOptions o = base;
  ObjectReader r(j, path);
  read_option_fields(r, o, ego_option_fields());
  if (const Json* k = r.child("kriging")) o.kriging = kriging_options_from_json(*k, r.path_of("kriging"), base.kriging);
  if (const Json* a = r.child("ars")) o.ars = ars_options_from_json(*a, r.path_of("ars"), base.ars);
  r.finish();
  o.validate(path);
  return o;
}

EgoOptions paper_ego_options() { return EgoOptions{}; }

EgoOptions ml_ego_options() {
  EgoOptions o;
  o.kriging.correlation = Correlation::Matern52;
  o.kriging.trend = Trend::Constant;
  o.kriging.length_scale_mode = LengthScaleMode::MaximumLikelihood;
  o.kriging.nugget = 1e-6;
  o.exploit_last = 2;
  o.trust_region = 0.25;
  // The fits, nearly all of ml mode's time, made cheaper (README, "Measured"): one cold start,
  // a refit every second iteration (the others grow the factor in O(n^2)), warm fits of at most
  // 20 likelihood evaluations, stopping at a relative improvement of 1e-6.
  o.kriging.ml_starts = 1;
  o.kriging.ml_warm_evaluations = 20;
  o.kriging.ml_relative_tolerance = 1e-6;
  // Long horizons (README, "Why ml mode stops its design at 80 points"): the design stops at 80 points and the rest
  // of the budget goes to EI iterations, refit about five times a solve (every second iteration
  // up to n_max = 14); the trust region halves after three iterations in a row without
  // improvement; the nugget is estimated with the length-scales.
  o.max_initial_points = 80;
  o.refit_every = 0;
  o.trust_region_failures = 3;
  o.trust_region_min = 0.05;
  o.kriging.estimate_nugget = true;
  // A warm-started solve fits cold (README, "ml mode against paper mode on the zone scenes"):
  // when a zone enters the horizon, the likelihood's best basin moves from long length-scales
  // to short ones, and a warm fit of 20 evaluations from the last step's goes to the long ones.
  o.warm_start_hyper = false;
  return o;
}

std::string to_string(SolveStatus s) { return s == SolveStatus::Completed ? "completed" : "time_budget"; }

// ---------------------------------------------------------------- result

std::string SolveResult::brief_report() const {
  std::ostringstream m;
  m << solver << ": best " << format_number(y_best) << " after " << evaluations << " evaluations";
  if (!iterations.empty()) m << " (" << iterations.size() << " EI iterations)";
  m << ", " << elapsed_ms << " ms [fit " << fit_ms << ", EI search " << search_ms << ", objective " << objective_ms
    << "]";
  if (hit_time_budget) m << ", stopped by the time budget";
  return m.str();
}

Json to_json(const SolveResult& r, bool with_timing) {
  Json its = Json::array();
  for (const auto& it : r.iterations) {
    Json ij{{"iteration", it.iteration},
                       {"design_size", it.design_size},
                       {"refit", it.refit},
                       {"length_scales", vector_to_json(it.length_scales)},
                       {"nugget", it.nugget},
                       {"jitter", it.jitter},
                       {"sigma2", it.sigma2},
                       {"beta", it.beta},
                       {"y_mean", it.y_mean},
                       {"y_std", it.y_std},
                       {"log_likelihood", it.log_likelihood},
                       {"y_min", it.y_min},
                       {"ei_max", it.ei_max},
                       {"log_ei_max", std::isfinite(it.log_ei_max) ? Json(it.log_ei_max) : Json(nullptr)},
                       {"exploit", it.exploit},
                       {"x_next", vector_to_json(it.x_next)},
                       {"skipped", it.skipped},
                       {"ars_evaluations", it.ars_evaluations},
                       {"likelihood_evaluations", it.likelihood_evaluations}};
    if (std::isfinite(it.y_cap)) ij["y_cap"] = it.y_cap;
    if (it.search_lo.size() != 0) {
      ij["search_lo"] = vector_to_json(it.search_lo);
      ij["search_hi"] = vector_to_json(it.search_hi);
    }
    if (with_timing) {
      ij["fit_ms"] = it.fit_ms;
      ij["search_ms"] = it.search_ms;
      ij["objective_ms"] = it.objective_ms;
    }
    its.push_back(std::move(ij));
  }
  Json j{{"solver", r.solver},
              {"x_best", vector_to_json(r.x_best)},
              {"y_best", r.y_best},
              {"X", matrix_to_json(r.X)},
              {"y", vector_to_json(r.y)},
              {"origin", r.origin},
              {"iterations", its},
              {"evaluations", r.evaluations},
              {"status", to_string(r.status)},
              {"hit_time_budget", r.hit_time_budget}};
  if (r.weight.size() > 0) j["weight"] = vector_to_json(r.weight);
  if (with_timing) {
    j["elapsed_ms"] = r.elapsed_ms;
    j["fit_ms"] = r.fit_ms;
    j["search_ms"] = r.search_ms;
    j["objective_ms"] = r.objective_ms;
  }
  return j;
}

SolveResult solve_result_from_json(const Json& j, const std::string& path) {
  SolveResult r;
  ObjectReader rd(j, path);
  rd.required("solver", r.solver);
  rd.required("x_best", r.x_best);
  rd.required("y_best", r.y_best);
  if (const Json* X = rd.child("X")) r.X = json_matrix(*X, rd.path_of("X"));
  rd.read("y", r.y);
  if (const Json* o = rd.child("origin")) {
    if (!o->is_array()) throw InputError(rd.path_of("origin"), "expected an array of integers, got " + describe_json(*o));
    for (std::size_t i = 0; i < o->size(); ++i) {
      const Json& v = (*o)[i];
      if (!v.is_number_integer() || v.get<long long>() < -2 || v.get<long long>() > 1000000)
        throw InputError(rd.path_of("origin") + "[" + std::to_string(i) + "]",
                         "expected an integer >= -2 (-2 local search, -1 warm start, 0 initial design, k EI iteration k), "
                         "got " +
                             describe_json(v));
      r.origin.push_back(v.get<int>());
    }
  }
  if (r.X.rows() != r.y.size() || r.origin.size() != static_cast<std::size_t>(r.y.size()))
    throw InputError(path, "X, y and origin must have the same length");
  if (r.x_best.size() != r.X.cols() && r.X.rows() > 0)
    throw InputError(rd.path_of("x_best"), "expected " + std::to_string(r.X.cols()) + " values (the points' dimension), got " +
                                               std::to_string(r.x_best.size()));
  if (const Json* its = rd.child("iterations")) {
    if (!its->is_array()) throw InputError(rd.path_of("iterations"), "expected an array, got " + describe_json(*its));
    for (std::size_t i = 0; i < its->size(); ++i) {
      ObjectReader ir((*its)[i], rd.path_of("iterations") + "[" + std::to_string(i) + "]");
      EgoIteration it;
      ir.required("iteration", it.iteration);
      ir.required("design_size", it.design_size);
      ir.required("refit", it.refit);
      ir.required("length_scales", it.length_scales);
      ir.required("nugget", it.nugget);
      ir.required("jitter", it.jitter);
      ir.read("sigma2", it.sigma2);
      require_nonnegative(it.sigma2, ir.path_of("sigma2"));  // a process variance
      require_nonnegative(it.nugget, ir.path_of("nugget"));
      require_nonnegative(it.jitter, ir.path_of("jitter"));
      ir.read("beta", it.beta);
      ir.read("y_mean", it.y_mean);
      ir.read("y_std", it.y_std);
      ir.read("log_likelihood", it.log_likelihood);
      ir.read("y_min", it.y_min);
      if (const Json* c = ir.child("y_cap")) {
        it.y_cap = json_number(*c, ir.path_of("y_cap"));
        if (!std::isfinite(it.y_cap))
          throw InputError(ir.path_of("y_cap"), "expected a finite number (absent: the values uncapped), got " +
                                                    format_number(it.y_cap));
      }
      ir.read("ei_max", it.ei_max);
      if (const Json* l = ir.child("log_ei_max"))
        it.log_ei_max = l->is_null() ? -std::numeric_limits<double>::infinity() : json_number(*l, ir.path_of("log_ei_max"));
      ir.read("exploit", it.exploit);
      ir.read("x_next", it.x_next);
      ir.read("search_lo", it.search_lo);
      ir.read("search_hi", it.search_hi);
      ir.read("skipped", it.skipped);
      ir.read("ars_evaluations", it.ars_evaluations);
      ir.read("likelihood_evaluations", it.likelihood_evaluations);
      ir.read("fit_ms", it.fit_ms);
      ir.read("search_ms", it.search_ms);
      ir.read("objective_ms", it.objective_ms);
      ir.finish();
      const Eigen::Index d = r.X.cols();
      if (it.length_scales.size() != d)
        throw InputError(ir.path_of("length_scales"), "expected " + std::to_string(d) + " values (the points' dimension), got " +
                                                          std::to_string(it.length_scales.size()));
      if (!(it.length_scales.array() > 0.0).all() || !it.length_scales.allFinite())
        throw InputError(ir.path_of("length_scales"), "must all be finite and > 0");
      if (it.x_next.size() != 0 && it.x_next.size() != d)
        throw InputError(ir.path_of("x_next"), "expected " + std::to_string(d) + " values, got " +
                                                   std::to_string(it.x_next.size()));
      if (it.search_lo.size() != it.search_hi.size() || (it.search_lo.size() != 0 && it.search_lo.size() != d))
        throw InputError(ir.path_of("search_lo"), "expected search_lo and search_hi of " + std::to_string(d) +
                                                      " values each, got " + std::to_string(it.search_lo.size()) + " and " +
                                                      std::to_string(it.search_hi.size()));
      if (it.search_lo.size() != 0 && (!it.search_lo.allFinite() || !it.search_hi.allFinite() ||
                                       !(it.search_lo.array() <= it.search_hi.array()).all()))
        throw InputError(ir.path_of("search_lo"), "must be finite with search_lo <= search_hi");
      if (!(it.nugget >= 0.0) || !std::isfinite(it.nugget) || !(it.jitter >= 0.0) || !std::isfinite(it.jitter))
        throw InputError(ir.path_of("nugget"), "nugget and jitter must be finite and >= 0");
      if (it.design_size < 2 || it.design_size > r.X.rows())
        throw InputError(ir.path_of("design_size"), "must be between 2 and the number of points, got " +
                                                         std::to_string(it.design_size));
      r.iterations.push_back(std::move(it));
    }
  }
  rd.read("evaluations", r.evaluations);
  if (const Json* w = rd.child("weight")) {
    r.weight = json_vector(*w, rd.path_of("weight"));
    if (r.weight.size() != r.X.rows())
      throw InputError(rd.path_of("weight"), "expected " + std::to_string(r.X.rows()) + " values (one a point), got " +
                                                 std::to_string(r.weight.size()));
  }
  std::string status = to_string(r.status);
  rd.read_choice("status", status, {"completed", "time_budget"});
  r.status = status == "time_budget" ? SolveStatus::TimeBudget : SolveStatus::Completed;
  rd.read("hit_time_budget", r.hit_time_budget);
  rd.read("elapsed_ms", r.elapsed_ms);
  rd.read("fit_ms", r.fit_ms);
  rd.read("search_ms", r.search_ms);
  rd.read("objective_ms", r.objective_ms);
  rd.finish();
  return r;
}

// ---------------------------------------------------------------- the algorithm

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Evaluated points, appended in order, with a guard against non-finite objective values.
class History {
public:
  History(const Objective& f, int d, int capacity) : f_(f), X_(capacity, d), y_(capacity) {}

  double evaluate(const Eigen::VectorXd& x, int origin) {
    const double v = f_(x);
    append(x, v, origin);
    return v;
  }
  void append(const Eigen::VectorXd& x, double v, int origin) {
    if (!std::isfinite(v)) {
      std::ostringstream m;
      m << "returned " << format_number(v) << " at x = [";
      for (Eigen::Index i = 0; i < x.size(); ++i) m << (i ? ", " : "") << format_number(x[i]);
      m << "]; the objective must be finite everywhere in the box";
      throw InputError("objective", m.str());
    }
    if (n_ == X_.rows()) {
      X_.conservativeResize(2 * n_ + 1, Eigen::NoChange);
      y_.conservativeResize(2 * n_ + 1);
    }
    X_.row(n_) = x.transpose();
    y_[n_] = v;
    origin_.push_back(origin);
    ++n_;
  }
  // Rows of X with their origins, by one call of a batched objective.
  void evaluate_rows(const BatchedObjective& batch, const Eigen::MatrixXd& X, const std::vector<int>& origins) {
    const Eigen::VectorXd v = batch(X);
    if (v.size() != X.rows())
      throw InputError("objective", "a batched objective returned " + std::to_string(v.size()) + " values for " +
                                        std::to_string(X.rows()) + " points");
    for (Eigen::Index i = 0; i < X.rows(); ++i) append(X.row(i).transpose(), v[i], origins[static_cast<std::size_t>(i)]);
  }
  int size() const { return n_; }
  auto X() const { return X_.topRows(n_); }
  auto y() const { return y_.head(n_); }
  int best() const {
    Eigen::Index i;
    y_.head(n_).minCoeff(&i);
    return static_cast<int>(i);
  }
  void move_into(SolveResult& r) {
    r.X = X_.topRows(n_);
    r.y = y_.head(n_);
    r.origin = std::move(origin_);
    r.evaluations = n_;
    if (n_ > 0) {
      const int b = best();
      r.x_best = r.X.row(b).transpose();
      r.y_best = r.y[b];
    }
  }

private:
  const Objective& f_;
  Eigen::MatrixXd X_;
  Eigen::VectorXd y_;
  std::vector<int> origin_;
  int n_ = 0;
};

void check_box_and_warm(const Box& box, const WarmStart& warm) {
  box.validate("bounds");
  if (warm.points.rows() > 0 && warm.points.cols() != box.dim())
    throw InputError("warm_start.points", "have dimension " + std::to_string(warm.points.cols()) + ", the box has " +
                                              std::to_string(box.dim()));
}

void record_model(EgoIteration& it, const KrigingModel& m) {
  it.design_size = m.n();
  it.length_scales = m.length_scales;
  it.nugget = m.nugget;
  it.jitter = m.jitter;
  it.sigma2 = m.sigma2;
  it.beta = m.beta;
  it.y_mean = m.y_mean;
  it.y_std = m.y_std;
  it.log_likelihood = m.log_likelihood;
}

}  // namespace

Box ego_search_box(const Box& box, const Eigen::VectorXd& best, double trust_region) {
  if (!(trust_region > 0.0)) return box;
  const Eigen::VectorXd half = trust_region * 0.5 * (box.hi - box.lo);
  return Box((best - half).cwiseMax(box.lo), (best + half).cwiseMin(box.hi));
}

double winsorize_cap(const Eigen::VectorXd& y, double q) {
  if (!(q > 0.0 && q < 1.0) || y.size() == 0) return std::numeric_limits<double>::infinity();
  std::vector<double> v(y.data(), y.data() + y.size());
  const auto rank = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + rank, v.end());
  return v[static_cast<std::size_t>(rank)];
}

namespace {
// The n0 points of step 1: a Latin hypercube over the box; in a warm-started solve with
// warm_design_region > 0, a share of them is a Latin hypercube round the first warm-start point.
Eigen::MatrixXd initial_design(int n0, const Box& box, const EgoOptions& options, const WarmStart& warm, Rng& rng) {
  if (!(options.warm_design_region > 0.0) || warm.points.rows() == 0)
    return maximin_latin_hypercube(n0, box, options.maximin_candidates, rng);
  const int local = std::clamp(static_cast<int>(std::lround(options.warm_design_fraction * n0)), 1, n0);
  const Box near = ego_search_box(box, box.clamp(warm.points.row(0).transpose()), options.warm_design_region);
  Eigen::MatrixXd U(n0, box.dim());
  U.topRows(local) = maximin_latin_hypercube(local, near, options.maximin_candidates, rng);
  if (local < n0) U.bottomRows(n0 - local) = maximin_latin_hypercube(n0 - local, box, options.maximin_candidates, rng);
  return U;
}

// polish_evaluations: Nelder-Mead from the best point so far, on the objective itself. Each
// evaluation joins the history (origin -2); the search stops at the count, at the time budget
// (then it returns true), or when the simplex converges (xtol_rel 1e-10).
bool polish(History& hist, const Box& box, const EgoOptions& options, const std::function<bool()>& out_of_time) {
  int left = options.polish_evaluations;
  bool timed_out = false;
  nlopt_search(NloptAlgorithm::NelderMead, box, hist.X().row(hist.best()).transpose(), options.polish_step,
               options.polish_evaluations + 1,  // the count below stops it first
               1e-10, [&](const Eigen::Map<const Eigen::VectorXd>& x, double*) -> std::optional<double> {
                 if (left <= 0 || (timed_out = out_of_time())) return std::nullopt;
                 --left;
                 return hist.evaluate(x, -2);
               });
  return timed_out;
}

// Algorithm 1 for either kind of objective: `batched`, when given, evaluates the whole initial
// design in one call (the EI points, one at a time, go through `objective`).
SolveResult ego_run(const Objective& objective, const BatchedObjective* batched, const Box& box,
                    const EgoOptions& options, Rng& rng, const WarmStart& warm) {
  const auto t0 = Clock::now();
  options.validate();
  check_box_and_warm(box, warm);
  const int d = box.dim();
  // The warm-start points are part of the initial design of n0 points, so a solve never makes
  // more than n0 + n_max evaluations (the budget every solver is compared on).
  const int n0 = std::max(1, options.initial_points_for(d) - static_cast<int>(warm.points.rows()));
  const bool time_limited = options.time_budget_ms > 0.0;
  auto out_of_time = [&] { return time_limited && ms_since(t0) >= options.time_budget_ms; };

  SolveResult res;
  res.solver = "ego";
  const int n_max = options.iterations_for(d);
  validate_ego_size(options, d, static_cast<int>(warm.points.rows()), "options");
  History hist(objective, d, n0 + static_cast<int>(warm.points.rows()) + n_max + options.polish_evaluations);

  // Steps 1-2: initial design (Latin hypercube), with any warm-start points in it.
  auto t_obj = Clock::now();
  const Eigen::MatrixXd U0 = initial_design(n0, box, options, warm, rng);
  if (batched) {
    Eigen::MatrixXd first(warm.points.rows() + n0, d);
    std::vector<int> origins;
    for (Eigen::Index i = 0; i < warm.points.rows(); ++i) {
      first.row(i) = box.clamp(warm.points.row(i).transpose()).transpose();
      origins.push_back(-1);
    }
    first.bottomRows(n0) = U0;
    origins.insert(origins.end(), static_cast<std::size_t>(n0), 0);
    hist.evaluate_rows(*batched, first, origins);
  } else {
    for (Eigen::Index i = 0; i < warm.points.rows() && !out_of_time(); ++i) hist.evaluate(box.clamp(warm.points.row(i).transpose()), -1);
    for (int i = 0; i < n0 && !(hist.size() >= 2 && out_of_time()); ++i) hist.evaluate(U0.row(i).transpose(), 0);
  }
  res.objective_ms += ms_since(t_obj);

  // Steps 3-10: n_max EI iterations.
  KrigingModel model;
  const bool fixed = options.kriging.length_scale_mode == LengthScaleMode::Fixed;
  ArsOptions ars_options = options.ars;
  ars_options.evaluations = options.ei_evaluations_for(d);
  int points_in_model = 0;
  double y_cap = std::numeric_limits<double>::infinity();  // winsorize_quantile's cap, set at each fit
  const int refit_interval = options.refit_interval_for(d);
  // The trust region in use: it halves after trust_region_failures iterations in a row that do
  // not improve on the best point (never below trust_region_min).
  double trust_region = options.trust_region;
  int failures = 0;
  for (int i = 1; i <= n_max; ++i) {
    if (out_of_time()) {
      res.hit_time_budget = true;
      break;
    }
    EgoIteration it;
    it.iteration = i;
    // Step 5: fit (or, with fixed length-scales, grow the factor by the points added since).
    auto t = Clock::now();
    const bool refit = fixed ? !options.incremental_update : (i - 1) % refit_interval == 0;
    if (i == 1 || refit) {
      const KrigingHyper seed = (i > 1) ? model.hyper() : options.warm_start_hyper ? warm.hyper : KrigingHyper{};
      y_cap = winsorize_cap(hist.y(), options.winsorize_quantile);
      model = fit_kriging(hist.X(), hist.y().cwiseMin(y_cap), box, options.kriging, seed);
      it.refit = true;
      it.likelihood_evaluations = model.likelihood_evaluations;
    } else {
      for (int k = points_in_model; k < hist.size(); ++k)
        add_point(model, hist.X().row(k).transpose(), std::min(hist.y()[k], y_cap));
      it.refit = false;
    }
    it.y_cap = y_cap;
    points_in_model = hist.size();
    record_model(it, model);
    it.fit_ms = ms_since(t);

    // Steps 6-7: y_min and the EI maximizer, by ARS from the best design points.
    t = Clock::now();
    ExpectedImprovement ei(model);
    it.y_min = ei.y_min();
    const int ns = std::min(options.ars_start_points, hist.size());
    std::vector<int> order(static_cast<std::size_t>(hist.size()));
    for (int k = 0; k < hist.size(); ++k) order[static_cast<std::size_t>(k)] = k;
    std::partial_sort(order.begin(), order.begin() + ns, order.end(),
                      [&](int a, int b) {  // ties to the earlier point: order[0] is the first minimum
                        return hist.y()[a] < hist.y()[b] || (hist.y()[a] == hist.y()[b] && a < b);
                      });
    Eigen::MatrixXd starts(ns, d);
    for (int k = 0; k < ns; ++k) starts.row(k) = hist.X().row(order[static_cast<std::size_t>(k)]);
    it.exploit = i > n_max - options.exploit_last;
    PredictWorkspace ws;
    Eigen::VectorXd mean, var;
    const BatchObjective criterion =
        it.exploit ? BatchObjective([&](const Eigen::MatrixXd& Xq, Eigen::ArrayXd& f) {
          predict(model, Xq, mean, var, ws);
          f = mean.array();
        })
        : options.log_ei ? BatchObjective([&](const Eigen::MatrixXd& Xq, Eigen::ArrayXd& f) {
            ei.log_ei(Xq, f);
            f = -f;
          })
                         : BatchObjective([&](const Eigen::MatrixXd& Xq, Eigen::ArrayXd& f) { f = -ei(Xq); });
    const Box search = ego_search_box(box, starts.row(0).transpose(), trust_region);
    if (options.trust_region > 0.0) {  // recorded, so that a view draws the box that was searched
      it.search_lo = search.lo;
      it.search_hi = search.hi;
    }
    const ArsResult ars = adaptive_random_search(criterion, search, starts, ars_options, rng);
    it.x_next = ars.x;
    it.ars_evaluations = ars.evaluations;
    const Eigen::MatrixXd xq = ars.x.transpose();
    it.ei_max = ei(xq)[0];
    it.log_ei_max = ei.log_ei(xq)[0];
    it.search_ms = ms_since(t);

    // Step 8: evaluate, unless the point duplicates a design point (nothing to learn there).
    const Eigen::MatrixXd s_new = box.to_scaled(xq);
    const Eigen::MatrixXd s_old = box.to_scaled(hist.X());
    const double nearest = (s_old.rowwise() - s_new.row(0)).rowwise().norm().minCoeff();
    t = Clock::now();
    const double best_before = hist.y()[order[0]];
    bool improved = false;
    if (nearest <= options.duplicate_tolerance) {
      it.skipped = true;
    } else {
      improved = hist.evaluate(ars.x, i) < best_before;
    }
    if (options.trust_region > 0.0 && options.trust_region_failures > 0) {
      failures = improved ? 0 : failures + 1;
      if (failures == options.trust_region_failures) {
        trust_region = std::max(0.5 * trust_region, std::min(options.trust_region_min, options.trust_region));
        failures = 0;
      }
    }
    it.objective_ms = ms_since(t);
    res.fit_ms += it.fit_ms;
    res.search_ms += it.search_ms;
    res.objective_ms += it.objective_ms;
    res.iterations.push_back(std::move(it));
  }
  // Beyond the paper: a local search from the best point (polish_evaluations > 0).
  if (options.polish_evaluations > 0 && !res.hit_time_budget && !out_of_time()) {
    const auto t = Clock::now();
    res.hit_time_budget = polish(hist, box, options, out_of_time);
    res.objective_ms += ms_since(t);
  }
  // Step 11: the best evaluated point.
  hist.move_into(res);
  res.status = res.hit_time_budget ? SolveStatus::TimeBudget : SolveStatus::Completed;
  if (!res.hit_time_budget && time_limited && hist.size() < n0 + static_cast<int>(warm.points.rows())) {
    res.hit_time_budget = true;
    res.status = SolveStatus::TimeBudget;
  }
  res.elapsed_ms = ms_since(t0);
  return res;
}
}  // namespace

SolveResult ego_minimize(const Objective& objective, const Box& box, const EgoOptions& options, Rng& rng,
                         const WarmStart& warm) {
  return ego_run(objective, nullptr, box, options, rng, warm);
}

SolveResult ego_minimize_batched(const BatchedObjective& objective, const Box& box, const EgoOptions& options,
                                 Rng& rng, const WarmStart& warm) {
  const Objective one = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd v = objective(x.transpose());
    if (v.size() != 1)
      throw InputError("objective", "a batched objective returned " + std::to_string(v.size()) + " values for 1 point");
    return v[0];
  };
  return ego_run(one, &objective, box, options, rng, warm);
}


SolveResult random_search_minimize(const Objective& objective, const Box& box, int evaluations, Rng& rng,
                                   const WarmStart& warm) {
  const auto t0 = Clock::now();
  check_box_and_warm(box, warm);
  if (evaluations < 1) throw InputError("random.evaluations", "must be >= 1, got " + std::to_string(evaluations));
  const int d = box.dim();
  SolveResult res;
  res.solver = "random";
  // The warm-start points count in the budget.
  const int draws = std::max(1, evaluations - static_cast<int>(warm.points.rows()));
  History hist(objective, d, draws + static_cast<int>(warm.points.rows()));
  for (Eigen::Index i = 0; i < warm.points.rows(); ++i) hist.evaluate(box.clamp(warm.points.row(i).transpose()), -1);
  Eigen::VectorXd x;
  for (int k = 0; k < draws; ++k) {
    box.draw_uniform(rng, x);
    hist.evaluate(x, 0);
  }
  hist.move_into(res);
  res.elapsed_ms = ms_since(t0);
  res.objective_ms = res.elapsed_ms;
  return res;
}

KrigingModel ego_model_at(const SolveResult& r, int k, const Box& box, const KrigingOptions& kriging) {
  if (k < 0 || k >= static_cast<int>(r.iterations.size()))
    throw InputError("iteration", "must be in [0, " + std::to_string(r.iterations.size()) + "), got " + std::to_string(k));
  // Back to the last iteration that built its model from scratch, then replay the updates.
  int start = k;
  while (start > 0 && !r.iterations[static_cast<std::size_t>(start)].refit) --start;
  const EgoIteration& base = r.iterations[static_cast<std::size_t>(start)];
  KrigingModel m = assemble_kriging(r.X.topRows(base.design_size), r.y.head(base.design_size).cwiseMin(base.y_cap), box,
                                    kriging, {base.length_scales, base.nugget, base.jitter});
  const int target = r.iterations[static_cast<std::size_t>(k)].design_size;
  for (int p = base.design_size; p < target; ++p) add_point(m, r.X.row(p).transpose(), std::min(r.y[p], base.y_cap));
  return m;
}

}  // namespace egompc::engine
