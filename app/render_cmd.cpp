// `egompc render TRACE.json`: frames, videos and grid exports of a saved run, without re-running it.
#include <cstdio>
#include <filesystem>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "render/video.hpp"

namespace egompc::app {

using namespace egompc::engine;
using namespace egompc::render;

namespace {
// A whole string of decimal digits as an int (no sign, no spaces, no trailing text).
bool parse_digits(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoi(s);
  return true;
}
}  // namespace

std::pair<int, int> parse_size(const std::string& s, const std::string& flag) {
  const auto x = s.find('x');
  int w = 0, h = 0;
  if (x == std::string::npos || !parse_digits(s.substr(0, x), w) || !parse_digits(s.substr(x + 1), h))
    throw UsageError(flag, "expects WIDTHxHEIGHT, e.g. 1280x720, got \"" + s + "\"");
  if (w < 200 || h < 150 || w > kMaxFrameSide || h > kMaxFrameSide)
    throw UsageError(flag, "must be between 200x150 and " + std::to_string(kMaxFrameSide) + "x" +
                               std::to_string(kMaxFrameSide) + ", got " + s);
  return {w, h};
}

std::unique_ptr<GlContext> offscreen_context_for_flag(const std::string& gl) {
  try {
    return create_offscreen_context(gl);
  } catch (const RenderError& e) {
    throw InputError("--gl", e.what());
  }
}

std::vector<FrameSpec> plan_frames(const Trace& t, const RenderOptions& o) {
  std::vector<FrameSpec> frames;
  const int n = static_cast<int>(t.steps.size());
  if (n == 0) throw InputError("trace", "has no steps to render");
  auto iterations_of = [&](int k) { return static_cast<int>(t.steps[static_cast<std::size_t>(k)].solve.iterations.size()); };
  auto add = [&](int k, int it) {
    FrameSpec f;
    f.step = k;
    f.iteration = it;
    f.dim_x = o.dim_x;
    f.dim_y = o.dim_y;
    f.resolution = o.resolution;
    f.colormap = o.colormap;
    frames.push_back(f);
  };
  if (o.step >= n) throw UsageError("--step", "must be in [0, " + std::to_string(n - 1) + "], got " + std::to_string(o.step));
  const int first = o.all ? 0 : o.step, last = o.all ? n - 1 : o.step;
  for (int k = first; k <= last; ++k) {
    if (o.iterations && iterations_of(k) > 0) {
      for (int i = 0; i < iterations_of(k); ++i) add(k, i);
    } else {
      add(k, -1);
    }
  }
  // The explanatory sequence of one step ends with the vehicle moved on to the next one.
  if (o.iterations && !o.all && o.step + 1 < n) add(o.step + 1, iterations_of(o.step + 1) > 0 ? 0 : -1);
  return frames;
}

int render_trace(const Trace& trace, const RenderOptions& o) {
  namespace fs = std::filesystem;
  const Layout layout = layout_by_name_or_file(o.layout);
  const int d = trace.scene.decision_dim();
  if (d > 1 && (o.dim_x >= d || o.dim_y >= d || o.dim_x == o.dim_y))
    throw UsageError("--dims", "expects two different coordinates of u_h in [0, " + std::to_string(d - 1) + "], got " +
                                   std::to_string(o.dim_x) + "," + std::to_string(o.dim_y));
  const std::vector<FrameSpec> frames = plan_frames(trace, o);
  std::unique_ptr<VideoWriter> video;
  if (!o.video.empty()) video = std::make_unique<VideoWriter>(o.video, o.width, o.height, o.fps);  // checks ffmpeg first
  if (o.video.empty() || o.export_grids) prepare_output_folder(o.out, "--out");
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag(o.gl);
  Renderer renderer(*ctx);
  ProgressLine progress;
  int written = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::vector<SliceGrids> grids;
    const Image img = render_frame(renderer, layout, trace, frames[i], o.width, o.height, o.export_grids ? &grids : nullptr);
    if (video) {
      video->add(img);
    } else {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05d.png", static_cast<int>(i));
      write_png(img, (fs::path(o.out) / name).string());
      ++written;
    }
    for (const auto& g : grids) {
      char name[96];
      std::snprintf(name, sizeof name, "grid_step%03d_iter%02d.csv", g.step, g.iteration);
      write_file_atomically((fs::path(o.out) / name).string(), slice_csv(g));
    }
    progress.update("egompc render: frame " + std::to_string(i + 1) + "/" + std::to_string(frames.size()));
  }
  progress.done();
  if (video) {
    video->finish();
    if (!o.quiet) std::printf("wrote %s (%d frames, %dx%d, %d fps)\n", o.video.c_str(), video->frames(), o.width, o.height, o.fps);
  } else if (!o.quiet) {
    std::printf("wrote %d frame(s) %s/frame_*.png (%dx%d, %s)\n", written, o.out.c_str(), o.width, o.height, ctx->name().c_str());
  }
  return 0;
}

