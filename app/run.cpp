// `egompc run SCENE.json`: simulate the closed loop, stream DIR/trace.jsonl and DIR/steps.csv
// a step at a time, print a summary.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "engine/mpc/simulate.hpp"

namespace egompc::app {

using namespace egompc::engine;

namespace {


std::string steps_csv_header(const TraceInfo& info) {
  std::ostringstream c;
  c << "step,t";
  for (const auto& v : info.states) c << "," << v.name;
  for (const auto& v : info.controls) c << "," << v.name;
  c << ",cost,step_ms,jitter,evaluations,solver_status\n";
  return c.str();
}

std::string steps_csv_row(const TraceStep& s) {
  std::ostringstream c;
  c << s.index << "," << format_number(s.time);
  for (Eigen::Index i = 0; i < s.state.size(); ++i) c << "," << format_number(s.state[i]);
  for (Eigen::Index i = 0; i < s.control.size(); ++i) c << "," << format_number(s.control[i]);
  c << "," << format_number(s.cost) << "," << format_number(s.step_ms) << ",";
  if (!s.solve.iterations.empty()) c << format_number(s.solve.iterations.back().jitter);
  c << "," << s.solve.evaluations << "," << to_string(s.solve.status) << "\n";
  return c.str();
}

// The folders that creating `dir` makes (none when it exists), outermost first.
std::vector<std::filesystem::path> missing_folders(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> out;
  for (fs::path p = fs::absolute(fs::path(dir), ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    out.insert(out.begin(), p);
    if (p == p.parent_path()) break;
  }
  return out;
}

// Removes the folders a failed run created, innermost first, each only if it is empty (the
// writers have removed their temporary files by then): bad input leaves nothing behind.
// An interrupt (Ctrl-C) removes them too, if empty (engine::track_created_folder).
struct CreatedFolders {
  std::vector<std::filesystem::path> folders;
  bool keep = false;
  explicit CreatedFolders(std::vector<std::filesystem::path> f) : folders(std::move(f)) {
    for (const auto& p : folders) track_created_folder(p.string());
  }
  ~CreatedFolders() {
    for (const auto& p : folders) untrack_created_folder(p.string());
    if (keep) return;
    for (auto it = folders.rbegin(); it != folders.rend(); ++it) {
      std::error_code ec;
      if (std::filesystem::is_empty(*it, ec) && !ec) std::filesystem::remove(*it, ec);
    }
  }
};

}  // namespace

Json summary_json(const Trace& t) {
  const RunSummary& s = t.summary;
  return Json{{"scene", t.scene.name},
              {"seed", t.scene.seed},
              {"solver", solver_label(t.scene.solver)},
              {"status", to_string(s.status)},
              {"steps", s.steps},
              {"time_to_goal", s.time_to_goal >= 0 ? Json(s.time_to_goal) : Json(nullptr)},
              {"closed_loop_cost", s.closed_loop_cost},
              {"control_energy", s.control_energy},
              {"min_clearance", std::isfinite(s.min_clearance) ? Json(s.min_clearance) : Json(nullptr)},
              {"final_distance", s.final_distance},
              {"closest_approach", s.closest_approach},
              {"evaluations", s.evaluations},
              {"step_ms_mean", s.step_ms_mean},
              {"step_ms_std", s.step_ms_std},
              {"step_ms_median", s.step_ms_median},
              {"step_ms_max", s.step_ms_max},
              {"evaluation_ms", t.scene.evaluation_ms},
              {"modelled_step_ms_median", s.modelled_step_ms_median}};
}

void print_summary(const Trace& t, std::FILE* out) {
  const RunSummary& s = t.summary;
  std::fprintf(out, "scene            %s (seed %llu, solver %s)\n", t.scene.name.c_str(),
               static_cast<unsigned long long>(t.scene.seed),
               solver_label(t.scene.solver).c_str());
  std::fprintf(out, "status           %s after %d steps\n", to_string(s.status).c_str(), s.steps);
  if (s.time_to_goal >= 0) std::fprintf(out, "time to goal     %.3f s\n", s.time_to_goal);
  else
    std::fprintf(out, "time to goal     not reached (%.3f m from the goal, %.3f m at the closest)\n", s.final_distance,
                 s.closest_approach);
  std::fprintf(out, "closed-loop cost %.4f\n", s.closed_loop_cost);
  std::fprintf(out, "control energy   %.6f (sum of ||u||^2 delta)\n", s.control_energy);
  char clearance[48];
  std::snprintf(clearance, sizeof clearance, "%.3f m", s.min_clearance);
  std::fprintf(out, "min clearance    %s\n", std::isfinite(s.min_clearance) ? clearance : "no zones");
  std::fprintf(out, "step time        mean %.3f ms, std %.3f, median %.3f, max %.3f (%d evaluations in all)\n",
               s.step_ms_mean, s.step_ms_std, s.step_ms_median, s.step_ms_max, s.evaluations);
  if (t.scene.evaluation_ms > 0)
    std::fprintf(out, "modelled step    median %.3f ms (the solver's time + evaluations x %g ms)\n",
                 s.modelled_step_ms_median, t.scene.evaluation_ms);
}

void apply_solver_flag(Scene& scene, const std::string& name) {
  try {
    set_solver_by_name(scene, name, "--solver");
  } catch (const InputError& e) {
    throw UsageError("--solver", e.message());
  }
}

void check_output_folder(const std::string& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(flag, "\"" + dir + "\" exists and is not a folder");
  // The folder, or the nearest ancestor that exists: it must be a writable folder.
  fs::path p = fs::absolute(fs::path(dir), ec);
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty() || !fs::is_directory(p, ec))
    throw InputError(flag, "cannot create folder \"" + dir + "\": \"" + p.string() + "\" is not a folder");
  if (::access(p.c_str(), W_OK) != 0)
    throw InputError(flag, "folder \"" + (p == fs::absolute(fs::path(dir), ec) ? dir : p.string()) + "\" is not writable");
}

std::string folder_name(const std::string& name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (out.empty() || out.find_first_not_of('.') == std::string::npos) out = "run";
  if (out.front() == '.') out.front() = '_';
  return out.substr(0, 100);
}

void prepare_output_folder(const std::string& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(flag, "\"" + dir + "\" exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(flag, "cannot create folder \"" + dir + "\": " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(flag, "folder \"" + dir + "\" is not writable");
  require_creatable_in(dir, flag);  // root passes access() on a read-only or virtual file system (/sys)
}

ProgressLine::ProgressLine() : start_(std::chrono::steady_clock::now()), tty_(::isatty(2) != 0) {}

void ProgressLine::update(const std::string& text) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (s < 1.0 || s - last_ < (tty_ ? 0.2 : 2.0)) return;
  last_ = s;
  shown_ = true;
  std::fprintf(stderr, tty_ ? "\r%-78s" : "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::done() {
  if (shown_ && tty_) std::fputc('\n', stderr);
}

int run_command(int argc, char** argv, int first) {
  Args args("egompc run SCENE.json [flags]",
            "Simulates the closed loop of the scene: at each step the solver minimizes the cost\n"
            "predicted over the horizon, the first control is applied for delta, and so on until\n"
            "the goal is within reach, the step budget is spent or a zone is entered. Writes\n"
            "DIR/trace.jsonl (everything, to render later) and DIR/steps.csv (a row per step),\n"
            "and prints a summary. Exit 0 when the run completed, 2 on bad input, 1 on failure.",
            {{"--seed", "N", "override the scene's seed"},
             {"--solver", "NAME", solver_names_text()},
             {"--out", "DIR", "output folder (default out/SCENE-NAME)"},
             {"--json", "", "print the summary as one JSON object"},
             {"--render", "", "also draw the dashboard of every step to DIR/frames/ (see egompc render)"}},
            1, 1);
  if (!args.parse(argc, argv, first)) return 0;
  Scene scene = load_scene(args.positional()[0]);
  if (args.has("--seed")) scene.seed = static_cast<std::uint64_t>(args.integer("--seed", 1, 0, (1LL << 62)));
  if (args.has("--solver")) apply_solver_flag(scene, args.value("--solver"));
  scene.validate();
  // The default folder is named after the scene, made safe (a name "../../x" stays inside out/).
  const std::string out = args.value("--out", "out/" + folder_name(scene.name));
  check_output_folder(out, "--out");  // refused before running
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::equivalent(fs::path(out) / "trace.jsonl", args.positional()[0], ec) ||
        fs::equivalent(fs::path(out) / "steps.csv", args.positional()[0], ec))
      throw InputError("--out", "\"" + out + "\" would overwrite the scene file itself; choose another folder");
  }

