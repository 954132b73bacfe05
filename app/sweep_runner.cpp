// The machinery of sweeps (app/sweep_runner.hpp): run records written whole, the run loop over
// threads, results collected from folders, and the merge into tables and figures.
#include "app/sweep_runner.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>

#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/sweep_report.hpp"
#include "engine/mpc/simulate.hpp"
#include "render/canvas.hpp"
#include "render/export.hpp"

namespace egompc::app {

using namespace egompc::engine;
namespace fs = std::filesystem;

namespace {

void write_run_file(const fs::path& runs, const std::string& id, const Json& line) {
  write_file_atomically((runs / (id + ".json")).string(), line.dump() + "\n");
}

// A finished run's record, or null when absent or not whole (a run to redo).
Json read_run_file(const fs::path& runs, const std::string& id) {
  std::ifstream f(runs / (id + ".json"), std::ios::binary);
  if (!f) return nullptr;
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Json j = Json::parse(text, nullptr, false);
  // A record of ours, whole: anything else (cut short, edited by hand) is a run to redo.
  auto is = [&](const char* key, bool (Json::*kind)() const noexcept) { return j.contains(key) && (j.at(key).*kind)(); };
  if (j.is_discarded() || !j.is_object() || !is("id", &Json::is_string) || j.at("id") != id) return nullptr;
  if (!is("outcome", &Json::is_string) || !is("params", &Json::is_object) || !is("scene", &Json::is_string) ||
      !is("solver", &Json::is_string) || !is("software", &Json::is_string))
    return nullptr;
  const std::string outcome = j.at("outcome").get<std::string>();
  if (outcome == "failed") return is("error", &Json::is_string) ? j : Json(nullptr);
  if (outcome != "done" || !is("summary", &Json::is_object) || !is("step_ms", &Json::is_array) || !is("path", &Json::is_array) ||
      !is("controls", &Json::is_array))
    return nullptr;
  for (const auto& t : j.at("step_ms"))
    if (!t.is_number()) return nullptr;
  for (const auto& q : j.at("path"))
    if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number()) return nullptr;
  for (const auto& u : j.at("controls"))
    if (!u.is_array()) return nullptr;
  return j;
}

// One closed loop of the sweep, to its record. Bad input of the run (an override that makes the
// scene invalid, a solver that cannot start) fails the run alone; anything else stops the sweep.
Json run_one(const SweepSpec& spec, const SweepRun& run, const fs::path& runs) {
  const auto t0 = std::chrono::steady_clock::now();
  Json line{{"id", run.id}, {"index", run.index}, {"scene", run.scene}, {"solver", run.solver}, {"params", run.params}};
  // The seed, known even when the run's scene turns out invalid.
  const auto base = std::find(spec.scene_names.begin(), spec.scene_names.end(), run.scene) - spec.scene_names.begin();
  line["seed"] = run.params.contains("seed") ? run.params["seed"] : spec.scenes[static_cast<std::size_t>(base)].value("seed", Json(nullptr));
  try {
    const Scene scene = sweep_scene(spec, run);
    line["solver"] = solver_label(scene.solver);
    line["seed"] = scene.seed;
    Rng rng(scene.seed);
    SimulateHooks hooks;
    hooks.keep_steps = false;
    std::vector<double> step_ms;
    Json path = Json::array(), controls = Json::array();
    int px = 0, py = 1;
    std::unique_ptr<TraceWriter> writer;
    const fs::path trace_dir = runs / run.id;
    hooks.on_start = [&](const Trace& header) {
      px = header.info.planar.x, py = header.info.planar.y;
      path.push_back({header.scene.start[px], header.scene.start[py]});
      if (spec.traces) {
        std::error_code ec;
        fs::create_directories(trace_dir, ec);
        if (ec) throw SystemError("cannot create " + trace_dir.string() + ": " + ec.message());
        writer = std::make_unique<TraceWriter>((trace_dir / "trace.jsonl").string(), header);
      }
    };
    hooks.on_step_done = [&](const TraceStep& s, const std::vector<Eigen::VectorXd>& flown) {
      step_ms.push_back(s.step_ms);
      controls.push_back(vector_to_json(s.control));
      for (const auto& q : flown) path.push_back({q[px], q[py]});
      if (writer) writer->step(s, flown);
    };
    const Trace t = simulate(scene, rng, hooks);
    if (writer) writer->finish(t.summary, t.final_state);
    Json summary = summary_json(t);
    for (const char* k : {"scene", "seed", "solver"}) summary.erase(k);
    line["outcome"] = "done";
    line["summary"] = summary;
    line["step_ms"] = step_ms;
    line["path"] = path;
    line["controls"] = controls;
  } catch (const InputError& e) {
    line["outcome"] = "failed";
    line["error"] = e.what();
  } catch (const NumericalError& e) {  // a run's own failure, recorded like bad input; a full disk stops the sweep
    line["outcome"] = "failed";
    line["error"] = std::string("numerical failure: ") + e.what();
  }
  line["software"] = version_string();
  line["machine"] = machine_json();  // what its wall times were measured on
  line["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return line;
}

}  // namespace

// DIR/sweep.json: written when absent (or when only tables and figures changed); a folder that
// holds another spec's runs is refused.
void claim_sweep_folder(const SweepSpec& spec, const fs::path& out) {
  const fs::path file = out / "sweep.json";
  const std::string fp = sweep_fingerprint(spec);
  Json j = to_json(spec);
  j["fingerprint"] = fp;
  j["runs"] = spec.run_count();
  std::error_code ec;
  if (fs::exists(file, ec)) {
    const Json old = read_json_file(file.string());
    const std::string old_fp = old.is_object() ? old.value("fingerprint", "") : "";
    if (old_fp != fp)
      throw InputError("--out", "\"" + out.string() + "\" holds the runs of another sweep spec (fingerprint " + old_fp + ", this spec " + fp +
                                    "); choose another folder, or remove its sweep.json to reuse the runs whose parameters match");
    if (old == j) return;
  }
  write_file_atomically(file.string(), j.dump(1) + "\n");
}

SweepFolder read_sweep_folder(const std::string& dir) {
  const fs::path file = fs::path(dir) / "sweep.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "expected a sweep's results folder; it is not a folder");
  if (!fs::exists(file, ec)) throw InputError(dir, "expected a sweep's results folder with sweep.json; there is none");
  const Json j = read_json_file(file.string());
  SweepFolder f;
  f.dir = dir;
  try {
    f.spec = sweep_spec_from_json(j, "");
  } catch (const InputError& e) {
    throw in_file(file.string(), e);
  }
  f.fingerprint = sweep_fingerprint(f.spec);
  if (j.value("fingerprint", "") != f.fingerprint)
    throw InputError(file.string() + ": fingerprint", "does not match its spec (edited by hand?): expected " + f.fingerprint);
  return f;
}

namespace {

// What the merge's tables and figures read of a record beyond its summary, so that the rest of
// the record (a run's whole flown path: most of its bytes) is not held for every run at once.
struct RecordNeeds {
  bool path = false, controls = false, step_ms = false;
};

RecordNeeds record_needs(const SweepSpec& spec, bool figures) {
  RecordNeeds n;
  for (const auto& t : spec.tables) n.step_ms |= t.step_times;
  if (!figures) return n;
  for (const auto& f : spec.figures) {
    if (f.kind == "step_time") n.step_ms = true;
    else if (f.kind == "controls") n.controls = true;
    else if (f.kind != "line" && f.kind != "box" && f.kind != "success") n.path = true;  // trajectories
  }
  return n;
}

}  // namespace

std::vector<Json> collect_sweep_results(const SweepSpec& spec, const std::vector<fs::path>& folders, std::vector<std::string>* missing,
                                        bool whole) {
  const RecordNeeds needs = whole ? RecordNeeds{true, true, true} : record_needs(spec, true);
  std::vector<Json> results;
  for (std::size_t i = 0; i < spec.run_count(); ++i) {
    const SweepRun run = sweep_run(spec, i);
    Json found;
    for (const auto& f : folders)
      if (!(found = read_run_file(f / "runs", run.id)).is_null()) break;
    if (found.is_null()) {
      if (missing) missing->push_back(run.id);
      continue;
    }
    found["index"] = i;  // a run found by its id may have had another index in an older spec
    if (!needs.path) found.erase("path");
    if (!needs.controls) found.erase("controls");
    if (!needs.step_ms) found.erase("step_ms");
    results.push_back(std::move(found));
  }
  return results;
}

MergeReport merge_sweep(const SweepSpec& spec, const std::vector<fs::path>& folders, const fs::path& out, const MergeOptions& options) {
  std::vector<std::string> missing;
  const std::vector<Json> results = collect_sweep_results(spec, folders, &missing, /*whole=*/false);
  return merge_results(spec, results, missing, out, options);
}

MergeReport merge_results(const SweepSpec& spec, const std::vector<Json>& results, const std::vector<std::string>& missing,
                          const fs::path& out, const MergeOptions& options) {
  MergeReport rep;
  rep.runs = spec.run_count();
  std::vector<std::string> failed;
  for (const auto& r : results)
    if (r.value("outcome", "") == "failed") failed.push_back(r.value("id", "") + " (" + r.value("error", "") + ")");
  const bool partial = options.partial, figures = options.figures, quiet = options.quiet;
  rep.missing = missing.size();
  rep.failed = failed.size();
  if (!missing.empty() && !partial)
    throw InputError("merge", std::to_string(missing.size()) + " of " + std::to_string(rep.runs) + " runs have no results yet (the first: " +
                                  missing.front() + "); run the missing shards, or merge with --partial");
  fs::create_directories(out / "tables");
  {  // a line at a time: the file is not held in memory beside the records
    AtomicFile jsonl((out / "results.jsonl").string());
    for (const auto& r : results) jsonl.write(sweep_results_line(r).dump() + "\n");
    jsonl.commit();
  }
  write_file_atomically((out / "results.csv").string(), sweep_results_csv(spec, results));
  std::vector<SweepTable> tables = spec.tables;
  if (tables.empty()) tables.push_back(default_sweep_table(spec));
  std::vector<std::string> wrote{"results.csv", "results.jsonl"};
  for (const auto& t : tables) {
    const TableText text = sweep_table(spec, t, results);
    write_file_atomically((out / "tables" / (t.name + ".csv")).string(), text.csv);
    write_file_atomically((out / "tables" / (t.name + ".md")).string(), text.markdown);
    wrote.push_back("tables/" + t.name + ".csv, .md");
  }
  if (figures && !spec.figures.empty()) {
    fs::create_directories(out / "figures");
    const std::unique_ptr<render::GlContext> ctx = offscreen_context_for_flag("auto");
    render::Renderer r(*ctx);
    for (const auto& f : spec.figures) {
      const auto [w, h] = sweep_figure_size(spec, f);
      auto draw = [&](render::Canvas c) { draw_sweep_figure(r, c, spec, f, results, w, h); };
      const std::string base = (out / "figures" / f.name).string();
      for (const char* ext : {".png", ".pdf", ".svg"}) render::write_figure(r, base + ext, w, h, draw);
      wrote.push_back("figures/" + f.name + ".png, .pdf, .svg");
    }
  }
  if (!quiet) {
    std::printf("merged           %zu of %zu runs into %s%s\n", results.size(), rep.runs, out.c_str(),
                missing.empty() ? "" : (" (" + std::to_string(missing.size()) + " missing)").c_str());
    if (!failed.empty()) {
      std::printf("failed runs      %zu:\n", failed.size());
      for (std::size_t k = 0; k < failed.size() && k < 10; ++k) std::printf("  %s\n", failed[k].c_str());
      if (failed.size() > 10) std::printf("  ... and %zu more (results.csv lists them)\n", failed.size() - 10);
    }
    std::string list;
    for (const auto& w : wrote) list += (list.empty() ? "" : ", ") + w;
    std::printf("wrote            %s\n", list.c_str());
  }
  return rep;
}

SweepRunReport run_sweep(const SweepSpec& spec, const fs::path& out, const SweepRunOptions& options) {
  claim_sweep_folder(spec, out);
  const fs::path runs = out / "runs";
  std::error_code ec;
  fs::create_directories(runs, ec);
  if (ec) throw InputError("--out", "cannot create \"" + runs.string() + "\": " + ec.message());
  remove_stale_temp_files(runs.string());
  const std::size_t k = options.shard, n = options.shards;
  const int jobs = options.jobs;
  const bool quiet = options.quiet;
  // This shard's runs that have no record yet.
  std::vector<SweepRun> todo;
  std::size_t skipped = 0;
  const auto mine = shard_indices(spec.run_count(), k, n);
  const std::string version = version_string();
  for (std::size_t i : mine) {
    SweepRun run = sweep_run(spec, i);
    const Json record = read_run_file(runs, run.id);
    if (record.is_null() || (options.redo_other_versions && record.value("software", "") != version)) todo.push_back(std::move(run));
    else ++skipped;
  }

  std::atomic<std::size_t> next{0}, done{0}, failed{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  ProgressLine progress;
  std::mutex progress_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  // Ctrl-C: the finished runs are on disk already; say so, and how to go on.
  set_interrupt_note([&done, &failed, skipped, total = mine.size()] {
    return std::to_string(done.load() + skipped) + " of " + std::to_string(total) + " runs of this shard finished (" +
           std::to_string(failed.load()) + " failed) and kept; run the same command again to resume";
  });
  struct NoteGuard {
    ~NoteGuard() { set_interrupt_note({}); }
  } note_guard;
  auto worker = [&] {
    while (!stop) {
      const std::size_t i = next++;
      if (i >= todo.size()) return;
      try {
        const Json line = run_one(spec, todo[i], runs);
        write_run_file(runs, todo[i].id, line);
        if (line.value("outcome", "") == "failed") ++failed;
        const std::size_t d = ++done;
        if (!quiet) {
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double rate = d / std::max(s, 1e-9);
          char buf[160];
          std::snprintf(buf, sizeof buf, "egompc sweep: %zu/%zu runs (%zu failed), %.2f runs/s, about %.0f s left", d + skipped,
                        mine.size(), failed.load(), rate, (todo.size() - d) / std::max(rate, 1e-9));
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress.update(buf);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const int threads = std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(todo.size(), 1)));
  if (threads <= 1) {
    worker();  // one job runs in this thread: it needs no thread of its own
  } else {
    std::vector<std::thread> pool;
    for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (!quiet) progress.done();
  if (error) std::rethrow_exception(error);
  SweepRunReport rep;
  rep.in_shard = mine.size();
  rep.ran = done.load();
  rep.failed = failed.load();
  rep.skipped = skipped;
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace egompc::app
