// The closed-loop yardstick (engine/mpc/yardstick.hpp): a trace's controls flown open loop give
// its closed-loop cost bit for bit; the yardstick is never above any run it starts from, flies
// to its own cost, repeats exactly, and beats the per-step reference where the horizon is myopic.
#include "engine/mpc/yardstick.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/simulate.hpp"

using namespace egompc::engine;

namespace {
Scene scene_named(const std::string& name, const std::string& solver) {
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / (name + ".json")).string());
  set_solver_by_name(s, solver, "solver");
  return s;
}
Trace run(Scene s, std::uint64_t seed) {
  s.seed = seed;
  Rng rng(seed);
  return simulate(s, rng);
}
}  // namespace

TEST(Yardstick, AFlownTraceGivesItsClosedLoopCostBitForBit) {
  for (const char* name : {"fig8", "zone_wall_gap", "zone_disk_on_line", "teach_variable_speed"})
    for (const char* solver : {"mppi", "random", "gradient"}) {
      const Scene s = scene_named(name, solver);
      const Trace t = run(s, 3);
      const FlownRun f = fly_controls(make_problem(s), applied_controls(t));
      EXPECT_EQ(f.cost, t.summary.closed_loop_cost) << name << " " << solver;
      EXPECT_EQ(f.status, t.summary.status) << name << " " << solver;
      EXPECT_EQ(f.steps, t.summary.steps) << name << " " << solver;
      EXPECT_EQ(f.time_to_goal, t.summary.time_to_goal) << name << " " << solver;
    }
}

TEST(Yardstick, IsNeverAboveARunItStartsFromAndFliesToItsOwnCost) {
  const Scene s = scene_named("zone_wall_gap", "mppi");
  const Problem p = make_problem(s);
  std::vector<YardstickStart> starts;
  std::vector<double> costs;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Trace t = run(s, seed);
    starts.push_back({"mppi seed " + std::to_string(seed), applied_controls(t)});
    if (t.summary.status == RunStatus::GoalReached) costs.push_back(t.summary.closed_loop_cost);
  }
  ASSERT_FALSE(costs.empty());
  YardstickOptions o;
  o.evaluations = 3000;
  const Yardstick y = compute_yardstick(p, starts, o);
  for (double c : costs) EXPECT_LE(y.cost, c);
  EXPECT_LT(y.cost, *std::min_element(costs.begin(), costs.end())) << "the pattern search improved on the best run";
  EXPECT_LE(y.cost, y.start_cost);
  EXPECT_EQ(y.best_start_cost, *std::min_element(costs.begin(), costs.end()));
  EXPECT_LE(y.evaluations, o.evaluations);
  const FlownRun again = fly_controls(p, y.controls);
  EXPECT_EQ(again.status, RunStatus::GoalReached);
  EXPECT_EQ(again.cost, y.cost);
  const Yardstick z = compute_yardstick(p, starts, o);
  EXPECT_EQ(z.cost, y.cost) << "deterministic";
  EXPECT_EQ(z.controls, y.controls);
}

TEST(Yardstick, BeatsTheMyopicReferenceOnTheSlalom) {
  // The reference MPC's best plan of each step flies a long detour round the second wall; the
  // whole run, optimized, is cheaper (the per-step reference is no closed-loop lower bound).
  const Scene s = scene_named("zone_slalom", "reference");
  const Trace ref = run(s, 1);
  ASSERT_EQ(ref.summary.status, RunStatus::GoalReached);
  const Trace mppi = run(scene_named("zone_slalom", "mppi"), 1);
  YardstickOptions o;
  o.evaluations = 2000;
  const Yardstick y = compute_yardstick(make_problem(s), {{"reference", applied_controls(ref)}, {"mppi", applied_controls(mppi)}}, o);
  EXPECT_LT(y.cost, ref.summary.closed_loop_cost);
  EXPECT_LE(y.cost, mppi.summary.status == RunStatus::GoalReached ? mppi.summary.closed_loop_cost : y.cost);
}

TEST(Yardstick, SaysWhenNoRunGivenReachesTheGoal) {
  const Scene s = scene_named("fig8", "mppi");
  const Problem p = make_problem(s);
  Eigen::MatrixXd straight = Eigen::MatrixXd::Zero(3, 1);  // three steps: nowhere near the goal
  try {
    compute_yardstick(p, {{"short", straight}});
    ADD_FAILURE() << "a yardstick from no run that arrives";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reaches the goal"), std::string::npos) << e.what();
  }
  try {
    compute_yardstick(p, {{"wide", Eigen::MatrixXd::Zero(3, 2)}});
    ADD_FAILURE() << "two controls a step for a one-input model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controls a step"), std::string::npos) << e.what();
  }
  YardstickOptions bad;
  bad.polish_starts = 0;
  EXPECT_THROW(bad.validate(), InputError);
}

TEST(Yardstick, TheCommittedStudysYardsticksFlyToTheirCosts) {
  // assets/study/yardsticks.json (scripts/study.sh): each scene's whole control sequence, flown
  // through the closed loop's rules, reaches the goal at exactly the cost the study used.
  const auto file = std::filesystem::path(EGOMPC_SOURCE_DIR) / "assets" / "study" / "yardsticks.json";
  const Json doc = read_json_file(file.string());
  ASSERT_EQ(doc.at("format"), "egompc yardsticks 1");
  ASSERT_GE(doc.at("scenes").size(), 9u);
  for (const auto& s : doc.at("scenes")) {
    const Scene scene = scene_named(s.at("scene").get<std::string>(), "mppi");
    const Json& rows = s.at("controls");
    Eigen::MatrixXd U(static_cast<Eigen::Index>(rows.size()), scene.controls.dim());
    for (std::size_t t = 0; t < rows.size(); ++t)
      for (std::size_t j = 0; j < rows[t].size(); ++j) U(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j)) = rows[t][j];
    const FlownRun f = fly_controls(make_problem(scene), U);
    EXPECT_EQ(f.status, RunStatus::GoalReached) << s.at("scene");
    EXPECT_EQ(f.cost, s.at("cost").get<double>()) << s.at("scene");
    EXPECT_LE(s.at("cost").get<double>(), s.at("best_start_cost").get<double>()) << s.at("scene");
  }
}
