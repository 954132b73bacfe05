// The interactive window for real: under Xvfb, a script of UI actions (load, run, scrub,
// change the slice dimensions, move the goal by a click on the map, re-run, export), then the
// exported files and the window's screenshot are checked.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/trace_lines.hpp"

namespace fs = std::filesystem;

namespace {
int run_shell(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string s;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) s.append(buf, n);
  const int status = pclose(p);
  if (out) *out = s;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The window under Xvfb (a 1600 x 900 screen) on `input` (a file under the source tree), playing
// `script` (a JSON list of actions, written to DIR/script.json); its exit code, its output in *out.
int run_window_script(const fs::path& dir, const std::string& input, const std::string& script, std::string* out,
                      const std::string& seconds = "120") {
  std::ofstream(dir / "script.json") << script;
  return run_shell("timeout " + seconds + " xvfb-run -a -s '-screen 0 1600x900x24' " + std::string(EGOMPC_BINARY) + " gui " +
                       EGOMPC_SOURCE_DIR + "/" + input + " --script " + (dir / "script.json").string(),
                   out);
}

// A fresh folder for a test's files under the temporary folder.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
}  // namespace

TEST(Gui, WithoutADisplayItSaysSoInOneLineAndPointsToRender) {
  std::string out;
  const int code = run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(EGOMPC_BINARY) + " gui " +
                             EGOMPC_SOURCE_DIR + "/scenes/fig8.json", &out);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("no display"), std::string::npos) << out;
  EXPECT_NE(out.find("egompc render"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

TEST(Gui, AScriptedSessionUnderXvfbRunsScrubsMovesTheGoalAndExports) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path dir = fresh_dir("egompc_gui_test");
  const std::string d = dir.string();
  std::ofstream(dir / "script.json") << R"([
    {"action": "run"}, {"action": "wait"},
    {"action": "step", "value": 5}, {"action": "iteration", "value": 2},
    {"action": "set", "field": "dims", "value": [1, 2]},
    {"action": "set", "field": "layers", "value": ["mean", "truth", "ei"]},
    {"action": "key", "key": "right"},
    {"action": "click_map", "x": 20, "y": 21},
    {"action": "set", "field": "delta", "value": -1},
    {"action": "set", "field": "iterations", "value": 4},
    {"action": "set", "field": "solver.ego.ars.evaluations", "value": 500},
    {"action": "add_zone", "definition": {"shape": "disk", "center": [30, 5], "radius": 1.5}},
    {"action": "delete_zone", "zone": 1},
    {"action": "run"}, {"action": "wait"},
    {"action": "export_png", "file": ")" + d + R"(/frame.png"},
    {"action": "save_scene", "file": ")" + d + R"(/scene.json"},
    {"action": "save_trace", "file": ")" + d + R"(/trace.jsonl"},
    {"action": "export_video", "file": ")" + d + R"(/run.gif"},
    {"action": "screenshot", "file": ")" + d + R"(/during_export.png"},
    {"action": "export_video", "file": ")" + d + R"(/cancelled.mp4"}, {"action": "cancel_export"},
    {"action": "key", "key": "ctrl+e"}
  ])";
  std::string out;
  const int code = run_shell("timeout 300 xvfb-run -a -s '-screen 0 1600x900x24' " + std::string(EGOMPC_BINARY) + " gui " +
                             EGOMPC_SOURCE_DIR + "/scenes/fig8.json --size 1600x900 --out " + d + "/out --script " + d +
                             "/script.json --screenshot " + d + "/window.png", &out);
  ASSERT_EQ(code, 0) << out;
  // The scene as edited: goal moved by the click, the invalid delta refused (the last good value kept).
  const auto scene = nlohmann::json::parse(std::ifstream(dir / "scene.json"));
  EXPECT_EQ(scene["goal"], nlohmann::json({20.0, 21.0}));
  EXPECT_EQ(scene["horizon"]["delta"], 0.5);
  EXPECT_EQ(scene["solver"]["ego"]["iterations"], 4) << "the \"EI iterations\" field, set by the script";
  EXPECT_EQ(scene["solver"]["ego"]["ars"]["evaluations"], 500) << "a solver option, from its field list";
  ASSERT_EQ(scene["zones"].size(), 1u) << "a zone added, then the added one deleted";
  EXPECT_EQ(scene["zones"][0]["shape"], "box");
  // The trace of the re-run, toward the new goal.
  const auto trace = read_trace_lines((dir / "trace.jsonl").string());
  EXPECT_EQ(trace["scene"]["goal"], nlohmann::json({20.0, 21.0}));
  EXPECT_EQ(trace["summary"]["status"], "goal_reached");
  ASSERT_FALSE(trace["steps"].empty());
  for (const auto& st : trace["steps"]) EXPECT_EQ(st["solve"]["iterations"].size(), 4u) << "the re-run used 4 EI iterations";
  EXPECT_TRUE(fs::exists(dir / "out" / "frame.png")) << "Ctrl+E exports into --out";
  if (run_shell("command -v ffmpeg") == 0) {
    EXPECT_GT(fs::file_size(dir / "run.gif"), 10000u) << "the whole run as a GIF";
    // A video is written a frame per window frame: the window was live meanwhile (a
    // screenshot taken during the export), and a cancelled export leaves no file behind.
    EXPECT_TRUE(fs::exists(dir / "during_export.png"));
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find("cancelled"), std::string::npos) << e.path();
  }
  // The exported frame is the view; the screenshot is the whole window, showing the panels.
  int w = 0, h = 0, n = 0;
  unsigned char* frame = stbi_load((dir / "frame.png").c_str(), &w, &h, &n, 4);
  ASSERT_NE(frame, nullptr);
  EXPECT_GE(w, 640);
  stbi_image_free(frame);
  unsigned char* shot = stbi_load((dir / "window.png").c_str(), &w, &h, &n, 4);
  ASSERT_NE(shot, nullptr);
  EXPECT_EQ(w, 1600);
  EXPECT_EQ(h, 900);
  auto px = [&](int x, int y) { return shot + (static_cast<std::size_t>(y) * w + x) * 4; };
  // The view's header bar (242, 244, 248) right of the side panel, near the top, past the
  // end of its text.
  const unsigned char* header = px(1550, 18);
  EXPECT_NEAR(header[0], 242, 4);
  EXPECT_NEAR(header[2], 248, 4);
  // The heatmaps: many distinct colours in the view's upper right quadrant.
  std::set<unsigned> colours;
  for (int y = 100; y < 400; y += 3)
    for (int x = 1000; x < 1550; x += 3) colours.insert(px(x, y)[0] << 16 | px(x, y)[1] << 8 | px(x, y)[2]);
  EXPECT_GT(colours.size(), 200u);
  stbi_image_free(shot);
}

