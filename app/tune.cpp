// egompc tune: every solver at its best by one procedure (app/quality.hpp says which).
#include <algorithm>
#include <tuple>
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

// Pooled over the scenes: per solver, budget and warm start, the candidate that does best on
// all of them together (most runs reaching the goal, then the least sum of log median costs:
// each scene weighs the same). This is how the baselines' defaults were chosen (README).
Json pool_entries(const Json& entries, int seeds, std::string& text) {
  Json pooled = Json::array();
  std::vector<std::tuple<std::string, double, bool>> keys;
  for (const auto& e : entries) {
    const auto key = std::make_tuple(e["solver"].get<std::string>(), e["budget_factor"].get<double>(), e["warm_start"].get<bool>());
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  for (const auto& [solver, k, warm] : keys) {
    std::vector<int> reached;
    std::vector<double> log_cost;
    Scene probe;
    apply_solver_flag(probe, solver);
    const std::vector<Json> options_of = tuning_candidates(probe.solver.type);
    int scenes = 0;
    for (const auto& e : entries) {
      if (e["solver"] != solver || e["budget_factor"].get<double>() != k || e["warm_start"].get<bool>() != warm) continue;
      const Json& sc = e["scores"];
      if (!reached.empty() && sc.size() != reached.size())
        throw InputError("tuning entries", "differ in their number of candidates for " + solver + " (tuned by different builds?)");
      reached.resize(sc.size(), 0);
      log_cost.resize(sc.size(), 0.0);
      for (std::size_t c = 0; c < sc.size(); ++c) {
        reached[c] += sc[c][0].get<int>();
        log_cost[c] += std::log(std::max(sc[c][1].get<double>(), 1e-300));
      }
      ++scenes;
    }
    if (scenes < 2 || reached.size() < 2) continue;
    std::size_t b = 0;
    for (std::size_t c = 1; c < reached.size(); ++c)
      if (reached[c] > reached[b] || (reached[c] == reached[b] && log_cost[c] < log_cost[b])) b = c;
    const Json options = b < options_of.size() ? options_of[b] : Json(nullptr);
    pooled.push_back(Json{{"solver", solver}, {"budget_factor", k}, {"warm_start", warm}, {"options", options},
                          {"reached", reached[b]}, {"default_reached", reached[0]}, {"runs", seeds * scenes}});
    text += "  " + solver + " x" + engine::format_number(k) + (warm ? " warm" : "") + ": " +
            (options.is_object() && options.empty() ? "(defaults)" : options.dump()) + ", " + std::to_string(reached[b]) +
            " of " + std::to_string(seeds * scenes) + " runs (defaults " + std::to_string(reached[0]) + ")\n";
  }
  return pooled;
}

// The document as text: the top level's keys a line each, and each array's elements a line each
// (a diff of two tunings then shows which entries changed).
std::string document_text(const Json& doc) {
  std::string out = "{\n";
  std::size_t i = 0;
  for (const auto& [k, v] : doc.items()) {
    out += "  " + Json(k).dump() + ": ";
    if (v.is_array() && !v.empty()) {
      out += "[\n";
      for (std::size_t j = 0; j < v.size(); ++j) out += "    " + v[j].dump() + (j + 1 < v.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += v.dump();
    }
    out += ++i < doc.size() ? ",\n" : "\n";
  }
  return out + "}\n";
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
             {"--merge", "FILES", "join the entries of tuning documents made apart (same seeds) into --out, and pool them again"},
             {"--summary", "FILE", "print a tuning document's choices as Markdown (per solver and budget: pooled choice, runs reached)"},
             {"--grids", "", "print the tuning grids and stop"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  if (args.has("--grids")) {
    std::fputs(grids_text().c_str(), stdout);
    return 0;
  }
  if (args.has("--summary")) {
    const Json t = read_tuning_document(args.value("--summary"));
    std::printf("Tuning seeds %d to %d; pooled over the scenes tuned: the candidate with the most runs reaching the goal on all of them "
                "(then the least sum of log median costs), beside the defaults.\n\n"
                "| solver | budget | pooled choice | reached | defaults reached |\n|---|---|---|---|---|\n",
                t.value("first_seed", 0), t.value("first_seed", 0) + t.value("seeds", 0) - 1);
    for (const auto& p : t.value("pooled", Json::array())) {
      const Json& o = p.value("options", Json());
      std::string text = o.is_object() && o.empty() ? "(defaults)" : "";
      if (text.empty())
        for (const auto& [k, v] : o.items()) text += (text.empty() ? "" : ", ") + k + " " + v.dump();
      std::printf("| `%s` | %s | %s | %d of %d | %d |\n", p.value("solver", std::string()).c_str(),
                  budget_label(p.value("budget_factor", 0.0)).c_str(), text.c_str(), p.value("reached", 0), p.value("runs", 0),
                  p.value("default_reached", 0));
    }
    return 0;
  }
  if (args.has("--merge")) {
    if (!args.has("--out")) throw UsageError("--out", "is required with --merge: the document to write");
    for (const char* f : {"--only", "--solvers", "--budgets", "--warm", "--seeds", "--first-seed", "--scenes"})
      if (args.has(f)) throw UsageError(f, "is for tuning; --merge joins documents already made");
    Json doc = join_tuning_documents(args.value("--merge"));
    std::string text;
    doc["pooled"] = pool_entries(doc["entries"], doc.value("seeds", 0), text);
    const std::string out = args.value("--out");
    engine::require_output_target(out);
    engine::write_file_atomically(out, document_text(doc));
    std::printf("%zu entries%s%s\nwrote %s\n", doc["entries"].size(), text.empty() ? "" : "; pooled over the scenes:\n",
                text.c_str(), out.c_str());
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
  const std::vector<bool> warms = warm_list(args, "yes");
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
  std::string pooled_text;
  const Json pooled = pool_entries(entries, seeds, pooled_text);
  Json doc{{"format", "egompc tuning 1"},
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
    engine::write_file_atomically(out, document_text(doc));
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace egompc::app
