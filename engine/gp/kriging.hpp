// Kriging (Gaussian-process) surrogate of paper section 2.2: the model that EGO queries for a
// prediction and its uncertainty. Inputs are scaled to [-1,1]^d by the search box and outputs
// are standardized before fitting; every prediction is mapped back to the caller's units.
//
//   R_ij = k(||(u_i - u_j) / l||)           correlation (eq. 9 with l = 1: exp(-0.5 ||.||^2))
//   Yhat(u) = beta + r' R^-1 (y - beta)     eq. 10 (beta = 0: simple Kriging, the paper's)
//   s^2(u)  = sigma^2 (1 - r' R^-1 r)       eq. 12, plus (1 - 1'R^-1 r)^2 / 1'R^-1 1 for ordinary
#pragma once

#include <Eigen/Dense>
#include <string>

#include "engine/opt/box.hpp"
#include "engine/io/json_io.hpp"
#include "engine/io/options.hpp"

namespace egompc::engine {

enum class Correlation { SquaredExponential, Matern52 };
enum class Trend { Zero, Constant };              // simple Kriging (paper) / ordinary Kriging
enum class LengthScaleMode { Fixed, MaximumLikelihood };

struct KrigingOptions {
  Correlation correlation = Correlation::SquaredExponential;  // eq. 9
  Trend trend = Trend::Zero;                                  // eq. 10: zero-mean process
  LengthScaleMode length_scale_mode = LengthScaleMode::Fixed;
  double length_scale = 1.0;        // Fixed mode, scaled units (paper: 1); ML: first guess if no warm start
  double min_length_scale = 0.05;   // ML bounds, scaled units
  double max_length_scale = 50.0;
  int ml_starts = 4;                // ML starting points for a cold fit (a warm fit starts once, from the warm guess)
  int ml_max_evaluations = 60;      // likelihood evaluations per start
  int ml_warm_evaluations = 60;     // likelihood evaluations of a warm fit (from the last fit's length-scales)
  double ml_relative_tolerance = 1e-9;  // a start stops when an iteration improves -log L by less (relative), in [0, 0.1]
  double nugget = 0.0;              // added to the correlation diagonal (fraction of the process variance), >= 0
  bool estimate_nugget = false;     // ML mode: also estimate the nugget, in [min_nugget, max_nugget] (ours)
  double min_nugget = 1e-10;
  double max_nugget = 1e-2;
  double initial_jitter = 1e-12;    // first diagonal jitter tried; multiplied by 10 until Cholesky succeeds
  double max_jitter = 1e-2;         // give up (InputError) past this

  void validate(const std::string& path = "kriging") const;
};
Json to_json(const KrigingOptions&);
// Keys present in the JSON override `base` (the defaults unless given).
KrigingOptions kriging_options_from_json(const Json&, const std::string& path = "kriging", const KrigingOptions& base = {});
// The options' one field list: keys, members, ranges, help (engine/io/options.hpp).
const OptionFields<KrigingOptions>& kriging_option_fields();
std::string to_string(Correlation);
std::string to_string(Trend);
std::string to_string(LengthScaleMode);

// What a fit chose, beyond the data: with (X, y, domain, options) it determines the model.
struct KrigingHyper {
  Eigen::VectorXd length_scales;   // d, scaled units, > 0
  double nugget = 0.0;             // >= 0, fraction of the process variance
  double jitter = -1.0;            // >= 0: exactly this diagonal jitter; < 0: escalate from options.initial_jitter
};

// A fitted model. All fields are derived from (X, y, domain, options, hyper): assemble_kriging()
// with the same five rebuilds it exactly, which is how a saved trace redraws any step's surrogate.
struct KrigingModel {
  KrigingOptions options;
  Box domain;
  Eigen::MatrixXd X;               // n x d, design points, caller's units
  Eigen::VectorXd y;               // n, observed values, caller's units
  Eigen::VectorXd length_scales;   // d, scaled units
  double nugget = 0.0;             // the nugget in use (options.nugget, or the ML estimate)
  double jitter = 0.0;             // diagonal jitter that made Cholesky succeed
  double y_mean = 0.0, y_std = 1.0;  // standardization: ys = (y - y_mean) / y_std
  Eigen::MatrixXd Z;               // n x d, scaled inputs divided by the length-scales
  Eigen::VectorXd z_sqnorm;        // n, squared norms of the rows of Z
  Eigen::MatrixXd L;               // n x n, lower Cholesky factor of R + (nugget + jitter) I (upper triangle 0)
  Eigen::RowVectorXd scale, offset;  // z = x .* scale + offset maps inputs to scaled / length-scale units
  Eigen::VectorXd alpha;           // R^-1 (ys - beta)
  Eigen::VectorXd u_one;           // L^-1 1 (ordinary Kriging)
  double one_rinv_one = 0.0;       // 1' R^-1 1
  double beta = 0.0;               // trend, standardized units (0 for simple Kriging)
  double sigma2 = 0.0;             // process variance, standardized units, closed form
  double log_likelihood = 0.0;     // concentrated log-likelihood at these length-scales
  int likelihood_evaluations = 0;  // ML work done by the fit that produced this model

