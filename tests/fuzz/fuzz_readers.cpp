// A seeded mutation fuzzer for everything egompc parses: scenes, traces (one JSON document, and
// JSON Lines read from a file a step at a time), layouts and gui scripts.
// Each input is a mutated copy of a corpus file (bytes flipped, inserted or cut; or, on the
// parsed JSON, values replaced by other types, huge numbers, control characters, arrays grown
// or emptied, keys dropped). A reader may accept it or reject it with InputError; anything else
// (another exception, a crash, an ASan report) is a failure, and the input is saved.
//
//   egompc_fuzz [--iterations N] [--seconds S] [--seed K] [--save DIR] FILE...
//   (files whose path says trace, layout or script go to that reader, .jsonl traces to the
//   streaming one; the rest are scenes)
//   The CTest smoke run: tests/CMakeLists.txt; a longer run: README, "Fuzzing".
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/gui_script.hpp"
#include "engine/experiment/sweep.hpp"
#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"
#include "engine/io/rng.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/trace.hpp"
#include "render/slices.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

using namespace egompc;
using engine::Json;

namespace {

enum class Kind { Scene, Trace, TraceLines, Layout, Script, Sweep };

struct Seed {
  Kind kind;
  std::string name, text;
  std::string dir;  // the seed file's folder (a sweep spec names its scenes relative to it)
};

std::size_t pick(engine::Rng& r, std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(r.next_u64() % n); }

std::string mutate_bytes(std::string s, engine::Rng& r) {
  static const char* tokens[] = {"{", "}", "[", "]", ",", ":", "\"", "-", "1e400", "NaN", "null", "true",
                                 "2147483647", "-1", "0", "1e308", "\\u0000", "\x1b[31m", "\n", "99999999999"};
  const int edits = 1 + static_cast<int>(pick(r, 4));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = pick(r, s.size());
    switch (pick(r, 4)) {
      case 0: s[at] = static_cast<char>(pick(r, 256)); break;
      case 1: s.insert(at, tokens[pick(r, std::size(tokens))]); break;
      case 2: s.erase(at, 1 + pick(r, 16)); break;
      default: s.insert(at, s.substr(pick(r, s.size()), 1 + pick(r, 32))); break;
    }
  }
  return s;
}