TEST(Gui, APolygonsVertexMovesByScriptAndByTheRealMouseAndAZeroAreaMoveIsRefused) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path dir = fresh_dir("egompc_gui_polygon_test");
  const std::string d = dir.string();
  auto scene = nlohmann::json::parse(std::ifstream(std::string(EGOMPC_SOURCE_DIR) + "/scenes/fig8.json"));
  scene["zones"] = nlohmann::json::parse(R"([{"shape": "polygon", "vertices": [[7, 12], [10, 12], [8.5, 16]]}])");
  std::ofstream(dir / "polygon.json") << scene.dump(2);
  // The same path as dragging a vertex on the map; the second move would make the three
  // vertices collinear, and is refused.
  std::ofstream(dir / "script.json") << R"([
    {"action": "drag_vertex", "zone": 0, "vertex": 2, "to": [9, 17]},
    {"action": "drag_vertex", "zone": 0, "vertex": 2, "to": [8.5, 12]},
    {"action": "save_scene", "file": ")" + d + R"(/scene.json"}])";
  std::string out;
  const int code = run_shell("timeout 120 xvfb-run -a " + std::string(EGOMPC_BINARY) + " gui " + d + "/polygon.json --out " + d +
                                 "/out --script " + d + "/script.json",
                             &out);
  ASSERT_EQ(code, 0) << out;
  const auto saved = nlohmann::json::parse(std::ifstream(dir / "scene.json"));
  EXPECT_EQ(saved["zones"][0]["vertices"], nlohmann::json::parse("[[7, 12], [10, 12], [9, 17]]"));

  // And with the real mouse (xdotool): press on the vertex (9, 17), drag it right and up.
  if (run_shell("command -v xdotool") != 0) GTEST_SKIP() << "xdotool is not installed";
  std::ofstream(dir / "polygon2.json") << saved.dump(2);
  std::ofstream(dir / "script2.json") << R"([{"action": "sleep", "seconds": 0.5}, {"action": "locate", "x": 9, "y": 17},
    {"action": "sleep", "seconds": 5}, {"action": "save_scene", "file": ")" + d + R"(/scene2.json"}])";
  std::ofstream(dir / "drive.sh") << "#!/bin/bash\n"
      << EGOMPC_BINARY << " gui " << d << "/polygon2.json --script " << d << "/script2.json --out " << d
      << "/out > " << d << "/stdout.txt &\npid=$!\n"
      << "for i in $(seq 100); do grep -q locate " << d << "/stdout.txt 2>/dev/null && break; sleep 0.1; done\n"
      << "read vx vy < <(grep 'locate 9 17' " << d << "/stdout.txt | awk '{print $6, $7}')\n"
      << "xdotool mousemove $vx $vy; sleep 0.3; xdotool mousedown 1; sleep 0.2\n"
      << "for s in 1 2 3 4 5 6 7 8; do xdotool mousemove $((vx + 5*s)) $((vy - 4*s)); sleep 0.05; done\n"
      << "sleep 0.2; xdotool mouseup 1\nwait $pid\n";
  ASSERT_EQ(run_shell("timeout 120 xvfb-run -a -s '-screen 0 1600x900x24' bash " + d + "/drive.sh", &out), 0) << out;
  const auto moved = nlohmann::json::parse(std::ifstream(dir / "scene2.json"))["zones"][0]["vertices"];
  EXPECT_EQ(moved[0], nlohmann::json({7.0, 12.0})) << moved.dump();
  EXPECT_EQ(moved[1], nlohmann::json({10.0, 12.0})) << moved.dump();
  EXPECT_GT(moved[2][0].get<double>(), 10.0) << moved.dump();  // dragged 40 px right ...
  EXPECT_GT(moved[2][1].get<double>(), 18.0) << moved.dump();  // ... and 32 px up
}

