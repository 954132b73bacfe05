// One frame: a header line, then a layout's panels, each drawn by its view (render/views.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/mpc/trace.hpp"
#include "render/layout.hpp"
#include "render/views.hpp"

namespace egompc::render {

struct FrameSpec {
  int step = 0;
  int iteration = -1;   // EGO iteration within the step (-1: the last)
  int dim_x = 0, dim_y = 1;
  int resolution = 128;
  std::string colormap;  // "" = viridis for mean, std and truth, magma for EI; or "viridis", "magma", "diverging"
  std::string ei_scale = "auto";  // "auto", "linear" or "log" (ei_on_log_scale)
  int partial_samples = 0;  // > 0: slices and the matrix as partial dependence (SliceSpec::partial_samples)
  bool zoom = false;        // slices and the matrix over the step's samples (SliceSpec::zoom)
  // Threads for the slices' predictions (SliceSpec::threads; 0: one per CPU). The same pixels
  // for any count; 1 where the other cores are busy already (frames encoded on worker threads).
  int slice_threads = 0;
  // Set: the slices' colour ranges (one scale over a sequence's frames, render --iterations);
  // unset: each frame's own.
  std::optional<SliceRanges> colour_ranges;
  bool operator==(const FrameSpec&) const = default;
};

// The slice a frame computes for its slice panels (the step clamped to the trace's).
SliceSpec frame_slice_spec(const engine::Trace&, const Layout&, const FrameSpec&);
// The colour ranges over `frames` of one trace, widened over every frame's slice: what a
// sequence passes as each frame's colour_ranges. Unset when the layout draws no slice.
std::optional<SliceRanges> sequence_colour_ranges(const engine::Trace&, const Layout&, const std::vector<FrameSpec>& frames);

// What a drawn frame shows where: its map (or plans) panel and its slice panels, with the step
// and the u_h* the slices go through. A click on the map and the window's hover read a mouse
// position with it (render/linking.hpp), and tests find where a world point landed.
struct FrameHits {
  int step = 0;
  std::optional<AxisMap> map;
  bool map_shows_plans = false;  // the plans view: every evaluated plan drawn; else only the applied one
  std::vector<SliceRegion> slices;
  Eigen::VectorXd u_best;
};

// One frame: a header line, then the layout's panels. Slices are computed here (once per frame).
Image render_frame(Renderer&, const Layout&, const engine::Trace&, const FrameSpec&, int width, int height,
                   std::vector<SliceGrids>* grids_out = nullptr, FrameHits* hits = nullptr);

}  // namespace egompc::render
