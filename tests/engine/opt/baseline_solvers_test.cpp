// MPPI, CEM, gradient NMPC and Subplex (engine/opt/baseline_solvers.hpp): each keeps to its
// budget exactly and records every evaluation, repeats bit for bit for a seed, starts from the
// warm plan, and finds the minimum of a smooth bowl; MPPI returns its weighted mean.
#include "engine/opt/baseline_solvers.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "engine/io/error.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/simulate.hpp"

using namespace egompc::engine;

namespace {

const Box kBox{Eigen::VectorXd::Constant(5, -1.0), Eigen::VectorXd::Constant(5, 1.0)};
const Eigen::VectorXd kCentre = (Eigen::VectorXd(5) << 0.3, -0.2, 0.5, 0.1, -0.4).finished();

// A bowl with its minimum 0 at kCentre, counting its calls.
struct Bowl {
  mutable int calls = 0;
  double operator()(const Eigen::VectorXd& x) const {
    ++calls;
    return (x - kCentre).squaredNorm();
  }
};

using Run = std::function<SolveResult(const Objective&, int budget, Rng&, const WarmStart&)>;

// The defaults are tuned for the closed loop around zones (wide noise, few rounds, a coarse
// finite-difference step: egompc tune's choice); on this smooth bowl each solver runs as a
// bowl asks, with narrow noise and fine differences, to check the mechanism itself.
MppiOptions bowl_mppi() {
  MppiOptions o;
  o.noise = 0.3;
  o.rounds = 1;
  o.temperature = 0.1;
  return o;
}
CemOptions bowl_cem() {
  CemOptions o;
  o.rounds = 4;
  o.elite_fraction = 0.2;
  o.initial_std = 0.5;
  return o;
}
GradientOptions bowl_gradient() {
  GradientOptions o;
  o.step = 1e-4;
  return o;
}

std::vector<std::pair<std::string, Run>> solvers() {
  return {
      {"mppi", [](const Objective& f, int b, Rng& r, const WarmStart& w) { return mppi_minimize(f, kBox, bowl_mppi(), b, r, w); }},
      {"cem", [](const Objective& f, int b, Rng& r, const WarmStart& w) { return cem_minimize(f, kBox, bowl_cem(), b, r, w); }},
      {"gradient", [](const Objective& f, int b, Rng&, const WarmStart& w) { return gradient_minimize(f, kBox, bowl_gradient(), b, w); }},
      {"subplex", [](const Objective& f, int b, Rng& r, const WarmStart& w) { return subplex_minimize(f, kBox, {}, b, r, w); }},
  };
}

}  // namespace

TEST(BaselineSolvers, EachKeepsToItsBudgetAndRecordsEveryEvaluation) {
  for (const auto& [name, run] : solvers()) {
    for (int budget : {2, 7, 60, 600}) {
      Bowl bowl;
      Rng rng(1);
      const SolveResult r = run(std::cref(bowl), budget, rng, {});
      EXPECT_EQ(r.solver, name);
      EXPECT_EQ(r.evaluations, bowl.calls) << name << " counted every call";
      EXPECT_LE(r.evaluations, budget) << name;
      if (name == "mppi" || name == "cem") {
        EXPECT_EQ(r.evaluations, budget) << name << " spends it all";
      }
      ASSERT_EQ(r.X.rows(), r.evaluations) << name;
      ASSERT_EQ(r.y.size(), r.evaluations) << name;
      ASSERT_EQ(static_cast<int>(r.origin.size()), r.evaluations) << name;
      for (Eigen::Index i = 0; i < r.X.rows(); ++i) {
        EXPECT_TRUE(kBox.contains(r.X.row(i).transpose())) << name << " point " << i;
        EXPECT_DOUBLE_EQ(r.y[i], (Eigen::VectorXd(r.X.row(i).transpose()) - kCentre).squaredNorm()) << name;
      }
      EXPECT_EQ(r.y_best, (r.x_best - kCentre).squaredNorm()) << name << ": y_best is the cost of x_best";
    }
  }
}

TEST(BaselineSolvers, EachRepeatsBitForBitForASeedAndFindsTheBowlsMinimum) {
  for (const auto& [name, run] : solvers()) {
    Bowl a, b;
    Rng ra(7), rb(7);
    const SolveResult x = run(std::cref(a), 300, ra, {}), y = run(std::cref(b), 300, rb, {});
    EXPECT_EQ(x.X, y.X) << name;
    EXPECT_EQ(x.y_best, y.y_best) << name;
    // One round of MPPI is one weighted mean (the closed loop iterates it through the warm
    // start); four rounds of CEM refit twice as often as they sample; the local searches converge.
    const double tolerance = name == "mppi" ? 0.1 : name == "cem" ? 0.05 : 1e-6;
    EXPECT_LT(x.y_best, tolerance) << name;
    EXPECT_LT(x.y_best, 0.25 * kCentre.squaredNorm()) << name << " moved well past the centre";
  }
}

