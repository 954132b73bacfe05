// Files in and out, so that nothing already written is lost or left half-written and nothing that
// is not ours is replaced: every output is a regular file written under an unpredictable
// temporary name, created exclusively (never through a planted link), and renamed into place;
// every input is a regular file of bounded size (a FIFO or /dev/zero is refused, not read).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace egompc::engine {

// The largest file a reader takes whole (a scene, a layout, a script, a sweep spec, a trace
// of the old single-document format): 256 MiB, the bound of one trace line.
constexpr std::uint64_t kMaxInputFileBytes = 256ull << 20;

// Throws InputError(filename) unless `filename` names an existing regular file of at most
// `max_bytes` ("is a folder, expected WHAT", "is a FIFO, not a regular file; expected WHAT",
// "does not exist, expected WHAT"); links are followed.
void require_input_file(const std::string& filename, const std::string& what,
                        std::uint64_t max_bytes = kMaxInputFileBytes);
// Throws InputError(filename) when `filename` exists and is not a regular file: an output never
// replaces a folder, a device (/dev/null, /dev/full), a FIFO or a socket.
void require_output_target(const std::string& filename);

// ".tmp.NAME.HOST.PID.rXXXXXXXX" beside `filename`: HOST this machine's name (letters, digits
// and '-' kept), PID this process, XXXXXXXX eight random hex digits (so no one can plant the
// name beforehand). remove_stale_temp_files() also knows the older ".tmp.NAME.HOST.PID".
std::string temp_name_for(const std::string& filename);
// Creates `path` exclusively (O_CREAT | O_EXCL | O_NOFOLLOW, mode 0666 less the umask) and
// returns its descriptor, or -1 with errno set (EEXIST when anything, a link included, is there).
int create_exclusive_file(const std::string& path);
// A new temporary file (its descriptor, or -1 with errno set) or folder (true, or false with
// errno set) beside `filename`: temp_name_for's name, created exclusively (a name met already,
// planted or not, is drawn again, up to 8 times), its path in `tmp` and tracked (track_temp_path).
int create_temp_file_for(const std::string& filename, std::string& tmp);
bool create_temp_folder_for(const std::string& filename, std::string& tmp);
// Removes ".tmp.*" files and folders in `folder` that this machine's process PID left and is
// gone; another machine's (a shared folder) are never touched. Returns how many.
int remove_stale_temp_files(const std::string& folder);
// This machine's name as temp_name_for writes it.
std::string this_host();

// Temporary files and folders of this process that are not yet renamed into place. The
// command-line program removes them when it is interrupted (SIGINT, SIGTERM), so that a
// cancelled command leaves nothing hidden behind (README, "Commands").
void track_temp_path(const std::string& path);
void untrack_temp_path(const std::string& path);
// Folders a command created for its output: on an interrupt each is removed if it is empty by
// then (rmdir: never a folder with anything in it), innermost first.
void track_created_folder(const std::string& path);
void untrack_created_folder(const std::string& path);
// Removes every tracked temporary path (files, and folders with what they hold), then the
// tracked created folders that are empty; returns how many temporary paths went.
int remove_tracked_temp_paths();

// A file written piece by piece under a temporary name and renamed into place by commit(): a
// reader never sees it half-written, and a writer destroyed before commit() (an exception, a
// cancelled run) removes its temporary file. Throws InputError naming the file when the target
// is not a regular file or cannot be created, SystemError when writing fails.
class AtomicFile {
public:
  explicit AtomicFile(std::string filename);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const std::string& text);
  void commit();
  const std::string& filename() const { return filename_; }
  const std::string& temp_name() const { return tmp_; }
  // The open temporary file, for a writer that is not ours (Cairo's stream, say).
  std::FILE* stream() { return f_; }

private:
  std::string filename_, tmp_;
  std::FILE* f_ = nullptr;
  [[noreturn]] void fail_writing();
};

// An exclusive lock on a folder, held until destroyed: two commands writing into one output
// folder at once would mix their files. It is a lock on the folder itself (flock), so it leaves
// nothing in the folder and goes with the process however it ends. Throws InputError(flag)
// when another process holds it.
class FolderLock {
public:
  FolderLock(const std::string& folder, const std::string& flag);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

private:
  int fd_ = -1;
};

// Throws InputError(flag) unless a file can be created in `folder` (made and removed at once):
// the check that access(W_OK) cannot make for root on a read-only or virtual file system.
void require_creatable_in(const std::string& folder, const std::string& flag);

// Write text to `filename` through an AtomicFile.
void write_file_atomically(const std::string& filename, const std::string& text);
// Renames the temporary `tmp` (made by create_exclusive_file) over `target`, after checking
// that the target is still not a non-regular file; removes `tmp` and throws SystemError on
// failure (InputError for a target that became a device or a folder meanwhile).
void rename_into_place(const std::string& tmp, const std::string& target);

}  // namespace egompc::engine
