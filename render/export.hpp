// Public header. The shortest way from a trace to pictures, for programs built on the library:
// one frame of a step as PNG, or every step as a video, through the same offscreen renderer,
// views and layouts as `egompc render`.
#pragma once

#include <string>

#include "engine/mpc/trace.hpp"

namespace egompc::render {

struct ExportOptions {
  std::string layout = "dashboard";  // "dashboard", "surrogate", "map", or a layout JSON file
  int width = 1280, height = 720;    // pixels, even, 64..8192
  int fps = 4;                       // video frames per second, 1..120
  std::string gl = "auto";           // "osmesa", "egl" or "auto"
};

// The frame of step `step` (0-based) as a PNG file, written atomically.
void write_step_png(const engine::Trace& trace, int step, const std::string& filename, const ExportOptions& = {});
// One frame per step, MP4 (H.264) or GIF by the file's extension, through ffmpeg. Throws
// engine::InputError when ffmpeg is missing or the file cannot be written.
void write_video(const engine::Trace& trace, const std::string& filename, const ExportOptions& = {});

}  // namespace egompc::render
