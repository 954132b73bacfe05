#include "engine/opt/ego.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "engine/io/error.hpp"
#include "engine/gp/expected_improvement.hpp"
#include "engine/opt/test_problems.hpp"

using namespace egompc::engine;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median over seeds of the gap to the known minimum, for EGO and for random search with
// EGO's budget, using the same seeds.
void compare_with_random_search(const TestProblem& p, const EgoOptions& o, int seeds, double& ego_gap, double& rs_gap) {
  std::vector<double> ego, rs;
  const EgoSolver solver(o);
  const RandomSearchSolver baseline(o);
  for (int s = 1; s <= seeds; ++s) {
    Rng r1(s), r2(s);
    ego.push_back(solver.minimize(p.f, p.box, r1, {}).y_best - p.minimum);
    rs.push_back(baseline.minimize(p.f, p.box, r2, {}).y_best - p.minimum);
  }
  ego_gap = median(ego);
  rs_gap = median(rs);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no exception";
}

}  // namespace

TEST(Ego, BeatsRandomSearchWithTheSameBudgetOnBranin) {
  for (const EgoOptions& o : {paper_ego_options(), ml_ego_options()}) {
    double ego, rs;
    // Paper mode only beats random search on Branin by a median gap of ~0.6 against ~0.8-1.5:
    // 41 seeds keep that comparison stable (checked on five disjoint seed ranges).
    compare_with_random_search(branin_problem(), o, 41, ego, rs);
    EXPECT_LT(ego, rs) << to_json(o).dump();
  }
}

TEST(Ego, BeatsRandomSearchWithTheSameBudgetOnHartmann6) {
  EgoOptions o = ml_ego_options();
  double ego, rs;
  compare_with_random_search(hartmann6_problem(), o, 11, ego, rs);
  EXPECT_LT(ego, rs);
}

TEST(Ego, HistoryRecordsTheBudgetAndWhereEachPointCameFrom) {
  const TestProblem p = uav_problem(3);
  EgoOptions o = ml_ego_options();
  Rng rng(7);
  WarmStart warm;
  warm.points = Eigen::MatrixXd::Zero(1, 3);
  const SolveResult r = ego_minimize(p.f, p.box, o, rng, warm);
  ASSERT_EQ(r.iterations.size(), 10u);
  EXPECT_EQ(std::count(r.origin.begin(), r.origin.end(), -1), 1);
  EXPECT_EQ(std::count(r.origin.begin(), r.origin.end(), 0), 29) << "the warm point is one of the n0 = 30";
  int skipped = 0;
  for (const auto& it : r.iterations) skipped += it.skipped;
  EXPECT_EQ(r.evaluations, 30 + 10 - skipped);
  EXPECT_EQ(r.X.rows(), r.evaluations);
  for (int k = 1; k <= 10; ++k) {
    const auto& it = r.iterations[static_cast<std::size_t>(k - 1)];
    EXPECT_EQ(it.iteration, k);
    EXPECT_EQ(it.length_scales.size(), 3);
    EXPECT_EQ(it.exploit, k > 10 - o.exploit_last);
    if (!it.skipped) {
      EXPECT_EQ(std::count(r.origin.begin(), r.origin.end(), k), 1);
    }
  }
  // The answer is the best evaluated point.
  Eigen::Index best;
  r.y.minCoeff(&best);
  EXPECT_EQ(r.y_best, r.y[best]);
  EXPECT_TRUE(r.x_best == r.X.row(best).transpose());
  EXPECT_EQ(p.f(r.x_best), r.y_best);
}

