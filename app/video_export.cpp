#include "app/video_export.hpp"

namespace egompc::app {

VideoExport::VideoExport(const std::string& file, std::shared_ptr<const engine::Trace> trace, render::Layout layout,
                         render::FrameSpec spec, int width, int height)
    : video_(std::make_unique<render::VideoWriter>(file, width, height, 6)),
      trace_(std::move(trace)),
      layout_(std::move(layout)),
      spec_(std::move(spec)),
      width_(width),
      height_(height),
      total_(static_cast<int>(trace_->steps.size())),
      file_(file) {}

bool VideoExport::advance(render::Renderer& renderer) {
  if (complete_) return true;
  spec_.step = next_;
  video_->add(render::render_frame(renderer, layout_, *trace_, spec_, width_, height_));
  if (++next_ < total_) return false;
  video_->finish();
  complete_ = true;
  return true;
}

std::string VideoExport::status() const {
  if (complete_) return "wrote " + file_ + " (" + std::to_string(video_->frames()) + " frames)";
  return "exporting " + file_ + ": " + std::to_string(next_) + " of " + std::to_string(total_) + " frames";
}

}  // namespace egompc::app
