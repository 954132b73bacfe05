// The window's video export: one frame rendered per window frame (advance), so the window stays
// live while it is written. The trace, the layout and the slice settings are those shown when
// the export started, so a re-run or a change of slice meanwhile does not change it. The video
// appears under its name only when complete (render::VideoWriter); cancelling, or destroying an
// unfinished export, removes the partial file.
#pragma once

#include <memory>
#include <string>

#include "engine/mpc/trace.hpp"
#include "render/frame.hpp"
#include "render/layout.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"

namespace egompc::app {

class VideoExport {
public:
  // Opens FILE.mp4 or FILE.gif (ffmpeg) for `trace`'s steps at 6 frames/s; InputError when the
  // file or ffmpeg cannot be had.
  VideoExport(const std::string& file, std::shared_ptr<const engine::Trace> trace, render::Layout layout,
              render::FrameSpec spec, int width, int height);
  // Draws and writes the next step's frame; true when that was the last (the video is then
  // complete and in place).
  bool advance(render::Renderer& renderer);
  const std::string& file() const { return file_; }
  int done() const { return next_; }
  int total() const { return total_; }
  // "exporting FILE: K of N frames", or "wrote FILE (N frames)" when complete.
  std::string status() const;

private:
  std::unique_ptr<render::VideoWriter> video_;
  std::shared_ptr<const engine::Trace> trace_;
  render::Layout layout_;
  render::FrameSpec spec_;
  int width_, height_, next_ = 0, total_ = 0;
  std::string file_;
  bool complete_ = false;
};

}  // namespace egompc::app
