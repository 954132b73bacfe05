// Reading traces: a trace of an earlier release still reads, every size the views rely on is
// checked at load time, with the JSON path of the first wrong one (render then never reads out
// of bounds), and a version-3 trace streams a step at a time.
#include "engine/mpc/trace.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include "engine/io/error.hpp"
#include "engine/io/rng.hpp"
#include "engine/mpc/simulate.hpp"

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

TEST(Trace, ATraceFileIsToldFromASceneWhateverItsVersionAndLayout) {
  const std::filesystem::path src(EGOMPC_SOURCE_DIR);
  EXPECT_TRUE(is_trace_file((src / "tests/data/traces/fig8_two_steps_v3.jsonl").string()));  // JSON lines
  EXPECT_TRUE(is_trace_file((src / "tests/data/traces/fig8_two_steps_v1.json").string()));   // one document
  EXPECT_FALSE(is_trace_file((src / "scenes/fig8.json").string()));                          // a scene over many lines
  const auto dir = std::filesystem::temp_directory_path() / ("egompc_is_trace_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "one_line.json") << read_json_file((src / "scenes/fig8.json").string()).dump();
  EXPECT_FALSE(is_trace_file((dir / "one_line.json").string())) << "a scene on one line";
  std::ofstream(dir / "compact.json") << v1_trace().dump();
  EXPECT_TRUE(is_trace_file((dir / "compact.json").string())) << "a trace document on one line";
  std::ofstream(dir / "broken.json") << "{\n  \"format\": \n";
  EXPECT_THROW(is_trace_file((dir / "broken.json").string()), InputError);
  EXPECT_THROW(is_trace_file((dir / "missing.json").string()), InputError);
  EXPECT_THROW(is_trace_file(dir.string()), InputError);
  std::filesystem::remove_all(dir);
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
       "steps[0].solve.origin[0]: expected an integer >= -2"},
      {[](Json& t) { t["steps"][0]["solve"]["y"].erase(0); }, "steps[0].solve: X, y and origin must have the same length"},
      {[](Json& t) { t["version"] = 7; }, "version: expected 1 or 2 in a trace that is one JSON document (version 3 is JSON Lines), got 7"},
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

// ---------------------------------------------------------------- version 3: JSON Lines

namespace {

Scene short_scene(int steps) {
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig8.json").string());
  s.stop.max_steps = steps;
  return s;
}

std::string temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("egompc_trace_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::string> lines_of(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const std::string& file, const std::vector<std::string>& lines) {
  std::ofstream out(file, std::ios::trunc);
  for (const auto& l : lines) out << l << "\n";
}

}  // namespace

TEST(Trace, AVersionThreeTraceIsOneLinePerStepAndReadsBackToTheSameTrace) {
  Rng rng(3);
  const Trace t = simulate(short_scene(4), rng);
  const std::string file = temp_file("round_trip.jsonl");
  save_trace(t, file);
  const auto lines = lines_of(file);
  ASSERT_EQ(lines.size(), t.steps.size() + 2);  // header, a line per step, the closing line
  EXPECT_EQ(Json::parse(lines.front())["version"], 3);
  EXPECT_TRUE(Json::parse(lines[1]).contains("step"));
  EXPECT_TRUE(Json::parse(lines.back()).contains("end"));
  const Trace back = load_trace(file);
  EXPECT_EQ(to_json(back).dump(), to_json(t).dump());
  EXPECT_EQ(back.path.size(), t.path.size());
}

TEST(Trace, AStreamedRunWritesTheSameFileAsOneKeptInMemory) {
  const Scene scene = short_scene(5);
  Rng a(9), b(9);
  const Trace kept = simulate(scene, a);
  const std::string kept_file = temp_file("kept.jsonl"), streamed_file = temp_file("streamed.jsonl");
  save_trace(kept, kept_file);
  std::unique_ptr<TraceWriter> writer;
  SimulateHooks hooks;
  hooks.keep_steps = false;
  hooks.on_start = [&](const Trace& header) { writer = std::make_unique<TraceWriter>(streamed_file, header); };
  hooks.on_step_done = [&](const TraceStep& s, const std::vector<Eigen::VectorXd>& flown) { writer->step(s, flown); };
  const Trace streamed = simulate(scene, b, hooks);
  EXPECT_TRUE(streamed.steps.empty());
  EXPECT_TRUE(streamed.path.empty());
  EXPECT_EQ(streamed.summary.steps, kept.summary.steps);
  EXPECT_EQ(streamed.summary.closed_loop_cost, kept.summary.closed_loop_cost);
  writer->finish(streamed.summary, streamed.final_state);
  EXPECT_EQ(lines_of(streamed_file), lines_of(kept_file));
}

TEST(Trace, ATraceFileHoldsOneStepsHistoryAtATime) {
  Rng rng(4);
  const Trace t = simulate(short_scene(4), rng);
  const std::string file = temp_file("focus.jsonl");
  save_trace(t, file);
  TraceFile f(file);
  ASSERT_EQ(f.steps(), 4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(f.trace().steps[k].solve.X.rows(), 0) << "not loaded before focus";
    EXPECT_EQ(f.iterations(k), static_cast<int>(t.steps[k].solve.iterations.size()));
    EXPECT_EQ(f.trace().steps[k].control, t.steps[k].control);  // the light part is always there
  }
  f.focus(2);
  EXPECT_EQ(to_json(f.trace().steps[2].solve, false).dump(), to_json(t.steps[2].solve, false).dump());
  f.focus(1);
  EXPECT_EQ(f.trace().steps[2].solve.X.rows(), 0) << "the previous focus is dropped";
  EXPECT_EQ(f.trace().steps[1].solve.X, t.steps[1].solve.X);
  EXPECT_EQ(f.trace().path.size(), t.path.size());
  EXPECT_THROW(f.focus(4), InputError);
  // An older trace is read whole.
  TraceFile old((std::filesystem::path(EGOMPC_SOURCE_DIR) / "tests" / "data" / "traces" / "fig8_two_steps_v1.json").string());
  EXPECT_EQ(old.steps(), 2);
  EXPECT_GT(old.trace().steps[1].solve.X.rows(), 0);
}

TEST(Trace, ABrokenVersionThreeTraceNamesTheFileAndTheLine) {
  Rng rng(5);
  const std::string file = temp_file("broken.jsonl");
  save_trace(simulate(short_scene(3), rng), file);
  const auto good = lines_of(file);
  auto expect_refused = [&](std::vector<std::string> lines, const std::string& message) {
    write_lines(file, lines);
    for (int streamed = 0; streamed < 2; ++streamed) {
      try {
        if (streamed) (void)TraceFile(file);
        else (void)load_trace(file);
        ADD_FAILURE() << "accepted: " << message;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      }
    }
  };
  auto cut = good;
  cut.pop_back();  // a run killed before its end: no closing line
  expect_refused(cut, "ends after 3 steps without its closing");
  auto swapped = good;
  std::swap(swapped[1], swapped[2]);
  expect_refused(swapped, "step (line 2).index: expected 0 (steps in order), got 1");
  auto extra = good;
  extra.push_back(good[1]);
  expect_refused(extra, "line 6: expected nothing after the closing \"end\" line");
  auto bad_json = good;
  bad_json[2] = bad_json[2].substr(0, bad_json[2].size() / 2);
  expect_refused(bad_json, "line 3");
  auto wrong_size = good;
  Json s = Json::parse(good[2]);
  s["step"]["u_h"] = {1.0};
  wrong_size[2] = s.dump();
  expect_refused(wrong_size, "step (line 3).u_h: expected 3 values, got 1");
  auto not_a_step = good;
  not_a_step[1] = "[1, 2]";
  expect_refused(not_a_step, "line 2: expected {\"step\": ...} or {\"end\": ...}");
  auto lost_last = good;  // the last step line gone, the closing line kept
  lost_last.erase(lost_last.end() - 2);
  expect_refused(lost_last, "end.summary.steps: says 3 steps, the file holds 2 step lines");
  auto lost_first = good;
  lost_first.erase(lost_first.begin() + 1);
  expect_refused(lost_first, "step (line 2).index: expected 0 (steps in order), got 1");
  auto negative = good;  // a process variance below zero is no model the views can rebuild
  Json n = Json::parse(good[1]);
  ASSERT_FALSE(n["step"]["solve"]["iterations"].empty());
  n["step"]["solve"]["iterations"][0]["sigma2"] = -1.0;
  negative[1] = n.dump();
  expect_refused(negative, "solve.iterations[0].sigma2: must be >= 0, got -1");
}

// The bound of a trace line is checked as the line is read: a step line past kMaxTraceLineBytes
// is refused, and so is a first line (which may be a whole document of format 1 or 2) past the
// bound of a whole file, neither read whole into memory first.
TEST(Trace, ALineIsRefusedAsSoonAsItPassesItsBound) {
  const std::string file = temp_file("endless.jsonl");
  Rng rng(5);
  save_trace(simulate(short_scene(1), rng), file);
  const auto good = lines_of(file);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << good[0] << "\n{\"step\": ";
  }
  const auto header = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, header + kMaxTraceLineBytes + (1 << 20));  // sparse: zeros, no newline
  try {
    (void)TraceFile(file);
    ADD_FAILURE() << "an endless step line was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2 is longer than " + std::to_string(kMaxTraceLineBytes >> 20) + " MiB"),
              std::string::npos)
        << e.what();
  }
  {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << "{\"format\": \"egompc-trace\", ";
  }
  std::filesystem::resize_file(file, kMaxInputFileBytes + (1 << 20));
  for (auto read : {std::function<void()>([&] { (void)TraceFile(file); }),
                    std::function<void()>([&] { (void)is_trace_file(file); })}) {
    try {
      read();
      ADD_FAILURE() << "an endless first line was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("line 1 is longer than " + std::to_string(kMaxInputFileBytes >> 20) + " MiB"),
                std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove(file);
}
