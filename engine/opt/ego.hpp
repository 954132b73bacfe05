// Efficient Global Optimization (Jones et al. 1998; the paper's Algorithm 1): a Latin
// hypercube design, a Kriging model of the objective, then n_max points chosen one at a time
// by maximizing expected improvement with adaptive random search, on a fixed budget so that
// one NMPC step fits in real time. Also pure random search with the same budget (the
// baseline of Frew 2005) behind the same Solver interface, so the NMPC loop can swap them.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/opt/adaptive_random_search.hpp"
#include "engine/opt/box.hpp"
#include "engine/io/json_io.hpp"
#include "engine/gp/kriging.hpp"
#include "engine/io/rng.hpp"

namespace egompc::engine {

// The expensive function y(u_h): a finite value for every point of the box.
using Objective = std::function<double(const Eigen::VectorXd& x)>;
// The same for a whole matrix of points at once, one a row: n values for n rows.
using BatchedObjective = std::function<Eigen::VectorXd(const Eigen::MatrixXd& X)>;

struct EgoOptions {
  int initial_points = 0;          // n0; 0 means 10 * d (Jones et al. 1998; paper: 10 * m * h)
  int max_initial_points = 0;      // > 0, with initial_points = 0: the design is 10 d points but at most this many, and
                                   // the points it saves go to EI iterations, so the budget stays 10 d + iterations (ours)
  int iterations = 10;             // n_max, EI iterations (paper: 10), before any points max_initial_points adds
  int maximin_candidates = 1;      // > 1: best of that many Latin hypercubes by maximin (ours)
  bool log_ei = true;              // ARS maximizes log EI: same argmax as EI, no flat zeros (ours)
  int ars_start_points = 1;        // ARS starts from this many best design points (and uniform draws)
  int ei_evaluations_per_dimension = 200;  // ARS budget per iteration: min(ars.evaluations, this * d); 0: ars.evaluations (ours)
  int exploit_last = 0;            // the last this many iterations minimize the Kriging mean instead of
                                   // maximizing EI: with a fixed budget, nothing is left to explore for (ours)
  double trust_region = 0.0;       // > 0: each iteration searches only within this many half-ranges of the
                                   // best design point, per coordinate (0: the whole box, as the paper) (ours)
  double duplicate_tolerance = 1e-8;  // an EI point this close (scaled units) to a design point is skipped
  bool incremental_update = true;  // fixed length-scales: grow the Cholesky factor in O(n^2) per point
  int refit_every = 1;             // ML length-scales: refit at iterations 1, 1 + k, 1 + 2k, ...; between,
                                   // grow the factor with the last fit's hyper-parameters (O(n^2) per point);
                                   // 0: k = max(2, n_max / 5), about five fits a solve (ours)
  int trust_region_failures = 0;   // > 0, with trust_region > 0: after this many iterations in a row that do not
                                   // improve on the best point, the trust region halves, down to trust_region_min
                                   // (the failure rule of TuRBO, Eriksson et al. 2019); 0: fixed (ours)
  double trust_region_min = 0.05;  // the smallest trust region halving reaches, half-ranges
  double time_budget_ms = 0.0;     // > 0: anytime stop after this wall time, returning the best so far
  bool warm_start_hyper = true;    // warm-started solves: the first ML fit starts from the last step's hyper-parameters
                                   // (one start of ml_warm_evaluations); false: it is a cold fit, as in a cold solve (ours)
  double warm_design_region = 0.0; // > 0, in a warm-started solve: warm_design_fraction of the Latin hypercube is drawn
                                   // within this many half-ranges of the first warm-start point, per coordinate (a
                                   // local design round the last plan, as TuRBO's local models); 0: the whole box (ours)
  double warm_design_fraction = 1.0;  // the share of the design warm_design_region draws locally; the rest spans the box
  double winsorize_quantile = 0.0; // in (0, 1): at each fit, the values above this quantile of those observed so far are
                                   // capped at it for the Kriging model, and the points added until the next fit at the
                                   // same cap (the Winsorize transform of Ax); the best value, EI's y_min, is unchanged.
                                   // A zone's penalty then stands as a plateau, not a cliff the model rings round.
                                   // 0 or 1: the values as observed (ours)
  int polish_evaluations = 0;      // > 0: after the EI iterations, a local search on the objective (NLopt's Nelder-Mead,
                                   // from the best point, its first simplex polish_step of each range) of this many
                                   // evaluations, origin -2 in the history. Part of the budget evaluations_for(d): the
                                   // solvers compared with EGO get them too (ours)
  double polish_step = 0.01;       // the local search's first steps, a fraction of each range
  KrigingOptions kriging;          // paper: squared exponential, zero trend, unit length-scale
  ArsOptions ars;                  // paper: fixed budget of EI evaluations (we use 1000)

