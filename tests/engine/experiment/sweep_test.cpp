// Sweep specs: the product of runs, their ids and shards, overrides applied to scenes, and
// every kind of bad spec refused with the field that is wrong.
#include "engine/experiment/sweep.hpp"

#include <gtest/gtest.h>

#include <set>

namespace egompc::engine {
namespace {

const std::string kScenes = std::string(EGOMPC_SOURCE_DIR) + "/scenes";

Json spec_json() {
  return Json::parse(R"({
    "name": "t",
    "scenes": ["fig8.json", "zone_disk_on_line.json"],
    "solvers": ["ego-paper", "mppi", "reference"],
    "vary": [{"seed": {"from": 1, "to": 4}},
             {"horizon.h": [3, 4], "horizon.delta": [0.5, 0.25]}]
  })");
}

std::string error_of(const Json& j) {
  try {
    sweep_spec_from_json(j, kScenes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, TheProductCrossesScenesSolversAndAxesWithZippedPathsVaryingTogether) {
  const SweepSpec s = sweep_spec_from_json(spec_json(), kScenes);
  EXPECT_EQ(s.run_count(), 2u * 3u * 4u * 2u);
  // Within an axis, paths in the order of their names.
  EXPECT_EQ(s.swept_paths(), (std::vector<std::string>{"seed", "horizon.delta", "horizon.h"}));
  std::set<std::string> ids, combos;
  for (std::size_t i = 0; i < s.run_count(); ++i) {
    const SweepRun r = sweep_run(s, i);
    EXPECT_EQ(r.index, i);
    ids.insert(r.id);
    combos.insert(r.scene + r.solver + r.params.dump());
    // The zipped pair moves together: h = 3 with delta 0.5, h = 4 with 0.25.
    EXPECT_EQ(r.params["horizon.h"].get<int>() == 3, r.params["horizon.delta"].get<double>() == 0.5) << r.params.dump();
  }
  EXPECT_EQ(ids.size(), s.run_count());
  EXPECT_EQ(combos.size(), s.run_count());
  // Scene outermost, then solver, then the axes with the last fastest.
  EXPECT_EQ(sweep_run(s, 0).scene, "fig8");
  EXPECT_EQ(sweep_run(s, 0).solver, "ego-paper");
  EXPECT_EQ(sweep_run(s, 1).params["horizon.h"], 4);
  EXPECT_EQ(sweep_run(s, 2).params["seed"], 2);
  EXPECT_EQ(sweep_run(s, 8).solver, "mppi");
  EXPECT_EQ(sweep_run(s, 24).scene, "zone_disk_on_line");
}

TEST(Sweep, ARunKeepsItsIdWhenTheSpecIsReorderedOrGrown) {
  const SweepSpec a = sweep_spec_from_json(spec_json(), kScenes);
  Json grown = spec_json();
  grown["vary"] = Json::parse(R"([{"horizon.delta": [0.5, 0.25], "horizon.h": [3, 4]}, {"seed": {"from": 1, "to": 9}}])");
  grown["solvers"] = Json::parse(R"(["cem", "reference", "mppi", "ego-paper"])");
  const SweepSpec b = sweep_spec_from_json(grown, kScenes);
  std::set<std::string> ids_b;
  for (std::size_t i = 0; i < b.run_count(); ++i) ids_b.insert(sweep_run(b, i).id);
  for (std::size_t i = 0; i < a.run_count(); ++i) EXPECT_TRUE(ids_b.count(sweep_run(a, i).id)) << i;
  EXPECT_NE(sweep_fingerprint(a), sweep_fingerprint(b));
  // Tables and figures do not change what runs: the fingerprint stays.
  Json more = spec_json();
  more["tables"] = Json::parse(R"([{"name": "x", "group_by": ["solver"]}])");
  EXPECT_EQ(sweep_fingerprint(a), sweep_fingerprint(sweep_spec_from_json(more, kScenes)));
  // The normalized spec reads back to the same spec.
  EXPECT_EQ(sweep_fingerprint(sweep_spec_from_json(to_json(a), "")), sweep_fingerprint(a));
  EXPECT_EQ(to_json(sweep_spec_from_json(to_json(a), "")), to_json(a));
}

TEST(Sweep, ShardsPartitionTheRuns) {
  for (std::size_t n : {1u, 2u, 3u, 7u, 50u}) {
    std::vector<int> seen(23, 0);
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t i : shard_indices(23, k, n)) ++seen[i];
    for (int c : seen) EXPECT_EQ(c, 1) << "n = " << n;
  }
  EXPECT_TRUE(shard_indices(23, 0, 4).empty());
  EXPECT_TRUE(shard_indices(23, 5, 4).empty());
}

TEST(Sweep, OverridesAndTheSolverReachTheRunsScene) {
  const SweepSpec s = sweep_spec_from_json(spec_json(), kScenes);
  const SweepRun r = sweep_run(s, 8 + 3);  // fig8, mppi, seed 2, h = 4
  const Scene scene = sweep_scene(s, r);
  EXPECT_EQ(scene.name, "fig8");
  EXPECT_EQ(scene.solver.type, "mppi");
  EXPECT_EQ(scene.seed, 2u);
  EXPECT_EQ(scene.horizon.h, 4);
  EXPECT_EQ(scene.horizon.delta, 0.25);
  // A preset replaces the EGO options; a path into them then overrides one.
  Json j = spec_json();
  j["solvers"] = {"ego-ml"};
  j["scenes"] = {"fig8.json"};  // its zone is a box
  j["vary"] = Json::parse(R"([{"solver.ego.iterations": [3, 7]}, {"zones[0].max": [[10.0, 16.0], [11.0, 17.0]]}])");
  const SweepSpec m = sweep_spec_from_json(j, kScenes);
  const Scene ml = sweep_scene(m, sweep_run(m, 3));
  EXPECT_EQ(ml.solver.mode, "ml");
  EXPECT_EQ(ml.solver.ego.kriging.length_scale_mode, ego_preset("ml").kriging.length_scale_mode);
  EXPECT_EQ(ml.solver.ego.iterations, 7);
  EXPECT_EQ(ml.zones[0].hi[0], 11.0);
}

TEST(Sweep, AnOverrideThatMakesASceneInvalidFailsThatRunAloneNamingTheField) {
  Json j = spec_json();
  j["vary"] = Json::parse(R"([{"horizon.delta": [0.5, -1.0]}])");
  const SweepSpec s = sweep_spec_from_json(j, kScenes);  // the spec itself is fine
  EXPECT_NO_THROW(sweep_scene(s, sweep_run(s, 0)));
  try {
    sweep_scene(s, sweep_run(s, 1));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "horizon.delta");
    EXPECT_NE(std::string(e.what()).find("with horizon.delta = -1.0"), std::string::npos) << e.what();
  }
}

TEST(Sweep, RangesOfWholeNumbersAndOfEvenlySpacedOnes) {
  Json j = spec_json();
  j["vary"] = Json::parse(R"([{"seed": {"from": 2, "to": 10, "step": 4}},
                              {"solver.mppi.temperature": {"from": 0.01, "to": 1, "count": 3, "log": true}}])");
  const SweepSpec s = sweep_spec_from_json(j, kScenes);
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].values[0], (std::vector<Json>{2, 6, 10}));
  ASSERT_EQ(s.axes[1].size(), 3u);
  EXPECT_NEAR(s.axes[1].values[0][1].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(s.axes[1].values[0][2].get<double>(), 1.0, 1e-12);
}

