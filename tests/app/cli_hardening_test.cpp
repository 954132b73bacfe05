// The egompc command against hostile or broken surroundings: outputs that are devices or FIFOs,
// inputs that never end, two writers in one folder, folders no file can be made in, names that
// are not UTF-8 or look like URLs, and interrupts. Each ends in one clear line and exit 2 (bad
// input), or, for an interrupt, in exit 130 with nothing hidden left behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli.hpp"

namespace fs = std::filesystem;
using namespace cli_support;

namespace {

const std::string kScenes = std::string(EGOMPC_SOURCE_DIR) + "/scenes/";

int count_temp_files(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    n += it->path().filename().string().rfind(".tmp.", 0) == 0;
  return n;
}

// The command started in the background with its output in `log`; returns its pid.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    std::string bin = EGOMPC_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits (at most 60 s) until `dir` holds a temporary file: the command is mid-write.
bool wait_for_temp_file(const fs::path& dir) {
  for (int i = 0; i < 6000; ++i) {
    if (count_temp_files(dir) > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST(CliHardening, OutputsThatAreDevicesOrFifosAreRefusedAndKept) {
  const fs::path d = fresh_dir("devices");
  ASSERT_EQ(egompc("run " + kScenes + "fig8.json --out " + (d / "run").string()).code, 0);
  const std::string trace = (d / "run" / "trace.jsonl").string();
  fs::create_directories(d / "v");
  ASSERT_EQ(::mkfifo((d / "v" / "pipe.mp4").c_str(), 0600), 0);
  const Result fifo = egompc("render " + trace + " --video " + (d / "v" / "pipe.mp4").string());
  EXPECT_EQ(fifo.code, 2) << fifo.out;
  EXPECT_NE(fifo.out.find("is a FIFO; egompc writes only regular files"), std::string::npos) << fifo.out;
  EXPECT_TRUE(fs::is_fifo(d / "v" / "pipe.mp4"));
  EXPECT_EQ(count_temp_files(d / "v"), 0);
  // A frame set whose frame name is taken by a FIFO: refused before the old set is touched, the
  // FIFO kept, and the earlier frames still there.
  ASSERT_EQ(egompc("render " + trace + " --step 0 --iterations --size 320x240 --out " + (d / "f").string()).code, 0);
  ASSERT_TRUE(fs::exists(d / "f" / "frame_00001.png"));
  fs::remove(d / "f" / "frame_00000.png");
  ASSERT_EQ(::mkfifo((d / "f" / "frame_00000.png").c_str(), 0600), 0);
  const Result frame = egompc("render " + trace + " --size 320x240 --out " + (d / "f").string());
  EXPECT_EQ(frame.code, 2) << frame.out;
  EXPECT_TRUE(fs::is_fifo(d / "f" / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(d / "f" / "frame_00001.png")) << "the earlier frame set is kept";
  EXPECT_EQ(count_temp_files(d / "f"), 0);
  fs::remove_all(d);
}

TEST(CliHardening, InputsThatNeverEndAreRefusedBeforeTheyAreRead) {
  const fs::path d = fresh_dir("endless");
  fs::create_directories(d);
  ASSERT_EQ(::mkfifo((d / "scene.json").c_str(), 0600), 0);
  const Result fifo = egompc("run " + (d / "scene.json").string());  // would block for ever if opened
  EXPECT_EQ(fifo.code, 2);
  EXPECT_NE(fifo.out.find("is a FIFO, not a regular file; expected a JSON file"), std::string::npos) << fifo.out;
  const Result zero = egompc("run /dev/zero");  // would fill the memory
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.out.find("/dev/zero: is a device"), std::string::npos) << zero.out;
  const Result trace = egompc("render /dev/zero --out " + (d / "o").string());
  EXPECT_EQ(trace.code, 2) << trace.out;
  fs::remove_all(d);
}

TEST(CliHardening, ASecondWriterIntoOneRunFolderIsRefusedNotMixedIn) {
  const fs::path d = fresh_dir("lock");
  fs::create_directories(d / "out");
  // Another egompc holds the folder (as a run does from its start to its end).
  const int fd = ::open((d / "out").c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  for (const std::string& cmd : {"run " + kScenes + "fig8.json --out " + (d / "out").string(),
                                "render " + std::string(EGOMPC_SOURCE_DIR) + "/tests/data/traces/fig8_two_steps_v3.jsonl --out " +
                                    (d / "out").string()}) {
    const Result r = egompc(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("--out: folder \"" + (d / "out").string() + "\" is being written by another egompc command"),
              std::string::npos)
        << r.out;
  }
  EXPECT_TRUE(fs::is_empty(d / "out")) << "nothing written by the refused commands";
  ::close(fd);
  EXPECT_EQ(egompc("run " + kScenes + "fig8.json --out " + (d / "out").string()).code, 0) << "free again";
  fs::remove_all(d);
}

TEST(CliHardening, BadInputThatLookedLikeOurFailureExitsWith2) {
  const fs::path d = fresh_dir("exit2");
  fs::create_directories(d);
  // A folder that root may "write" by access() but where no file can be made.
  if (fs::is_directory("/proc/self")) {
    const Result r = egompc("render " + std::string(EGOMPC_SOURCE_DIR) + "/tests/data/traces/fig8_two_steps_v3.jsonl --out /proc/self");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("--out: folder \"/proc/self\" is not writable"), std::string::npos) << r.out;
  }
  // A control box too narrow to scale, and a trust region too small for the search box.
  nlohmann::json scene = nlohmann::json::parse(slurp(kScenes + "fig8.json"));
  scene["controls"] = {{"lower", {0.0}}, {"upper", {1e-308}}};
  std::ofstream(d / "narrow.json") << scene.dump();
  const Result narrow = egompc("run " + (d / "narrow.json").string() + " --out " + (d / "n").string());
  EXPECT_EQ(narrow.code, 2) << narrow.out;
  EXPECT_NE(narrow.out.find("controls: bound 0 must be at least 1e-100 wide"), std::string::npos) << narrow.out;
  scene = nlohmann::json::parse(slurp(kScenes + "fig8.json"));
  scene["solver"]["ego"]["trust_region"] = 1e-300;
  std::ofstream(d / "tr.json") << scene.dump();
  const Result tr = egompc("run " + (d / "tr.json").string() + " --out " + (d / "t").string());
  EXPECT_EQ(tr.code, 2) << tr.out;
  EXPECT_NE(tr.out.find("solver.ego.trust_region: must be >= 1e-06, or 0 (the whole box), got 1e-300"), std::string::npos) << tr.out;
  // A design too large for one step, refused when the scene is read.
  scene = nlohmann::json::parse(slurp(kScenes + "fig8.json"));
  scene["solver"]["ego"]["initial_points"] = 10000;
  std::ofstream(d / "big.json") << scene.dump();
  const Result big = egompc("run " + (d / "big.json").string() + " --out " + (d / "b").string());
  EXPECT_EQ(big.code, 2) << big.out;
  EXPECT_NE(big.out.find("solver.ego.initial_points: the design, warm-start points and iterations together must be at most 2000"),
            std::string::npos)
      << big.out;
  EXPECT_FALSE(fs::exists(d / "n") || fs::exists(d / "t") || fs::exists(d / "b"));
  // A folder name that is not UTF-8 (Linux allows any bytes): the summary is still JSON.
  const std::string latin1 = (d / "caf\xe9").string();
  const Result json = egompc("run " + kScenes + "fig8.json --json --out '" + latin1 + "'");
  EXPECT_EQ(json.code, 0) << json.out;
  const auto j = nlohmann::json::parse(json.stdout_);
  EXPECT_EQ(j.at("out").get<std::string>(), (d / "caf\xef\xbf\xbd").string());
  EXPECT_TRUE(fs::exists(fs::path(latin1) / "trace.jsonl"));
  fs::remove_all(d);
}

TEST(CliHardening, AVideoPathIsAFileForFfmpegNeverAUrl) {
  const fs::path d = fresh_dir("url");
  const fs::path folder = d / "http:" / "127.0.0.1:9";  // "http:/127.0.0.1:9/v.gif" to a URL reader
  fs::create_directories(folder);
  const std::string trace = std::string(EGOMPC_SOURCE_DIR) + "/tests/data/traces/fig8_two_steps_v3.jsonl";
  const std::string video = (fs::path("http:") / "127.0.0.1:9" / "v.gif").string();
  // Run from inside d, so that the path is relative, "http:/..." as a user would type it.
  const std::string cmd = "cd " + d.string() + " && " + EGOMPC_BINARY + " render " + trace + " --all --size 320x240 --video " + video;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_GT(fs::file_size(folder / "v.gif"), 100u);
  EXPECT_EQ(count_temp_files(d), 0);
  fs::remove_all(d);
}

TEST(CliHardening, CtrlCLeavesNoTemporaryFileAndExits130) {
  const fs::path d = fresh_dir("interrupt");
  fs::create_directories(d);
  // A run slow enough to be caught mid-step: the reference solver on a 15-step horizon.
  const pid_t pid = start({"run", kScenes + "long_h15_zone.json", "--solver", "reference", "--out", (d / "run").string()},
                          d / "run.log");
  ASSERT_TRUE(wait_for_temp_file(d / "run")) << slurp(d / "run.log");
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  EXPECT_EQ(wait_exit(pid), 130) << slurp(d / "run.log");
  EXPECT_NE(slurp(d / "run.log").find("egompc: interrupted (Ctrl-C); 2 unfinished file(s) removed"), std::string::npos)
      << slurp(d / "run.log");
  EXPECT_FALSE(fs::exists(d / "run")) << "the folder the run made, empty again, went too";

  // SIGTERM of a sweep: the finished runs are kept and it says how to resume.
  const pid_t sweep = start({"sweep", std::string(EGOMPC_SOURCE_DIR) + "/tests/data/sweeps/slow.json", "--out", (d / "sweep").string(),
                             "--jobs", "1"},
                            d / "sweep.log");
  for (int i = 0; i < 6000 && !(fs::exists(d / "sweep" / "runs") && !fs::is_empty(d / "sweep" / "runs")); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::kill(sweep, SIGTERM), 0);
  EXPECT_EQ(wait_exit(sweep), 128 + SIGTERM) << slurp(d / "sweep.log");
  const std::string log = slurp(d / "sweep.log");
  EXPECT_NE(log.find("runs of this shard finished"), std::string::npos) << log;
  EXPECT_NE(log.find("run the same command again to resume"), std::string::npos) << log;
  EXPECT_EQ(count_temp_files(d / "sweep"), 0);
  fs::remove_all(d);
}

// A sweep's tables say what machine their times were measured on (each run records it).
TEST(CliHardening, ASweepsTablesNameTheMachineTheirTimesCameFrom) {
  const fs::path d = fresh_dir("machine");
  const Result r = egompc("sweep " + std::string(EGOMPC_SOURCE_DIR) + "/tests/data/sweeps/tiny.json --quiet --no-figures --out " +
                          (d / "s").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::string md;
  for (const auto& e : fs::directory_iterator(d / "s" / "tables"))
    if (e.path().extension() == ".md") md = slurp(e.path());
  EXPECT_NE(md.find("Times measured on "), std::string::npos) << md;
  EXPECT_NE(md.find(" CPUs, Kriging kernels "), std::string::npos) << md;
  EXPECT_NE(md.find("load average (1 min) "), std::string::npos) << md;
  const auto record = nlohmann::json::parse(slurp(d / "s" / "results.jsonl").substr(0, slurp(d / "s" / "results.jsonl").find('\n')));
  EXPECT_GE(record.at("machine").at("cpus").get<int>(), 1);
  fs::remove_all(d);
}
