// `egompc render TRACE`: frames, videos and grid exports of a saved run, without re-running it.
#include <cstdio>
#include <cstring>
#include <map>
#include <cerrno>
#include <sys/stat.h>
#include <algorithm>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "render/image.hpp"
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

std::vector<FrameSpec> plan_frames(const TraceFile& t, const RenderOptions& o) {
  std::vector<FrameSpec> frames;
  const int n = t.steps();
  if (n == 0) throw InputError("trace", "has no steps to render");
  auto iterations_of = [&](int k) { return t.iterations(k); };
  auto add = [&](int k, int it) {
    FrameSpec f;
    f.step = k;
    f.iteration = it;
    f.dim_x = o.dim_x;
    f.dim_y = o.dim_y;
    f.resolution = o.resolution;
    f.colormap = o.colormap;
    f.ei_scale = o.ei_scale;
    f.partial_samples = o.partial_samples;
    f.zoom = o.zoom;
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

namespace {

bool frames_dir_needed(const RenderOptions& o) { return o.video.empty() || o.export_grids; }

bool is_frame_set_file(const std::string& name) {
  auto ends = [&](const char* e) {
    const std::size_t n = std::strlen(e);
    return name.size() >= n && name.compare(name.size() - n, n, e) == 0;
  };
  return (name.rfind("frame_", 0) == 0 && ends(".png")) || (name.rfind("grid_step", 0) == 0 && ends(".csv"));
}

// Removes the previous frame_*.png and grid_*.csv of `out`, then moves the staged ones in.
void replace_frame_set(const std::string& staging, const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // Every new name checked first (a device or FIFO in its place is refused): the old set is
  // removed only once the new one can take its place.
  for (fs::directory_iterator it(staging, ec), end; !ec && it != end; it.increment(ec))
    engine::require_output_target((fs::path(out) / it->path().filename()).string());
  std::vector<fs::path> old;
  for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file() && is_frame_set_file(it->path().filename().string())) old.push_back(it->path());
  for (const auto& p : old) fs::remove(p, ec);
  for (fs::directory_iterator it(staging, ec), end; !ec && it != end; it.increment(ec))
    engine::rename_into_place(it->path().string(), (fs::path(out) / it->path().filename()).string());
  fs::remove_all(staging, ec);
  engine::untrack_temp_path(staging);
}

// The staging folder goes when the render fails (a cancelled or failed render keeps the old set).
struct StagingGuard {
  std::string dir;
  ~StagingGuard() {
    std::error_code ec;
    if (!dir.empty()) {
      std::filesystem::remove_all(dir, ec);
      engine::untrack_temp_path(dir);
    }
  }
};

}  // namespace

int render_trace(TraceFile& file, const RenderOptions& o) {
  namespace fs = std::filesystem;
  const Trace& trace = file.trace();
  const Layout layout = layout_by_name_or_file(o.layout);
  const int d = trace.scene.decision_dim();
  if (d > 1 && (o.dim_x >= d || o.dim_y >= d || o.dim_x == o.dim_y))
    throw UsageError("--dims", "expects two different coordinates of u_h in [0, " + std::to_string(d - 1) + "], got " +
                                   std::to_string(o.dim_x) + "," + std::to_string(o.dim_y));
  const std::vector<FrameSpec> frames = plan_frames(file, o);
  std::unique_ptr<VideoWriter> video;
  if (!o.video.empty()) video = std::make_unique<VideoWriter>(o.video, o.width, o.height, o.fps);  // checks ffmpeg first
  std::optional<engine::FolderLock> lock;  // a second render into the same folder is refused, not mixed in
  if (frames_dir_needed(o)) {
    prepare_output_folder(o.out, "--out");
    lock.emplace(o.out, "--out");
  }
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag(o.gl);
  Renderer renderer(*ctx);
  // Frames and grids are written into a staging folder inside --out and moved into place at the
  // end, replacing the previous set whole: a killed render leaves the old set (and a staging
  // folder that the next render removes), a shorter run leaves no stale frames of a longer one.
  std::string staging;
  if (frames_dir_needed(o)) {
    engine::remove_stale_temp_files(o.out);
    if (!engine::create_temp_folder_for((fs::path(o.out) / "frames").string(), staging))
      throw engine::SystemError("cannot create the staging folder \"" + staging + "\": " + std::strerror(errno));
  }
  StagingGuard guard{staging};
  // PNGs are encoded and written on other cores while this one draws the next frame (declared
  // after the guard: destroyed first, so nothing is written into a staging folder being removed).
  std::optional<PngWriterPool> pngs;
  if (!video) pngs.emplace();
  ProgressLine progress;
  int written = 0;
  // A sequence's frames of one step share one colour scale: the slices' ranges over them all.
  std::map<int, std::optional<SliceRanges>> step_ranges;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::vector<SliceGrids> grids;
    file.focus(frames[i].step);  // this step's solver history, read from the file
    FrameSpec spec = frames[i];
    if (o.iterations && !o.per_frame_scale) {
      auto it = step_ranges.find(spec.step);
      if (it == step_ranges.end()) {
        std::vector<FrameSpec> of_step;
        for (const auto& f : frames)
          if (f.step == spec.step) of_step.push_back(f);
        it = step_ranges.emplace(spec.step, sequence_colour_ranges(trace, layout, of_step)).first;
      }
      spec.colour_ranges = it->second;
    }
    // While PNG workers encode the frames drawn before on the other cores, threads for the
    // slices only contend (bench render: 0.97 of the frames/s to disk with them, 1.15 x on the
    // dashboard alone); a single frame has the cores to itself.
    if (pngs && frames.size() > 1) spec.slice_threads = 1;
    Image img = render_frame(renderer, layout, trace, spec, o.width, o.height, o.export_grids ? &grids : nullptr);
    if (video) {
      video->add(img);
    } else {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05d.png", static_cast<int>(i));
      pngs->write(std::move(img), (fs::path(staging) / name).string());
      ++written;
    }
    for (const auto& g : grids) {
      char name[96];
      if (grids.size() == 1) std::snprintf(name, sizeof name, "grid_step%03d_iter%02d.csv", g.step, g.iteration);
      else if (g.dim_y < 0) std::snprintf(name, sizeof name, "grid_step%03d_iter%02d_u%d.csv", g.step, g.iteration, g.dim_x);
      else std::snprintf(name, sizeof name, "grid_step%03d_iter%02d_u%d_u%d.csv", g.step, g.iteration, g.dim_x, g.dim_y);
      write_file_atomically((fs::path(staging) / name).string(), slice_csv(g));
    }
    progress.update("egompc render: frame " + std::to_string(i + 1) + "/" + std::to_string(frames.size()));
  }
  if (pngs) pngs->finish();
  if (!staging.empty()) replace_frame_set(staging, o.out);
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
  std::string layouts;
  for (const std::string& n : layout_names()) layouts += (layouts.empty() ? "" : ", ") + n;
  return {{"--layout", "NAME|FILE", layouts + " (the first is the default), or a layout .json"},
          {"--step", "K", "the step to draw (default 0)"},
          {"--all", "", "every step"},
          {"--iterations", "", "a frame per EGO iteration of the chosen step(s): the explanatory sequence, each step's frames on one colour scale"},
          {"--per-frame-scale", "", "with --iterations: each frame's colour scale from its own slice (they then differ from frame to frame)"},
          {"--size", "WxH", "frame size in pixels (default 1280x720)"},
          {"--dims", "I,J", "the two coordinates of u_h of the slices (default 0,1)"},
          {"--resolution", "N", "slice grid cells per axis (default 128)"},
          {"--colormap", "NAME", "viridis, magma or diverging for every slice (default: viridis, magma for EI)"},
          {"--ei-scale", "auto|linear|log", "EI on a log scale (log EI) when it underflows or spans many decades (auto, the default), or always, or never"},
          {"--partial-dependence", "N", "slices and the slice matrix as partial dependence: each cell averaged over N samples of the other coordinates (1 to 1024; default: exact slices through u_h*)"},
          {"--zoom", "", "slices over the step's samples instead of the whole box: from the least to the largest of the points the step evaluated, u_h*, the chosen points and the searched regions, a tenth wider each side"},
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
  o.per_frame_scale = a.has("--per-frame-scale");
  if (o.per_frame_scale && !o.iterations) throw UsageError("--per-frame-scale", "is for --iterations sequences");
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
  o.partial_samples = static_cast<int>(a.integer("--partial-dependence", 0, 1, render::kMaxPartialSamples));
  o.zoom = a.has("--zoom");
  o.ei_scale = a.value("--ei-scale", "auto");
  if (o.ei_scale != "auto" && o.ei_scale != "linear" && o.ei_scale != "log")
    throw UsageError("--ei-scale", "expected auto, linear or log, got \"" + o.ei_scale + "\"");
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
  Args args("egompc render TRACE [flags]",
            "Draws a saved run: the map (trajectory, zones, predicted horizon), the controls, slices of\n"
            "the Kriging mean, standard deviation, true cost and EI over two coordinates of u_h (the\n"
            "others at u_h*), and EGO's convergence, offscreen to PNG frames, MP4 or GIF. Nothing is\n"
            "re-run: each step's Kriging model is rebuilt from the trace.",
            render_flags(), 1, 1);
  if (!args.parse(argc, argv, first)) return 0;
  RenderOptions o = render_options_from(args);
  TraceFile file(args.positional()[0]);
  return render_trace(file, o);
}

}  // namespace egompc::app