  int initial_points_for(int d) const {
    if (initial_points > 0) return initial_points;
    return max_initial_points > 0 ? std::min(10 * d, max_initial_points) : 10 * d;
  }
  // n_max at dimension d: iterations, plus the design points max_initial_points saved.
  int iterations_for(int d) const { return iterations + (initial_points > 0 ? 0 : 10 * d - initial_points_for(d)); }
  // The budget, n0 + n_max (+ polish_evaluations): every solver compared with EGO gets this many evaluations.
  int evaluations_for(int d) const { return initial_points_for(d) + iterations_for(d) + polish_evaluations; }
  // Iterations between two ML fits (refit_every, or its rule when 0).
  int refit_interval_for(int d) const { return refit_every > 0 ? refit_every : std::max(2, iterations_for(d) / 5); }
  int ei_evaluations_for(int d) const {
    return ei_evaluations_per_dimension > 0 ? std::min(ars.evaluations, ei_evaluations_per_dimension * d) : ars.evaluations;
  }
  void validate(const std::string& path = "ego") const;
};
Json to_json(const EgoOptions&);
// Keys present in the JSON override `base` (the defaults unless given), nested objects too.
EgoOptions ego_options_from_json(const Json&, const std::string& path = "ego", const EgoOptions& base = {});
// The options' one field list, its nested kriging and ars aside (engine/io/options.hpp).
const OptionFields<EgoOptions>& ego_option_fields();

// Totals a solve may not pass (ego_minimize throws InputError): the decision dimension, the
// points of the Kriging model (design, warm start and EI iterations: its factor is n x n), and
// the numbers of the history ((n + polish_evaluations) x d).
constexpr int kMaxEgoDimension = 100;
constexpr int kMaxEgoModelPoints = 2000;
// Every solver's history (points x d numbers, recorded in the trace): 2e6 numbers make a trace
// line of about 40 MB, within kMaxTraceLineBytes.
constexpr double kMaxHistoryNumbers = 2e6;
constexpr double kMaxEgoHistoryNumbers = kMaxHistoryNumbers;
// Throws InputError (under `path`) when a solve at dimension d with `warm_points` warm-start
// points would pass one of those totals.
void validate_ego_size(const EgoOptions& o, int d, int warm_points = 0, const std::string& path = "ego");

// The paper's method as printed: SE correlation with unit length-scale, simple Kriging.
EgoOptions paper_ego_options();
// Ours: Matern 5/2, ordinary Kriging, anisotropic length-scales and the nugget by maximum
// likelihood, the EI search kept within a quarter of each half-range of the best point
// (trust_region = 0.25, halved after three iterations in a row without improvement), the last
// two iterations spent on the Kriging mean's minimizer, a design of at most 80 points (the
// budget 10 d + 10 stays: above d = 8 the rest goes to EI iterations), and a cold first fit in
// warm-started solves too (warm_start_hyper = false).
EgoOptions ml_ego_options();

// What one EI iteration did, with enough to rebuild its Kriging model exactly.
struct EgoIteration {
  int iteration = 0;               // 1-based
  int design_size = 0;             // the model was fit on the first design_size points of the history
  bool refit = true;               // model built from scratch (else: previous model plus add_point)
  Eigen::VectorXd length_scales;   // scaled units
  double nugget = 0.0;
  double jitter = 0.0;
  double sigma2 = 0.0, beta = 0.0, y_mean = 0.0, y_std = 1.0, log_likelihood = 0.0;  // diagnostics
  double y_min = 0.0;              // best value known when EI was maximized
  double y_cap = std::numeric_limits<double>::infinity();  // the model saw min(y, y_cap) (winsorize_quantile); inf: y
  double ei_max = 0.0;             // EI at the chosen point (caller's units)
  double log_ei_max = 0.0;
  bool exploit = false;            // x_next minimizes the Kriging mean (EgoOptions::exploit_last), not -EI
  Eigen::VectorXd x_next;          // the point the criterion chose
  Eigen::VectorXd search_lo, search_hi;  // the box it was searched in, when a trust region narrowed it
                                   // (EgoOptions::trust_region > 0); empty: the whole box
  bool skipped = false;            // x_next duplicated a design point and was not evaluated
  int ars_evaluations = 0, likelihood_evaluations = 0;
  double fit_ms = 0.0, search_ms = 0.0, objective_ms = 0.0;
};

enum class SolveStatus { Completed, TimeBudget };
std::string to_string(SolveStatus);

// Points with origin: 0 = initial design, k >= 1 = chosen by EI iteration k, -1 = warm start,
// -2 = the local search after the EI iterations (EgoOptions::polish_evaluations).
struct SolveResult {
  std::string solver;              // "ego", "random", ...
  Eigen::VectorXd x_best;          // best evaluated point (Algorithm 1, step 11)
  double y_best = 0.0;
  Eigen::MatrixXd X;               // every evaluated point, in order, one a row
  Eigen::VectorXd y;
  std::vector<int> origin;
  std::vector<EgoIteration> iterations;  // EGO only
  Eigen::VectorXd weight;          // MPPI: each evaluated point's weight in its round's mean (empty for others)
  int evaluations = 0;             // objective evaluations
  SolveStatus status = SolveStatus::Completed;
  bool hit_time_budget = false;
  double elapsed_ms = 0.0, fit_ms = 0.0, search_ms = 0.0, objective_ms = 0.0;