TEST(Ego, TheWarmStartsHyperParametersSeedTheFirstFitOnlyWhenAsked) {
  const TestProblem p = uav_problem(3);
  WarmStart warm;
  warm.points = Eigen::MatrixXd::Zero(1, 3);
  WarmStart warm_hyper = warm;
  warm_hyper.hyper.length_scales = Eigen::Vector3d(0.3, 0.4, 0.5);
  warm_hyper.hyper.nugget = 1e-4;
  auto solve = [&](const EgoOptions& o, const WarmStart& w) {
    Rng rng(5);
    return ego_minimize(p.f, p.box, o, rng, w);
  };
  // ml mode: a cold first fit, the same solve as with no hyper-parameters at all.
  EgoOptions o = ml_ego_options();
  ASSERT_FALSE(o.warm_start_hyper);
  const SolveResult cold = solve(o, warm_hyper);
  const SolveResult none = solve(o, warm);
  EXPECT_TRUE(cold.X == none.X);
  EXPECT_TRUE(cold.iterations.front().length_scales == none.iterations.front().length_scales);
  // Asked to: one start from the given length-scales, at most ml_warm_evaluations of the likelihood.
  o.warm_start_hyper = true;
  const SolveResult seeded = solve(o, warm_hyper);
  EXPECT_LE(seeded.iterations.front().likelihood_evaluations, o.kriging.ml_warm_evaluations);
  EXPECT_GT(cold.iterations.front().likelihood_evaluations, o.kriging.ml_warm_evaluations)
      << "a cold fit runs up to ml_max_evaluations";
  EXPECT_FALSE(seeded.iterations.front().length_scales == cold.iterations.front().length_scales);
  // Without hyper-parameters in the warm start the option changes nothing.
  EXPECT_TRUE(solve(o, warm).X == none.X);
}

TEST(Ego, AWarmDesignRegionDrawsTheDesignRoundTheLastPlan) {
  const TestProblem p = uav_problem(6);
  const Box& box = p.box;
  WarmStart warm;
  warm.points = Eigen::MatrixXd(1, 6);
  warm.points << 0.9, -0.9, 0.2, 0.0, -0.3, 1.0;  // on the box's edge in its last coordinate
  auto solve = [&](const EgoOptions& o, const WarmStart& w) {
    Rng rng(3);
    return ego_minimize(p.f, box, o, rng, w);
  };
  EgoOptions o = ml_ego_options();
  const int n0 = o.initial_points_for(6) - 1;  // the warm point is one of the design's points
  auto design = [&](const SolveResult& r) { return r.X.middleRows(1, n0); };
  // The region: within 0.25 half-ranges of the warm point, each coordinate, clipped to the box.
  const Eigen::VectorXd half_range = 0.25 * 0.5 * (box.hi - box.lo);
  const Eigen::VectorXd lo = (warm.points.row(0).transpose() - half_range).cwiseMax(box.lo);
  const Eigen::VectorXd hi = (warm.points.row(0).transpose() + half_range).cwiseMin(box.hi);
  auto inside = [&](const Eigen::RowVectorXd& x) {
    return (x.transpose().array() >= lo.array()).all() && (x.transpose().array() <= hi.array()).all();
  };
  const SolveResult plain = solve(o, warm);
  o.warm_design_region = 0.25;
  const SolveResult local = solve(o, warm);
  o.warm_design_fraction = 0.5;
  const SolveResult half = solve(o, warm);
  ASSERT_EQ(plain.origin[1], 0);
  ASSERT_EQ(local.evaluations, plain.evaluations);  // the same budget
  int plain_in = 0, local_in = 0, half_in = 0;
  for (int i = 0; i < n0; ++i) {
    plain_in += inside(design(plain).row(i));
    local_in += inside(design(local).row(i));
    half_in += inside(design(half).row(i));
  }
  EXPECT_EQ(local_in, n0);
  EXPECT_GE(half_in, n0 / 2);
  EXPECT_LT(half_in, n0);        // the other half spans the box
  EXPECT_LT(plain_in, n0 / 10);  // a box 0.25^6 of the whole holds few of a plain design's
  // A Latin hypercube in the region: each coordinate's n0 values fall one in each of n0 equal
  // slices of the region's side.
  for (int j = 0; j < 6; ++j) {
    std::vector<int> slices(static_cast<std::size_t>(n0), 0);
    for (int i = 0; i < n0; ++i) {
      const double t = (design(local)(i, j) - lo[j]) / (hi[j] - lo[j]);
      ++slices[static_cast<std::size_t>(std::min(n0 - 1, static_cast<int>(t * n0)))];
    }
    EXPECT_EQ(*std::max_element(slices.begin(), slices.end()), 1) << "coordinate " << j;
  }
  // Without a warm start the option changes nothing; bad values name the field.
  EXPECT_TRUE(solve(o, {}).X == solve(ml_ego_options(), {}).X);
  o.warm_design_fraction = 0.0;
  EXPECT_NE(message_of([&] { o.validate(); }).find("ego.warm_design_fraction"), std::string::npos);
  o.warm_design_fraction = 1.0;
  o.warm_design_region = -1.0;
  EXPECT_NE(message_of([&] { o.validate(); }).find("ego.warm_design_region"), std::string::npos);
}