TEST(Gui, TheRealMouseResizesAZoneByItsCornerAndMovesTheGoalByAClick) {
  if (run_shell("command -v xvfb-run") != 0 || run_shell("command -v xdotool") != 0)
    GTEST_SKIP() << "xvfb-run or xdotool is not installed (Debian's xvfb, xdotool)";
  const fs::path dir = fresh_dir("egompc_gui_mouse_test");
  const std::string d = dir.string();
  std::ofstream(dir / "script.json") << R"([{"action": "sleep", "seconds": 0.5},
    {"action": "locate", "x": 10, "y": 16}, {"action": "locate", "x": 18, "y": 8},
    {"action": "sleep", "seconds": 8}, {"action": "save_scene", "file": ")" + d + R"(/scene.json"}])";
  // Inside the virtual display: the window in the background, xdotool driving it from the
  // pixels it prints for the box corner (10, 16) and an empty spot (18, 8).
  std::ofstream(dir / "drive.sh") << "#!/bin/bash\n"
      << EGOMPC_BINARY << " gui " << EGOMPC_SOURCE_DIR << "/scenes/fig8.json --script " << d << "/script.json --out " << d
      << "/out > " << d << "/stdout.txt &\npid=$!\n"
      << "for i in $(seq 100); do [ $(grep -c locate " << d << "/stdout.txt 2>/dev/null) -ge 2 ] && break; sleep 0.1; done\n"
      << "read cx cy < <(grep 'locate 10 16' " << d << "/stdout.txt | awk '{print $6, $7}')\n"
      << "read mx my < <(grep 'locate 18 8' " << d << "/stdout.txt | awk '{print $6, $7}')\n"
      << "xdotool mousemove $cx $cy; sleep 0.3; xdotool mousedown 1; sleep 0.2\n"
      << "for s in 1 2 3 4 5 6 7 8; do xdotool mousemove $((cx + 5*s)) $((cy - 4*s)); sleep 0.05; done\n"
      << "sleep 0.2; xdotool mouseup 1; sleep 0.3; xdotool mousemove $mx $my; sleep 0.2; xdotool click 1\n"
      << "wait $pid\n";
  std::string out;
  ASSERT_EQ(run_shell("timeout 120 xvfb-run -a -s '-screen 0 1600x900x24' bash " + d + "/drive.sh", &out), 0) << out;
  const auto scene = nlohmann::json::parse(std::ifstream(dir / "scene.json"));
  const auto& zone = scene["zones"][0];
  EXPECT_EQ(zone["min"], nlohmann::json({7.0, 12.0})) << "the opposite corner stays";
  EXPECT_GT(zone["max"][0].get<double>(), 11.5) << zone.dump();   // dragged 40 px right ...
  EXPECT_GT(zone["max"][1].get<double>(), 17.0) << zone.dump();   // ... and 32 px up
  EXPECT_NEAR(scene["goal"][0].get<double>(), 18.0, 0.3);
  EXPECT_NEAR(scene["goal"][1].get<double>(), 8.0, 0.3);
}