  std::string brief_report() const;  // one line
};
// with_timing = false leaves out every wall-clock field, so that the same run serializes to
// the same bytes (traces); solve_result_from_json reads either form.
Json to_json(const SolveResult&, bool with_timing = true);
SolveResult solve_result_from_json(const Json&, const std::string& path = "result");

// Beyond the paper: what the previous NMPC step knew.
struct WarmStart {
  Eigen::MatrixXd points;          // initial points (e.g. the previous u_h* shifted), one a row: part of the design and the budget
  KrigingHyper hyper;              // seeds the first ML fit if EgoOptions::warm_start_hyper (empty length-scales: cold)
};

SolveResult ego_minimize(const Objective& objective, const Box& box, const EgoOptions& options, Rng& rng,
                         const WarmStart& warm = {});

// The same with a vectorized objective: the initial design (and warm-start points) in one call,
// then each EI point as a one-row matrix. Identical history to ego_minimize for the same values.
SolveResult ego_minimize_batched(const BatchedObjective& objective, const Box& box, const EgoOptions& options,
                                 Rng& rng, const WarmStart& warm = {});

// Where an EGO iteration searches its criterion: the whole box, or (trust_region > 0) the part
// of it within trust_region half-ranges of `best`, the best design point so far.
Box ego_search_box(const Box& box, const Eigen::VectorXd& best, double trust_region);

// winsorize_quantile's cap on the values y (at least one): with q in (0, 1), the value of rank
// floor(q (n - 1)) among the n sorted (so never below the smallest); otherwise +inf.
double winsorize_cap(const Eigen::VectorXd& y, double q);

// Uniform random sampling, `evaluations` points in all with the warm-start points among them; best kept.
SolveResult random_search_minimize(const Objective& objective, const Box& box, int evaluations, Rng& rng,
                                   const WarmStart& warm = {});

// The Kriging model of iteration k (0-based index into result.iterations), rebuilt from the
// history bit for bit as ego_minimize built it.
KrigingModel ego_model_at(const SolveResult& result, int k, const Box& box, const KrigingOptions& kriging);

class Solver {
public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  virtual int evaluations_for(int d) const = 0;  // the objective budget at dimension d
  virtual SolveResult minimize(const Objective& objective, const Box& box, Rng& rng, const WarmStart& warm) const = 0;
};

class EgoSolver : public Solver {
public:
  explicit EgoSolver(EgoOptions options) : options_(std::move(options)) { options_.validate(); }
  std::string name() const override { return "ego"; }
  int evaluations_for(int d) const override { return options_.evaluations_for(d); }
  SolveResult minimize(const Objective& f, const Box& box, Rng& rng, const WarmStart& warm) const override {
    return ego_minimize(f, box, options_, rng, warm);
  }
  const EgoOptions& options() const { return options_; }

private:
  EgoOptions options_;
};

// Random search with EGO's budget for the same options: n0 + n_max evaluations.
class RandomSearchSolver : public Solver {
public:
  explicit RandomSearchSolver(EgoOptions budget_of) : budget_(std::move(budget_of)) { budget_.validate(); }
  std::string name() const override { return "random"; }
  int evaluations_for(int d) const override { return budget_.evaluations_for(d); }
  SolveResult minimize(const Objective& f, const Box& box, Rng& rng, const WarmStart& warm) const override {
    return random_search_minimize(f, box, evaluations_for(box.dim()), rng, warm);
  }

private:
  EgoOptions budget_;
};

}  // namespace egompc::engine