TEST(Ego, SameSeedSameHistoryBitForBit) {
  const TestProblem p = hartmann6_problem();
  for (const EgoOptions& o : {paper_ego_options(), ml_ego_options()}) {
    Rng a(99), b(99), c(100);
    const SolveResult ra = ego_minimize(p.f, p.box, o, a);
    const SolveResult rb = ego_minimize(p.f, p.box, o, b);
    const SolveResult rc = ego_minimize(p.f, p.box, o, c);
    EXPECT_TRUE(ra.X == rb.X);
    EXPECT_TRUE(ra.y == rb.y);
    EXPECT_EQ(ra.origin, rb.origin);
    for (std::size_t k = 0; k < ra.iterations.size(); ++k) {
      EXPECT_TRUE(ra.iterations[k].length_scales == rb.iterations[k].length_scales);
      EXPECT_EQ(ra.iterations[k].ei_max, rb.iterations[k].ei_max);
    }
    EXPECT_FALSE(ra.X == rc.X);
  }
}

TEST(Ego, EachIterationsModelRebuildsExactlyFromTheHistory) {
  const TestProblem p = uav_problem(2);
  EgoOptions winsorized = ml_ego_options();
  winsorized.winsorize_quantile = 0.5;  // the rebuild must cap the values as the solve did
  for (const EgoOptions& o : {paper_ego_options(), ml_ego_options(), winsorized}) {
    Rng rng(3);
    const SolveResult r = ego_minimize(p.f, p.box, o, rng);
    // Through JSON too, as a renderer reading trace.json would.
    const SolveResult back = solve_result_from_json(to_json(r));
    for (int k = 0; k < static_cast<int>(back.iterations.size()); ++k) {
      const auto& it = back.iterations[static_cast<std::size_t>(k)];
      const KrigingModel m = ego_model_at(back, k, p.box, o.kriging);
      EXPECT_EQ(m.n(), it.design_size);
      EXPECT_EQ(m.sigma2, it.sigma2) << "iteration " << k;
      ExpectedImprovement ei(m);
      EXPECT_EQ(ei(it.x_next.transpose())[0], it.ei_max) << "iteration " << k;
    }
  }
}

