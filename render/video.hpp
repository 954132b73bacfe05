// MP4 (H.264, yuv420p) and GIF by piping raw RGBA frames to an ffmpeg process. The video is
// written under a temporary name and renamed when ffmpeg has finished, so an interrupted
// render leaves no half-written file.
#pragma once

#include <cstdio>
#include <string>

#include "render/image.hpp"

namespace egompc::render {

// The ffmpeg on PATH, or "" if there is none.
std::string find_ffmpeg();

class VideoWriter {
public:
  // filename ends in .mp4 or .gif; width and height even. Throws engine::InputError.
  VideoWriter(const std::string& filename, int width, int height, int fps);
  ~VideoWriter();  // without finish(): the partial video is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void add(const Image& frame);
  void finish();
  int frames() const { return frames_; }

private:
  std::string filename_, tmp_;
  int width_, height_, frames_ = 0;
  std::FILE* pipe_ = nullptr;
};

}  // namespace egompc::render
