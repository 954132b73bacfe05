#include "engine/gp/kriging.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/error.hpp"
#include "engine/gp/latin_hypercube.hpp"
#include "engine/io/rng.hpp"

using namespace egompc::engine;

namespace {

KrigingOptions options_for(Correlation c, Trend t, double ls = 1.0) {
  KrigingOptions o;
  o.correlation = c;
  o.trend = t;
  o.length_scale = ls;
  return o;
}

Eigen::VectorXd test_function(const Eigen::MatrixXd& X) {
  Eigen::VectorXd y(X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i) y[i] = std::sin(3.0 * X(i, 0)) + X.row(i).squaredNorm() + 10.0;
  return y;
}

struct Case {
  Correlation c;
  Trend t;
};
const Case kCases[] = {{Correlation::SquaredExponential, Trend::Zero},
                       {Correlation::SquaredExponential, Trend::Constant},
                       {Correlation::Matern52, Trend::Zero},
                       {Correlation::Matern52, Trend::Constant}};

// Brute force, straight from the formulas with a dense inverse (no Cholesky, no batching).
void dense_reference(const KrigingModel& m, const Eigen::VectorXd& xq, double& mean, double& var) {
  const int n = m.n();
  const Eigen::MatrixXd S = m.domain.to_scaled(m.X);
  const Eigen::RowVectorXd sq = m.domain.to_scaled(xq.transpose());
  Eigen::MatrixXd R(n, n);
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double q = ((S.row(i) - S.row(j)).array() / m.length_scales.transpose().array()).square().sum();
      R(i, j) = correlation_of_sqdist(m.options.correlation, q) + (i == j ? m.nugget + m.jitter : 0.0);
    }
    r[i] = correlation_of_sqdist(m.options.correlation,
                                 ((S.row(i) - sq).array() / m.length_scales.transpose().array()).square().sum());
  }
  const Eigen::MatrixXd Ri = R.inverse();
  const double mu = m.y.mean();
  const double sd = std::sqrt((m.y.array() - mu).square().mean());
  const Eigen::VectorXd ys = (m.y.array() - mu) / sd;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(n);
  const double beta = m.options.trend == Trend::Constant ? one.dot(Ri * ys) / one.dot(Ri * one) : 0.0;
  const Eigen::VectorXd res = ys - beta * one;
  const double s2 = res.dot(Ri * res) / n;
  mean = mu + sd * (beta + r.dot(Ri * res));
  double v = 1.0 - r.dot(Ri * r);
  if (m.options.trend == Trend::Constant) v += std::pow(1.0 - one.dot(Ri * r), 2) / one.dot(Ri * one);
  var = sd * sd * s2 * v;
}

}  // namespace

TEST(Kriging, InterpolatesDesignPoints) {
  Rng rng(3);
  const Box box = Box::cube(3, -2.0, 2.0);
  const Eigen::MatrixXd X = latin_hypercube(20, box, rng);
  const Eigen::VectorXd y = test_function(X);
  for (const auto& c : kCases) {
    const KrigingModel m = fit_kriging(X, y, box, options_for(c.c, c.t));
    Eigen::VectorXd mean, var;
    predict(m, X, mean, var);
    for (int i = 0; i < m.n(); ++i) {
      EXPECT_NEAR(mean[i], y[i], 1e-6) << "point " << i;
      EXPECT_LT(var[i], 1e-8 * m.process_variance()) << "point " << i;
    }
  }
}

TEST(Kriging, VarianceTendsToProcessVarianceFarFromData) {
  // Design points in one corner, short length-scale: the opposite corner is "far".
  Eigen::MatrixXd X(4, 2);
  X << 0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 0.1, 0.1;
  Eigen::VectorXd y(4);
  y << 1.0, 2.0, 4.0, 3.0;
  const Box box = Box::cube(2, 0.0, 1.0);
  Eigen::MatrixXd far(1, 2);
  far << 1.0, 1.0;
  for (const auto& c : kCases) {
    const KrigingModel m = fit_kriging(X, y, box, options_for(c.c, c.t, 0.05));
    Eigen::VectorXd mean, var;
    predict(m, far, mean, var);
    // Simple Kriging: sigma^2; ordinary adds the trend's uncertainty sigma^2 / 1'R^-1 1.
    const double expected = m.process_variance() * (c.t == Trend::Constant ? 1.0 + 1.0 / m.one_rinv_one : 1.0);
    EXPECT_NEAR(var[0], expected, 1e-9 * expected);
    EXPECT_NEAR(mean[0], m.y_mean + m.y_std * m.beta, 1e-9);
  }
}