TEST(Ego, WinsorizingCapsTheValuesTheModelSeesNotTheHistory) {
  // The cap: the value of rank floor(q (n - 1)) among the sorted values; off at 0 and 1.
  Eigen::VectorXd v(5);
  v << 5, 1, 4, 2, 3;
  EXPECT_EQ(winsorize_cap(v, 0.5), 3.0);
  EXPECT_EQ(winsorize_cap(v, 0.8), 4.0);
  EXPECT_EQ(winsorize_cap(v, 0.1), 1.0);
  EXPECT_EQ(winsorize_cap(v, 0.0), INFINITY);
  EXPECT_EQ(winsorize_cap(v, 1.0), INFINITY);
  // A cliff: a penalty of 1000 on half of Branin's box, as a zone adds to a plan's cost.
  const TestProblem b = branin_problem();
  const Objective cliff = [&](const Eigen::VectorXd& x) { return b.f(x) + (x[0] > 2.5 ? 1000.0 : 0.0); };
  EgoOptions o = ml_ego_options();
  o.iterations = 20;
  o.refit_every = 5;
  o.winsorize_quantile = 0.5;
  Rng rng(4);
  const SolveResult r = ego_minimize(cliff, b.box, o, rng);
  ASSERT_EQ(r.iterations.size(), 20u);
  EXPECT_GT(r.y.maxCoeff(), 1000.0);  // the history keeps the values as observed
  double cap = 0.0;
  for (int k = 0; k < 20; ++k) {
    const EgoIteration& it = r.iterations[static_cast<std::size_t>(k)];
    if (it.refit) cap = winsorize_cap(r.y.head(it.design_size), 0.5);  // a fit takes the median of the values so far
    EXPECT_EQ(it.refit, k % 5 == 0) << "iteration " << k;
    EXPECT_EQ(it.y_cap, cap) << "iteration " << k;  // points added between fits are capped alike
    const KrigingModel m = ego_model_at(r, k, b.box, o.kriging);
    EXPECT_TRUE(m.y == r.y.head(it.design_size).cwiseMin(cap)) << "iteration " << k;
    EXPECT_EQ(it.y_min, r.y.head(it.design_size).minCoeff()) << "iteration " << k;  // EI's y_min is not capped
  }
  EXPECT_LT(cap, 1000.0);  // more than half the values are off the cliff's top
  // Recorded in the JSON only when on; a bad value names the field.
  EXPECT_TRUE(to_json(r)["iterations"][0].contains("y_cap"));
  Rng rng2(4);
  EXPECT_FALSE(to_json(ego_minimize(cliff, b.box, ml_ego_options(), rng2))["iterations"][0].contains("y_cap"));
  Json bad = to_json(r);
  bad["iterations"][3]["y_cap"] = "high";
  EXPECT_NE(message_of([&] { solve_result_from_json(bad); }).find("iterations[3].y_cap"), std::string::npos);
  o.winsorize_quantile = 1.5;
  EXPECT_NE(message_of([&] { o.validate(); }).find("ego.winsorize_quantile"), std::string::npos);
}

TEST(Ego, APolishSearchesLocallyFromTheBestPointAfterTheIterations) {
  const TestProblem p = uav_problem(5);
  EgoOptions o = ml_ego_options();
  const int d = 5, B = o.evaluations_for(d);
  o.polish_evaluations = 120;
  EXPECT_EQ(o.evaluations_for(d), B + 120) << "the local search is part of the budget";
  EXPECT_EQ(RandomSearchSolver(o).evaluations_for(d), B + 120) << "the baselines get the same budget";
  Rng r1(3), r2(3);
  const SolveResult plain = ego_minimize(p.f, p.box, ml_ego_options(), r1);
  const SolveResult r = ego_minimize(p.f, p.box, o, r2);
  const int n = static_cast<int>(plain.y.size());
  // The EI iterations are untouched; the local search comes after them, from their best point.
  ASSERT_EQ(r.iterations.size(), plain.iterations.size());
  EXPECT_TRUE(r.X.topRows(n) == plain.X);
  EXPECT_TRUE(r.y.head(n) == plain.y);
  ASSERT_EQ(r.y.size(), n + 120);
  for (int k = 0; k < static_cast<int>(r.y.size()); ++k) EXPECT_EQ(r.origin[static_cast<std::size_t>(k)] == -2, k >= n) << k;
  EXPECT_TRUE(r.X.row(n).transpose() == plain.x_best) << "Nelder-Mead's first point is the best point so far";
  EXPECT_LE((r.X.row(n + 1) - r.X.row(n)).cwiseAbs().maxCoeff(), o.polish_step * (p.box.hi - p.box.lo).maxCoeff() + 1e-12)
      << "its first simplex is polish_step of each range";
  for (int k = n; k < static_cast<int>(r.y.size()); ++k) {
    EXPECT_TRUE(p.box.contains(r.X.row(k).transpose())) << k;
    EXPECT_EQ(p.f(r.X.row(k).transpose()), r.y[k]) << k;
  }
  EXPECT_LT(r.y_best, plain.y_best) << "on a smooth problem the local search improves on EGO's best point";
  EXPECT_EQ(r.y_best, r.y.minCoeff());
  const KrigingModel last = ego_model_at(r, static_cast<int>(r.iterations.size()) - 1, p.box, o.kriging);
  EXPECT_EQ(last.n(), r.iterations.back().design_size) << "no iteration's model holds the local search's points";
  // Deterministic; the origins survive JSON; an origin below -2 names its index.
  Rng r3(3);
  EXPECT_EQ(to_json(ego_minimize(p.f, p.box, o, r3), false), to_json(r, false));
  const SolveResult back = solve_result_from_json(to_json(r));
  EXPECT_EQ(back.origin, r.origin);
  Json bad = to_json(r);
  bad["origin"][2] = -3;
  EXPECT_NE(message_of([&] { solve_result_from_json(bad); }).find("origin[2]: expected an integer >= -2"), std::string::npos);
  // The time budget stops it too.
  const Objective slow = [&](const Eigen::VectorXd& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return p.f(x);
  };
  EgoOptions q = paper_ego_options();
  q.initial_points = 5;
  q.iterations = 0;
  q.polish_evaluations = 100000;
  q.time_budget_ms = 100.0;  // the 5 design points take about 5 ms: the search always starts
  Rng r4(1);
  const SolveResult timed = ego_minimize(slow, p.box, q, r4);
  EXPECT_TRUE(timed.hit_time_budget);
  EXPECT_GT(std::count(timed.origin.begin(), timed.origin.end(), -2), 0);
  EXPECT_LT(timed.evaluations, 5 + 1000);
  // Bounds.
  o.polish_step = 0.0;
  EXPECT_NE(message_of([&] { o.validate(); }).find("ego.polish_step"), std::string::npos);
  o.polish_step = 0.01;
  o.polish_evaluations = -1;
  EXPECT_NE(message_of([&] { o.validate(); }).find("ego.polish_evaluations"), std::string::npos);
}

