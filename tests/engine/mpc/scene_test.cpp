#include "engine/mpc/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/io/error.hpp"

using namespace egompc::engine;
namespace fs = std::filesystem;

TEST(Scene, EveryShippedSceneLoadsValidatesAndRoundTrips) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(EGOMPC_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".json") continue;
    ++n;
    const Scene s = load_scene(e.path().string());
    EXPECT_FALSE(s.description.empty()) << e.path();
    EXPECT_EQ(s.name, e.path().stem().string()) << "a scene's name is its file name";
    const Json j = to_json(s);
    EXPECT_EQ(to_json(scene_from_json(j)), j) << e.path();
  }
  EXPECT_GE(n, 20);
}

TEST(Scene, MalformedScenesEachGetTheirOwnMessage) {
  const fs::path dir = fs::path(EGOMPC_SOURCE_DIR) / "tests" / "data" / "bad_scenes";
  const Json expected = read_json_file((dir / "expected_messages.json").string());
  int n = 0;
  std::set<std::string> messages;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "expected_messages.json") continue;
    ++n;
    ASSERT_TRUE(expected.contains(name)) << name << " has no expected message";
    try {
      load_scene(e.path().string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find(expected[name].get<std::string>()), std::string::npos) << name << ": " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
      messages.insert(what.substr(what.find(".json: ") + 7));
    }
  }
  EXPECT_GE(n, 15);
  EXPECT_EQ(static_cast<int>(messages.size()), n) << "every malformed scene gets its own message";
}

TEST(Scene, OverridesApplyOnTopOfTheNamedPreset) {
  const Json j = Json::parse(R"({"controls": {"lower": [-1], "upper": [1]}, "horizon": {"h": 3, "delta": 0.5},
                                 "solver": {"mode": "ml", "ego": {"iterations": 4, "kriging": {"nugget": 0.001}}}})");
  const Scene s = scene_from_json(j);
  EXPECT_EQ(s.solver.ego.iterations, 4);
  EXPECT_EQ(s.solver.ego.kriging.nugget, 0.001);
  EXPECT_EQ(s.solver.ego.kriging.length_scale_mode, LengthScaleMode::MaximumLikelihood);  // from the ml preset
  EXPECT_EQ(s.decision_dim(), 3);
  EXPECT_EQ(s.decision_box().hi, Eigen::VectorXd::Ones(3));
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 2.5 * 0.5);
}

TEST(Scene, TheTurningRadiusRuleTakesTheLargerOfTheStepAndTheTightestTurn) {
  Scene s = default_scene();  // unicycle at 2.5 m/s, omega in [-1, 1], delta = 0.5 s
  EXPECT_EQ(s.stop.tolerance_rule, "step");
  EXPECT_DOUBLE_EQ(s.turning_radius(), 2.5);
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 1.25);
  s.stop.tolerance_rule = "turning_radius";
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 2.5);
  s.controls.lo[0] = -0.5;  // the largest |omega| sets the radius
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 2.5);
  s.controls.hi[0] = 0.5;
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 5.0);
  s.stop.goal_tolerance = 0.7;  // an explicit radius wins
  EXPECT_DOUBLE_EQ(s.goal_tolerance(), 0.7);
  // The variable-speed model: its slowest speed turns tightest; one that can stop turns on the spot.
  Scene v = scene_from_json(Json::parse(R"({"model": {"type": "variable_speed_unicycle"},
      "controls": {"lower": [-1, 1], "upper": [1, 3]}, "horizon": {"h": 2, "delta": 0.5}, "stop": {"tolerance_rule": "turning_radius"}})"));
  EXPECT_DOUBLE_EQ(v.turning_radius(), 1.0);
  EXPECT_DOUBLE_EQ(v.goal_tolerance(), 3.0 * 0.5) << "the step at top speed is the larger";
  v.controls.lo[1] = 0.0;
  EXPECT_DOUBLE_EQ(v.turning_radius(), 0.0);
  // Written and read back.
  EXPECT_EQ(scene_from_json(to_json(s)).stop.tolerance_rule, "turning_radius");
  const Json j = to_json(scene_from_json(Json::parse(R"({"controls": {"lower": [-1], "upper": [1]}, "horizon": {"h": 2, "delta": 0.5}, "stop": {"tolerance_rule": "turning_radius"}})")));
  EXPECT_EQ(j["stop"]["tolerance_rule"], "turning_radius");
}
