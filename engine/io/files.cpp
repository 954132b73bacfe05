#include "engine/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "engine/io/error.hpp"

namespace egompc::engine {

namespace fs = std::filesystem;

namespace {

// "a device", "a FIFO", ... for a stat mode that is not a regular file's.
const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::mutex tracked_mutex;
std::set<std::string>& tracked() {
  static std::set<std::string> paths;
  return paths;
}
std::vector<std::string>& created_folders() {  // in the order they were made
  static std::vector<std::string> folders;
  return folders;
}

// Eight hex digits no one can guess beforehand (the kernel's randomness, not our seeded Rng).
std::string nonce() {
  static std::mutex m;
  static std::random_device device;
  std::lock_guard<std::mutex> lock(m);
  const unsigned v = device();
  char b[16];
  std::snprintf(b, sizeof b, "r%08x", v);
  return b;
}

bool is_nonce(const std::string& s) {
  if (s.size() != 9 || s[0] != 'r') return false;
  return s.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
}

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

void require_input_file(const std::string& filename, const std::string& what, std::uint64_t max_bytes) {
  struct stat st {};
  if (::stat(filename.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(filename, "does not exist, expected " + what);
    throw InputError(filename, "cannot be read (" + std::string(std::strerror(errno)) + "), expected " + what);
  }
  if (S_ISDIR(st.st_mode)) throw InputError(filename, "is a folder, expected " + what);
  if (!S_ISREG(st.st_mode))
    throw InputError(filename, std::string("is ") + kind_of(st.st_mode) + ", not a regular file; expected " + what);
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw InputError(filename, "is " + std::to_string(st.st_size) + " bytes, more than the " +
                                   std::to_string(max_bytes >> 20) + " MiB such a file may have; expected " + what);
}

void require_output_target(const std::string& filename) {
  struct stat st {};
  if (::stat(filename.c_str(), &st) != 0) return;  // absent (or unreachable: creating it will say)
  if (S_ISDIR(st.st_mode)) throw InputError(filename, "is a folder, expected a file name");
  if (!S_ISREG(st.st_mode))
    throw InputError(filename, std::string("is ") + kind_of(st.st_mode) +
                                   "; egompc writes only regular files and never replaces another kind");
}

std::string this_host() {
  char b[256] = {0};
  std::string s;
  if (::gethostname(b, sizeof b - 1) == 0)
    for (char c : std::string(b)) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return s.empty() ? "host" : s.substr(0, 64);
}

std::string temp_name_for(const std::string& filename) {
  const fs::path target(filename);
  std::string name = ".tmp.";
  name += target.filename().string();
  name += '.';
  name += this_host();
  name += '.';
  name += std::to_string(::getpid());
  name += '.';
  name += nonce();
  return (target.parent_path() / name).string();
}

int create_exclusive_file(const std::string& path) {
  // 0666 less the umask, as fopen's files: a sweep folder shared by a group stays readable to it.
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
}

namespace {

// `create` on fresh temp names beside `filename` until one is new (at most 8 draws); tracks it.
template <class Create>
bool create_temp_for(const std::string& filename, std::string& tmp, Create create) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    tmp = temp_name_for(filename);
    if (create(tmp)) {
      track_temp_path(tmp);
      return true;
    }
    if (errno != EEXIST) break;
  }
  return false;
}

}  // namespace

int create_temp_file_for(const std::string& filename, std::string& tmp) {
  int fd = -1;
  create_temp_for(filename, tmp, [&](const std::string& p) { return (fd = create_exclusive_file(p)) >= 0; });
  return fd;
}

bool create_temp_folder_for(const std::string& filename, std::string& tmp) {
  // mkdir is exclusive by nature: never a folder or link planted under that name.
  return create_temp_for(filename, tmp, [](const std::string& p) { return ::mkdir(p.c_str(), 0777) == 0; });
}

int remove_stale_temp_files(const std::string& folder) {
  std::error_code ec;
  int removed = 0;
  const std::string host = this_host();
  for (fs::directory_iterator it(folder.empty() ? "." : folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".tmp.", 0) != 0) continue;
    // From the end: [.rXXXXXXXX] .PID .HOST (the older names have no nonce).
    std::size_t end_of = name.size();
    auto segment_before = [&](std::size_t e) -> std::pair<std::string, std::size_t> {
      if (e <= 5) return {"", std::string::npos};
      const auto dot = name.find_last_of('.', e - 1);
      if (dot == std::string::npos || dot < 4) return {"", std::string::npos};
      return {name.substr(dot + 1, e - dot - 1), dot};
    };
    auto [last, last_dot] = segment_before(end_of);
    if (last_dot == std::string::npos) continue;
    if (is_nonce(last)) std::tie(last, last_dot) = segment_before(last_dot);
    if (last_dot == std::string::npos || !all_digits(last)) continue;
    const auto [h, host_dot] = segment_before(last_dot);
    // Only this machine's writers: on a folder that several machines share, another's pid says nothing here.
    if (host_dot == std::string::npos || h != host) continue;
    const pid_t p = static_cast<pid_t>(std::stol(last));
    if (p == ::getpid() || (::kill(p, 0) == 0 || errno != ESRCH)) continue;  // its writer may still be at work
    std::error_code rm;
    fs::remove_all(it->path(), rm);
    if (!rm) ++removed;
  }
  return removed;
}