TEST(Ego, TimeBudgetStopsEarlyAndReturnsTheBestSoFar) {
  const TestProblem p = branin_problem();
  const Objective slow = [&](const Eigen::VectorXd& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return p.f(x);
  };
  EgoOptions o;
  o.time_budget_ms = 15.0;
  Rng rng(1);
  const SolveResult r = ego_minimize(slow, p.box, o, rng);
  EXPECT_TRUE(r.hit_time_budget);
  EXPECT_EQ(r.status, SolveStatus::TimeBudget);
  EXPECT_LT(r.evaluations, 30);
  EXPECT_GE(r.evaluations, 2);
  EXPECT_EQ(r.y_best, r.y.minCoeff());
  // Without the budget the same solve runs to the end.
  o.time_budget_ms = 0.0;
  Rng rng2(1);
  const SolveResult full = ego_minimize(p.f, p.box, o, rng2);
  EXPECT_FALSE(full.hit_time_budget);
  EXPECT_EQ(full.iterations.size(), 10u);
}

TEST(Ego, BadInputGetsAMessageNamingTheProblem) {
  const TestProblem p = branin_problem();
  Rng rng(1);
  const EgoOptions ok;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, Box(Eigen::VectorXd(0), Eigen::VectorXd(0)), ok, rng); })
                .find("dimension must be >= 1"),
            std::string::npos);
  EXPECT_NE(message_of([&] { ego_minimize(p.f, Box::cube(2, 1.0, -1.0), ok, rng); }).find("lower < upper"),
            std::string::npos);
  Box inf_box = Box::cube(2, 0.0, 1.0);
  inf_box.hi[1] = INFINITY;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, inf_box, ok, rng); }).find("must be finite"), std::string::npos);
  EgoOptions o = ok;
  o.initial_points = 1;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, p.box, o, rng); }).find("ego.initial_points: must be in [2, 10000], got 1"),
            std::string::npos);
  o = ok;
  o.iterations = -1;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, p.box, o, rng); }).find("ego.iterations"), std::string::npos);
  o = ok;
  o.ars.evaluations = -10;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, p.box, o, rng); }).find("ego.ars.evaluations"), std::string::npos);
  o = ok;
  o.trust_region = -0.1;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, p.box, o, rng); }).find("ego.trust_region: must be >= 1e-06, or 0 (the whole box), got -0.1"),
            std::string::npos);
  o = ok;
  o.time_budget_ms = -1.0;
  EXPECT_NE(message_of([&] { ego_minimize(p.f, p.box, o, rng); }).find("ego.time_budget_ms: must be >= 0"),
            std::string::npos);
  const Objective nan_at_some = [](const Eigen::VectorXd& x) { return x[0] > 2.0 ? std::nan("") : x.squaredNorm(); };
  EXPECT_NE(message_of([&] { ego_minimize(nan_at_some, p.box, ok, rng); }).find("objective: returned NaN"),
            std::string::npos);
  const Objective inf_everywhere = [](const Eigen::VectorXd&) { return INFINITY; };
  EXPECT_NE(message_of([&] { random_search_minimize(inf_everywhere, p.box, 10, rng); }).find("returned inf"),
            std::string::npos);
  EXPECT_NE(message_of([&] { random_search_minimize(p.f, p.box, -3, rng); }).find("must be >= 1, got -3"),
            std::string::npos);
}