TEST(Sweep, BadSpecsNameTheFieldWhatWasExpectedAndWhatWasFound) {
  struct Case {
    const char* patch;  // merged into the good spec
    const char* expect;
  };
  const Case cases[] = {
      {R"({"scenes": []})", "scenes: expected a non-empty array"},
      {R"({"scenes": ["nope.json"]})", "scenes[0]:"},
      {R"({"scenes": ["fig8.json", "fig8.json"]})", "scenes[1].name: two scenes are named \"fig8\""},
      {R"({"solvers": ["ego-fast"]})", "solvers[0]: expected one of"},
      {R"({"solvers": ["mppi", "mppi"]})", "solvers[1]: \"mppi\" is listed twice"},
      {R"({"vary": [{"horizon.hh": [2]}]})", "vary[0].horizon.hh: scene \"fig8\" has no \"horizon.hh\"; did you mean \"h\"?"},
      {R"({"vary": [{"zones[3].radius": [2]}]})", "has no \"zones[3].radius\""},
      {R"({"vary": [{"horizon.h": []}]})", "vary[0].horizon.h: expected at least one value, got an empty array"},
      {R"({"vary": [{"horizon.h": [2, 3], "horizon.delta": [0.5]}]})", "the paths of one axis vary together"},
      {R"({"vary": [{"horizon.h": ["three"]}]})", "vary[0].horizon.h[0]: expected a number like the scene's \"horizon.h\""},
      {R"({"vary": [{"horizon.h": [2]}, {"horizon.h": [3]}]})", "varies in two axes"},
      {R"({"vary": [{"horizon.h": [2, 2]}]})", "position 1 repeats an earlier one"},
      {R"({"vary": [{"solver.type": ["cem"]}]})", "the solver varies through the spec's \"solvers\" list"},
      {R"({"vary": [{"seed": {"from": 5, "to": 1}}]})", "vary[0].seed.to: must be >= from (5), got 1"},
      {R"({"vary": [{"seed": {"from": 1, "to": 100000000}}]})", "at most 100000"},
      {R"({"vary": [{"seed": {"from": 1, "to": 1000}}, {"solver.ego.iterations": {"from": 1, "to": 1000}}]})", "the product has"},
      {R"({"vary": [{"horizon..h": [2]}]})", "expected a scene path"},
      {R"({"figures": [{"name": "f", "kind": "pie"}]})", "figures[0].kind: expected one of"},
      {R"({"figures": [{"name": "f", "kind": "line"}]})", "figures[0].x: a line figure needs x"},
      {R"({"figures": [{"name": "f", "kind": "box", "y": "cost"}]})", "figures[0].y: expected a metric"},
      {R"({"tables": [{"name": "t", "group_by": ["horizon.steps"]}]})", "tables[0].group_by[0]: expected \"scene\", \"solver\", a swept path"},
      {R"({"tables": [{"name": "../x"}]})", "tables[0].name: expected a file-safe name"},
      {R"({"reps": 3})", "reps"},
  };
  for (const auto& c : cases) {
    Json j = spec_json();
    j.merge_patch(Json::parse(c.patch));
    const std::string e = error_of(j);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.patch << "\n got: " << e;
  }
}

