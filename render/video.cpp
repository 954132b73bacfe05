#include "render/video.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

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
  try {
    engine::require_output_target(filename);  // never a device or FIFO renamed over
  } catch (const InputError& e) {
    throw InputError("--video", e.what());
  }
  if (::access(dir.c_str(), W_OK) != 0) throw InputError("--video", "folder \"" + dir.string() + "\" is not writable");
  engine::remove_stale_temp_files(dir.string());
  // Created here, exclusively (never through a planted link), and handed to ffmpeg as its own
  // descriptor: ffmpeg never reads the user's path, so a folder named "http:" is not a URL to it.
  const int out = engine::create_temp_file_for((dir / target.filename()).string(), tmp_);
  if (out < 0) throw InputError("--video", "cannot create a file in folder \"" + dir.string() + "\"");
  auto abandon = [&](const char* why) {  // the destructor does not run for a constructor that throws
    ::close(out);
    ::unlink(tmp_.c_str());
    engine::untrack_temp_path(tmp_);
    throw engine::SystemError(why);
  };
  std::vector<std::string> args{ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba", "-s",
                                 std::to_string(width) + "x" + std::to_string(height), "-r", std::to_string(fps), "-i", "-"};
  if (ext == ".mp4") {
    for (const char* a : {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "20", "-movflags",
                          "+faststart", "-f", "mp4"})
      args.emplace_back(a);
  } else {
    for (const char* a : {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer", "-f", "gif"})
      args.emplace_back(a);
  }
  args.push_back("file:/proc/self/fd/" + std::to_string(out));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) abandon("--video: cannot create a pipe to ffmpeg");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    abandon("--video: cannot start ffmpeg (fork failed)");
  }
  if (pid == 0) {  // ffmpeg: killed if egompc dies first
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;  // egompc's own signal mask (its interrupt handling) is not ffmpeg's
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(fds[0], 0);
    ::fcntl(out, F_SETFD, 0);  // the output stays open across exec
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out);
  ::close(fds[0]);
  fd_ = fds[1];
  pid_ = pid;
}

int VideoWriter::wait_ffmpeg() {
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void VideoWriter::add(const Image& f) {
  if (f.width != width_ || f.height != height_) throw InputError("--video", "frames must all have the same size");
  const unsigned char* p = f.rgba.data();
  std::size_t left = f.rgba.size();
  while (left > 0) {  // SIGPIPE is ignored by egompc: an early ffmpeg exit shows as EPIPE here
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw engine::SystemError("--video: ffmpeg stopped reading frames (see its message above)");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  ::close(fd_);
  fd_ = -1;
  const int status = wait_ffmpeg();
  std::error_code ec;
  if (status != 0) {
    std::filesystem::remove(tmp_, ec);
    engine::untrack_temp_path(tmp_);
    finished_ = true;
    throw engine::SystemError("--video: ffmpeg failed writing \"" + filename_ + "\" (exit status " + std::to_string(status) + ")");
  }
  engine::rename_into_place(tmp_, filename_);
  finished_ = true;
}

VideoWriter::~VideoWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    wait_ffmpeg();
  }
  if (!finished_ && !tmp_.empty()) {
    ::unlink(tmp_.c_str());
    engine::untrack_temp_path(tmp_);
  }
}

}  // namespace egompc::render