std::vector<FlagSpec> render_flags() {
  return {{"--layout", "NAME|FILE", "dashboard (default), surrogate, map, or a layout .json"},
          {"--step", "K", "the step to draw (default 0)"},
          {"--all", "", "every step"},
          {"--iterations", "", "a frame per EGO iteration of the chosen step(s): the explanatory sequence"},
          {"--size", "WxH", "frame size in pixels (default 1280x720)"},
          {"--dims", "I,J", "the two coordinates of u_h of the slices (default 0,1)"},
          {"--resolution", "N", "slice grid cells per axis (default 128)"},
          {"--colormap", "NAME", "viridis, magma or diverging for every slice (default: viridis, magma for EI)"},
          {"--out", "DIR", "folder for PNG frames and grids (default out/render)"},
          {"--video", "FILE", "write FILE.mp4 (H.264) or FILE.gif through ffmpeg instead of PNG frames"},
          {"--fps", "N", "video frame rate (default 4)"},
          {"--export-grids", "", "also write each slice grid as CSV (coordinates, mean, sd, truth, ei)"},
          {"--gl", "osmesa|egl|auto", "offscreen OpenGL backend (default auto)"}};
}

RenderOptions render_options_from(const Args& a) {
  RenderOptions o;
  o.layout = a.value("--layout", "dashboard");
  o.all = a.has("--all");
  if (o.all && a.has("--step")) throw UsageError("--step", "cannot be combined with --all");
  o.step = static_cast<int>(a.integer("--step", 0, 0, 1000000));
  o.iterations = a.has("--iterations");
  if (a.has("--size")) std::tie(o.width, o.height) = parse_size(a.value("--size"), "--size");
  if (a.has("--dims")) {
    const std::string v = a.value("--dims");
    const auto comma = v.find(',');
    if (comma == std::string::npos || !parse_digits(v.substr(0, comma), o.dim_x) ||
        !parse_digits(v.substr(comma + 1), o.dim_y))
      throw UsageError("--dims", "expects two coordinates I,J, e.g. 0,1, got \"" + v + "\"");
  }
  o.resolution = static_cast<int>(a.integer("--resolution", 128, 2, kMaxResolution));
  o.colormap = a.value("--colormap", "");
  if (!o.colormap.empty() && o.colormap != "viridis" && o.colormap != "magma" && o.colormap != "diverging")
    throw UsageError("--colormap", "expected viridis, magma or diverging, got \"" + o.colormap + "\"");
  o.out = a.value("--out", "out/render");
  o.video = a.value("--video", "");
  o.fps = static_cast<int>(a.integer("--fps", 4, 1, 240));
  o.export_grids = a.has("--export-grids");
  o.gl = a.value("--gl", "auto");
  if (o.gl != "auto" && o.gl != "osmesa" && o.gl != "egl")
    throw UsageError("--gl", "expected osmesa, egl or auto, got \"" + o.gl + "\"");
  return o;
}

int render_command(int argc, char** argv, int first) {
  Args args("egompc render TRACE.json [flags]",
            "Draws a saved run: the map (trajectory, zones, predicted horizon), the controls, slices of\n"
            "the Kriging mean, standard deviation, true cost and EI over two coordinates of u_h (the\n"
            "others at u_h*), and EGO's convergence, offscreen to PNG frames, MP4 or GIF. Nothing is\n"
            "re-run: each step's Kriging model is rebuilt from the trace.",
            render_flags(), 1, 1);
  if (!args.parse(argc, argv, first)) return 0;
  RenderOptions o = render_options_from(args);
  const Trace trace = load_trace(args.positional()[0]);
  return render_trace(trace, o);
}

}  // namespace egompc::app