TEST(Ego, OptionsRoundTripThroughJson) {
  EgoOptions o = ml_ego_options();
  o.time_budget_ms = 40.0;
  o.trust_region = 0.3;
  o.ars.evaluations = 500;
  const Json j = to_json(o);
  EXPECT_EQ(to_json(ego_options_from_json(j)), j);
  Json bad = j;
  bad["ars"]["evalutions"] = 3;
  EXPECT_NE(message_of([&] { ego_options_from_json(bad); }).find("ego.ars.evalutions: unknown key (did you mean \"evaluations\"?)"),
            std::string::npos);
  bad = j;
  bad["iterations"] = "ten";
  EXPECT_NE(message_of([&] { ego_options_from_json(bad); }).find("ego.iterations: expected an integer, got a string \"ten\""),
            std::string::npos);
}

TEST(Ego, ATrustRegionKeepsEachSearchNearTheBestPointSoFar) {
  // Each iteration's new point lies within trust_region half-ranges of the best point of the
  // design its model was fit on, coordinate by coordinate; with 0, points go beyond that.
  const TestProblem p = hartmann6_problem();
  const Eigen::VectorXd half = 0.5 * (p.box.hi - p.box.lo);
  for (const double tr : {0.2, 0.0}) {
    EgoOptions o = paper_ego_options();
    o.trust_region = tr;
    double farthest = 0.0;  // in half-ranges
    for (int s = 1; s <= 3; ++s) {
      Rng rng(s);
      const SolveResult r = ego_minimize(p.f, p.box, o, rng);
      ASSERT_EQ(r.iterations.size(), 10u);
      for (const EgoIteration& it : r.iterations) {
        Eigen::Index best;
        r.y.head(it.design_size).minCoeff(&best);
        const Eigen::ArrayXd off = (it.x_next - r.X.row(best).transpose()).array().abs() / half.array();
        farthest = std::max(farthest, off.maxCoeff());
        ASSERT_TRUE(p.box.contains(it.x_next));
        // The recorded search box is that region, clipped to the box, and holds the point chosen.
        if (tr > 0.0) {
          const Box region = ego_search_box(p.box, r.X.row(best).transpose(), tr);
          ASSERT_EQ(it.search_lo.size(), 6);
          EXPECT_EQ(it.search_lo, region.lo);
          EXPECT_EQ(it.search_hi, region.hi);
          EXPECT_TRUE((it.x_next.array() >= it.search_lo.array()).all() && (it.x_next.array() <= it.search_hi.array()).all());
        } else {
          EXPECT_EQ(it.search_lo.size(), 0) << "the whole box is not recorded";
        }
      }
      // Written to JSON and read back with the rest of the result.
      const SolveResult back = solve_result_from_json(to_json(r), "solve");
      for (std::size_t k = 0; k < r.iterations.size(); ++k) {
        EXPECT_EQ(back.iterations[k].search_lo, r.iterations[k].search_lo);
        EXPECT_EQ(back.iterations[k].search_hi, r.iterations[k].search_hi);
      }
    }
    if (tr > 0.0) {
      EXPECT_LE(farthest, tr * (1.0 + 1e-12));
    } else {
      EXPECT_GT(farthest, 0.2);
    }
  }
}

