// egompc tune: every solver at its best by one procedure (app/quality.hpp says which).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/quality.hpp"
#include "app/run_support.hpp"
#include "app/table.hpp"
#include "engine/io/error.hpp"
#include "engine/io/files.hpp"
#include "engine/io/statistics.hpp"

namespace egompc::app {

using engine::InputError;
using engine::Json;
using engine::Scene;

namespace {

struct Score {
  int reached = 0;
  double cost_median = 0;
};

Score score_candidate(const Scene& s, int first_seed, int seeds) {
  Score sc;
  std::vector<double> costs;
  for (int i = 0; i < seeds; ++i) {
    const engine::Trace t = run_once(s, static_cast<std::uint64_t>(first_seed + i));
    costs.push_back(t.summary.closed_loop_cost);
    sc.reached += t.summary.status == engine::RunStatus::GoalReached;
  }
  sc.cost_median = engine::median(costs);
  return sc;
}

// More runs reaching the goal first; then the lower median cost; equal: the earlier candidate.
bool better(const Score& a, const Score& b) {
  return a.reached != b.reached ? a.reached > b.reached : a.cost_median < b.cost_median;
}

std::string grids_text() {
  std::string s = "The tuning grids (every combination is a candidate, after the solver's defaults):\n";
  for (const auto& g : tuning_grids()) {
    s += "  " + g.group + " (" + std::to_string(tuning_candidates(g.group).size() - 1) + " combinations):";
    for (const auto& a : g.axes) {
      s += " " + a.key + " {";
      for (std::size_t i = 0; i < a.values.size(); ++i) s += (i ? ", " : "") + a.values[i].dump();
      s += "}";
    }
    s += "\n";
  }
  s += "  random, reference: nothing to tune (their budget is all there is)\n";
  return s;
}

}  // namespace

int tune_command(int argc, char** argv, int first) {
  Args args("egompc tune [flags]",
            "Tunes each solver's own options for the closed loop, by one procedure for every solver, EGO\n"
            "included: for each scene, solver, budget and warm start, every candidate of the solver's grid\n"
            "(its defaults first; --grids lists them) flies the closed loop on the tuning seeds, and the one\n"
            "that reaches the goal most often wins, ties broken by the lower median closed-loop cost, then by\n"
            "the grid's order. The same evaluation budget as 'bench quality --budgets'. --out writes the chosen\n"
            "options, which 'egompc bench quality --tuned FILE' uses on evaluation seeds disjoint from these.\n"
            "Deterministic: the same scenes, build and seeds give the same document.",
            {{"--only", "LIST", "comma-separated scene names (required)"},
             {"--scenes", "DIR", "folder of the scenes (default scenes)"},
             {"--solvers", "LIST", "comma-separated among " + engine::solver_names_text() + " (required)"},
             {"--budgets", "LIST", "multiples of EGO's budget B (default 1)"},
             {"--warm", "no|yes|both", "warm start (default yes)"},
             {"--seeds", "N", "tuning seeds per candidate (default 10)"},
             {"--first-seed", "S", "the first tuning seed (default 1001: seeds S to S + N - 1)"},
             {"--out", "FILE", "write the tuning document (JSON) to FILE"},
             {"--grids", "", "print the tuning grids and stop"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  if (args.has("--grids")) {
    std::fputs(grids_text().c_str(), stdout);
    return 0;
  }
  if (!args.has("--only")) throw UsageError("--only", "is required: the scenes to tune on");
  if (!args.has("--solvers")) throw UsageError("--solvers", "is required: the solvers to tune");
  const std::string dir = args.value("--scenes", "scenes");
  const std::vector<std::string> names = split_list(args.value("--only"));
  const std::vector<std::string> solvers = split_list(args.value("--solvers"));
  const std::vector<double> budgets = parse_number_list("--budgets", args.value("--budgets", "1"), 0.01, 100.0);
  const int seeds = static_cast<int>(args.integer("--seeds", 10, 1, 100000));
  const int first_seed = static_cast<int>(args.integer("--first-seed", 1001, 1, 1000000000));
  const std::string w = args.value("--warm", "yes");
  if (w != "no" && w != "yes" && w != "both") throw UsageError("--warm", "expected no, yes or both, got \"" + w + "\"");
  std::vector<bool> warms;
  if (w != "yes") warms.push_back(false);
  if (w != "no") warms.push_back(true);
  const std::string out = args.value("--out", "");
  if (!out.empty()) {
    const std::string folder = std::filesystem::path(out).parent_path().string();
    check_output_folder(folder.empty() ? "." : folder, "--out");
    engine::require_output_target(out);
  }
  std::vector<Scene> scenes;
  for (const auto& n : names) scenes.push_back(scene_from_folder(dir, n));
  for (const auto& solver : solvers) {
    Scene probe = scenes.front();
    apply_solver_flag(probe, solver);
  }
  Json entries = Json::array();
  Table table({"scene", "solver", "budget", "warm", "candidates", "reached", "cost_median", "default_reached",
               "default_cost_median", "options"});
  ProgressLine progress;
  for (const Scene& base : scenes)
    for (const auto& solver : solvers)
      for (const double k : budgets)
        for (const bool warm : warms) {
          Scene named = base;
          apply_solver_flag(named, solver);
          const std::vector<Json> candidates = tuning_candidates(named.solver.type);
          Score best, defaults;
          std::size_t chosen = 0;
          Json scores = Json::array();
          for (std::size_t c = 0; c < candidates.size(); ++c) {
            Scene s = named;
            apply_options_patch(s, candidates[c], "tuning candidate");
            scale_budget(s, k);
            s.solver.warm_start = warm;
            s.validate();
            progress.update("egompc tune: " + base.name + ", " + solver + " x" + engine::format_number(k) +
                            (warm ? " warm" : "") + ", candidate " + std::to_string(c + 1) + "/" +
                            std::to_string(candidates.size()));
            const Score sc = score_candidate(s, first_seed, seeds);
            scores.push_back(Json::array({sc.reached, sc.cost_median}));
            if (c == 0) defaults = best = sc;
            else if (better(sc, best)) {
              best = sc;
              chosen = c;
            }
          }
          entries.push_back(Json{{"scene", base.name},
                                 {"solver", solver},
                                 {"budget_factor", k},
                                 {"warm_start", warm},
                                 {"options", candidates[chosen]},
                                 {"candidates", candidates.size()},
                                 {"reached", best.reached},
                                 {"cost_median", best.cost_median},
                                 {"default_reached", defaults.reached},
                                 {"default_cost_median", defaults.cost_median},
                                 {"scores", std::move(scores)}});
          table.add({base.name, solver, engine::format_number(k), warm ? "yes" : "no", std::to_string(candidates.size()),
                     std::to_string(best.reached) + "/" + std::to_string(seeds), fixed(best.cost_median, 2),
                     std::to_string(defaults.reached) + "/" + std::to_string(seeds), fixed(defaults.cost_median, 2),
                     candidates[chosen].empty() ? "(defaults)" : candidates[chosen].dump()});
        }
  progress.done();
  // Pooled over the scenes: the candidate that does best on all of them together (most runs
  // reaching the goal, then the least sum of log median costs: each scene weighs the same).
  // This is how the baselines' defaults were chosen (the README's "Fair baselines").
  Json pooled = Json::array();
  std::string pooled_text;
  if (scenes.size() > 1)
    for (const auto& solver : solvers)
      for (const double k : budgets)
        for (const bool warm : warms) {
          std::vector<int> reached;
          std::vector<double> log_cost;
          for (const auto& e : entries) {
            if (e["solver"] != solver || e["budget_factor"].get<double>() != k || e["warm_start"].get<bool>() != warm) continue;
            const Json& sc = e["scores"];
            reached.resize(sc.size(), 0);
            log_cost.resize(sc.size(), 0.0);
            for (std::size_t c = 0; c < sc.size(); ++c) {
              reached[c] += sc[c][0].get<int>();
              log_cost[c] += std::log(std::max(sc[c][1].get<double>(), 1e-300));
            }
          }
          if (reached.size() < 2) continue;
          std::size_t b = 0;
          for (std::size_t c = 1; c < reached.size(); ++c)
            if (reached[c] > reached[b] || (reached[c] == reached[b] && log_cost[c] < log_cost[b])) b = c;
          Scene named = scenes.front();
          apply_solver_flag(named, solver);
          const Json options = tuning_candidates(named.solver.type)[b];
          pooled.push_back(Json{{"solver", solver}, {"budget_factor", k}, {"warm_start", warm}, {"options", options},
                                {"reached", reached[b]}, {"default_reached", reached[0]}, {"runs", seeds * static_cast<int>(scenes.size())}});
          pooled_text += "  " + solver + " x" + engine::format_number(k) + (warm ? " warm" : "") + ": " +
                         (options.empty() ? "(defaults)" : options.dump()) + ", " + std::to_string(reached[b]) + " of " +
                         std::to_string(seeds * static_cast<int>(scenes.size())) + " runs (defaults " + std::to_string(reached[0]) + ")\n";
        }
  const Json doc{{"format", "egompc tuning 1"},
                 {"software", engine::version_string()},
                 {"procedure", "each candidate flies the closed loop on every tuning seed; most runs reaching the goal wins, "
                               "then the lower median closed-loop cost, then the earlier candidate (the defaults first)"},
                 {"scores", "each entry's scores: [reached, median cost] of every candidate, in tuning_candidates' order"},
                 {"first_seed", first_seed},
                 {"seeds", seeds},
                 {"entries", entries},
                 {"pooled", pooled}};
  table.print(stdout);
  std::printf("\nreached: tuning runs (seeds %d to %d) that reached the goal without entering a zone; cost_median: their\n"
              "median closed-loop cost; default_*: the same with the solver's defaults.\n",
              first_seed, first_seed + seeds - 1);
  if (!pooled_text.empty()) std::printf("\npooled over the scenes (the best candidate on all of them together):\n%s", pooled_text.c_str());
  if (!out.empty()) {
    engine::write_file_atomically(out, doc.dump(2) + "\n");
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace egompc::app
