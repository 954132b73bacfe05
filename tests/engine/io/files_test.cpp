#include "engine/io/files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <string>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"

using namespace egompc::engine;
namespace fs = std::filesystem;

namespace {

// A fresh folder of this test, removed with it.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("egompc_files_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(Files, TempNamesAreUnpredictableAndNamedForTheirWriter) {
  std::set<std::string> names;
  for (int i = 0; i < 50; ++i) names.insert(temp_name_for("/x/out/trace.jsonl"));
  EXPECT_EQ(names.size(), 50u) << "each temp name is new: none can be planted beforehand";
  const std::string n = *names.begin();
  const std::string prefix = "/x/out/.tmp.trace.jsonl." + this_host() + "." + std::to_string(::getpid()) + ".r";
  EXPECT_EQ(n.rfind(prefix, 0), 0u) << n;
  EXPECT_EQ(n.size(), prefix.size() + 8) << n;
}

TEST(Files, AnExclusiveCreateNeverFollowsAPlantedLink) {
  Scratch s("link");
  const fs::path victim = s.dir / "victim.txt", planted = s.dir / "planted";
  std::ofstream(victim) << "precious";
  fs::create_symlink(victim, planted);
  EXPECT_LT(create_exclusive_file(planted.string()), 0);
  EXPECT_EQ(errno, EEXIST);
  fs::create_symlink(s.dir / "nowhere", s.dir / "dangling");  // a link to a file not yet there
  EXPECT_LT(create_exclusive_file((s.dir / "dangling").string()), 0);
  EXPECT_FALSE(fs::exists(s.dir / "nowhere"));
  EXPECT_EQ(read(victim), "precious");
  const int fd = create_exclusive_file((s.dir / "new").string());
  ASSERT_GE(fd, 0);
  ::close(fd);
  EXPECT_TRUE(fs::is_regular_file(s.dir / "new"));
}

TEST(Files, OutputsNeverReplaceADeviceAFifoOrAFolder) {
  Scratch s("targets");
  const fs::path fifo = s.dir / "pipe.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(message_of([&] { write_file_atomically(fifo.string(), "x"); }).find("is a FIFO"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo)) << "still a FIFO, not a regular file renamed over it";
  // A device of our own (the twin of /dev/full; root only), never the machine's: had the check
  // regressed, the test would have replaced /dev/full with a regular file.
  const fs::path dev = s.dir / "full";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    EXPECT_NE(message_of([&] { write_file_atomically(dev.string(), "x"); }).find("is a device"), std::string::npos);
    EXPECT_TRUE(fs::is_character_file(dev));
  }
  fs::create_directory(s.dir / "folder.json");
  EXPECT_NE(message_of([&] { write_file_atomically((s.dir / "folder.json").string(), "x"); }).find("is a folder"),
            std::string::npos);
  // A link to a regular file is fine: the link is replaced, the file it named is kept.
  std::ofstream(s.dir / "old.json") << "old";
  fs::create_symlink(s.dir / "old.json", s.dir / "link.json");
  write_file_atomically((s.dir / "link.json").string(), "new");
  EXPECT_EQ(read(s.dir / "link.json"), "new");
  EXPECT_EQ(read(s.dir / "old.json"), "old");
  int temps = 0;
  for (const auto& e : fs::directory_iterator(s.dir)) temps += e.path().filename().string().rfind(".tmp.", 0) == 0;
  EXPECT_EQ(temps, 0);
}

TEST(Files, InputsMustBeRegularFilesOfBoundedSize) {
  Scratch s("inputs");
  const fs::path fifo = s.dir / "scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO would block the reader for ever, /dev/zero fill its memory: both refused before a byte is read.
  EXPECT_NE(message_of([&] { read_json_file(fifo.string()); }).find("is a FIFO, not a regular file"), std::string::npos);
  if (fs::exists("/dev/zero")) {
    EXPECT_NE(message_of([] { read_json_file("/dev/zero"); }).find("is a device"), std::string::npos);
  }
  EXPECT_NE(message_of([&] { read_json_file((s.dir / "absent.json").string()); }).find("does not exist"), std::string::npos);
  const fs::path big = s.dir / "big.json";  // sparse: no disk used
  std::ofstream(big) << "{}";
  fs::resize_file(big, kMaxInputFileBytes + 1);
  EXPECT_NE(message_of([&] { read_json_file(big.string()); }).find("MiB such a file may have"), std::string::npos);
}

TEST(Files, StaleTempFilesOfDeadWritersGoInBothNameFormats) {
  Scratch s("stale");
  const std::string host = this_host();
  const std::string dead_old = ".tmp.a.json." + host + ".4194303";             // before 0.3: no nonce
  const std::string dead_new = ".tmp.b.json." + host + ".4194303.r0123abcd";   // a dead pid, with a nonce
  const std::string live = ".tmp.c.json." + host + "." + std::to_string(::getpid()) + ".r89abcdef";
  const std::string other = ".tmp.d.json.another-node.4194303.r0123abcd";     // another machine's
  for (const auto& n : {dead_old, dead_new, live, other}) std::ofstream(s.dir / n) << "x";
  EXPECT_EQ(remove_stale_temp_files(s.dir.string()), 2);
  EXPECT_FALSE(fs::exists(s.dir / dead_old));
  EXPECT_FALSE(fs::exists(s.dir / dead_new));
  EXPECT_TRUE(fs::exists(s.dir / live));
  EXPECT_TRUE(fs::exists(s.dir / other));
}

TEST(Files, TrackedTempPathsAndEmptyCreatedFoldersGoOnAnInterrupt) {
  Scratch s("tracked");
  const fs::path made = s.dir / "made", inner = made / "inner";
  fs::create_directories(inner);
  track_created_folder(made.string());
  track_created_folder(inner.string());
  {
    AtomicFile f((inner / "trace.jsonl").string());
    f.write("half a line");
    EXPECT_TRUE(fs::exists(f.temp_name()));
    EXPECT_EQ(remove_tracked_temp_paths(), 1);  // as the interrupt handler does
    EXPECT_FALSE(fs::exists(f.temp_name()));
  }
  EXPECT_FALSE(fs::exists(made)) << "the folders the command made, empty now, went too";
  // A created folder that holds anything stays.
  fs::create_directories(inner);
  std::ofstream(inner / "kept.csv") << "x";
  track_created_folder(inner.string());
  EXPECT_EQ(remove_tracked_temp_paths(), 0);
  EXPECT_TRUE(fs::exists(inner / "kept.csv"));
}

TEST(Files, AFolderLockRefusesASecondWriter) {
  Scratch s("lock");
  {
    const FolderLock first(s.dir.string(), "--out");
    const std::string m = message_of([&] { FolderLock second(s.dir.string(), "--out"); });
    EXPECT_NE(m.find("--out: folder"), std::string::npos) << m;
    EXPECT_NE(m.find("is being written by another egompc command"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(FolderLock again(s.dir.string(), "--out")) << "released with its holder";
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(s.dir)) ++entries;
  EXPECT_EQ(entries, 0) << "the lock leaves nothing in the folder";
}

TEST(Files, AFolderWhereNoFileCanBeCreatedIsBadInput) {
  Scratch s("creatable");
  EXPECT_NO_THROW(require_creatable_in(s.dir.string(), "--out"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(s.dir)) ++entries;
  EXPECT_EQ(entries, 0) << "the probe is removed";
  // /proc refuses new files even to root, whom access(W_OK) lets through.
  if (fs::is_directory("/proc/self")) {
    EXPECT_NE(message_of([] { require_creatable_in("/proc/self", "--out"); }).find("is not writable"), std::string::npos);
  }
}
