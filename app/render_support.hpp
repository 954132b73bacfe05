// What `egompc render`, `egompc run --render` and `egompc figures` share.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.hpp"
#include "engine/mpc/trace.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

namespace egompc::app {

constexpr int kMaxFrameSide = 4096;   // --size: at most 4096 x 4096 pixels
constexpr int kMaxResolution = render::kMaxSliceResolution;  // --resolution: slice cells per axis

struct RenderOptions {
  std::string layout = "dashboard";
  bool all = false;
  int step = 0;
  bool iterations = false;
  bool per_frame_scale = false;   // --per-frame-scale: each frame's colours from its own slice, not the step's
  int width = 1280, height = 720;
  int dim_x = 0, dim_y = 1;
  int resolution = 128;
  std::string colormap;
  std::string ei_scale = "auto";  // auto, linear or log (render/views.hpp, ei_on_log_scale)
  int partial_samples = 0;        // --partial-dependence N: 0 exact slices, else N <= render::kMaxPartialSamples
  bool zoom = false;              // --zoom: slices over the step's samples (render::slice_extent)
  std::string out = "out/render";
  std::string video;
  int fps = 4;
  bool export_grids = false;
  std::string gl = "auto";
  bool quiet = false;
};

std::vector<FlagSpec> render_flags();
RenderOptions render_options_from(const Args&);
std::pair<int, int> parse_size(const std::string& s, const std::string& flag);
std::vector<render::FrameSpec> plan_frames(const engine::Trace&, const RenderOptions&);
// Draws the frames of `o` from the trace, loading each step's solver history as it goes.
int render_trace(engine::TraceFile&, const RenderOptions&);
// The offscreen context named by --gl; a failure is bad input (exit 2) naming the flag.
std::unique_ptr<render::GlContext> offscreen_context_for_flag(const std::string& gl);

}  // namespace egompc::app