// Expected values computed independently in plain Python (explicit 3x3 inverse of R) for
// X = {0, 0.5, 1} in [0, 1] (scaled -1, 0, 1), y = {1, 3, 2}, squared exponential, l = 1,
// query x = 0.25.
TEST(Kriging, SimpleKrigingMatchesHandComputedThreePointExample) {
  Eigen::MatrixXd X(3, 1);
  X << 0.0, 0.5, 1.0;
  Eigen::VectorXd y(3);
  y << 1.0, 3.0, 2.0;
  const KrigingModel m = fit_kriging(X, y, Box::cube(1, 0.0, 1.0), options_for(Correlation::SquaredExponential, Trend::Zero));
  Eigen::MatrixXd q(1, 1);
  q << 0.25;
  Eigen::VectorXd mean, var;
  predict(m, q, mean, var);
  EXPECT_NEAR(mean[0], 2.1815641970180053, 1e-9);
  EXPECT_NEAR(var[0], 0.0459643115806875, 1e-9);
}

TEST(Kriging, OrdinaryKrigingMatchesHandComputedThreePointExample) {
  Eigen::MatrixXd X(3, 1);
  X << 0.0, 0.5, 1.0;
  Eigen::VectorXd y(3);
  y << 1.0, 3.0, 2.0;
  const KrigingModel m =
      fit_kriging(X, y, Box::cube(1, 0.0, 1.0), options_for(Correlation::SquaredExponential, Trend::Constant));
  Eigen::MatrixXd q(1, 1);
  q << 0.25;
  Eigen::VectorXd mean, var;
  predict(m, q, mean, var);
  EXPECT_NEAR(mean[0], 2.1928822770133354, 1e-9);
  EXPECT_NEAR(var[0], 0.04166888556940177, 1e-9);
}

TEST(Kriging, BatchedPredictionMatchesDenseInverseOnRandomData) {
  // Design sizes around the prediction kernel's blocks of 6 rows; batches around its chunks of
  // 8 and its groups of 3 chunks.
  Rng rng(11);
  Eigen::VectorXd lo(3), hi(3);
  lo << -1.0, 0.0, 10.0;
  hi << 2.0, 0.5, 30.0;
  const Box box(lo, hi);
  for (const int n : {2, 3, 5, 6, 7, 13, 17}) {
    const Eigen::MatrixXd X = latin_hypercube(n, box, rng);
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y[i] = rng.normal() * 5.0 + 100.0;
    for (const int q : {1, 8, 9, 24, 33, 49}) {
      const Eigen::MatrixXd Q = latin_hypercube(q, box, rng);
      for (const auto& c : kCases) {
        KrigingOptions o = options_for(c.c, c.t, 0.7);
        o.nugget = 1e-6;
        Eigen::VectorXd ls(3);
        ls << 0.6, 1.3, 2.2;
        const KrigingModel m = assemble_kriging(X, y, box, o, {ls, o.nugget});
        Eigen::VectorXd mean, var;
        predict(m, Q, mean, var);
        ASSERT_EQ(mean.size(), q);
        ASSERT_EQ(var.size(), q);
        for (int k = 0; k < q; ++k) {
          double rm, rv;
          dense_reference(m, Q.row(k).transpose(), rm, rv);
          EXPECT_NEAR(mean[k], rm, 1e-7 * std::abs(rm)) << "n " << n << ", batch " << q << ", point " << k;
          EXPECT_NEAR(var[k], rv, 1e-7 * m.process_variance()) << "n " << n << ", batch " << q << ", point " << k;
        }
      }
    }
  }
}

TEST(Kriging, APredictionDoesNotDependOnTheRestOfItsBatch) {
  // Each query is computed on its own lane: alone or among others, bit for bit the same
  // (so a search's results do not depend on how it batches its candidates).
  Rng rng(5);
  const Box box(Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0));
  const Eigen::MatrixXd X = latin_hypercube(23, box, rng);
  const Eigen::VectorXd y = test_function(X);
  const Eigen::MatrixXd Q = latin_hypercube(21, box, rng);
  for (const auto& c : kCases) {
    const KrigingModel m = assemble_kriging(X, y, box, options_for(c.c, c.t, 0.8), {Eigen::VectorXd::Constant(4, 0.8), 0.0});
    Eigen::VectorXd mean, var, m1, v1;
    predict(m, Q, mean, var);
    for (int k = 0; k < Q.rows(); ++k) {
      predict(m, Q.row(k), m1, v1);
      EXPECT_EQ(m1[0], mean[k]) << k;
      EXPECT_EQ(v1[0], var[k]) << k;
    }
  }
}