TEST(Gui, AUsersTraceIsShownAndExportedButNotReRun) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path dir = fresh_dir("egompc_gui_user");
  const std::string d = dir.string();
  std::string out;
  const int code = run_window_script(dir, "tests/data/traces/double_integrator_user.json", R"([
    {"action": "run"}, {"action": "wait"}, {"action": "step", "value": 2},
    {"action": "export_png", "file": ")" + d + R"(/frame.png"},
    {"action": "save_trace", "file": ")" + d + R"(/trace.jsonl"}
  ])", &out);
  ASSERT_EQ(code, 0) << out;
  // The run was refused (the model lives in the program that made the trace), and the script is told so.
  EXPECT_NE(out.find("gui: not run: \"double_integrator\" is a model of your own"), std::string::npos) << out;
  // The trace is the one loaded.
  const auto trace = read_trace_lines((dir / "trace.jsonl").string());
  EXPECT_EQ(trace["problem"]["model"], "double_integrator");
  EXPECT_EQ(trace["steps"].size(), 3u);
  int w = 0, h = 0, n = 0;
  unsigned char* frame = stbi_load((dir / "frame.png").c_str(), &w, &h, &n, 4);
  ASSERT_NE(frame, nullptr);
  EXPECT_GE(w, 640);
  stbi_image_free(frame);
  fs::remove_all(dir);
}

TEST(Gui, ATraceRunWroteOpensAsJsonLinesAndTheZoomReachesTheFrame) {
  // `egompc run` writes trace.jsonl: the window opens it (it once took only one JSON document),
  // and the script's zoom field changes the exported frame (the slices' extent and titles).
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path dir = fresh_dir("egompc_gui_jsonl");
  const std::string d = dir.string();
  std::string out;
  const int code = run_window_script(dir, "tests/data/traces/fig8_ml_winsorized_two_steps.jsonl", R"([
    {"action": "step", "value": 1},
    {"action": "export_png", "file": ")" + d + R"(/whole.png"},
    {"action": "set", "field": "zoom", "value": true},
    {"action": "export_png", "file": ")" + d + R"(/zoomed.png"},
    {"action": "save_trace", "file": ")" + d + R"(/trace.jsonl"}
  ])", &out);
  ASSERT_EQ(code, 0) << out;
  const auto trace = read_trace_lines((dir / "trace.jsonl").string());
  EXPECT_EQ(trace["steps"].size(), 2u) << "the trace loaded, not a new run";
  int w = 0, h = 0, n = 0, w2 = 0, h2 = 0;
  unsigned char* a = stbi_load((dir / "whole.png").c_str(), &w, &h, &n, 4);
  unsigned char* b = stbi_load((dir / "zoomed.png").c_str(), &w2, &h2, &n, 4);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(w, w2);
  ASSERT_EQ(h, h2);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h * 4; ++i) differ += a[i] != b[i];
  EXPECT_GT(differ, 1000u) << "the zoomed frame is another picture";
  stbi_image_free(a);
  stbi_image_free(b);
  // A file that is not JSON is one line naming it, exit 2.
  std::ofstream(dir / "bad.jsonl") << "{\"format\": \"egompc-trace\"\n{oops\n";
  std::string bad_out;
  const int bad = run_shell("timeout 60 xvfb-run -a " + std::string(EGOMPC_BINARY) + " gui " + (dir / "bad.jsonl").string(), &bad_out);
  EXPECT_EQ(bad, 2) << bad_out;
  EXPECT_NE(bad_out.find("bad.jsonl"), std::string::npos) << bad_out;
  fs::remove_all(dir);
}

