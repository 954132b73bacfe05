// `egompc figures`: runs the paper's scenes and writes Figures 2 to 8 as PNG, PDF and SVG, and
// Table 1 as CSV and Markdown; Fig. 5 shows the time per step against the horizon as medians
// with 5-95 % whiskers (the paper's mean +- std bars reach below 0 ms).
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "app/table.hpp"
#include "engine/io/statistics.hpp"
#include "render/canvas.hpp"
#include "render/charts.hpp"
#include "render/views.hpp"

namespace egompc::app {

using namespace egompc::engine;
using namespace egompc::render;

namespace {

const std::vector<std::string> kFigures = {"fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "table1"};

std::string table1_csv(const std::vector<Table1Row>& rows) {
  std::ostringstream c;
  c << "h,delta_ms,steps,mean_ms,std_ms,paper_mean_ms,paper_std_ms,speedup,cost_ratio\n";
  for (const auto& r : rows)
    c << r.h << "," << r.delta_ms << "," << r.step_ms.size() << "," << format_number(r.mean_ms) << ","
      << format_number(r.std_ms) << "," << r.paper_mean_ms << "," << r.paper_std_ms << "," << format_number(r.speedup)
      << "," << (std::isfinite(r.cost_ratio) ? format_number(r.cost_ratio) : "") << "\n";
  return c.str();
}

std::string table1_markdown(const std::vector<Table1Row>& rows) {
  std::ostringstream m;
  m << "| h x delta | mean ms | std ms | paper mean ms | paper std ms | speed-up | closed-loop cost / reference |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    m << "| " << r.h << " x " << r.delta_ms << " | " << fixed(r.mean_ms, 3) << " | " << fixed(r.std_ms, 3) << " | "
      << r.paper_mean_ms << " | " << r.paper_std_ms << " | " << fixed(r.speedup, 1) << " | " << fixed(r.cost_ratio, 5) << " |\n";
  m << "\nTime per NMPC step of EGO in paper mode over " << (rows.empty() ? 0 : rows.front().step_ms.size())
    << " steps per configuration, on this machine; the paper's figures are for C++ on a 2.2 GHz Intel CPU (2012).\n";
  return m.str();
}

}  // namespace

int figures_command(int argc, char** argv, int first) {
  Args args("egompc figures [--all | NAME...] [flags]",
            "Runs the paper's scenes and writes its figures: fig2 (trajectories for four time steps),\n"
            "fig3 (controls over time), fig4 (20 seeds), fig5 (time per step against the horizon),\n"
            "fig6 (limited turn rate, several time steps), fig7 (limited turn rate, several goals),\n"
            "fig8 (obstacle avoidance) as PNG, and table1 as CSV and Markdown.",
            {{"--all", "", "every figure (the default when no NAME is given)"},
             {"--out", "DIR", "output folder (default out/figures)"},
             {"--scenes", "DIR", "folder of the paper's scenes (default scenes)"},
             {"--size", "WxH", "figure size in pixels (default 1000x800)"},
             {"--steps", "N", "NMPC steps per Table 1 configuration (default 200)"},
             {"--formats", "LIST", "any of png, pdf, svg, comma-separated (default png,pdf,svg)"},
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
  const int steps = static_cast<int>(args.integer("--steps", 200, 1, 100000));
  const std::string dir = args.value("--scenes", "scenes");
  const std::string out = args.value("--out", "out/figures");
  const std::string gl = args.value("--gl", "auto");
  const std::vector<std::string> formats = split_list(args.value("--formats", "png,pdf,svg"));
  if (formats.empty()) throw UsageError("--formats", "expected some of png, pdf, svg; got none");
  for (const auto& f : formats)
    if (f != "png" && f != "pdf" && f != "svg") throw UsageError("--formats", "expected some of png, pdf, svg; got \"" + f + "\"");
  // Check every scene exists before any work.
  const std::map<std::string, std::vector<std::string>> scenes = {
      {"fig2", {"fig2_200ms", "fig2_250ms", "fig2_335ms", "fig2_500ms"}},
      {"fig3", {"fig3"}},
      {"fig4", {"fig4"}},
      {"fig6", {"fig6_250ms", "fig6_500ms", "fig6_1000ms"}},
      {"fig7", {"fig7_north", "fig7_northeast", "fig7_northwest", "fig7_east"}},
      {"fig8", {"fig8"}}};
  for (const auto& n : names)
    if (scenes.count(n))
      for (const auto& s : scenes.at(n)) scene_from_folder(dir, s);
  prepare_output_folder(out, "--out");
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag(gl);
  Renderer r(*ctx);
  namespace fs = std::filesystem;
  // Each figure drawn once per format by the same code: a raster frame, or a vector page.
  auto save = [&](const std::string& name, const std::function<void(Canvas)>& draw) {
    for (const auto& format : formats) {
      const std::string file = (fs::path(out) / (name + "." + format)).string();
      if (format == "png") write_png(r.render(w, h, [&](ImDrawList& dl) { draw(dl); }), file);
      else write_vector(file, w, h, [&](Canvas c) {
        c.AddRectFilled({0, 0}, {static_cast<float>(w), static_cast<float>(h)}, rgba(255, 255, 255));
        draw(c);
      });
      std::printf("wrote %s\n", file.c_str());
    }
  };
  auto run_all = [&](const std::vector<std::string>& list) {
    std::vector<Trace> ts;
    for (const auto& s : list) {
      std::fprintf(stderr, "egompc figures: running %s\n", s.c_str());
      const Scene sc = scene_from_folder(dir, s);
      ts.push_back(run_once(sc, sc.seed));
    }
    return ts;
  };
  auto pointers = [](const std::vector<Trace>& ts) {
    std::vector<const Trace*> p;
    for (const auto& t : ts) p.push_back(&t);
    return p;
  };
  const Rect full{0, 0, static_cast<float>(w), static_cast<float>(h)};
  std::vector<Table1Row> table1;
  for (const auto& n : names) {
    if (n == "fig2") {
      const auto ts = run_all(scenes.at("fig2"));
      save(n, [&](Canvas dl) {
        draw_trajectories(r, dl, full, pointers(ts), {"T = 5 x 200 ms", "T = 4 x 250 ms", "T = 3 x 335 ms", "T = 2 x 500 ms"},
                          "Fig. 2: guidance with a 1 s horizon, omega in [\u22121, 1] rad/s");
      });
    } else if (n == "fig3") {
      const auto ts = run_all(scenes.at("fig3"));
      save(n, [&](Canvas dl) { draw_controls(r, dl, full, ts[0], -1, "Fig. 3: controls over time, T = 4 x 250 ms"); });
    } else if (n == "fig4") {
      const Scene sc = scene_from_folder(dir, "fig4");
      std::vector<Trace> ts;
      std::fprintf(stderr, "egompc figures: running fig4 with seeds 1 to 20\n");
      for (std::uint64_t seed = 1; seed <= 20; ++seed) ts.push_back(run_once(sc, seed));
      save(n, [&](Canvas dl) {
        draw_trajectories(r, dl, full, pointers(ts), {"20 runs, seeds 1 to 20"}, "Fig. 4: 20 runs with T = 2 x 500 ms");
      });
    } else if (n == "fig6") {
      const auto ts = run_all(scenes.at("fig6"));
      save(n, [&](Canvas dl) {
        draw_trajectories(r, dl, full, pointers(ts), {"delta = 250 ms", "delta = 500 ms", "delta = 1000 ms"},
                          "Fig. 6: omega in [\u22120.1, 0.1] rad/s, h = 2, goal [30, \u221220]");
      });
    } else if (n == "fig7") {
      const auto ts = run_all(scenes.at("fig7"));
      save(n, [&](Canvas dl) {
        draw_trajectories(r, dl, full, pointers(ts), {"goal [0, 45]", "goal [45, 30]", "goal [\u221230, 50]", "goal [55, \u22125]"},
                          "Fig. 7: omega in [\u22120.1, 0.1] rad/s, T = 2 x 250 ms, several goals");
      });
    } else if (n == "fig8") {
      const auto ts = run_all(scenes.at("fig8"));
      save(n, [&](Canvas dl) {
        draw_trajectories(r, dl, full, pointers(ts), {"EGO, zone weight 10\u2074"}, "Fig. 8: obstacle avoidance (eq. 17)");
      });
    } else if (n == "fig5" || n == "table1") {
      if (table1.empty()) {
        std::fprintf(stderr, "egompc figures: timing the ten Table 1 configurations, %d steps each\n", steps);
        table1 = compute_table1(dir, steps, true);
      }
      if (n == "table1") {
        for (const auto& [ext, text] : {std::pair{".csv", table1_csv(table1)}, std::pair{".md", table1_markdown(table1)}}) {
          const std::string file = (fs::path(out) / (std::string("table1") + ext)).string();
          write_file_atomically(file, text);
          std::printf("wrote %s\n", file.c_str());
        }
      } else {
        // Ours: every step's time, as median and 5-95 %. The paper's: the mean +- std it
        // published (all it gives), clipped at 0 ms where the bar would reach below.
        BandSeries ours{"this machine: median, 5-95 %", {}, {}, {}, {}}, paper{"paper: mean \u00b1 std, clipped at 0", {}, {}, {}, {}};
        for (const auto& row : table1)
          if (row.delta_ms == 500) {
            ours.x.push_back(row.h), ours.centre.push_back(median(row.step_ms));
            ours.lo.push_back(quantile(row.step_ms, 0.05)), ours.hi.push_back(quantile(row.step_ms, 0.95));
            paper.x.push_back(row.h), paper.centre.push_back(row.paper_mean_ms);
            paper.lo.push_back(std::max(0.0, row.paper_mean_ms - row.paper_std_ms)), paper.hi.push_back(row.paper_mean_ms + row.paper_std_ms);
          }
        save(n, [&](Canvas dl) {
          const Rect left{0, 0, w * 0.5f, static_cast<float>(h)}, right{w * 0.5f, 0, w * 0.5f, static_cast<float>(h)};
          draw_band_chart(r, dl, left, {ours}, "Fig. 5: time per step (delta = 500 ms), here", "prediction steps h", "ms per NMPC step", false, true);
          draw_band_chart(r, dl, right, {paper}, "the paper's Table 1", "prediction steps h", "ms per NMPC step", false, true);
        });
      }
    }
  }
  return 0;
}

}  // namespace egompc::app