Json random_value(engine::Rng& r) {
  switch (pick(r, 12)) {
    case 0: return nullptr;
    case 1: return true;
    case 2: return 2147483647;
    case 3: return -2147483647;
    case 4: return 1e308;
    case 5: return -0.0;
    case 6: return std::string("a\x1b[2Jb\nc");
    case 7: return std::string(300, 'x');
    case 8: return Json::array();
    case 9: return Json::object();
    case 10: return Json::array({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
    default: return static_cast<double>(static_cast<std::int64_t>(r.next_u64() % 2000001) - 1000000) / 1000.0;
  }
}

// Change one node of the document, chosen by walking down from the root.
void mutate_json(Json& j, engine::Rng& r, int depth = 0) {
  if ((!j.is_object() && !j.is_array()) || j.empty() || pick(r, 4) == 0 || depth > 12) {
    if (j.is_array() && !j.empty() && pick(r, 3) == 0) {
      if (pick(r, 2)) j.erase(j.begin() + static_cast<std::ptrdiff_t>(pick(r, j.size())));
      else for (int k = 0; k < 3; ++k) j.push_back(j[pick(r, j.size())]);
      return;
    }
    j = random_value(r);
    return;
  }
  if (j.is_object()) {
    auto it = j.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(pick(r, j.size())));
    if (pick(r, 10) == 0) {
      j.erase(it);
      return;
    }
    mutate_json(it.value(), r, depth + 1);
  } else {
    mutate_json(j[pick(r, j.size())], r, depth + 1);
  }
}

// What the views read of a step.
void draw_step(const engine::Trace& t, int k) {
  render::SliceSpec spec;
  spec.step = k;
  spec.resolution = 4;
  spec.dim_y = t.scene.decision_dim() > 1 ? 1 : 0;
  (void)render::compute_slice(t, spec);
  spec.zoom = true;  // the extent from the step's points, whatever they hold
  (void)render::compute_slice(t, spec);
  double x0, x1, y0, y1;
  render::map_range(t, x0, x1, y0, y1);
}

// A JSON Lines trace: one line mutated as JSON, or lines dropped or repeated.
std::string mutate_lines(const std::string& text, engine::Rng& r);

std::string g_lines_file;  // where a .jsonl input is written for the streaming reader

// Feed one input to its reader; false on a failure (the reader threw something else).
bool feed(Kind kind, const std::string& text, std::string& why, bool& accepted, const std::string& dir = "") {
  accepted = false;
  try {
    if (kind == Kind::TraceLines) {
      std::ofstream(g_lines_file, std::ios::binary | std::ios::trunc) << text;
      (void)engine::is_trace_file(g_lines_file);  // how the window tells a trace from a scene
      engine::TraceFile f(g_lines_file);
      for (int k = 0; k < f.steps(); ++k) {
        f.focus(k);
        draw_step(f.trace(), k);
      }
      accepted = true;
      return true;
    }
    const Json j = engine::parse_json_text(text, "input");
    switch (kind) {
      case Kind::Scene: {
        const engine::Scene s = engine::scene_from_json(j);
        (void)engine::make_problem(s);  // every check a run does before its loop
        break;
      }
      case Kind::Trace: {
        const engine::Trace t = engine::trace_from_json(j);
        if (!t.steps.empty()) draw_step(t, 0);
        break;
      }
      case Kind::TraceLines: break;
      case Kind::Layout: (void)render::layout_from_json(j); break;
      case Kind::Script: app::validate_script(j, "input"); break;
      case Kind::Sweep: {
        // The spec, its normal form read back, and the scenes of its first and last runs.
        const engine::SweepSpec spec = engine::sweep_spec_from_json(j, dir);
        const engine::SweepSpec again = engine::sweep_spec_from_json(engine::to_json(spec), "");
        if (engine::sweep_fingerprint(again) != engine::sweep_fingerprint(spec)) throw std::logic_error("the normal form changed the fingerprint");
        for (std::size_t i : {std::size_t{0}, spec.run_count() - 1}) {
          try {
            (void)engine::sweep_scene(spec, engine::sweep_run(spec, i));
          } catch (const engine::InputError&) {  // a run of its own may be invalid: it fails alone
          }
        }
        break;
      }
    }
    accepted = true;
  } catch (const engine::InputError&) {
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  return true;
}

std::string mutate_lines(const std::string& text, engine::Rng& r) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (lines.empty()) return text;
  const std::size_t at = pick(r, lines.size());
  switch (pick(r, 4)) {
    case 0: lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at)); break;
    case 1: lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[pick(r, lines.size())]); break;
    default: {
      Json j = Json::parse(lines[at], nullptr, false);
      if (j.is_discarded()) break;
      const int edits = 1 + static_cast<int>(pick(r, 3));
      for (int e = 0; e < edits; ++e) mutate_json(j, r);
      lines[at] = j.dump();
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string slurp(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  long iterations = 1000;
  double seconds = 0;
  std::uint64_t seed = 1;
  std::string save = ".";
  std::vector<Seed> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iterations" && i + 1 < argc) iterations = std::stol(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::stod(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
    else if (a == "--save" && i + 1 < argc) save = argv[++i];
    else {
      const std::string name = std::filesystem::path(a).filename().string();
      const bool lines = name.size() > 6 && name.compare(name.size() - 6, 6, ".jsonl") == 0;
      const Kind k = a.find("sweeps/") != std::string::npos  ? Kind::Sweep
                     : a.find("trace") != std::string::npos    ? (lines ? Kind::TraceLines : Kind::Trace)
                     : a.find("layout") != std::string::npos ? Kind::Layout
                     : a.find("script") != std::string::npos ? Kind::Script
                                                              : Kind::Scene;
      corpus.push_back({k, name, slurp(a), std::filesystem::path(a).parent_path().string()});
    }
  }
  if (corpus.empty()) {
    std::fprintf(stderr, "usage: egompc_fuzz [--iterations N] [--seconds S] [--seed K] [--save DIR] FILE...\n");
    return 2;
  }
  g_lines_file = save + "/.fuzz_input." + std::to_string(::getpid()) + ".jsonl";
  engine::Rng rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  long n = 0, accepted = 0;
  for (; n < iterations || seconds > 0; ++n) {
    if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
    const Seed& s = corpus[pick(rng, corpus.size())];
    std::string input;
    if (pick(rng, 3) == 0) {
      input = mutate_bytes(s.text, rng);
    } else if (s.kind == Kind::TraceLines) {
      input = mutate_lines(s.text, rng);
    } else {
      Json j = Json::parse(s.text, nullptr, false);
      if (j.is_discarded()) continue;
      const int edits = 1 + static_cast<int>(pick(rng, 3));
      for (int e = 0; e < edits; ++e) mutate_json(j, rng);
      input = j.dump();
    }
    std::string why;
    bool ok = false;
    if (!feed(s.kind, input, why, ok, s.dir)) {
      const std::string file = save + "/fuzz_failure_" + std::to_string(n) + "_" + s.name;
      std::ofstream(file, std::ios::binary) << input;
      std::fprintf(stderr, "fuzz: input %ld (from %s) failed: %s; saved as %s\n", n, s.name.c_str(), why.c_str(),
                   file.c_str());
      return 1;
    }
    accepted += ok;
  }
  std::remove(g_lines_file.c_str());
  std::printf("fuzz: %ld inputs from %zu seeds, %ld accepted, %ld rejected as bad input, 0 failures\n", n,
              corpus.size(), accepted, n - accepted);
  return 0;
}
