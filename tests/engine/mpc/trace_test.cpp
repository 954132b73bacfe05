// Reading traces: a trace of an earlier release still reads, and every size the views rely on
// is checked at load time, with the JSON path of the first wrong one (render then never reads
// out of bounds).
#include "engine/mpc/trace.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "engine/io/error.hpp"

using namespace egompc::engine;

namespace {
Json v1_trace() {
  return read_json_file((std::filesystem::path(EGOMPC_SOURCE_DIR) / "tests" / "data" / "traces" /
                         "fig8_two_steps_v1.json").string());
}
}  // namespace

TEST(Trace, AVersionOneTraceReadsAndGetsItsProblemFromTheScene) {
  const Trace t = trace_from_json(v1_trace());
  EXPECT_EQ(t.steps.size(), 2u);
  EXPECT_EQ(t.info.model, "unicycle");
  EXPECT_EQ(t.info.controls.at(0).unit, "rad/s");
  EXPECT_TRUE(t.info.builtin);
  EXPECT_EQ(t.steps[0].cost_terms.values.size(), 4u);
  EXPECT_GT(t.steps[0].cost_terms.values[0], 0.0);  // "distance" read by name
  // Written again, it is a version-2 trace that reads back to the same.
  const Json j = to_json(t);
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(to_json(trace_from_json(j)).dump(), j.dump());
}

TEST(Trace, EverySizeTheViewsUseIsCheckedWithItsPath) {
  const std::vector<std::pair<std::function<void(Json&)>, std::string>> cases = {
      {[](Json& t) { t["steps"][0]["state"] = Json::array(); }, "steps[0].state: expected 3 values, got 0"},
      {[](Json& t) { t["steps"][0]["control"] = Json::array(); }, "steps[0].control: expected 1 values, got 0"},
      {[](Json& t) { t["path"][1] = Json::array(); }, "path[1]: expected 3 values, got 0"},
      {[](Json& t) { t["steps"][0]["u_h"] = {0.1}; }, "steps[0].u_h: expected 3 values, got 1"},
      {[](Json& t) { t["steps"][1]["predicted"].erase(0); }, "steps[1].predicted: expected 4 states, got 3"},
      {[](Json& t) { t["steps"][0]["predicted"][2] = {1.0}; }, "steps[0].predicted[2]: expected 3 values, got 1"},
      {[](Json& t) { t["scene"]["horizon"]["h"] = 5; }, "steps[0].u_h: expected 5 values, got 3"},
      {[](Json& t) { t["steps"][0]["solve"]["iterations"][0]["x_next"] = {0.1}; },
       "steps[0].solve.iterations[0].x_next: expected 3 values, got 1"},
      {[](Json& t) { t["steps"][0]["solve"]["iterations"][0]["length_scales"] = {1.0}; },
       "steps[0].solve.iterations[0].length_scales: expected 3 values"},
      {[](Json& t) { t["steps"][0]["solve"]["iterations"][0]["design_size"] = 100000; },
       "steps[0].solve.iterations[0].design_size: must be between 2 and the number of points"},
      {[](Json& t) {
         for (auto& o : t["steps"][0]["solve"]["origin"]) o = "a";
       },
       "steps[0].solve.origin[0]: expected an integer >= -1"},
      {[](Json& t) { t["steps"][0]["solve"]["y"].erase(0); }, "steps[0].solve: X, y and origin must have the same length"},
      {[](Json& t) { t["version"] = 7; }, "version: expected 1 or 2, got 7"},
      {[](Json& t) { t["final_state"] = {1.0}; }, "final_state: expected 3 values, got 1"},
      {[](Json& t) {
         t["scene"]["start"] = {2.0, 3.0};
       },
       "scene.start: expected 3 values"},
      {[](Json& t) { t["problem"] = {{"model", "m"}, {"cost", "c"}, {"position", {0, 5}}}; },
       "problem.position: must index the 0 states"},
  };
  for (const auto& [mutate, message] : cases) {
    Json j = v1_trace();
    mutate(j);
    try {
      (void)trace_from_json(j);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}
