#include "render/export.hpp"

#include "engine/io/error.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

namespace egompc::render {

namespace {
void check(const engine::Trace& t, const ExportOptions& o) {
  if (t.steps.empty()) throw engine::InputError("trace", "has no steps to draw");
  if (o.width < 64 || o.width > 8192 || o.height < 64 || o.height > 8192 || o.width % 2 || o.height % 2)
    throw engine::InputError("size", "expected even width and height in [64, 8192], got " + std::to_string(o.width) +
                                         "x" + std::to_string(o.height));
  if (o.fps < 1 || o.fps > 120) throw engine::InputError("fps", "must be in [1, 120], got " + std::to_string(o.fps));
}
}  // namespace

void write_step_png(const engine::Trace& t, int step, const std::string& filename, const ExportOptions& o) {
  check(t, o);
  if (step < 0 || step >= static_cast<int>(t.steps.size()))
    throw engine::InputError("step", "must be in [0, " + std::to_string(t.steps.size() - 1) + "], got " +
                                         std::to_string(step));
  const Layout layout = layout_by_name_or_file(o.layout);
  auto ctx = create_offscreen_context(o.gl);
  Renderer renderer(*ctx);
  FrameSpec f;
  f.step = step;
  write_png(render_frame(renderer, layout, t, f, o.width, o.height), filename);
}

void write_video(const engine::Trace& t, const std::string& filename, const ExportOptions& o) {
  check(t, o);
  const Layout layout = layout_by_name_or_file(o.layout);
  VideoWriter video(filename, o.width, o.height, o.fps);  // checks ffmpeg first
  auto ctx = create_offscreen_context(o.gl);
  Renderer renderer(*ctx);
  for (int k = 0; k < static_cast<int>(t.steps.size()); ++k) {
    FrameSpec f;
    f.step = k;
    video.add(render_frame(renderer, layout, t, f, o.width, o.height));
  }
  video.finish();
}

}  // namespace egompc::render
