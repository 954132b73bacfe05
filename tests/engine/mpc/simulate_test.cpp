#include "engine/mpc/simulate.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/gp/expected_improvement.hpp"

using namespace egompc::engine;

namespace {
Scene scene_named(const std::string& name) {
  return load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / (name + ".json")).string());
}
Trace run(Scene s, std::uint64_t seed) {
  s.seed = seed;
  Rng rng(seed);
  return simulate(s, rng);
}
}  // namespace

TEST(Simulate, EveryFig2ConfigurationReachesTheGoal) {
  for (const char* name : {"fig2_200ms", "fig2_250ms", "fig2_335ms", "fig2_500ms"}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const Trace t = run(scene_named(name), seed);
      EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << name << " seed " << seed;
      EXPECT_LT(t.summary.final_distance, t.scene.goal_tolerance());
      // 25.5 m at 2.5 m/s is about 10 s; a detour would show here.
      EXPECT_LT(t.summary.time_to_goal, 11.5) << name;
    }
  }
}

TEST(Simulate, LimitedRangeScenesKeepTheTurnRateWithinItsBounds) {
  for (const char* name : {"fig6_500ms", "fig7_north", "fig7_east"}) {
    const Trace t = run(scene_named(name), 4);
    ASSERT_GT(t.steps.size(), 10u);
    for (const auto& s : t.steps) {
      ASSERT_LE(std::abs(s.control[0]), 0.1) << name << " step " << s.index;
      for (Eigen::Index i = 0; i < s.u_h.size(); ++i) ASSERT_LE(std::abs(s.u_h[i]), 0.1);
    }
  }
  // Fig. 7's goals are reachable; Fig. 6's lies inside the turning circle (see the scene).
  EXPECT_EQ(run(scene_named("fig7_north"), 1).summary.status, RunStatus::GoalReached);
  EXPECT_EQ(run(scene_named("fig6_500ms"), 1).summary.status, RunStatus::MaxSteps);
}

TEST(Simulate, Fig8NeverEntersTheZoneOver20SeedsAndEntersItWithThePapersWeight) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Trace t = run(scene_named("fig8"), seed);
    EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << "seed " << seed;
    EXPECT_GT(t.summary.min_clearance, 0.0) << "seed " << seed;
  }
  Scene paper_weight = scene_named("fig8");
  paper_weight.cost.zone = 1.0;  // eq. 17 as printed: a penalty of 1 against a squared distance of ~650
  paper_weight.cost.zone_margin = 0.0;
  const Trace t = run(paper_weight, 1);
  EXPECT_EQ(t.summary.status, RunStatus::ZoneEntered);
  EXPECT_LT(t.summary.min_clearance, 0.0);
}

TEST(Simulate, TheTwoInputTeachingSceneGoesAroundItsDiskAndSoDoesTheExactMpc) {
  // At 1.5 s (the scene) EGO in ml mode and the reference MPC both go around the disk; with a
  // 1 s horizon EGO flies into it, and the per-step optimum only just passes (egompc 0.2's weaker
  // reference, ten Latin-hypercube starts of Subplex, flew into it too).
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Trace t = run(scene_named("teach_variable_speed"), seed);
    EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << "seed " << seed;
    EXPECT_GT(t.summary.min_clearance, 0.0) << "seed " << seed;
  }
  Scene reference = scene_named("teach_variable_speed");
  reference.solver.type = "reference";
  EXPECT_EQ(run(reference, 1).summary.status, RunStatus::GoalReached);
  reference.horizon.h = 2;
  EXPECT_EQ(run(reference, 1).summary.status, RunStatus::GoalReached);
  Scene short_horizon = scene_named("teach_variable_speed");
  short_horizon.horizon.h = 2;
  EXPECT_EQ(run(short_horizon, 1).summary.status, RunStatus::ZoneEntered);
}

TEST(Simulate, SameSceneAndSeedGiveByteIdenticalTraces) {
  for (const char* name : {"fig8", "teach_variable_speed"}) {
    const std::string a = to_json(run(scene_named(name), 7)).dump();
    const std::string b = to_json(run(scene_named(name), 7)).dump();
    EXPECT_EQ(a, b) << name;
    EXPECT_NE(a, to_json(run(scene_named(name), 8)).dump()) << name;
  }
  // With the geodesic distance too (its grid is built anew for each run).
  Scene trap = scene_named("zone_u_trap");
  trap.stop.max_steps = 6;
  EXPECT_EQ(to_json(run(trap, 7)).dump(), to_json(run(trap, 7)).dump());
}

