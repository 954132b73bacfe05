// `egompc bench memory`: the peak resident memory of the commands whose memory grows with their
// input, each run as a child process of this very binary and measured by the kernel's own account
// of it (wait4's ru_maxrss): `render` of the last step of a long trace against a short one (the
// growth per step of the timeline it holds), and `sweep merge` of a large sweep against a small
// one (the growth per run). The figures the README's Memory paragraph and Bounds table quote.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "engine/io/files.hpp"
#include "engine/io/json_io.hpp"
#include "engine/io/statistics.hpp"

namespace egompc::app {

using namespace egompc::engine;
namespace fs = std::filesystem;

namespace {

std::string self_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw SystemError("bench memory: cannot find its own binary (/proc/self/exe): " + ec.message());
  return p.string();
}

// Runs this binary with `args` (its output to `log`) and returns its peak resident memory (MiB);
// SystemError when it fails.
double peak_mib(const std::vector<std::string>& args, const fs::path& log) {
  const std::string bin = self_binary();
  const pid_t pid = ::fork();
  if (pid < 0) throw SystemError("bench memory: fork failed");
  if (pid == 0) {
    sigset_t none;  // not egompc's blocked interrupt signals
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<std::string> copy = args;
    std::vector<char*> argv{const_cast<char*>(bin.c_str())};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage ru {};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : args) cmd += " " + a;
    throw SystemError("bench memory: 'egompc" + cmd + "' failed; see " + log.string());
  }
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // KiB on Linux
}

// fig8's model and horizon with random search and no zone, the goal out of reach (a stop radius
// of a micrometre): a run of exactly `steps` steps, fast whatever its length.
Json long_scene(const Json& fig8, int steps) {
  Json s = fig8;
  s["name"] = "bench_memory";
  s["zones"] = Json::array();
  s["solver"] = {{"type", "random"}};
  s["stop"] = {{"max_steps", steps}, {"goal_tolerance", 1e-6}};
  return s;
}

struct Growth {
  double small_mib = 0, large_mib = 0, per_item_kib = 0;
};

Growth growth(const std::vector<double>& small, const std::vector<double>& large, int n_small, int n_large) {
  Growth g;
  g.small_mib = median(small);
  g.large_mib = median(large);
  g.per_item_kib = (g.large_mib - g.small_mib) * 1024.0 / (n_large - n_small);
  return g;
}

}  // namespace

int bench_memory(int argc, char** argv, int first) {
  Args args("egompc bench memory [flags]",
            "Peak resident memory (the kernel's ru_maxrss of a child process, median of --repeats) of\n"
            "'egompc render' at the last step of a trace of --steps steps against one of 10 steps, and of\n"
            "'egompc sweep merge --no-figures' of --runs runs against 20; prints each peak and the growth\n"
            "per step and per run. The traces and sweeps are made first (random search on fig8's model\n"
            "without its zone, so that every run has its length), in TMPDIR, and removed at the end.",
            {{"--steps", "N", "steps of the long trace (default 10000, 100 to 1,000,000)"},
             {"--runs", "N", "runs of the large sweep (default 2000, 100 to 100,000)"},
             {"--repeats", "N", "measurements of each command, the median reported (default 3, 1 to 20)"},
             {"--scenes", "DIR", "folder of fig8.json (default scenes)"},
             {"--json", "", "print the results as one JSON object"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const int steps = static_cast<int>(args.integer("--steps", 10000, 100, 1000000));
  const int runs = static_cast<int>(args.integer("--runs", 2000, 100, 100000));
  const int repeats = static_cast<int>(args.integer("--repeats", 3, 1, 20));
  const std::string fig8_file = (fs::path(args.value("--scenes", "scenes")) / "fig8.json").string();
  const Json fig8 = read_json_file(fig8_file);
  const BenchTempFolder scratch("egompc_bench_memory");
  const fs::path& dir = scratch.path();
  constexpr int kShortSteps = 10, kSmallRuns = 20;

  // render: the timeline of every step is held, the solver history of the drawn one only.
  std::vector<double> render_short, render_long;
  for (const int n : {kShortSteps, steps}) {
    const fs::path scene = dir / ("steps" + std::to_string(n) + ".json"), out = dir / ("run" + std::to_string(n));
    write_file_atomically(scene.string(), long_scene(fig8, n).dump());
    (void)peak_mib({"run", scene.string(), "--out", out.string()}, dir / "run.log");
    for (int r = 0; r < repeats; ++r)
      (n == kShortSteps ? render_short : render_long)
          .push_back(peak_mib({"render", (out / "trace.jsonl").string(), "--step", std::to_string(n - 1), "--out",
                               (dir / "frames").string()},
                              dir / "render.log"));
  }
  // sweep merge: every run's record (its summary) is held until the tables are written.
  std::vector<double> merge_small, merge_large;
  const fs::path base_scene = dir / "sweep_scene.json";
  write_file_atomically(base_scene.string(), long_scene(fig8, 2).dump());
  for (const int n : {kSmallRuns, runs}) {
    const fs::path spec = dir / ("sweep" + std::to_string(n) + ".json"), out = dir / ("sweep" + std::to_string(n));
    const Json s{{"name", "bench_memory"},
                 {"scenes", {base_scene.string()}},
                 {"solvers", {"random"}},
                 {"vary", {{{"seed", {{"from", 1}, {"to", n}}}}}}};
    write_file_atomically(spec.string(), s.dump());
    (void)peak_mib({"sweep", spec.string(), "--out", out.string(), "--jobs", "2", "--no-merge", "--quiet"}, dir / "sweep.log");
    for (int r = 0; r < repeats; ++r)
      (n == kSmallRuns ? merge_small : merge_large)
          .push_back(peak_mib({"sweep", "merge", out.string(), "--no-figures"}, dir / "merge.log"));
  }
  const Growth render = growth(render_short, render_long, kShortSteps, steps);
  const Growth merge = growth(merge_small, merge_large, kSmallRuns, runs);
  const Json j{{"machine", machine_json()},
               {"repeats", repeats},
               {"render_steps", {kShortSteps, steps}},
               {"render_peak_mib", {render.small_mib, render.large_mib}},
               {"render_kib_per_step", render.per_item_kib},
               {"merge_runs", {kSmallRuns, runs}},
               {"merge_peak_mib", {merge.small_mib, merge.large_mib}},
               {"merge_kib_per_run", merge.per_item_kib}};
  if (args.has("--json")) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("peak resident memory, median of %d (the kernel's ru_maxrss of each command)\n", repeats);
  std::printf("render --step LAST, %6d steps: %7.1f MiB; %d steps: %7.1f MiB; %.2f KiB per step\n", kShortSteps,
              render.small_mib, steps, render.large_mib, render.per_item_kib);
  std::printf("sweep merge,        %6d runs:  %7.1f MiB; %d runs:  %7.1f MiB; %.2f KiB per run\n", kSmallRuns,
              merge.small_mib, runs, merge.large_mib, merge.per_item_kib);
  std::printf("%s\n", machine_line().c_str());
  return 0;
}

}  // namespace egompc::app