TEST(Kriging, LikelihoodGradientMatchesFiniteDifferences) {
  Rng rng(5);
  const Box box = Box::cube(3, 0.0, 1.0);
  const Eigen::MatrixXd X = latin_hypercube(25, box, rng);
  const Eigen::VectorXd y = test_function(X);
  Eigen::VectorXd ls(3);
  ls << 0.4, 0.9, 1.7;
  const double nugget = 1e-3;
  for (const auto& c : kCases) {
    const KrigingOptions o = options_for(c.c, c.t);
    Eigen::VectorXd g;
    kriging_log_likelihood(X, y, box, o, ls, nugget, &g, true);
    ASSERT_EQ(g.size(), 4);
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      auto at = [&](double step) {
        Eigen::VectorXd l = ls;
        double nu = nugget;
        if (k < 3) l[k] *= std::exp(step);
        else nu *= std::exp(step);
        return kriging_log_likelihood(X, y, box, o, l, nu, nullptr, true);
      };
      const double fd = (at(h) - at(-h)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-5 * (1.0 + std::abs(fd))) << "parameter " << k;
    }
  }
}

TEST(Kriging, MaximumLikelihoodRecoversLengthScalesOfAKnownProcess) {
  // Draw y ~ GP(0, R) with anisotropic length-scales (0.3, 1.2) on 120 points of [-1,1]^2.
  Rng rng(2024);
  const Box box = Box::cube(2, -1.0, 1.0);
  const Eigen::MatrixXd X = latin_hypercube(120, box, rng);
  Eigen::VectorXd truth(2);
  truth << 0.3, 1.2;
  const int n = static_cast<int>(X.rows());
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      R(i, j) = correlation_of_sqdist(Correlation::Matern52,
                                      ((X.row(i) - X.row(j)).array() / truth.transpose().array()).square().sum()) +
                (i == j ? 1e-8 : 0.0);
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = rng.normal();
  const Eigen::VectorXd y = Eigen::MatrixXd(R.llt().matrixL()) * z;
  KrigingOptions o = options_for(Correlation::Matern52, Trend::Constant);
  o.length_scale_mode = LengthScaleMode::MaximumLikelihood;
  const KrigingModel m = fit_kriging(X, y, box, o);
  EXPECT_GT(m.likelihood_evaluations, 0);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(std::log(m.length_scales[k]), std::log(truth[k]), std::log(1.35)) << k;
  // The ML estimate beats the truth's likelihood (it is the maximum, after all).
  EXPECT_GE(m.log_likelihood, kriging_log_likelihood(X, y, box, o, truth, 0.0) - 1e-9);
}

TEST(Kriging, DuplicatedDesignPointsFitThroughJitter) {
  Eigen::MatrixXd X(5, 2);
  X << 0.1, 0.2, 0.5, 0.5, 0.5, 0.5, 0.9, 0.1, 0.5, 0.5;  // the same point three times
  Eigen::VectorXd y(5);
  y << 1.0, 2.0, 2.0, 0.5, 2.0;
  KrigingOptions o;
  o.initial_jitter = 1e-18;  // below rounding: the factor must not be trusted there
  const KrigingModel m = fit_kriging(X, y, Box::cube(2, 0.0, 1.0), o);
  EXPECT_GT(m.jitter, o.initial_jitter);  // escalated
  EXPECT_LE(m.jitter, o.max_jitter);
  Eigen::VectorXd mean, var;
  predict(m, X, mean, var);
  EXPECT_TRUE(mean.allFinite());
  EXPECT_NEAR(mean[1], 2.0, 1e-3);
}

TEST(Kriging, AFactorizationThatNoAllowedJitterSavesIsANumericalFailureNotBadInput) {
  // The same point twice with different values: R is singular, and with the jitter capped far
  // below what it needs the fit fails. The input is valid; the failure is ours (exit 1, not 2).
  Eigen::MatrixXd X(3, 2);
  X << 0.1, 0.2, 0.5, 0.5, 0.5, 0.5;
  Eigen::VectorXd y(3);
  y << 1.0, 2.0, 3.0;
  KrigingOptions o;
  o.initial_jitter = 1e-18;
  o.max_jitter = 1e-17;
  try {
    fit_kriging(X, y, Box::cube(2, 0.0, 1.0), o);
    ADD_FAILURE() << "a singular matrix was factored";
  } catch (const InputError& e) {
    ADD_FAILURE() << "reported as bad input: " << e.what();
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.where(), "kriging");
    EXPECT_NE(std::string(e.what()).find("not positive definite even with jitter 1e-17"), std::string::npos) << e.what();
    const SystemError& as_system = e;  // app/ turns every SystemError into exit 1
    EXPECT_NE(std::string(as_system.what()).find("kriging: "), std::string::npos);
  }
  o.max_jitter = 1e-2;  // what the default allows: the fit goes through
  EXPECT_NO_THROW(fit_kriging(X, y, Box::cube(2, 0.0, 1.0), o));
}