TEST(Simulate, TraceRoundTripsAndRebuildsEachStepsKrigingModelExactly) {
  Scene s = scene_named("fig8");
  s.solver.mode = "ml";
  s.solver.ego = ego_preset("ml");
  const Trace t = run(s, 2);
  const Json j = to_json(t);
  const Trace back = trace_from_json(Json::parse(j.dump()));
  EXPECT_EQ(to_json(back), j);
  for (std::size_t k : {std::size_t{0}, back.steps.size() / 2, back.steps.size() - 1}) {
    const SolveResult& r = back.steps[k].solve;
    ASSERT_EQ(r.iterations.size(), 10u);
    for (int i : {0, 5, 9}) {
      const KrigingModel m = ego_model_at(r, i, back.scene.decision_box(), back.scene.solver.ego.kriging);
      ExpectedImprovement ei(m);
      const EgoIteration& it = r.iterations[static_cast<std::size_t>(i)];
      EXPECT_EQ(ei(it.x_next.transpose())[0], it.ei_max);
      EXPECT_EQ(m.sigma2, it.sigma2);
    }
  }
}

TEST(Simulate, WarmStartAddsTheShiftedPreviousSolutionToEachDesign) {
  Scene s = scene_named("fig2_250ms");
  s.solver.warm_start = true;
  const Trace t = run(s, 3);
  ASSERT_GT(t.steps.size(), 5u);
  EXPECT_EQ(std::count(t.steps[0].solve.origin.begin(), t.steps[0].solve.origin.end(), -1), 0);
  for (std::size_t k = 1; k < t.steps.size(); ++k) {
    const SolveResult& r = t.steps[k].solve;
    ASSERT_EQ(r.origin[0], -1);
    const Eigen::VectorXd& prev = t.steps[k - 1].u_h;
    EXPECT_TRUE(r.X.row(0).head(3).transpose() == prev.tail(3)) << "step " << k;
    EXPECT_EQ(r.X(0, 3), prev[3]);
  }
  EXPECT_EQ(t.summary.status, RunStatus::GoalReached);
}

TEST(Simulate, EverySolverRunsTheSameSceneToTheGoal) {
  for (const char* solver : {"random", "grid", "multistart"}) {
    Scene s = scene_named("fig2_500ms");
    s.solver.type = solver;
    s.solver.reference.starts = 3;
    const Trace t = run(s, 1);
    EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << solver;
  }
}

TEST(Simulate, TheZoneScenesSeparateSolvers) {
  // The wall with a gap off the straight line: EGO finds the gap, gradient NMPC flies into the wall.
  Scene wall = scene_named("zone_wall_gap");
  EXPECT_EQ(run(wall, 1).summary.status, RunStatus::GoalReached);
  wall.solver.type = "gradient";
  EXPECT_EQ(run(wall, 1).summary.status, RunStatus::ZoneEntered);
  // The disk on the straight line: ml mode goes around it.
  Scene disk = scene_named("zone_disk_on_line");
  disk.solver.mode = "ml";
  disk.solver.ego = ml_ego_options();
  const Trace t = run(disk, 1);
  EXPECT_EQ(t.summary.status, RunStatus::GoalReached);
  EXPECT_GT(t.summary.min_clearance, 0.0);
}

TEST(Simulate, MlModeWarmStartedFitsColdAndSoGoesAroundTheDisk) {
  // Seed 4, warm-started: at step 6 the disk enters the horizon. A first fit started from the
  // last step's length-scales (7 to 19) goes to the long ones of the smooth cost (over 20), no
  // plan evaluated avoids the disk, and the run enters it. The cold fit finds the short
  // length-scales the jump calls for, and the run goes around.
  Scene disk = scene_named("zone_disk_on_line");
  disk.solver.mode = "ml";
  disk.solver.ego = ml_ego_options();
  disk.solver.warm_start = true;
  ASSERT_FALSE(disk.solver.ego.warm_start_hyper);
  const Trace cold = run(disk, 4);
  EXPECT_EQ(cold.summary.status, RunStatus::GoalReached);
  ASSERT_GT(cold.steps.size(), 6u);
  const EgoIteration& first = cold.steps[6].solve.iterations.front();
  EXPECT_LT(first.length_scales.maxCoeff(), 5.0) << "the cold fit at the step the disk appears";

  disk.solver.ego.warm_start_hyper = true;
  const Trace warm = run(disk, 4);
  EXPECT_EQ(warm.summary.status, RunStatus::ZoneEntered);
  ASSERT_GT(warm.steps.size(), 6u);
  EXPECT_GT(warm.steps[6].solve.iterations.front().length_scales.minCoeff(), 10.0) << "the warm fit stays long";
  // Until the disk appears both fly all but straight at it (the straight line meets its centre).
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LT(std::abs(cold.steps[k].control[0]), 0.1) << "step " << k;
    EXPECT_LT(std::abs(warm.steps[k].control[0]), 0.1) << "step " << k;
  }
}