TEST(BaselineSolvers, TheWarmPlanIsWhereTheyStart) {
  WarmStart warm;
  warm.points = kCentre.transpose();
  for (const auto& [name, run] : solvers()) {
    Bowl bowl;
    Rng rng(3);
    const SolveResult r = run(std::cref(bowl), 40, rng, warm);
    if (name == "gradient" || name == "subplex") {
      EXPECT_EQ(r.X.row(0), kCentre.transpose()) << name;
    }
    EXPECT_LT(r.y_best, 0.05) << name;
  }
}

TEST(BaselineSolvers, BobyqaKeepsTheBudgetAndItsQuadraticModelsBeatSubplexOnACoupledBowl) {
  // The local search with algorithm "bobyqa": the same budget accounting and starts as Subplex,
  // and on a coupled quadratic, which its quadratic models learn, far closer to the minimum than
  // Subplex with the same 60 evaluations (one start from the centre each).
  SubplexOptions bobyqa, subplex;
  bobyqa.algorithm = "bobyqa";
  bobyqa.starts = subplex.starts = 1;
  bobyqa.xtol_rel = subplex.xtol_rel = 1e-12;
  for (int budget : {2, 7, 60, 600}) {
    Bowl bowl;
    Rng rng(1);
    const SolveResult r = subplex_minimize(std::cref(bowl), kBox, bobyqa, budget, rng, {});
    EXPECT_EQ(r.evaluations, bowl.calls);
    EXPECT_LE(r.evaluations, budget);
    ASSERT_EQ(r.X.rows(), r.evaluations);
    for (Eigen::Index i = 0; i < r.X.rows(); ++i) EXPECT_TRUE(kBox.contains(r.X.row(i).transpose())) << i;
    EXPECT_EQ(r.X.row(0), kBox.center().transpose()) << "it starts from the nominal plan";
  }
  // A coupled bowl (condition number 51: the sum of the offsets weighs 50 times more), where a
  // search along subspaces of the coordinates, as Subplex's, zigzags.
  const Objective coupled = [](const Eigen::VectorXd& x) {
    const Eigen::VectorXd e = x - kCentre;
    return e.squaredNorm() + 10.0 * e.sum() * e.sum();
  };
  Rng ra(4), rb(4), rc(4);
  const SolveResult x = subplex_minimize(coupled, kBox, bobyqa, 60, ra, {});
  const SolveResult y = subplex_minimize(coupled, kBox, bobyqa, 60, rb, {});
  const SolveResult z = subplex_minimize(coupled, kBox, subplex, 60, rc, {});
  EXPECT_EQ(x.X, y.X) << "deterministic";
  // Measured: 3.0e-4 against Subplex's 0.23.
  EXPECT_LT(x.y_best, 1e-3);
  EXPECT_LT(x.y_best, 0.01 * z.y_best) << "Subplex reached " << z.y_best;
  // The option is read from a scene and checked there.
  EXPECT_EQ(subplex_options_from_json(Json{{"algorithm", "bobyqa"}}, "solver.subplex").algorithm, "bobyqa");
  try {
    subplex_options_from_json(Json{{"algorithm", "cobyla"}}, "solver.subplex");
    ADD_FAILURE() << "an unknown algorithm was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.subplex.algorithm"), std::string::npos) << e.what();
  }
}

TEST(BaselineSolvers, MppiReturnsTheWeightedMeanOfItsSamples) {
  Bowl bowl;
  Rng rng(5);
  MppiOptions o;
  o.temperature = 0.5;
  o.rounds = 1;
  o.nominal_sample = false;
  const int budget = 41;
  const SolveResult r = mppi_minimize(std::cref(bowl), kBox, o, budget, rng, {});
  ASSERT_EQ(r.weight.size(), budget);
  // The last evaluation is the mean: the weighted average of the samples (clamped, inside the box).
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(5);
  for (int k = 0; k < budget - 1; ++k) mean += r.weight[k] * r.X.row(k).transpose();
  EXPECT_LT((mean - r.x_best).norm(), 1e-12);
  EXPECT_EQ(r.X.row(budget - 1).transpose(), r.x_best);
  EXPECT_NEAR(r.weight.head(budget - 1).sum(), 1.0, 1e-12);
  EXPECT_EQ(r.weight[budget - 1], 0.0);
  // Weights fall with cost: the best sample weighs the most.
  Eigen::Index best_sample, heaviest;
  r.y.head(budget - 1).minCoeff(&best_sample);
  r.weight.head(budget - 1).maxCoeff(&heaviest);
  EXPECT_EQ(best_sample, heaviest);
}