TEST(Ego, TheTrustRegionHalvesTheMlGapOnTheSevenStepUavProblem) {
  // The case it was added for (bench ego, uav7, ml): the whole-box EI search spends most
  // iterations 10 to 70 above the optimum, in corners of the 7-cube; within a quarter
  // half-range of the best point it refines the minimizer instead. Measured over 40 seeds:
  // median gap 0.29 with, 0.57 without. 12 seeds here.
  const TestProblem p = uav_problem(7);
  std::vector<double> with, without;
  for (int s = 1; s <= 12; ++s) {
    EgoOptions o = ml_ego_options();
    Rng r1(s), r2(s);
    with.push_back(ego_minimize(p.f, p.box, o, r1).y_best - p.minimum);
    o.trust_region = 0.0;
    without.push_back(ego_minimize(p.f, p.box, o, r2).y_best - p.minimum);
  }
  EXPECT_LT(median(with), 0.4);
  EXPECT_LT(median(with), 0.8 * median(without));
}

TEST(Ego, AtMostEightyDesignPointsAndTheRestOfTheBudgetOnEiIterations) {
  // ml mode at d = 10: the design stops at max_initial_points = 80 and the 20 points it saves
  // go to EI iterations, so the budget is the paper's 10 d + 10 = 110; below d = 8 nothing changes.
  const EgoOptions o = ml_ego_options();
  EXPECT_EQ(o.initial_points_for(7), 70);
  EXPECT_EQ(o.iterations_for(7), 10);
  EXPECT_EQ(o.initial_points_for(10), 80);
  EXPECT_EQ(o.iterations_for(10), 30);
  EXPECT_EQ(o.evaluations_for(10), 110);
  EXPECT_EQ(paper_ego_options().evaluations_for(10), 110);
  EXPECT_EQ(EgoSolver(o).evaluations_for(10), 110);
  EXPECT_EQ(RandomSearchSolver(o).evaluations_for(10), 110) << "the baselines get the same budget";
  EgoOptions fixed = o;
  fixed.initial_points = 100;  // an explicit design is not capped, and adds nothing to n_max
  EXPECT_EQ(fixed.initial_points_for(10), 100);
  EXPECT_EQ(fixed.iterations_for(10), 10);

  const TestProblem p = uav_problem(10);
  Rng rng(5);
  const SolveResult r = ego_minimize(p.f, p.box, o, rng);
  ASSERT_EQ(r.iterations.size(), 30u);
  EXPECT_EQ(std::count(r.origin.begin(), r.origin.end(), 0), 80);
  int skipped = 0;
  for (const auto& it : r.iterations) skipped += it.skipped;
  EXPECT_EQ(r.evaluations, 110 - skipped);
  // The last exploit_last of the 30 minimize the mean; refits come every max(2, 30 / 5) = 6.
  for (int k = 1; k <= 30; ++k) {
    const EgoIteration& it = r.iterations[static_cast<std::size_t>(k - 1)];
    EXPECT_EQ(it.exploit, k > 30 - o.exploit_last) << k;
    EXPECT_EQ(it.refit, (k - 1) % 6 == 0) << k;
  }
  EXPECT_EQ(o.refit_interval_for(3), 2);
  EXPECT_EQ(o.refit_interval_for(15), 16);
}