TEST(Gui, TheViewIsShownPixelForPixelWhereItFits) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path dir = fresh_dir("egompc_gui_pixels");
  const std::string d = dir.string();
  std::string out;
  const int code = run_window_script(dir, "scenes/fig8.json", R"([
    {"action": "run"}, {"action": "wait"}, {"action": "step", "value": 2},
    {"action": "export_png", "file": ")" + d + R"(/frame.png"},
    {"action": "screenshot", "file": ")" + d + R"(/window.png"}
  ])", &out);
  ASSERT_EQ(code, 0) << out;
  int fw = 0, fh = 0, ww = 0, wh = 0, n = 0;
  unsigned char* frame = stbi_load((dir / "frame.png").c_str(), &fw, &fh, &n, 4);
  unsigned char* shot = stbi_load((dir / "window.png").c_str(), &ww, &wh, &n, 4);
  ASSERT_NE(frame, nullptr);
  ASSERT_NE(shot, nullptr);
  // The view region: right of the 330 px side panel, above the 92 px timeline; the frame
  // centred in it on whole pixels.
  ASSERT_LE(fw, ww - 330);
  ASSERT_LE(fh, wh - 92);
  const int x0 = 330 + (ww - 330 - fw) / 2, y0 = (wh - 92 - fh) / 2;
  // The header band (its text included: a scaled view would blur the glyphs' edges) is the
  // frame's, byte for byte. Below it the mouse may hover the view and draw over it.
  int differing = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < fw; ++x)
      for (int c = 0; c < 3; ++c)
        differing += frame[(static_cast<std::size_t>(y) * fw + x) * 4 + c] !=
                     shot[(static_cast<std::size_t>(y0 + y) * ww + x0 + x) * 4 + c];
  EXPECT_EQ(differing, 0);
  stbi_image_free(frame);
  stbi_image_free(shot);
  fs::remove_all(dir);
}

TEST(Gui, HoveringAPointOfASliceDrawsItsPredictedPathOnTheMap) {
  if (run_shell("command -v xvfb-run") != 0 || run_shell("command -v xdotool") != 0)
    GTEST_SKIP() << "xvfb-run or xdotool is not installed (Debian's xvfb, xdotool)";
  const fs::path dir = fresh_dir("egompc_gui_hover_test");
  const std::string d = dir.string();
  // A screenshot with the mouse off the view, then one with it on the point (0.6, -0.6) of the
  // mean slice (coordinates 0 and 1 of u_h), moved there by the real mouse.
  std::ofstream(dir / "script.json") << R"([{"action": "run"}, {"action": "wait"}, {"action": "step", "value": 3},
    {"action": "sleep", "seconds": 0.3}, {"action": "screenshot", "file": ")" + d + R"(/before.png"},
    {"action": "locate", "x": 0.6, "y": -0.6, "slice": true}, {"action": "sleep", "seconds": 4},
    {"action": "screenshot", "file": ")" + d + R"(/after.png"}])";
  std::ofstream(dir / "drive.sh") << "#!/bin/bash\n"
      << "xdotool mousemove 5 5\n"
      << EGOMPC_BINARY << " gui " << EGOMPC_SOURCE_DIR << "/scenes/fig8.json --script " << d << "/script.json --out " << d
      << "/out > " << d << "/stdout.txt &\npid=$!\n"
      << "for i in $(seq 300); do grep -q 'locate slice' " << d << "/stdout.txt 2>/dev/null && break; sleep 0.1; done\n"
      << "read sx sy < <(grep 'locate slice' " << d << "/stdout.txt | awk '{print $7, $8}')\n"
      << "xdotool mousemove $sx $sy; sleep 0.3; xdotool mousemove $((sx + 1)) $sy\nwait $pid\n";
  std::string out;
  ASSERT_EQ(run_shell("timeout 120 xvfb-run -a -s '-screen 0 1600x900x24' bash " + d + "/drive.sh", &out), 0) << out;
  // The hover's orange path on the map (the left part of the view) and its mark on the slices.
  auto orange_pixels = [](const fs::path& file, int x_max) {
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(file.c_str(), &w, &h, &n, 4);
    if (!img) return -1;
    int count = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < std::min(w, x_max); ++x) {
        const unsigned char* p = img + 4 * (static_cast<std::size_t>(y) * w + x);
        count += p[0] == 255 && p[1] == 140 && p[2] == 0;
      }
    stbi_image_free(img);
    return count;
  };
  const int map_right = 330 + (1600 - 330) * 36 / 100;  // the side bar, then the map's 36 % of the view
  const int before = orange_pixels(dir / "before.png", map_right), after = orange_pixels(dir / "after.png", map_right);
  ASSERT_GE(before, 0) << out;
  ASSERT_GE(after, 0) << out;
  EXPECT_GT(after, before + 30) << "the hovered plan's path is drawn on the map: " << before << " -> " << after;
  EXPECT_GT(orange_pixels(dir / "after.png", 1600), after + 30) << "and marked on the slices";
  fs::remove_all(dir);
}

