// A sweep: the closed loops of an experiment, declared once. A spec names base scenes, the
// solvers to compare and the parameters to vary (paths into the scene's JSON, crossed as a
// product; several paths in one axis vary together), and the tables and figures to make. Each
// run of the product has an index (its place in the product, scene outermost, then solver,
// then the axes in order) and a stable id made from its parameters, so a run keeps its id when
// the spec is reordered or grown.
//
//   {"name": "horizon", "scenes": ["../scenes/fig8.json"], "solvers": ["ego-paper", "mppi"],
//    "vary": [{"seed": {"from": 1, "to": 10}},
//             {"horizon.h": [2, 4], "horizon.delta": [0.5, 0.25]}],
//    "tables": [{"name": "by_h", "group_by": ["solver", "horizon.h"]}],
//    "figures": [{"name": "cost", "kind": "line", "x": "horizon.h", "y": "closed_loop_cost"}]}
//
// The README's "Sweeps" section documents every field and its bound.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/json_io.hpp"
#include "engine/mpc/scene.hpp"

namespace egompc::engine {

// Bounds (README, "Bounds"): a typo of 1e9 fails at once.
inline constexpr std::size_t kMaxSweepRuns = 250000;
inline constexpr std::size_t kMaxSweepScenes = 100;
inline constexpr std::size_t kMaxSweepAxes = 16;
inline constexpr std::size_t kMaxSweepAxisValues = 100000;
inline constexpr std::size_t kMaxSweepItems = 100;  // solvers, tables, figures, metrics

// One axis of the product: one or more scene paths and their values, position by position.
struct SweepAxis {
  std::vector<std::string> paths;          // "seed", "horizon.h", "solver.mppi.temperature", "zones.0.radius"
  std::vector<std::vector<Json>> values;   // values[p][i]: the value of paths[p] at position i
  std::size_t size() const { return values.empty() ? 0 : values.front().size(); }
};

// A table: runs grouped by `group_by` ("scene", "solver" or swept paths); per group the run
// count, failures, success rate, the median and 10-90 % of each metric, and the ratio of the
// closed-loop cost to the reference solver's run with the same parameters where the sweep has one.
struct SweepTable {
  std::string name;
  std::vector<std::string> group_by;
  std::vector<std::string> metrics;
  // Also the time per NMPC step pooled over every step of the group's runs: steps, mean, std,
  // median, 5 % and 95 % (Table 1 reports mean +- std).
  bool step_times = false;
};

// A figure drawn from the results. kind: "line" (median of y against x with a 10-90 % band, a
// line per series), "box" (y per series: box 25-75 %, whiskers 10-90 %, every run a dot),
// "success" (the share of runs that reached the goal per series, against x if given),
// "trajectories" (every flown path, coloured by series), "controls" (the applied controls over
// time of a panel's first run) or "step_time" (time per NMPC step per series, median with 5-95 %
// whiskers over every step of every run, against x if given). A panel per scene when the sweep
// has several. x, series, a table's group_by and `only` take "scene", "solver" or any scene path
// (swept, or fixed per scene such as "horizon.h" across scenes of different horizons).
struct SweepFigure {
  std::string name, kind, title;
  std::string x;                 // a swept path ("" for none where the kind allows)
  std::string y = "closed_loop_cost";  // a metric (line, box)
  std::string series = "solver";       // "scene", "solver" or a swept path
  // Only the runs whose key ("scene", "solver" or a swept path) takes one of the values:
  // {"solver": ["ego-paper", "mppi"]}. Empty: every run.
  Json only = Json::object();
  // Names for series values in the legend: {"fig2_200ms": "T = 5 x 200 ms"}.
  Json labels = Json::object();
};

struct SweepSpec {
  std::string name, title, description;
  std::vector<Json> scenes;            // each base scene in full (to_json of the loaded scene)
  std::vector<std::string> scene_names;
  std::vector<std::string> solvers;    // solver_names(); empty: each scene's own solver
  std::vector<SweepAxis> axes;
  std::string reference = "reference"; // the solver cost ratios are taken against, if swept
  bool traces = false;                 // also keep each run's trace.jsonl
  std::vector<SweepTable> tables;
  std::vector<SweepFigure> figures;

  std::size_t run_count() const;
  // Every swept path in axis order (the columns of the results).
  std::vector<std::string> swept_paths() const;
};

// The metrics a table or figure may name: the run summary's numbers.
const std::vector<std::string>& sweep_metrics();
// Strict, with field paths in errors; scene files are read relative to base_dir. Checks every
// override path against the scene's schema (the full JSON of each base scene) and the size of
// the product, but not whether each run's scene is valid: a run whose overrides make its scene
// invalid fails alone (sweep_scene) and the sweep goes on.
SweepSpec sweep_spec_from_json(const Json&, const std::string& base_dir);
SweepSpec load_sweep_spec(const std::string& filename);
// The normalized spec (scenes inlined): what a results folder records, and read back by
// sweep_spec_from_json. Its fingerprint tells two specs apart.
Json to_json(const SweepSpec&);
std::string sweep_fingerprint(const SweepSpec&);

struct SweepRun {
  std::size_t index = 0;
  std::string id;        // 16 hex digits of a hash of scene, solver and parameters
  std::string scene;     // the base scene's name
  std::string solver;    // "" when the spec names no solvers (the scene's own)
  Json params = Json::object();  // swept path -> value
};
SweepRun sweep_run(const SweepSpec&, std::size_t index);
// The run's scene: base, then its solver, then its overrides, validated. InputError naming the
// override that made it invalid.
Scene sweep_scene(const SweepSpec&, const SweepRun&);

// The runs of shard k of n (1 <= k <= n): the indices i with i mod n = k - 1.
std::vector<std::size_t> shard_indices(std::size_t runs, std::size_t k, std::size_t n);

// The value at a dotted path ("horizon.h", "zones.0.radius") of a JSON document; nullptr if absent.
const Json* json_at_path(const Json&, const std::string& path);

}  // namespace egompc::engine
