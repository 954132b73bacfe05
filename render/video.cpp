#include "render/video.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"

namespace egompc::render {

using engine::InputError;

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const std::string f = dir + "/ffmpeg";
    if (::access(f.c_str(), X_OK) == 0) return f;
  }
  return "";
}

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

VideoWriter::VideoWriter(const std::string& filename, int width, int height, int fps)
    : filename_(filename), width_(width), height_(height) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(filename).extension().string();
  if (ext != ".mp4" && ext != ".gif") throw InputError("--video", "expected a file ending in .mp4 or .gif, got \"" + filename + "\"");
  if (width % 2 || height % 2)
    throw InputError("--size", "a video needs an even width and height (yuv420p), got " + std::to_string(width) + "x" +
                                   std::to_string(height));
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    throw InputError("--video", "ffmpeg was not found on PATH; install Debian's ffmpeg, or omit --video to write PNG frames");
  const fs::path target(filename);
  std::error_code ec;
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(dir, ec)) throw InputError("--video", "folder \"" + dir.string() + "\" does not exist");
  if (fs::is_directory(target, ec)) throw InputError("--video", "\"" + filename + "\" is a folder, expected a file name");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError("--video", "folder \"" + dir.string() + "\" is not writable");
  engine::remove_stale_temp_files(dir.string());
  tmp_ = engine::temp_name_for((dir / target.filename()).string());  // unique per process
  std::ostringstream cmd;
  cmd << quote(ffmpeg) << " -y -loglevel error -f rawvideo -pix_fmt rgba -s " << width << "x" << height << " -r " << fps
      << " -i - ";
  if (ext == ".mp4") cmd << "-c:v libx264 -pix_fmt yuv420p -preset veryfast -crf 20 -movflags +faststart -f mp4 ";
  else cmd << "-vf \"split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer\" -f gif ";
  cmd << quote(tmp_);
  pipe_ = ::popen(cmd.str().c_str(), "w");
  if (!pipe_) throw InputError("--video", "cannot start ffmpeg");
}

void VideoWriter::add(const Image& f) {
  if (f.width != width_ || f.height != height_) throw InputError("--video", "frames must all have the same size");
  if (std::fwrite(f.rgba.data(), 1, f.rgba.size(), pipe_) != f.rgba.size())
    throw engine::SystemError("--video: ffmpeg stopped reading frames (see its message above)");
  ++frames_;
}

void VideoWriter::finish() {
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  std::error_code ec;
  if (status != 0) {
    std::filesystem::remove(tmp_, ec);
    throw engine::SystemError("--video: ffmpeg failed writing \"" + filename_ + "\" (exit status " + std::to_string(status) + ")");
  }
  std::filesystem::rename(tmp_, filename_, ec);
  if (ec) throw InputError("--video", "cannot rename the video into place: " + ec.message());
}

VideoWriter::~VideoWriter() {
  if (pipe_) {
    ::pclose(pipe_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

}  // namespace egompc::render