// --screenshot is written however a script ends: at its last action, and at a "quit" too (which
// used to close the window without it); and a device given as the screenshot is refused, kept.
TEST(Gui, TheScreenshotIsWrittenWhenAScriptEndsWithQuit) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path d = fresh_dir("egompc_gui_quit");
  std::ofstream(d / "script.json") << R"([{"action": "step", "value": 0}, {"action": "quit"}, {"action": "step", "value": 1}])";
  std::string out;
  const int code = run_shell("timeout 120 xvfb-run -a -s '-screen 0 1600x900x24' " + std::string(EGOMPC_BINARY) + " gui " +
                                 EGOMPC_SOURCE_DIR + "/tests/data/traces/fig8_two_steps_v3.jsonl --script " +
                                 (d / "script.json").string() + " --screenshot " + (d / "end.png").string(),
                             &out);
  ASSERT_EQ(code, 0) << out;
  ASSERT_TRUE(fs::exists(d / "end.png")) << out;
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((d / "end.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  // The frame was drawn, not a black or undefined buffer: more than one colour in it.
  bool varied = false;
  for (int i = 3; i < w * h * 3 && !varied; i += 3) varied = px[i] != px[0] || px[i + 1] != px[1] || px[i + 2] != px[2];
  stbi_image_free(px);
  EXPECT_TRUE(varied);
  EXPECT_EQ(w, 1600);
  fs::remove_all(d);
}

// A save that fails for want of space (an 8 KiB tmpfs, mounted by the test as root) is reported
// in the window, which stays open with its run and edits: the next action still works.
TEST(Gui, AFullDiskDuringASaveKeepsTheWindowAndItsEdits) {
  if (run_shell("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian's xvfb)";
  const fs::path d = fresh_dir("egompc_gui_full");
  fs::create_directories(d / "full");
  if (run_shell("mount -t tmpfs -o size=8k tmpfs " + (d / "full").string()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root, or no mount in this sandbox)";
  std::string out;
  const int code = run_window_script(d, "tests/data/traces/fig8_two_steps_v3.jsonl", R"([
    {"action": "set", "field": "seed", "value": 7},
    {"action": "save_trace", "file": ")" + (d / "full" / "trace.jsonl").string() + R"("},
    {"action": "save_scene", "file": ")" + (d / "scene.json").string() + R"("}
  ])", &out);
  run_shell("umount " + (d / "full").string());
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("gui: failed: "), std::string::npos) << out;
  EXPECT_NE(out.find("disk full"), std::string::npos) << out;
  // The window went on, and the edit made before the failed save is in the scene saved after it.
  const auto scene = nlohmann::json::parse(std::ifstream(d / "scene.json"));
  EXPECT_EQ(scene.at("seed"), 7);
  fs::remove_all(d);
}