TEST(BaselineSolvers, ATimeBudgetStopsThemEarlyWithTheBestSoFar) {
  for (const auto& [name, run] : solvers()) {
    (void)run;
    const auto slow = [](const Eigen::VectorXd& x) {
      volatile double s = 0;
      for (int i = 0; i < 200000; ++i) s = s + 1e-9;
      return (x - kCentre).squaredNorm() + s * 0.0;
    };
    Rng rng(2);
    SolveResult r;
    if (name == "mppi") {
      MppiOptions o;
      o.time_budget_ms = 5;
      r = mppi_minimize(slow, kBox, o, 100000, rng, {});
    } else if (name == "cem") {
      CemOptions o;
      o.time_budget_ms = 5;
      r = cem_minimize(slow, kBox, o, 100000, rng, {});
    } else if (name == "gradient") {
      GradientOptions o;
      o.time_budget_ms = 5;
      o.xtol_rel = 1e-300;
      r = gradient_minimize(slow, kBox, o, 100000, {});
    } else {
      SubplexOptions o;
      o.time_budget_ms = 5;
      o.xtol_rel = 1e-300;
      r = subplex_minimize(slow, kBox, o, 100000, rng, {});
    }
    EXPECT_LT(r.evaluations, 100000) << name;
    if (r.evaluations < 100000 && name != "gradient") {
      EXPECT_TRUE(r.hit_time_budget) << name;
    }
    EXPECT_GE(r.evaluations, 1) << name;
  }
}