  namespace fs = std::filesystem;
  const std::string trace_file = (fs::path(out) / "trace.jsonl").string();
  CreatedFolders created{missing_folders(out)};
  prepare_output_folder(out, "--out");  // the trace streams into it; removed again if the run fails
  const FolderLock lock(out, "--out");   // a second run into the same folder is refused, not mixed in
  Rng rng(scene.seed);
  ProgressLine progress;
  SimulateHooks hooks;
  std::unique_ptr<TraceWriter> writer;
  AtomicFile csv((fs::path(out) / "steps.csv").string());
  hooks.keep_steps = false;  // a step at a time to disk: memory stays that of one step
  hooks.on_start = [&](const Trace& header) {
    writer = std::make_unique<TraceWriter>(trace_file, header);
    csv.write(steps_csv_header(header.info));
  };
  hooks.on_step_done = [&](const TraceStep& s, const std::vector<Eigen::VectorXd>& flown) {
    writer->step(s, flown);
    csv.write(steps_csv_row(s));
    std::string where;
    if (scene.has_goal) {
      const double d = (Eigen::Vector2d(s.state[0], s.state[1]) - scene.goal).norm();
      char buf[64];
      std::snprintf(buf, sizeof buf, ", %.1f m from the goal", d);
      where = buf;
    }
    progress.update("egompc run: step " + std::to_string(s.index + 1) + "/" + std::to_string(scene.stop.max_steps) + where);
  };
  const Trace trace = simulate(scene, rng, hooks);
  progress.done();
  writer->finish(trace.summary, trace.final_state);
  csv.commit();
  created.keep = true;
  if (args.has("--render")) {
    RenderOptions ro;
    ro.all = true;
    ro.out = (fs::path(out) / "frames").string();
    ro.quiet = args.has("--json");
    TraceFile file(trace_file);
    render_trace(file, ro);
  }
  if (args.has("--json")) {
    Json j = summary_json(trace);
    j["out"] = out;
    // A folder name need not be UTF-8 (Linux allows any bytes): its other bytes print as U+FFFD.
    std::printf("%s\n", j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str());
  } else {
    print_summary(trace, stdout);
    std::printf("wrote            %s/trace.jsonl, %s/steps.csv\n", out.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace egompc::app
