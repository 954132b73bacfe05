// `egompc figures`: the paper's experiments, each a sweep spec in scenes/sweeps/paper/ run through
// the sweep machinery (app/sweep_runner.hpp), and their figures drawn in PNG, PDF and SVG:
// Figs. 2, 3, 4, 6, 7, 8 from their own specs, Fig. 5 and Table 1 from table1.json. A user
// copies a spec to start an experiment of their own.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "app/sweep_report.hpp"
#include "app/sweep_runner.hpp"
#include "app/table.hpp"
#include "engine/io/statistics.hpp"
#include "engine/mpc/simulate.hpp"
#include "render/slices.hpp"
#include "render/views.hpp"
#include "render/canvas.hpp"

namespace egompc::app {

using namespace egompc::engine;
using namespace egompc::render;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kFigures = {"fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "table1", "matrix"};

// The slice matrix of a d = 7 step (Table 1's 7 x 500 ms scene, seed 1, step 10): the Kriging mean
// on every pair of u_h's coordinates through u_h*, and the same as partial dependence averaged
// over 64 samples of the other coordinates. Not in the paper: what the surrogate looks like in
// the dimensions its Fig. 1 cannot show.
constexpr int kMatrixStep = 10, kMatrixSamples = 64;
void draw_matrix_figures(Renderer& r, const fs::path& scenes, const fs::path& out, const std::vector<std::string>& formats) {
  const Scene scene = load_scene((scenes / "table1_7x500.json").string());
  Rng rng(scene.seed);
  const Trace trace = simulate(scene, rng);
  if (static_cast<int>(trace.steps.size()) <= kMatrixStep)
    throw SystemError("figures matrix: the run of table1_7x500 ended before step " + std::to_string(kMatrixStep));
  const int w = 1920, h = 1080;
  for (const int samples : {0, kMatrixSamples}) {
    const SliceMatrix m = compute_slice_matrix(trace, kMatrixStep, -1, 40, true, samples);
    auto draw = [&](Canvas c) {
      c.AddRectFilled({0, 0}, {static_cast<float>(w), static_cast<float>(h)}, rgba(255, 255, 255));
      draw_slice_matrix(r, c, {0, 0, static_cast<float>(w), static_cast<float>(h)}, trace, m, SliceLayer::Mean);
    };
    const std::string name = samples ? "matrix_pd" : "matrix";
    for (const auto& format : formats) {
      const std::string file = (out / (name + "." + format)).string();
      write_figure(r, file, w, h, draw);
      std::printf("wrote %s\n", file.c_str());
    }
  }
}

// The spec a figure comes from: its own, but Fig. 5 is drawn from Table 1's runs.
std::string spec_of(const std::string& figure) { return figure == "fig5" ? "table1" : figure; }

// Table 1 as the paper has it, beside ours: the time per step pooled over the runs of each
// configuration (from the sweep's step times) and the speed-up over the paper's mean.
std::pair<std::string, std::string> table1_files(const SweepSpec& spec, const std::vector<Json>& results) {
  std::ostringstream c, m;
  c << "h,delta_ms,ei_evaluations,runs,reached,steps,mean_ms,std_ms,median_ms,p05_ms,p95_ms,paper_mean_ms,paper_std_ms,speedup\n";
  m << "| h x delta | EI evaluations an iteration | runs | reached | steps | mean ms | std ms | median [5 %, 95 %] ms | paper mean ms | paper std ms | speed-up |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : paper_table1()) {
    const std::string scene = "table1_" + std::to_string(p.h) + "x" + std::to_string(p.delta_ms);
    std::vector<double> ms;
    int runs = 0, reached = 0;
    for (const auto& r : results) {
      if (r.value("scene", "") != scene || r.value("outcome", "") != "done") continue;
      ++runs;
      reached += r.at("summary").value("status", "") == "goal_reached";
      for (const auto& t : r.at("step_ms")) ms.push_back(t.get<double>());
    }
    if (ms.empty()) throw InputError(spec.name, "the sweep has no finished runs of scene \"" + scene + "\" for Table 1");
    // The EI search's budget an iteration, as the base scene sets it (the paper fixes it without giving it).
    int ei_evaluations = 0;
    const auto named = std::find(spec.scene_names.begin(), spec.scene_names.end(), scene);
    if (named != spec.scene_names.end()) {
      const Scene s = scene_from_json(spec.scenes[static_cast<std::size_t>(named - spec.scene_names.begin())]);
      ei_evaluations = s.solver.ego.ei_evaluations_for(s.decision_dim());
    }
    const double mu = mean(ms), sd = stddev(ms);
    c << p.h << "," << p.delta_ms << "," << ei_evaluations << "," << runs << "," << reached << "," << ms.size() << "," << format_number(mu) << ","
      << format_number(sd) << "," << format_number(median(ms)) << "," << format_number(quantile(ms, 0.05)) << ","
      << format_number(quantile(ms, 0.95)) << "," << p.mean_ms << "," << p.std_ms << "," << format_number(p.mean_ms / mu) << "\n";
    m << "| " << p.h << " x " << p.delta_ms << " | " << ei_evaluations << " | " << runs << " | " << reached << " | " << ms.size() << " | " << fixed(mu, 3) << " | "
      << fixed(sd, 3) << " | " << fixed(median(ms), 3) << " [" << fixed(quantile(ms, 0.05), 3) << ", " << fixed(quantile(ms, 0.95), 3)
      << "] | " << p.mean_ms << " | " << p.std_ms << " | " << fixed(p.mean_ms / mu, 1) << " |\n";
  }
  m << "\nTime per NMPC step of EGO in paper mode, pooled over every step of the runs of sweep \"" << spec.name
    << "\" (scenes/sweeps/paper/table1.json), on this machine; the paper's figures are for C++ on a 2.2 GHz Intel CPU (2012).\n";
  return {c.str(), m.str()};
}

}  // namespace