TEST(BaselineSolvers, SceneOptionsAreValidatedWithTheirPathAndEachRunsAClosedLoop) {
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig2_500ms.json").string());
  for (const std::string type : {"mppi", "cem", "gradient", "subplex", "bobyqa"}) {
    set_solver_by_name(s, type, "solver");
    s.solver.warm_start = true;
    EXPECT_EQ(solver_label(s.solver), type);
    Rng rng(1);
    const Trace t = simulate(s, rng);
    EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << type;
    const int budget = s.make_solver()->evaluations_for(s.decision_dim());
    EXPECT_EQ(budget, 10 * s.decision_dim() + 10) << "EGO's budget by default";
    for (const auto& st : t.steps) {
      EXPECT_LE(st.solve.evaluations, budget) << type;
      EXPECT_EQ(st.solve.solver, type == "bobyqa" ? "subplex" : type) << "BOBYQA is the subplex solver's other algorithm";
    }
    // Through the trace and back.
    const Trace back = trace_from_json(to_json(t));
    EXPECT_EQ(to_json(back).dump(), to_json(t).dump()) << type;
  }
  const auto bad = [](const std::string& solver_json, const std::string& message) {
    Json j = read_json_file((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig2_500ms.json").string());
    j["solver"] = Json::parse(solver_json);
    try {
      (void)scene_from_json(j);
      ADD_FAILURE() << "accepted " << solver_json;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  bad(R"({"type": "mppi", "mppi": {"temperature": 0}})", "solver.mppi.temperature: must be > 0");
  bad(R"({"type": "cem", "cem": {"elite_fraction": 1.5}})", "solver.cem.elite_fraction");
  bad(R"({"type": "gradient", "gradient": {"algorithm": "newton"}})", "solver.gradient.algorithm");
  bad(R"({"type": "subplex", "subplex": {"starts": 0}})", "solver.subplex.starts");
  bad(R"({"type": "cem", "cem": {"evaluations": 1}})", "solver.cem.evaluations");
  bad(R"({"type": "mppi", "mppi": {"noize": 0.2}})", "solver.mppi.noize: unknown key");
}

TEST(BaselineSolvers, EgoAndRandomSearchCountTheWarmPlanInTheirBudgetToo) {
  WarmStart warm;
  warm.points = kCentre.transpose();
  EgoOptions o = paper_ego_options();
  const int budget = o.initial_points_for(5) + o.iterations;
  for (const bool use_warm : {false, true}) {
    Bowl a, b;
    Rng ra(4), rb(4);
    const SolveResult e = EgoSolver(o).minimize(std::cref(a), kBox, ra, use_warm ? warm : WarmStart{});
    const SolveResult r = RandomSearchSolver(o).minimize(std::cref(b), kBox, rb, use_warm ? warm : WarmStart{});
    EXPECT_EQ(e.evaluations, budget) << use_warm;
    EXPECT_EQ(a.calls, budget) << use_warm;
    EXPECT_EQ(r.evaluations, budget) << use_warm;
    EXPECT_EQ(b.calls, budget) << use_warm;
    if (use_warm) {
      EXPECT_EQ(e.origin[0], -1);
      EXPECT_EQ(e.X.row(0), kCentre.transpose());
      EXPECT_EQ(e.y_best, 0.0) << "the warm plan is the minimum here";
    }
  }
}

// The reference is the yardstick of every cost ratio: from the same state it must find a plan at
// least as good as the best any solver finds. Zone scenes at h = 5 (d = 5, the multi-start
// reference; the U trap with its geodesic distance), at states along an EGO run, against every
// solver and two seeds each.
TEST(BaselineSolvers, TheReferenceFindsAPlanAtLeastAsGoodAsAnySolversFromTheSameState) {
  for (const std::string name : {"zone_wall_gap", "zone_disk_on_line", "zone_u_trap"}) {
    Scene scene = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / (name + ".json")).string());
    scene.horizon.h = 5;
    scene.stop.max_steps = 24;
    Rng run_rng(1);
    const Trace run = simulate(scene, run_rng);
    const Problem problem = make_problem(scene);
    const Box box = problem.decision_box();
    for (std::size_t k = 0; k < run.steps.size(); k += 6) {
      const TraceStep& st = run.steps[k];
      const HorizonCost y(*problem.model, *problem.cost, st.state, st.time, problem.horizon);
      const Objective f = [&](const Eigen::VectorXd& u) { return y(u); };
      Scene ref_scene = scene;
      ref_scene.solver.type = "reference";
      Rng ref_rng(1);
      const double ref = ref_scene.make_solver()->minimize(f, box, ref_rng, {}).y_best;
      for (const std::string solver : {"ego-paper", "ego-ml", "random", "mppi", "cem", "gradient", "subplex", "bobyqa"}) {
        Scene s = scene;
        set_solver_by_name(s, solver, "solver");
        for (std::uint64_t seed : {1, 2}) {
          Rng rng(seed);
          const double other = s.make_solver()->minimize(f, box, rng, {}).y_best;
          EXPECT_LE(ref, other * (1 + 1e-12)) << name << ", step " << k << ": " << solver << " seed " << seed;
        }
      }
    }
  }
}

TEST(BaselineSolvers, MppiSamplesItsNominalPlanFirstInEachRoundAndWeighsEachRoundToOne) {
  // The defaults: the nominal plan itself (Williams et al. 2017) leads each round, and each
  // round's weighted mean is the next round's nominal.
  Bowl bowl;
  Rng rng(9);
  WarmStart warm;
  warm.points = kCentre.transpose() * 0.5;
  const MppiOptions o;
  ASSERT_TRUE(o.nominal_sample);
  ASSERT_GE(o.rounds, 2);
  const int budget = 31;  // 30 samples: 10 a round at 3 rounds
  const SolveResult r = mppi_minimize(std::cref(bowl), kBox, o, budget, rng, warm);
  ASSERT_EQ(r.evaluations, budget);
  const int per_round = (budget - 1) / o.rounds;
  EXPECT_EQ(r.X.row(0), warm.points.row(0)) << "the warm plan is the first sample";
  for (int round = 0; round < o.rounds; ++round) {
    const int first = round * per_round;
    EXPECT_EQ(r.origin[first], round);
    EXPECT_NEAR(r.weight.segment(first, per_round).sum(), 1.0, 1e-12) << "round " << round;
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(5);
    for (int k = first; k < first + per_round; ++k) mean += r.weight[k] * r.X.row(k).transpose();
    const Eigen::VectorXd next = round + 1 < o.rounds ? Eigen::VectorXd(r.X.row(first + per_round).transpose()) : r.x_best;
    EXPECT_LT((mean.cwiseMax(kBox.lo).cwiseMin(kBox.hi) - next).norm(), 1e-12) << "round " << round << "'s mean leads the next";
  }
  // Without it, the first sample is a perturbation.
  MppiOptions plain = o;
  plain.nominal_sample = false;
  Rng rng2(9);
  Bowl bowl2;
  const SolveResult q = mppi_minimize(std::cref(bowl2), kBox, plain, budget, rng2, warm);
  EXPECT_NE(q.X.row(0), warm.points.row(0));
}