TEST(Simulate, TheClosestApproachTellsALoiteringRunFromOneThatArrives) {
  const Trace reached = run(scene_named("fig2_500ms"), 1);
  ASSERT_EQ(reached.summary.status, RunStatus::GoalReached);
  EXPECT_LE(reached.summary.closest_approach, reached.summary.final_distance);
  Scene s = scene_named("table1_7x500");
  s.solver.ego = paper_ego_options();  // the default EI search (the scene's is smaller, for Table 1's timing)
  s.stop.tolerance_rule = "step";  // the stop radius v0 * delta = 1.25 m
  s.stop.max_steps = 120;
  ASSERT_DOUBLE_EQ(s.goal_tolerance(), 1.25);
  const Trace t = run(s, 1);
  EXPECT_EQ(t.summary.status, RunStatus::MaxSteps) << "paper mode circles the goal outside the 1.25 m stop radius";
  EXPECT_GT(t.summary.closest_approach, s.goal_tolerance());
  EXPECT_LT(t.summary.closest_approach, 3.0) << "but comes close: circling, not lost";
  double least = 1e300;
  for (const auto& x : t.path) least = std::min(least, (Eigen::Vector2d(x[0], x[1]) - s.goal).norm());
  EXPECT_DOUBLE_EQ(t.summary.closest_approach, least);
}

TEST(Simulate, TheTurningRadiusRuleLetsNearOptimalPlansArriveAndRanksTheReferenceFirst) {
  // Under the step rule, table1_7x500 rewards the worse optimizer: the reference and most EGO seeds
  // circle the goal for the whole budget, and a run that happens to fly over it stops early, cheaper.
  // Under the turning-radius rule (the scene's) every run arrives, and the reference is the cheapest.
  Scene s = scene_named("table1_7x500");
  ASSERT_EQ(s.stop.tolerance_rule, "turning_radius");
  ASSERT_DOUBLE_EQ(s.goal_tolerance(), 2.5);  // v0 / max|omega| = 2.5 / 1
  s.solver.type = "reference";
  const Trace ref = run(s, 1);
  ASSERT_EQ(ref.summary.status, RunStatus::GoalReached);
  EXPECT_LT(ref.summary.steps, 30);
  for (std::uint64_t seed : {1, 2, 3}) {
    Scene e = scene_named("table1_7x500");
    const Trace t = run(e, seed);
    EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << "seed " << seed;
    EXPECT_LE(t.summary.final_distance, 2.5) << "seed " << seed;
    EXPECT_GE(t.summary.closed_loop_cost, ref.summary.closed_loop_cost) << "seed " << seed;
    e.stop.tolerance_rule = "step";
    e.stop.max_steps = 60;
    const Trace loiter = run(e, seed);
    if (loiter.summary.status == RunStatus::MaxSteps) {
      EXPECT_GT(loiter.summary.closed_loop_cost, t.summary.closed_loop_cost) << "seed " << seed;
    }
  }
  s.stop.tolerance_rule = "step";
  s.stop.max_steps = 60;
  EXPECT_EQ(run(s, 1).summary.status, RunStatus::MaxSteps) << "the reference itself circles under the step rule";
}

TEST(Simulate, TheMyopicUTrapCatchesTheReferenceWhileRandomSearchCanEscapeIt) {
  // The trap is the receding horizon's, not the optimizer's: the per-step reference flies into the
  // cup, and random search with EGO's budget gets round it on some seeds (scene description).
  Scene s = scene_named("teach_u_trap_myopic");
  s.solver.type = "reference";
  const Trace ref = run(s, 1);
  EXPECT_EQ(ref.summary.status, RunStatus::ZoneEntered);
  EXPECT_LT(ref.summary.steps, 25);
  Scene r = scene_named("teach_u_trap_myopic");
  r.solver.type = "random";
  int escaped = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    const Trace t = run(r, seed);
    if (t.summary.status == RunStatus::GoalReached) {
      ++escaped;
      EXPECT_GT(t.summary.min_clearance, 0.0);
      EXPECT_LT(t.summary.closed_loop_cost, ref.summary.closed_loop_cost);
    }
  }
  EXPECT_GE(escaped, 1);
}

TEST(Simulate, WithTheGeodesicDistanceEgoGoesRoundTheUTrapThatCatchesItWithTheStraightLine) {
  // The same trap, solver and seed; only the cost's distance to the goal differs (scene
  // descriptions). ml mode, warm-started: the straight line pulls it into the cup, the shortest
  // path round the zones does not.
  for (const char* name : {"teach_u_trap_myopic", "zone_u_trap"}) {
    Scene s = scene_named(name);
    s.solver.mode = "ml";
    s.solver.ego = ml_ego_options();
    s.solver.warm_start = true;
    const Trace t = run(s, 1);
    if (std::string(name) == "zone_u_trap") {
      EXPECT_EQ(t.summary.status, RunStatus::GoalReached) << name;
      EXPECT_GT(t.summary.min_clearance, 0.0) << name;
      EXPECT_LE(t.summary.steps, 40) << name;
    } else {
      EXPECT_EQ(t.summary.status, RunStatus::ZoneEntered) << name;
    }
  }
}
