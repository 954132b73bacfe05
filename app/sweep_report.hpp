// What `egompc sweep` makes of a sweep's results: the results table (CSV), the spec's tables
// (CSV and Markdown) and its figures. A result is one run's record as `egompc sweep` writes it
// (DIR/runs/ID.json): id, index, scene, solver, params, outcome ("done" or "failed"), error,
// summary, software, wall_s, and for figures step_ms (every step's time), path (the flown
// planar path) and controls (every applied control).
#pragma once

#include <string>
#include <vector>

#include "engine/experiment/sweep.hpp"
#include "render/canvas.hpp"
#include "render/renderer.hpp"

namespace egompc::app {

// The columns of results.csv that hold wall-clock times: the only ones that differ between two
// runs of the same sweep on one build.
const std::vector<std::string>& sweep_wall_clock_columns();
std::string sweep_results_csv(const engine::SweepSpec&, const std::vector<engine::Json>& results);
// The line results.jsonl holds for a run: its record without step_ms and path.
engine::Json sweep_results_line(const engine::Json& result);

struct TableText {
  std::string csv, markdown;
};
TableText sweep_table(const engine::SweepSpec&, const engine::SweepTable&, const std::vector<engine::Json>& results);
// The table a spec without tables gets: by scene, solver and every swept path but the seed.
engine::SweepTable default_sweep_table(const engine::SweepSpec&);

// A figure of the spec, width x height, a panel per scene when the sweep has several (unless
// the figure's series or x is the scene), with a caption line: the spec's name, the version and
// the number of seeds.
// Drawn on a canvas: a raster frame (PNG) or a vector page (PDF, SVG).
void draw_sweep_figure(render::Renderer&, render::Canvas, const engine::SweepSpec&, const engine::SweepFigure&,
                       const std::vector<engine::Json>& results, int width, int height);
// The figure's size in pixels: 1000 x 726 for one panel, 620 per panel up to three a row.
std::pair<int, int> sweep_figure_size(const engine::SweepSpec&, const engine::SweepFigure&);

}  // namespace egompc::app