// scenes/ of the working folder when it holds the paper's sweep specs (a checkout), else the
// scenes installed beside this binary (PREFIX/bin/egompc: PREFIX/share/egompc/scenes).
static fs::path default_scenes_folder() {
  std::error_code ec;
  if (fs::is_directory(fs::path("scenes") / "sweeps" / "paper", ec)) return "scenes";
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "egompc" / "scenes";
    if (fs::is_directory(installed / "sweeps" / "paper", ec)) return installed;
  }
  return "scenes";
}

int figures_command(int argc, char** argv, int first) {
  Args args("egompc figures [--all | NAME...] [flags]",
            "Runs the paper's experiments and draws its figures: fig2 (trajectories for four time steps),\n"
            "fig3 (controls over time), fig4 (20 seeds), fig5 (time per step against the horizon:\n"
            "medians with 5-95 % whiskers), fig6 (limited turn rate, several time steps), fig7 (limited\n"
            "turn rate, several goals), fig8 (obstacle avoidance) as PNG, PDF and SVG, and table1 as CSV\n"
            "and Markdown; matrix: the slice matrix of a d = 7 step, exact and as partial dependence\n"
            "(1920 x 1080; not in the paper). Each experiment is a sweep spec in SCENES/sweeps/paper/ (README, \"Sweeps\"),\n"
            "run into OUT/sweeps/NAME/; a rerun of the same build reuses its finished runs.",
            {{"--all", "", "every figure (the default when no NAME is given)"},
             {"--out", "DIR", "output folder (default out/figures)"},
             {"--scenes", "DIR", "folder of the paper's scenes, with its sweep specs in sweeps/paper/ (default: scenes/ "
                                 "when it has them, else the installed ones, PREFIX/share/egompc/scenes)"},
             {"--size", "WxH", "figure size in pixels (default 1000x800)"},
             {"--formats", "LIST", "any of png, pdf, svg, comma-separated (default png,pdf,svg)"},
             {"--jobs", "J", "closed loops at once, in threads (default 1)"},
             {"--gl", "osmesa|egl|auto", "offscreen OpenGL backend (default auto)"}},
            0, 16);
  if (!args.parse(argc, argv, first)) return 0;
  std::vector<std::string> names = args.positional();
  if (args.has("--all") || names.empty()) names = kFigures;
  for (const auto& n : names)
    if (std::find(kFigures.begin(), kFigures.end(), n) == kFigures.end()) {
      std::string list;
      for (const auto& f : kFigures) list += (list.empty() ? "" : ", ") + f;
      throw UsageError(n, "unknown figure; expected some of " + list);
    }
  int w = 1000, h = 800;
  if (args.has("--size")) std::tie(w, h) = parse_size(args.value("--size"), "--size");
  const int jobs = static_cast<int>(args.integer("--jobs", 1, 1, 256));
  const fs::path scenes = args.has("--scenes") ? fs::path(args.value("--scenes")) : default_scenes_folder();
  const fs::path specs = scenes / "sweeps" / "paper";
  const fs::path out = args.value("--out", "out/figures");
  const std::vector<std::string> formats = split_list(args.value("--formats", "png,pdf,svg"));
  if (formats.empty()) throw UsageError("--formats", "expected some of png, pdf, svg; got none");
  for (const auto& f : formats)
    if (f != "png" && f != "pdf" && f != "svg") throw UsageError("--formats", "expected some of png, pdf, svg; got \"" + f + "\"");
  // Every spec read (and its scenes with it) before any work.
  std::map<std::string, SweepSpec> spec;
  for (const auto& n : names) {
    if (n == "matrix") continue;  // one closed loop, no sweep
    const std::string s = spec_of(n);
    if (spec.count(s)) continue;
    const fs::path file = specs / (s + ".json");
    std::error_code ec;
    if (!fs::exists(file, ec))
      throw UsageError("--scenes", "no sweep spec \"" + file.string() + "\" (pass --scenes DIR, the folder of the scenes with sweeps/paper/)");
    spec.emplace(s, load_sweep_spec(file.string()));
  }
  check_output_folder(out.string(), "--out");
  prepare_output_folder(out.string(), "--out");
  std::map<std::string, std::vector<Json>> results;
  for (const auto& [name, sp] : spec) {
    std::fprintf(stderr, "egompc figures: %s, %zu runs\n", name.c_str(), sp.run_count());
    const fs::path dir = out / "sweeps" / name;
    prepare_output_folder(dir.string(), "--out");
    SweepRunOptions ro;
    ro.jobs = jobs;
    ro.redo_other_versions = true;  // a figure shows what this build does
    run_sweep(sp, dir, ro);
    MergeOptions mo;
    mo.figures = false;
    mo.quiet = true;
    std::vector<std::string> missing;
    results[name] = collect_sweep_results(sp, {dir}, &missing);
    merge_results(sp, results[name], missing, dir, mo);  // its tables and results.csv beside its runs
  }
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag(args.value("--gl", "auto"));
  Renderer r(*ctx);
  for (const auto& n : names) {
    if (n == "matrix") {
      draw_matrix_figures(r, scenes, out, formats);
      continue;
    }
    const SweepSpec& sp = spec.at(spec_of(n));
    const std::vector<Json>& res = results.at(spec_of(n));
    if (n == "table1") {
      const auto [csv, md] = table1_files(sp, res);
      for (const auto& [ext, text] : {std::pair{".csv", csv}, std::pair{".md", md}}) {
        const std::string file = (out / (std::string("table1") + ext)).string();
        write_file_atomically(file, text);
        std::printf("wrote %s\n", file.c_str());
      }
      continue;
    }
    const auto f = std::find_if(sp.figures.begin(), sp.figures.end(), [&](const SweepFigure& x) { return x.name == n; });
    if (f == sp.figures.end()) throw InputError(sp.name + ".figures", "has no figure named \"" + n + "\"");
    auto draw = [&](Canvas c) { draw_sweep_figure(r, c, sp, *f, res, w, h); };
    for (const auto& format : formats) {
      const std::string file = (out / (n + "." + format)).string();
      write_figure(r, file, w, h, draw);
      std::printf("wrote %s\n", file.c_str());
    }
  }
  return 0;
}

}  // namespace egompc::app
