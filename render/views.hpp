// The views: each a pure function of a trace (or one step and EGO iteration of it) and its
// options, drawn into a rectangle of a draw list. A layout (render/layout.hpp) places views on a
// frame, composed by render_frame (render/frame.hpp); the same code draws `egompc render` frames
// and the interactive window.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/mpc/trace.hpp"
#include "render/plot.hpp"
#include "render/layout.hpp"
#include "render/slices.hpp"

namespace egompc::render {


// How the EI layer is drawn: "auto" puts it on a log scale (log10 EI, from the grids' natural log computed without
// underflow) when EI is 0 over the whole slice or the slice's median cell is below a millionth of
// its largest, so the panel shows what the search maximized (log EI); "linear", "log" force one.
bool ei_on_log_scale(const SliceGrids&, const std::string& ei_scale);


// map_out: where the map's plot area landed and what it shows (for the window's hover).
void draw_map(Renderer&, Canvas, Rect, const engine::Trace&, int step, bool with_plans = false, AxisMap* map_out = nullptr);

// Where a drawn slice panel (or cell of the slice matrix) shows which coordinates of u_h:
// dim_y < 0 for a 1-D slice, whose vertical axis is a value, not a coordinate.
struct SliceRegion {
  AxisMap axes;
  int dim_x = 0, dim_y = -1;
};

// Every plan a step's solver evaluated, as the planar path it predicts from the step's state (the
// built-in model rolled out over the horizon, h + 1 points), with how to draw it: `weight` in
// [0, 1] (MPPI: its sample's weight over the largest; 1 for the others), `kind` 0 for an
// initial-design or sampled plan, 1 for an EI point (EGO), 2 for the plan applied. Empty for
// a user's model (not rebuildable from the trace) or a step whose history is not loaded.
struct PlanPath {
  Eigen::VectorXd u;  // the plan, all d coordinates
  std::vector<Eigen::Vector2d> points;
  double cost = 0.0, weight = 1.0;
  int kind = 0;
};
std::vector<PlanPath> plan_paths(const engine::Trace&, int step);
// The planar path one plan u (d coordinates) predicts from the step's state, h + 1 points; empty
// for a user's model.
std::vector<Eigen::Vector2d> predicted_path(const engine::Trace&, int step, const Eigen::VectorXd& u);
// The cost range the plans view colours by: from the cheapest plan to the 90th percentile of the
// plans' costs (a zone's penalty would otherwise leave every other plan one colour); costs above
// it take the top colour.
std::pair<double, double> plan_cost_range(const std::vector<PlanPath>&);
void draw_controls(Renderer&, Canvas, Rect, const engine::Trace&, int step,
                   const std::string& title = "Applied controls");
// The EI layer also says what the iteration's search found (EI or log EI at the point it chose)
// and whether that point was skipped as a duplicate of a design point.
// How many of a solve's evaluations the convergence panel draws at EGO iteration `iteration`
// (-1: all): the design and the EI points up to that iteration's pick.
std::size_t convergence_shown(const engine::SolveResult&, int iteration);
// The marks a 2-D slice draws, as its key strip names them (only those it draws), and what the
// slice holds the other coordinates at ("omega_2, omega_3 held at u_h*"; "" at d <= 2).
std::vector<Plot::LegendEntry> slice_marks(const SliceGrids&);
std::string slice_holds(const engine::Trace&, const SliceGrids&);
// The colour range of each layer of a slice: [lo, hi] over its finite cells (lo > hi: none),
// log EI over the top of its range that the view draws. Widened over the frames of a sequence
// (render --iterations), one scale serves them all, so that frames compare and do not flicker.
struct SliceRanges {
  double lo[5] = {1, 1, 1, 1, 1}, hi[5] = {0, 0, 0, 0, 0};  // SliceLayer's order, then log EI
  bool operator==(const SliceRanges&) const = default;
};
SliceRanges slice_ranges(const SliceGrids&);
void widen(SliceRanges&, const SliceRanges&);
// fixed: the colour ranges to use (values beyond them saturate), instead of this slice's own.
void draw_slice(Renderer&, Canvas, Rect, const engine::Trace&, const SliceGrids&, SliceLayer,
                const std::string& colormap = "", const std::string& ei_scale = "auto",
                std::vector<SliceRegion>* regions = nullptr, const SliceRanges* fixed = nullptr);
void draw_convergence(Renderer&, Canvas, Rect, const engine::Trace&, int step, int iteration);
// The slice matrix (compute_slice_matrix): below the diagonal, cell (i, j) the 2-D slice of
// `layer` over coordinates j (x) and i (y), on one colour scale; on the diagonal, the 1-D slice
// of coordinate i: the mean with a +-2 sigma band and the true cost; the design points, u_h* and
// the next point marked. Readable at d = 7 in 1920 x 1080.
void draw_slice_matrix(Renderer&, Canvas, Rect, const engine::Trace&, const SliceMatrix&, SliceLayer layer,
                       const std::string& colormap = "", const std::string& ei_scale = "auto",
                       std::vector<SliceRegion>* regions = nullptr);
// The Kriging hyper-parameters on a log10 scale: above, against the EGO iteration within the step
// (the iteration shown marked); below, each step's last iteration against the step (the step
// shown marked). Length-scales (scaled inputs, one line each), sigma^2 (of the standardized
// output), nugget and jitter; a value of 0 (no nugget, no jitter) is not drawn, and said.
void draw_hyperparameters(Renderer&, Canvas, Rect, const engine::Trace&, int step, int iteration);
// The series the hyper-parameter view draws, log10 of each value (NaN where it is <= 0), from
// the iterations of a step or the last iteration of every step: what its test checks.
struct HyperSeries {
  std::string label;
  std::vector<double> x, log10_value;
};
std::vector<HyperSeries> hyper_series_of_step(const engine::Trace&, int step);
std::vector<HyperSeries> hyper_series_of_run(const engine::Trace&);

// The data range the map view shows for a trace (equal aspect is applied by Plot::set_range).
void map_range(const engine::Trace&, double& x0, double& x1, double& y0, double& y1);


// Coordinate j of u_h as a label: "ω₀" is omega(t), "v₁" is v(t + delta), ...
std::string decision_label(const engine::TraceInfo&, int j);

}  // namespace egompc::render
