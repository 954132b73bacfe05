// `egompc sweep SPEC.json`: run an experiment's closed loops (all, or one shard of them) into a
// results folder, resumably; `egompc sweep merge DIR...`: combine the folders of shards into
// results.csv, results.jsonl, the spec's tables and its figures (app/sweep_runner.hpp).
#include <cstdio>
#include <filesystem>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/run_support.hpp"
#include "app/sweep_runner.hpp"

namespace egompc::app {

using namespace egompc::engine;
namespace fs = std::filesystem;

namespace {

constexpr long long kMaxJobs = 256;
constexpr long long kMaxShards = 100000;

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&] {
    return UsageError("--shard", "expected K/N with 1 <= K <= N <= " + std::to_string(kMaxShards) + ", got \"" + text + "\"");
  };
  if (slash == std::string::npos) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.empty() || b.empty() || a.size() > 6 || b.size() > 6 || a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos)
    throw bad();
  const std::size_t k = std::stoul(a), n = std::stoul(b);
  if (k < 1 || n < 1 || k > n || n > static_cast<std::size_t>(kMaxShards)) throw bad();
  return {k, n};
}

int merge_command(int argc, char** argv, int first) {
  Args args("egompc sweep merge DIR... [flags]",
            "Combines the results folders of a sweep's shards (or one folder) into results.csv,\n"
            "results.jsonl, the spec's tables (CSV and Markdown) and its figures (PNG, PDF, SVG).\n"
            "Refuses folders of different specs, and a sweep with runs missing unless --partial.",
            {{"--out", "DIR", "where to write (default the first DIR)"},
             {"--partial", "", "merge the runs that have results, and say how many are missing"},
             {"--no-figures", "", "tables only (no OpenGL needed)"}},
            1, 1000);
  if (!args.parse(argc, argv, first)) return 0;
  std::vector<SweepFolder> folders;
  for (const auto& d : args.positional()) folders.push_back(read_sweep_folder(d));
  for (const auto& f : folders)
    if (f.fingerprint != folders.front().fingerprint)
      throw InputError(f.dir.string(), "holds shards of another sweep spec (fingerprint " + f.fingerprint + ", " +
                                           folders.front().dir.string() + " has " + folders.front().fingerprint + ")");
  const std::string out = args.value("--out", args.positional().front());
  prepare_output_folder(out, "--out");
  std::vector<fs::path> dirs;
  for (const auto& f : folders) dirs.push_back(f.dir);
  MergeOptions mo;
  mo.partial = args.has("--partial");
  mo.figures = !args.has("--no-figures");
  merge_sweep(folders.front().spec, dirs, out, mo);
  return 0;
}

}  // namespace

int sweep_command(int argc, char** argv, int first) {
  if (first < argc && std::string(argv[first]) == "merge") return merge_command(argc, argv, first + 1);
  Args args("egompc sweep SPEC.json [flags] | egompc sweep merge DIR... [flags]",
            "Runs the closed loops of a sweep spec: base scenes, solvers and varied parameters\n"
            "crossed as a product (README, \"Sweeps\"). Each run's record goes to DIR/runs/ID.json as\n"
            "it finishes; rerunning skips finished runs, so a killed sweep loses only the runs in\n"
            "flight. --shard K/N runs every N-th run from the K-th, for GNU parallel or a Slurm\n"
            "array (scripts/sweep_parallel.sh, scripts/sweep_slurm.sh). When every run of the sweep\n"
            "has finished, the results are merged into DIR (see 'egompc sweep merge --help').\n"
            "Exit 0 when the runs finished (failed runs are recorded, not fatal), 2 on bad input.",
            {{"--out", "DIR", "results folder (default out/sweeps/SPEC-NAME)"},
             {"--jobs", "J", "closed loops at once, in threads (default 1, at most 256)"},
             {"--shard", "K/N", "run only shard K of N (1 <= K <= N <= 100000)"},
             {"--no-merge", "", "do not merge, even when the sweep is complete"},
             {"--no-figures", "", "merge tables only (no OpenGL needed)"},
             {"--quiet", "", "no progress line and no summary"}},
            1, 1);
  if (!args.parse(argc, argv, first)) return 0;
  const SweepSpec spec = load_sweep_spec(args.positional()[0]);
  const int jobs = static_cast<int>(args.integer("--jobs", 1, 1, kMaxJobs));
  std::size_t k = 1, n = 1;
  if (args.has("--shard")) std::tie(k, n) = parse_shard(args.value("--shard"));
  const bool quiet = args.has("--quiet");
  const fs::path out = args.value("--out", "out/sweeps/" + folder_name(spec.name));
  check_output_folder(out.string(), "--out");
  prepare_output_folder(out.string(), "--out");
  SweepRunOptions ro;
  ro.jobs = jobs;
  ro.shard = k;
  ro.shards = n;
  ro.quiet = quiet;
  const SweepRunReport rep = run_sweep(spec, out, ro);
  if (!quiet)
    std::printf("sweep            %s: %zu runs in shard %zu/%zu, %zu run now (%zu failed) in %.1f s, %zu were done\n", spec.name.c_str(),
                rep.in_shard, k, n, rep.ran, rep.failed, rep.wall_s, rep.skipped);

  // The last shard to finish merges: every run of the sweep has its record.
  if (args.has("--no-merge")) return 0;
  // The records are read once: to see whether any is missing, and to merge them.
  std::vector<std::string> missing;
  const std::vector<Json> results = collect_sweep_results(spec, {out}, &missing, /*whole=*/false);
  if (!missing.empty()) {
    if (!quiet) std::printf("not merged       runs of other shards are still missing; 'egompc sweep merge %s' when they are done\n", out.c_str());
    return 0;
  }
  MergeOptions mo;
  mo.figures = !args.has("--no-figures");
  mo.quiet = quiet;
  merge_results(spec, results, missing, out, mo);
  return 0;
}

}  // namespace egompc::app
