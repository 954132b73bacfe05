// The machinery behind `egompc sweep` and `egompc figures`: a results folder claimed for one
// spec, a shard's runs run in threads (each run's record written whole, under a temporary name
// and a rename, so a run is finished or absent), records collected from one or more folders,
// and the merge into results.csv, results.jsonl, tables and figures.
//
// A folder: DIR/sweep.json (the normalized spec and its fingerprint), DIR/runs/ID.json (one
// line per run), DIR/runs/ID/trace.jsonl when the spec keeps traces, and after the merge
// DIR/results.csv, DIR/results.jsonl, DIR/tables/ and DIR/figures/. Shards may share DIR (a
// cluster's shared file system) or each have their own, merged afterwards.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/experiment/sweep.hpp"

namespace egompc::app {

// DIR/sweep.json written when absent, or rewritten when only the tables and figures changed;
// InputError (naming --out) when DIR holds another spec's runs.
void claim_sweep_folder(const engine::SweepSpec&, const std::filesystem::path& out);

struct SweepFolder {
  std::filesystem::path dir;
  engine::SweepSpec spec;
  std::string fingerprint;
};
// A results folder's spec, read back; InputError when DIR is not one.
SweepFolder read_sweep_folder(const std::string& dir);

struct SweepRunOptions {
  int jobs = 1;                       // threads, 1 to 256
  std::size_t shard = 1, shards = 1;  // run shard `shard` of `shards`
  bool quiet = false;                 // no progress line
  bool redo_other_versions = false;   // a record made by another version of egompc counts as missing
};
struct SweepRunReport {
  std::size_t in_shard = 0, ran = 0, failed = 0, skipped = 0;  // skipped: finished before
  double wall_s = 0.0;
};
// Runs the shard's runs that have no record in `out` (claimed first). A run whose scene is
// invalid, or whose solver refuses its input, is recorded as failed; any other error stops the
// sweep and is rethrown once the runs in flight have ended.
SweepRunReport run_sweep(const engine::SweepSpec&, const std::filesystem::path& out, const SweepRunOptions&);

// Every run's record found in the folders (the first folder that has it), in index order; the
// ids of runs without one go to `missing`. `whole`: the records as written; otherwise without
// the flown path, controls and step times where the spec's tables and figures do not read them
// (the merge of a large sweep then holds a few hundred bytes a run, not kilobytes).
std::vector<engine::Json> collect_sweep_results(const engine::SweepSpec&, const std::vector<std::filesystem::path>& folders,
                                                std::vector<std::string>* missing, bool whole = true);

struct MergeOptions {
  bool partial = false;  // merge with runs missing (else InputError)
  bool figures = true;   // draw the spec's figures (PNG, PDF, SVG), which needs OpenGL
  bool quiet = false;
};
struct MergeReport {
  std::size_t runs = 0, missing = 0, failed = 0;
};
// collect_sweep_results from the folders, then merge_results.
MergeReport merge_sweep(const engine::SweepSpec&, const std::vector<std::filesystem::path>& folders,
                        const std::filesystem::path& out, const MergeOptions&);
// The merge of records already collected (`missing`: the ids collect_sweep_results gave).
MergeReport merge_results(const engine::SweepSpec&, const std::vector<engine::Json>& results,
                          const std::vector<std::string>& missing, const std::filesystem::path& out, const MergeOptions&);

}  // namespace egompc::app