TEST(Ego, TheTrustRegionHalvesAfterThreeIterationsInARowWithoutImprovement) {
  // Replays the rule from the history: an iteration improves when its point is below every
  // earlier value; after trust_region_failures failures in a row the region halves (never below
  // trust_region_min). Each recorded search box must be the region so predicted, around the
  // best point so far; the run must halve at least once for the check to mean anything.
  const TestProblem p = uav_problem(12);
  const EgoOptions o = ml_ego_options();
  ASSERT_EQ(o.trust_region_failures, 3);
  int halvings = 0;
  for (int s = 1; s <= 2; ++s) {
    Rng rng(s);
    const SolveResult r = ego_minimize(p.f, p.box, o, rng);
    double tr = o.trust_region;
    int failures = 0, row = 0;
    while (r.origin[static_cast<std::size_t>(row)] == 0) ++row;  // the first EI point
    for (const EgoIteration& it : r.iterations) {
      Eigen::Index best;
      const double best_before = r.y.head(it.design_size).minCoeff(&best);
      const Box region = ego_search_box(p.box, r.X.row(best).transpose(), tr);
      ASSERT_EQ(it.search_lo, region.lo) << "iteration " << it.iteration << ", seed " << s;
      ASSERT_EQ(it.search_hi, region.hi) << "iteration " << it.iteration << ", seed " << s;
      bool improved = false;
      if (!it.skipped) improved = r.y[row++] < best_before;
      failures = improved ? 0 : failures + 1;
      if (failures == o.trust_region_failures) {
        const double next = std::max(0.5 * tr, o.trust_region_min);
        halvings += next < tr;
        tr = next;
        failures = 0;
      }
    }
  }
  EXPECT_GE(halvings, 1);
  // With the rule off, every box has the same half-width where the box does not clip it.
  EgoOptions off = o;
  off.trust_region_failures = 0;
  Rng rng(1);
  for (const EgoIteration& it : ego_minimize(p.f, p.box, off, rng).iterations)
    EXPECT_NEAR((it.search_hi - it.search_lo).maxCoeff(), 2.0 * o.trust_region, 1e-12);
}

// The totals no single option bounds: the dimension, the model's points (its factor is n x n) and
// the history's numbers, refused before any evaluation; and boxes too narrow to scale.
TEST(Ego, SizesBeyondTheTotalsAreRefusedBeforeAnyEvaluation) {
  int calls = 0;
  const Objective f = [&](const Eigen::VectorXd& x) { return ++calls, x.squaredNorm(); };
  auto message = [&](const Box& box, const EgoOptions& o) {
    try {
      Rng rng(1);
      (void)ego_minimize(f, box, o, rng);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(Box::cube(kMaxEgoDimension + 1, -1, 1), paper_ego_options()).find("at most 100 dimensions, got 101"),
            std::string::npos);
  EgoOptions big = paper_ego_options();
  big.initial_points = 2000;
  big.iterations = 1;
  EXPECT_NE(message(Box::cube(2, -1, 1), big).find("initial_points: the design, warm-start points and iterations "
                                                   "together must be at most 2000 points"),
            std::string::npos)
      << message(Box::cube(2, -1, 1), big);
  EgoOptions polish = paper_ego_options();
  polish.polish_evaluations = 1000000;
  EXPECT_NE(message(Box::cube(50, -1, 1), polish).find("polish_evaluations: the history's"), std::string::npos)
      << message(Box::cube(50, -1, 1), polish);
  EXPECT_NE(message(Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1e-308)), paper_ego_options())
                .find("bound 0 must be at least 1e-100 wide"),
            std::string::npos);
  EXPECT_EQ(calls, 0);
  EgoOptions tiny = ml_ego_options();
  EXPECT_THROW(ego_options_from_json(Json{{"trust_region", 1e-300}}, "ego", tiny), InputError);
  EXPECT_THROW(ego_options_from_json(Json{{"trust_region_min", 1e-300}}, "ego", tiny), InputError);
  EXPECT_NO_THROW(ego_options_from_json(Json{{"trust_region", 0}}, "ego", tiny));  // 0: the whole box
  // A box just wide enough still runs.
  Rng rng(1);
  EXPECT_NO_THROW(ego_minimize(f, Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1e-99)), paper_ego_options(), rng));
}