void track_temp_path(const std::string& path) {
  std::lock_guard<std::mutex> lock(tracked_mutex);
  tracked().insert(path);
}

void untrack_temp_path(const std::string& path) {
  std::lock_guard<std::mutex> lock(tracked_mutex);
  tracked().erase(path);
}

void track_created_folder(const std::string& path) {
  std::lock_guard<std::mutex> lock(tracked_mutex);
  created_folders().push_back(path);
}

void untrack_created_folder(const std::string& path) {
  std::lock_guard<std::mutex> lock(tracked_mutex);
  auto& f = created_folders();
  f.erase(std::remove(f.begin(), f.end(), path), f.end());
}

int remove_tracked_temp_paths() {
  std::lock_guard<std::mutex> lock(tracked_mutex);
  int removed = 0;
  for (const auto& p : tracked()) {
    std::error_code ec;
    if (fs::remove_all(p, ec) > 0 && !ec) ++removed;
  }
  tracked().clear();
  for (auto it = created_folders().rbegin(); it != created_folders().rend(); ++it) ::rmdir(it->c_str());
  created_folders().clear();
  return removed;
}

AtomicFile::AtomicFile(std::string filename) : filename_(std::move(filename)) {
  const fs::path target(filename_);
  {  // once per folder and process: temp files of writers killed earlier go
    static std::mutex m;
    static std::set<std::string> cleaned;
    const std::string folder = target.parent_path().string();
    std::lock_guard<std::mutex> lock(m);
    if (cleaned.insert(folder).second) remove_stale_temp_files(folder);
  }
  require_output_target(filename_);
  const int fd = create_temp_file_for(filename_, tmp_);
  if (fd < 0) {
    if (errno == ENOSPC || errno == EDQUOT) throw SystemError(filename_ + ": cannot be created (disk full?)");
    throw InputError(filename_, "cannot be written (is the folder writable?)");
  }
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    untrack_temp_path(tmp_);
    throw SystemError(filename_ + ": cannot open a stream on its temporary file");
  }
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    ::unlink(tmp_.c_str());
    untrack_temp_path(tmp_);
  }
}

void AtomicFile::fail_writing() {
  std::fclose(f_);
  f_ = nullptr;
  ::unlink(tmp_.c_str());
  untrack_temp_path(tmp_);
  throw SystemError(filename_ + ": writing failed (disk full?)");
}

void AtomicFile::write(const std::string& text) {
  if (!f_) throw SystemError(filename_ + ": written after it was committed");
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) fail_writing();
}

void AtomicFile::commit() {
  if (!f_) throw SystemError(filename_ + ": committed twice");
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail_writing();
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!closed) {
    ::unlink(tmp_.c_str());
    untrack_temp_path(tmp_);
    throw SystemError(filename_ + ": writing failed (disk full?)");
  }
  rename_into_place(tmp_, filename_);
}

void write_file_atomically(const std::string& filename, const std::string& text) {
  AtomicFile f(filename);
  f.write(text);
  f.commit();
}

void rename_into_place(const std::string& tmp, const std::string& target) {
  auto drop = [&] {
    ::unlink(tmp.c_str());
    untrack_temp_path(tmp);
  };
  try {
    require_output_target(target);  // it may have become a device or a folder since we began
  } catch (...) {
    drop();
    throw;
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    drop();
    throw SystemError(target + ": cannot be renamed into place: " + why);
  }
  untrack_temp_path(tmp);
}

FolderLock::FolderLock(const std::string& folder, const std::string& flag) {
  fd_ = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(flag, "cannot open folder \"" + folder + "\": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw InputError(flag, "folder \"" + folder + "\" is being written by another egompc command; wait for it to "
                             "finish, or choose another folder");
    throw InputError(flag, "cannot lock folder \"" + folder + "\": " + std::strerror(e));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

void require_creatable_in(const std::string& folder, const std::string& flag) {
  const std::string probe = temp_name_for((fs::path(folder.empty() ? "." : folder) / "probe").string());
  const int fd = create_exclusive_file(probe);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOSPC || e == EDQUOT) throw SystemError("cannot create a file in \"" + folder + "\": the disk is full");
    throw InputError(flag, "folder \"" + folder + "\" is not writable (" + std::strerror(e) + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace egompc::engine