TEST(Sweep, KeysMayBeAnyPathEveryBaseSceneHas) {
  // Table 1's horizon differs between its scenes without being swept: a figure's x may be it.
  Json j = spec_json();
  j["tables"] = Json::parse(R"([{"name": "t", "group_by": ["horizon.substeps", "model.speed"], "step_times": true}])");
  j["figures"] = Json::parse(R"([{"name": "f", "kind": "step_time", "x": "stop.max_steps", "series": "scene",
                                  "only": {"cost.zone_weight": [10000.0]}, "labels": {"fig8": "the box"}}])");
  const SweepSpec s = sweep_spec_from_json(j, kScenes);
  EXPECT_TRUE(s.tables[0].step_times);
  EXPECT_EQ(s.figures[0].labels["fig8"], "the box");
  EXPECT_EQ(to_json(sweep_spec_from_json(to_json(s), "")), to_json(s));
  j["figures"][0]["labels"] = {{"fig8", 3}};
  EXPECT_NE(error_of(j).find("figures[0].labels.fig8: expected a string"), std::string::npos) << error_of(j);
}

TEST(Sweep, JsonPathsReachObjectsAndArrays) {
  const Json j = Json::parse(R"({"a": {"b": [1, {"c": 2}]}})");
  ASSERT_NE(json_at_path(j, "a.b[1].c"), nullptr);
  EXPECT_EQ(*json_at_path(j, "a.b[1].c"), 2);
  EXPECT_EQ(*json_at_path(j, "a.b[0]"), 1);
  EXPECT_EQ(json_at_path(j, "a.b[2]"), nullptr);
  EXPECT_EQ(json_at_path(j, "a.x"), nullptr);
  EXPECT_THROW(json_at_path(j, "a.b[x]"), InputError);
}

}  // namespace
}  // namespace egompc::engine