TEST(Kriging, IncrementalUpdateEqualsRefit) {
  Rng rng(8);
  const Box box = Box::cube(4, -1.0, 1.0);
  const Eigen::MatrixXd X = latin_hypercube(30, box, rng);
  const Eigen::VectorXd y = test_function(X);
  const Eigen::MatrixXd Q = latin_hypercube(10, box, rng);
  for (const auto& c : kCases) {
    const KrigingOptions o = options_for(c.c, c.t, 0.8);
    KrigingModel inc = fit_kriging(X.topRows(20), y.head(20), box, o);
    for (int i = 20; i < 30; ++i) add_point(inc, X.row(i).transpose(), y[i]);
    const KrigingModel ref = assemble_kriging(X, y, box, o, {inc.length_scales, inc.nugget, inc.jitter});
    EXPECT_EQ(inc.n(), 30);
    EXPECT_NEAR((inc.L - ref.L).cwiseAbs().maxCoeff(), 0.0, 1e-10);
    EXPECT_NEAR(inc.sigma2, ref.sigma2, 1e-9 * ref.sigma2);
    EXPECT_NEAR(inc.beta, ref.beta, 1e-9);
    Eigen::VectorXd m1, v1, m2, v2;
    predict(inc, Q, m1, v1);
    predict(ref, Q, m2, v2);
    EXPECT_LT((m1 - m2).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((v1 - v2).cwiseAbs().maxCoeff(), 1e-8 * ref.process_variance());
  }
}

TEST(Kriging, RebuildFromRecordedHyperParametersIsBitIdentical) {
  Rng rng(9);
  const Box box = Box::cube(3, -1.0, 1.0);
  const Eigen::MatrixXd X = latin_hypercube(25, box, rng);
  const Eigen::VectorXd y = test_function(X);
  KrigingOptions o = options_for(Correlation::Matern52, Trend::Constant);
  o.length_scale_mode = LengthScaleMode::MaximumLikelihood;
  o.estimate_nugget = true;
  const KrigingModel fitted = fit_kriging(X, y, box, o);
  const KrigingModel rebuilt = assemble_kriging(X, y, box, o, fitted.hyper());
  EXPECT_TRUE(fitted.L == rebuilt.L);
  EXPECT_TRUE(fitted.alpha == rebuilt.alpha);
  EXPECT_EQ(fitted.sigma2, rebuilt.sigma2);
}

TEST(Kriging, BadInputThrowsWithTheProblemNamed) {
  const Box box = Box::cube(2, 0.0, 1.0);
  Eigen::MatrixXd X(3, 2);
  X << 0.1, 0.1, 0.5, 0.5, 0.9, 0.2;
  Eigen::VectorXd y(3);
  y << 1.0, 2.0, 3.0;
  const KrigingOptions o;
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { fit_kriging(X, y.head(2), box, o); }).find("3 rows but y has 2"), std::string::npos);
  EXPECT_NE(message([&] { fit_kriging(X.topRows(1), y.head(1), box, o); }).find("at least 2 points"), std::string::npos);
  Eigen::VectorXd bad = y;
  bad[1] = std::nan("");
  EXPECT_NE(message([&] { fit_kriging(X, bad, box, o); }).find("y[1]: must be finite"), std::string::npos);
  EXPECT_NE(message([&] { fit_kriging(X, y, Box::cube(3, 0.0, 1.0), o); }).find("dimension 3"), std::string::npos);
  KrigingOptions neg;
  neg.length_scale = -1.0;
  EXPECT_NE(message([&] { fit_kriging(X, y, box, neg); }).find("kriging.length_scale: must be > 0"), std::string::npos);
}

TEST(Kriging, OptionsRoundTripThroughJsonAndRejectUnknownKeys) {
  KrigingOptions o;
  o.correlation = Correlation::Matern52;
  o.trend = Trend::Constant;
  o.length_scale_mode = LengthScaleMode::MaximumLikelihood;
  o.nugget = 1e-6;
  const Json j = to_json(o);
  EXPECT_EQ(to_json(kriging_options_from_json(j)), j);
  Json typo = j;
  typo["lenght_scale"] = 2.0;
  try {
    kriging_options_from_json(typo);
    FAIL() << "typo accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "kriging.lenght_scale");
    EXPECT_NE(std::string(e.what()).find("did you mean \"length_scale\""), std::string::npos) << e.what();
  }
}
