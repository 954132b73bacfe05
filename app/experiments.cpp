// The paper's experiments as the benchmarks run them (app/run_support.hpp): a scene of the
// checkout's folder, one closed loop, and Table 1 timed over a number of NMPC steps.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/cli.hpp"
#include "app/run_support.hpp"
#include "engine/io/statistics.hpp"
#include "engine/mpc/simulate.hpp"

namespace egompc::app {

using namespace egompc::engine;

Scene scene_from_folder(const std::string& dir, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(dir) / (name + ".json");
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    throw UsageError("--scenes", "no scene \"" + p.string() + "\" (run from the egompc checkout, or pass --scenes DIR)");
  return load_scene(p.string());
}

Trace run_once(Scene s, std::uint64_t seed) {
  s.seed = seed;
  Rng rng(seed);
  return simulate(s, rng);
}

Trace run_reference(Scene s) {
  s.solver.type = "reference";
  s.solver.warm_start = false;
  return run_once(s, 1);
}

const std::vector<PaperTable1Row>& paper_table1() {
  static const std::vector<PaperTable1Row> rows{{1, 500, 22, 16}, {2, 500, 49, 28},  {3, 335, 72, 34},  {3, 500, 97, 44},
                                                {4, 250, 166, 115}, {4, 500, 139, 53}, {5, 200, 92, 20}, {5, 500, 174, 39},
                                                {6, 500, 250, 56}, {7, 500, 393, 59}};
  return rows;
}

std::vector<Table1Row> compute_table1(const std::string& dir, int want, bool with_reference,
                                      const std::function<void(Scene&)>& adjust) {
  std::vector<Table1Row> rows;
  ProgressLine progress;
  for (const auto& p : paper_table1()) {
    Scene scene = scene_from_folder(dir, "table1_" + std::to_string(p.h) + "x" + std::to_string(p.delta_ms));
    if (adjust) adjust(scene);
    Table1Row row;
    row.h = p.h;
    row.delta_ms = p.delta_ms;
    row.paper_mean_ms = p.mean_ms;
    row.paper_std_ms = p.std_ms;
    std::vector<double> costs, ttg, closest;
    std::uint64_t seed = 0;
    while (static_cast<int>(row.step_ms.size()) < want) {
      const Trace t = run_once(scene, ++seed);
      for (const auto& st : t.steps)
        if (static_cast<int>(row.step_ms.size()) < want) {
          row.step_ms.push_back(st.step_ms);
          for (const auto& it : st.solve.iterations) row.ei_evaluations = std::max(row.ei_evaluations, it.ars_evaluations);
        }
      costs.push_back(t.summary.closed_loop_cost);
      if (t.summary.time_to_goal >= 0) ttg.push_back(t.summary.time_to_goal);
      closest.push_back(t.summary.closest_approach);
      progress.update("table 1: " + std::to_string(p.h) + " x " + std::to_string(p.delta_ms) + " ms, " +
                      std::to_string(row.step_ms.size()) + "/" + std::to_string(want) + " steps");
    }
    row.runs = static_cast<int>(seed);
    row.mean_ms = mean(row.step_ms);
    row.std_ms = stddev(row.step_ms);
    row.median_ms = median(row.step_ms);
    row.speedup = p.mean_ms / row.mean_ms;
    row.speedup_median = p.mean_ms / row.median_ms;
    row.cost_ratio = with_reference ? median(costs) / run_reference(scene).summary.closed_loop_cost : std::nan("");
    row.time_to_goal_median_s = ttg.empty() ? std::nan("") : median(ttg);
    row.reached = static_cast<int>(ttg.size());
    row.closest_approach_median_m = median(closest);
    rows.push_back(std::move(row));
  }
  progress.done();
  return rows;
}

Json to_json(const Table1Row& r) {
  return Json{{"h", r.h},
              {"delta_ms", r.delta_ms},
              {"steps", static_cast<int>(r.step_ms.size())},
              {"runs", r.runs},
              {"ei_evaluations", r.ei_evaluations},
              {"mean_ms", r.mean_ms},
              {"std_ms", r.std_ms},
              {"median_ms", r.median_ms},
              {"paper_mean_ms", r.paper_mean_ms},
              {"paper_std_ms", r.paper_std_ms},
              {"speedup", r.speedup},
              {"speedup_median", r.speedup_median},
              {"cost_ratio", std::isfinite(r.cost_ratio) ? Json(r.cost_ratio) : Json(nullptr)},
              {"time_to_goal_median_s", std::isfinite(r.time_to_goal_median_s) ? Json(r.time_to_goal_median_s) : Json(nullptr)},
              {"reached", r.reached},
              {"closest_approach_median_m", r.closest_approach_median_m}};
}

}  // namespace egompc::app
