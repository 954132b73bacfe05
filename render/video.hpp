// MP4 (H.264, yuv420p) and GIF by piping raw RGBA frames to an ffmpeg process. The video is
// written under a temporary name and renamed when ffmpeg has finished, so an interrupted
// render leaves no half-written file; ffmpeg is started without a shell and dies with egompc
// (PR_SET_PDEATHSIG), so a killed render leaves no ffmpeg behind finishing a partial video.
#pragma once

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
  int fd_ = -1;       // ffmpeg's standard input
  int pid_ = -1;      // ffmpeg
  bool finished_ = false;
  int wait_ffmpeg();  // its exit status (-1 when it did not exit normally)
};

}  // namespace egompc::render