  int n() const { return static_cast<int>(X.rows()); }
  KrigingHyper hyper() const { return {length_scales, nugget, jitter}; }
  int dim() const { return static_cast<int>(X.cols()); }
  double process_variance() const { return sigma2 * y_std * y_std; }  // caller's units
};

// Fit on (X, y): X is n x d (one point a row) inside `domain`, y has n finite values.
// ML mode estimates anisotropic length-scales (and the nugget if asked); `warm` (its
// length-scales of size d, optional) seeds it. Throws InputError on inconsistent sizes,
// non-finite data, n < 2, or a factorization that fails even at max_jitter.
KrigingModel fit_kriging(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                         const KrigingOptions& options, const KrigingHyper& warm = {});

// Build the model at given hyper-parameters (rebuilding a recorded model when hyper.jitter >= 0).
KrigingModel assemble_kriging(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                              const KrigingOptions& options, const KrigingHyper& hyper);

// Add one observation keeping the length-scales and jitter: the Cholesky factor grows by a
// row in O(n^2) instead of a refit in O(n^3); y is re-standardized. Falls back to a refit
// with escalated jitter if the new point makes the factor lose definiteness.
void add_point(KrigingModel& model, const Eigen::VectorXd& x, double y);

// Reusable buffers for the batched prediction (avoids allocation in the EI search loop).
struct PredictWorkspace {
  Eigen::MatrixXd zq, cross;       // padded batch (rows a multiple of 8) x d, and x n
  Eigen::VectorXd w, s, t, zero_u; // per query: r'R^-1 (ys - beta), ||L^-1 r||^2, 1'R^-1 r
  Eigen::VectorXd scratch;         // the forward substitution's solved values
  Eigen::VectorXd mean, variance;  // for callers that want them kept here
};

// Mean and variance (caller's units) at the rows of Xq (m x d), the whole batch at once: the
// cross-correlations as one matrix, the mean as one product, and ||L^-1 r||^2 by a batched
// forward substitution. Variance is clamped at 0. Every sum runs in a fixed order, so the
// same model and queries give the same bits on every x86-64 CPU and build (fixed_order.hpp).
void predict(const KrigingModel& model, const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
             Eigen::VectorXd& variance);
void predict(const KrigingModel& model, const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
             Eigen::VectorXd& variance, PredictWorkspace& workspace);

// Concentrated log-likelihood of (X, y) at the given length-scales and nugget (jitter and
// standardization as fit_kriging uses them) and, if `gradient` is non-null, its gradient with
// respect to the log length-scales (d values) followed, if with_nugget, by the derivative with
// respect to log nugget. Exposed for tests (finite differences) and for diagnostics.
double kriging_log_likelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Box& domain,
                              const KrigingOptions& options, const Eigen::VectorXd& length_scales, double nugget,
                              Eigen::VectorXd* gradient = nullptr, bool with_nugget = false);

// Correlation as a function of squared scaled distance q = ||(a - b)/l||^2.
double correlation_of_sqdist(Correlation c, double q);

}  // namespace egompc::engine
