#include "app/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/crossover.hpp"
#include "app/run_support.hpp"
#include "app/table.hpp"
#include "engine/io/error.hpp"
#include "engine/io/files.hpp"
#include "engine/io/statistics.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/mpc/yardstick.hpp"

namespace egompc::app {

using engine::InputError;
using engine::Json;
using engine::RunStatus;
using engine::Scene;
using engine::Trace;

// ---------------------------------------------------------------- budgets and tuning grids

void scale_budget(Scene& s, double k) {
  const int d = s.decision_dim();
  engine::EgoOptions& e = s.solver.ego;
  const int n0 = e.initial_points_for(d), polish = e.polish_evaluations, B = e.evaluations_for(d);
  const int target = std::max(3, static_cast<int>(std::lround(k * B)));
  const auto share = [&](int part) { return static_cast<int>(std::lround(static_cast<double>(target) * part / B)); };
  const int polish_new = std::min(share(polish), target - 3);
  const int n0_new = std::clamp(share(n0), 2, target - polish_new - 1);
  e.initial_points = n0_new;
  e.polish_evaluations = polish_new;
  e.iterations = target - n0_new - polish_new;
  e.exploit_last = std::min(e.exploit_last, e.iterations);
  s.solver.mppi.evaluations = s.solver.cem.evaluations = s.solver.gradient.evaluations = s.solver.subplex.evaluations =
      target;
}

const std::vector<TuningGrid>& tuning_grids() {
  static const std::vector<TuningGrid> grids{
      {"mppi",
       {{"noise", {0.5, 1.0, 1.5, 2.0}},
        {"temperature", {0.03, 0.1, 0.3, 1.0}},
        {"spread", {"median", "mean"}},
        {"nominal_sample", {true, false}},
        {"rounds", {1, 3}}}},
      {"cem", {{"initial_std", {0.25, 0.5, 1.0}}, {"elite_fraction", {0.1, 0.2, 0.3}}, {"rounds", {2, 4, 8}}}},
      {"gradient", {{"step", {1e-4, 1e-3, 0.01, 0.025, 0.05}}, {"algorithm", {"slsqp", "lbfgs"}}}},
      {"subplex", {{"starts", {1, 2, 4, 8}}}},
      {"ego", {{"exploit_last", {0, 2}}, {"trust_region", {0.0, 0.5}}}},
  };
  return grids;
}

std::vector<Json> tuning_candidates(const std::string& group) {
  std::vector<Json> out{Json::object()};
  const auto g = std::find_if(tuning_grids().begin(), tuning_grids().end(), [&](const TuningGrid& t) { return t.group == group; });
  if (g == tuning_grids().end()) return out;
  std::vector<Json> product{Json::object()};
  for (const auto& axis : g->axes) {
    std::vector<Json> next;
    for (const auto& partial : product)
      for (const auto& v : axis.values) {
        Json c = partial;
        c[axis.key] = v;
        next.push_back(std::move(c));
      }
    product = std::move(next);
  }
  out.insert(out.end(), product.begin(), product.end());
  return out;
}

void apply_options_patch(Scene& s, const Json& patch, const std::string& path) {
  if (!patch.is_object()) throw InputError(path, "expected an object of solver options, got " + engine::describe_json(patch));
  if (patch.empty()) return;
  Json j = engine::to_json(s);
  Json& group = j["solver"][s.solver.type];
  if (!group.is_object()) throw InputError(path, "solver \"" + s.solver.type + "\" has no options to set");
  for (const auto& [k, v] : patch.items()) {
    if (!group.contains(k))
      throw InputError(path + "." + k, "is not an option of solver." + s.solver.type + " (see 'egompc options')");
    group[k] = v;
  }
  try {
    s = engine::scene_from_json(j);
  } catch (const InputError& e) {
    throw InputError(path + " (" + e.path() + ")", e.message());
  }
}

const Json* find_tuned(const Json& tuning, const std::string& scene, const std::string& solver, double k, bool warm) {
  for (const auto& e : tuning.at("entries"))
    if (e.at("scene") == scene && e.at("solver") == solver && e.at("budget_factor").get<double>() == k &&
        e.at("warm_start").get<bool>() == warm)
      return &e.at("options");
  return nullptr;
}

std::string budget_label(double k) {
  if (k == 1) return "B";
  if (k < 1 && std::abs(1 / k - std::round(1 / k)) < 1e-9) return "B/" + engine::format_number(std::round(1 / k));
  return engine::format_number(k) + " B";
}

// ---------------------------------------------------------------- intervals

std::pair<double, double> wilson_interval(int k, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + z2 / 2) / (1 + z2), half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n)) / (1 + z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::pair<double, double> median_interval(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN};
  std::sort(v.begin(), v.end());
  const int n = static_cast<int>(v.size());
  // P(Bin(n, 1/2) <= i), summed in logs; j is the largest rank with 2 P(B <= j - 1) <= 0.05.
  int j = 1;
  double cdf = 0.0;
  for (int i = 0; i < n; ++i) {
    cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
    if (2.0 * cdf > 0.05) break;
    j = i + 2;
  }
  j = std::min(j, (n + 1) / 2);
  return {v[static_cast<std::size_t>(j - 1)], v[static_cast<std::size_t>(n - j)]};
}

// ---------------------------------------------------------------- bench quality

namespace {

struct RunRecord {
  double cost = 0, time_to_goal = 0, closest = 0;
  bool reached = false;
};

}  // namespace

std::vector<bool> warm_list(const Args& args, const std::string& fallback) {
  const std::string w = args.value("--warm", fallback);
  if (w != "no" && w != "yes" && w != "both") throw UsageError("--warm", "expected no, yes or both, got \"" + w + "\"");
  std::vector<bool> out;
  if (w != "yes") out.push_back(false);
  if (w != "no") out.push_back(true);
  return out;
}

Json read_tuning_document(const std::string& file) {
  const Json t = engine::read_json_file(file);
  if (!t.is_object() || !t.contains("format") || t["format"] != "egompc tuning 1" || !t.contains("entries") || !t["entries"].is_array())
    throw InputError(file, "expected what 'egompc tune --out' writes (\"format\": \"egompc tuning 1\", \"entries\": [...])");
  for (const char* k : {"first_seed", "seeds"})
    if (!t.contains(k) || !t[k].is_number_integer() || t[k].get<long long>() < 1)
      throw InputError(file + ": " + k, "expected a positive integer");
  for (std::size_t i = 0; i < t["entries"].size(); ++i) {
    const Json& e = t["entries"][i];
    const std::string path = file + ": entries[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("scene") || !e["scene"].is_string() || !e.contains("solver") || !e["solver"].is_string() ||
        !e.contains("budget_factor") || !e["budget_factor"].is_number() || !e.contains("warm_start") ||
        !e["warm_start"].is_boolean() || !e.contains("options") || !e["options"].is_object())
      throw InputError(path, "expected {scene, solver, budget_factor, warm_start, options, scores, ...}");
    if (!e.contains("scores") || !e["scores"].is_array() || e["scores"].empty())
      throw InputError(path + ".scores", "expected [[reached, median cost], ...], a pair for each candidate");
    for (const auto& sc : e["scores"])
      if (!sc.is_array() || sc.size() != 2 || !sc[0].is_number_integer() || !sc[1].is_number())
        throw InputError(path + ".scores", "expected [[reached, median cost], ...], got an element " + engine::describe_json(sc));
  }
  if (t.contains("pooled")) {
    if (!t["pooled"].is_array()) throw InputError(file + ": pooled", "expected an array");
    for (std::size_t i = 0; i < t["pooled"].size(); ++i) {
      const Json& p = t["pooled"][i];
      const auto integer = [&](const char* k) { return p.contains(k) && p[k].is_number_integer(); };
      if (!p.is_object() || !p.contains("solver") || !p["solver"].is_string() || !p.contains("budget_factor") ||
          !p["budget_factor"].is_number() || !p.contains("options") || !(p["options"].is_object() || p["options"].is_null()) ||
          !integer("reached") || !integer("default_reached") || !integer("runs"))
        throw InputError(file + ": pooled[" + std::to_string(i) + "]",
                         "expected {solver, budget_factor, warm_start, options, reached, default_reached, runs}");
    }
  }
  return t;
}

Json join_tuning_documents(const std::string& list) {
  Json all;
  for (const auto& file : split_list(list)) {
    const Json t = read_tuning_document(file);
    if (all.is_null()) {
      all = t;
      continue;
    }
    for (const char* k : {"first_seed", "seeds"})
      if (all[k] != t[k])
        throw InputError(file + ": " + k, "is " + t[k].dump() + ", the first document's " + all[k].dump() + "; tune on one seed range");
    for (const auto& e : t["entries"]) all["entries"].push_back(e);
  }
  if (all.is_null()) throw InputError("tuning documents", "none given");
  all.erase("pooled");  // pooled over the first document's scenes only: the caller pools again if it needs to
  return all;
}

namespace {

// Runs bench quality's closed loops; a row per scene, solver, budget, warm start and evaluation cost.
// `yardsticks` receives each scene's yardstick: its cost, where it was polished from and its controls.
Json run_quality(const Args& args, Json& yardsticks) {
  const int seeds = static_cast<int>(args.integer("--seeds", 20, 1, 100000));
  const int first_seed = static_cast<int>(args.integer("--first-seed", 1, 1, 1000000000));
  const std::string dir = args.value("--scenes", "scenes");
  const std::vector<std::string> names =
      args.has("--only") ? split_list(args.value("--only"))
                         : std::vector<std::string>{"fig2_200ms", "fig2_250ms", "fig2_335ms", "fig2_500ms"};
  const std::vector<std::string> solvers = split_list(args.value("--solvers", "ego-paper,ego-ml,random"));
  const std::vector<double> budgets = parse_number_list("--budgets", args.value("--budgets", "1"), 0.01, 100.0);
  const std::vector<double> eval_ms_flag =
      args.has("--evaluation-ms") ? parse_number_list("--evaluation-ms", args.value("--evaluation-ms"), 0.0, 60000.0)
                                  : std::vector<double>{};
  const int long_horizon = static_cast<int>(args.integer("--yardstick-horizon", 2, 1, 5));
  engine::YardstickOptions yo;
  yo.evaluations = static_cast<int>(args.integer("--yardstick-evaluations", yo.evaluations, 0, 10000000));
  const std::vector<bool> warms = warm_list(args, "both");
  const Json tuning = args.has("--tuned") ? join_tuning_documents(args.value("--tuned")) : Json();
  if (!tuning.is_null()) {
    const long long t0 = tuning["first_seed"].get<long long>(), t1 = t0 + tuning["seeds"].get<long long>() - 1;
    if (first_seed <= t1 && t0 <= first_seed + seeds - 1)
      throw UsageError("--first-seed", "the evaluation seeds " + std::to_string(first_seed) + "-" +
                                           std::to_string(first_seed + seeds - 1) + " overlap the tuning seeds " +
                                           std::to_string(t0) + "-" + std::to_string(t1) + " of --tuned");
  }
  std::vector<Scene> scenes;
  for (const auto& n : names) scenes.push_back(scene_from_folder(dir, n));
  // Every name and every tuned entry checked before anything runs.
  for (const auto& solver : solvers) {
    Scene probe = scenes.front();
    apply_solver_flag(probe, solver);
    if (tuning.is_null() || tuning_candidates(probe.solver.type).size() == 1) continue;
    for (const auto& base : scenes)
      for (const double k : budgets)
        for (const bool warm : warms)
          if (!find_tuned(tuning, base.name, solver, k, warm))
            throw InputError("--tuned", "has no entry for scene " + base.name + ", solver " + solver + ", budget " +
                                            engine::format_number(k) + ", warm start " + (warm ? "yes" : "no") +
                                            "; make one with 'egompc tune --only " + base.name + " --solvers " + solver +
                                            " --budgets " + engine::format_number(k) + " --warm " + (warm ? "yes" : "no") + "'");
  }
  Json rows = Json::array();
  ProgressLine progress;
  for (const Scene& base : scenes) {
    const engine::Problem problem = engine::make_problem(base);
    // The per-step reference MPC, a longer-horizon one, and then every run of the study: the
    // yardstick's starts.
    std::vector<engine::YardstickStart> starts;
    progress.update("egompc bench quality: " + base.name + ", the reference MPC");
    const Trace ref_trace = run_reference(base);
    const double ref = ref_trace.summary.closed_loop_cost;
    starts.push_back({"reference", engine::applied_controls(ref_trace)});
    // The longer horizon within what a problem may have (m h <= kMaxDecisionDim): h x F, or less.
    const int m = base.controls.dim();
    const int h_long = std::min(base.horizon.h * long_horizon, engine::kMaxDecisionDim / std::max(1, m));
    if (long_horizon > 1 && h_long > base.horizon.h) {
      Scene longer = base;
      longer.horizon.h = h_long;
      progress.update("egompc bench quality: " + base.name + ", the reference MPC at h = " + std::to_string(h_long));
      const std::string label = h_long == base.horizon.h * long_horizon ? "reference at h x " + std::to_string(long_horizon)
                                                                        : "reference at h = " + std::to_string(h_long);
      starts.push_back({label, engine::applied_controls(run_reference(longer))});
    }
    const std::vector<double> eval_ms = eval_ms_flag.empty() ? std::vector<double>{base.evaluation_ms} : eval_ms_flag;
    struct Cell {
      Json head;
      std::vector<RunRecord> runs;
      std::vector<double> overhead, evals;
      std::vector<std::vector<double>> modelled;
    };
    std::vector<Cell> cells;
    for (const std::string& solver : solvers) {
      for (const double k : budgets) {
        for (const bool warm : warms) {
          Scene s = base;
          apply_solver_flag(s, solver);
          const Json* tuned = tuning.is_null() ? nullptr : find_tuned(tuning, base.name, solver, k, warm);
          if (tuned) apply_options_patch(s, *tuned, "--tuned (" + base.name + ", " + solver + ")");
          scale_budget(s, k);
          s.solver.warm_start = warm;
          s.validate();
          Cell c;
          c.modelled.resize(eval_ms.size());
          c.head = Json{{"scene", base.name},
                        {"d", base.decision_dim()},
                        {"solver", solver},
                        {"warm_start", warm},
                        {"budget_factor", k},
                        {"budget", s.make_solver()->evaluations_for(s.decision_dim())},
                        {"options", tuned ? *tuned : Json(nullptr)}};
          for (int i = 0; i < seeds; ++i) {
            const int seed = first_seed + i;
            const Trace t = run_once(s, static_cast<std::uint64_t>(seed));
            RunRecord r;
            r.cost = t.summary.closed_loop_cost;
            r.closest = t.summary.closest_approach;
            r.reached = t.summary.status == RunStatus::GoalReached;
            r.time_to_goal = t.summary.time_to_goal;
            c.runs.push_back(r);
            if (r.reached)
              starts.push_back({solver + " x" + engine::format_number(k) + (warm ? " warm" : "") + ", seed " + std::to_string(seed),
                                engine::applied_controls(t)});
            for (const auto& st : t.steps) {
              c.overhead.push_back(st.step_ms);
              c.evals.push_back(st.solve.evaluations);
              for (std::size_t e = 0; e < eval_ms.size(); ++e)
                c.modelled[e].push_back(st.step_ms + st.solve.evaluations * eval_ms[e]);
            }
            progress.update("egompc bench quality: " + base.name + ", " + solver + " x" + engine::format_number(k) +
                            (warm ? " warm" : "") + ", seed " + std::to_string(i + 1) + "/" + std::to_string(seeds));
          }
          cells.push_back(std::move(c));
        }
      }
    }
    progress.update("egompc bench quality: " + base.name + ", the yardstick from " + std::to_string(starts.size()) + " runs");
    // No run reached the goal (a scene cut short, say): the ratios are then to the reference's cost.
    engine::Yardstick y;
    try {
      y = engine::compute_yardstick(problem, starts, yo);
    } catch (const InputError& e) {  // none of the starts reaches the goal
      if (e.path() != "yardstick") throw;
      y = engine::Yardstick{};
    }
    if (y.from.empty()) {
      y.cost = ref;
      y.from = "none: no run reached the goal, so the ratios are to the reference MPC's cost";
    }
    Json controls = Json::array();
    for (Eigen::Index t = 0; t < y.controls.rows(); ++t) controls.push_back(engine::vector_to_json(y.controls.row(t).transpose()));
    yardsticks.push_back(Json{{"scene", base.name},
                              {"cost", y.cost},
                              {"from", y.from},
                              {"start_cost", y.start_cost},
                              {"best_start_cost", y.best_start_cost},
                              {"starts", starts.size()},
                              {"evaluations", y.evaluations},
                              {"steps", y.run.steps},
                              {"controls", std::move(controls)}});
    for (const Cell& c : cells) {
      std::vector<double> ratio, ratio_ref, ttg, closest;
      double ratio_min_reached = std::numeric_limits<double>::infinity();
      int success = 0;
      for (const auto& r : c.runs) {
        ratio.push_back(r.cost / y.cost);
        ratio_ref.push_back(r.cost / ref);
        closest.push_back(r.closest);
        if (r.reached) {
          ++success;
          ttg.push_back(r.time_to_goal);
          ratio_min_reached = std::min(ratio_min_reached, ratio.back());
        }
      }
      const auto [s_lo, s_hi] = wilson_interval(success, seeds);
      const auto [m_lo, m_hi] = median_interval(ratio);
      for (std::size_t e = 0; e < eval_ms.size(); ++e) {
        Json row = c.head;
        row["evaluation_ms"] = eval_ms[e];
        row["seeds"] = seeds;
        row["first_seed"] = first_seed;
        row["success_rate"] = static_cast<double>(success) / seeds;
        row["success_ci95"] = Json::array({s_lo, s_hi});
        row["reached"] = success;
        row["cost_ratio_median"] = engine::median(ratio);
        row["cost_ratio_median_ci95"] = Json::array({m_lo, m_hi});
        row["cost_ratio_p90"] = engine::quantile(ratio, 0.9);
        // Over the runs that reached the goal (>= 1: the yardstick bounds each); a run that failed
        // stopped early, and its cost is no flight to the goal.
        row["cost_ratio_min"] = success > 0 ? Json(ratio_min_reached) : Json(nullptr);
        row["cost_ratio_reference_median"] = engine::median(ratio_ref);
        row["yardstick_cost"] = y.cost;
        row["yardstick_from"] = y.from;
        row["reference_cost"] = ref;
        row["time_to_goal_median_s"] = ttg.empty() ? Json(nullptr) : Json(engine::median(ttg));
        row["closest_approach_median_m"] = engine::median(closest);
        row["evaluations_per_step_median"] = engine::median(c.evals);
        row["overhead_ms_median"] = engine::median(c.overhead);
        row["step_ms_median"] = engine::median(c.modelled[e]);
        row["step_ms_p90"] = engine::quantile(c.modelled[e], 0.9);
        rows.push_back(std::move(row));
      }
    }
  }
  progress.done();
  return rows;
}

// bench quality's rows as a table (the run's own, or read back by --from).
Table quality_table(const Json& rows) {
  Table table({"scene", "d", "solver", "warm", "budget", "eval_ms", "success", "cost_ratio_median", "ci95", "cost_ratio_p90",
               "ratio_to_ref", "evals_step", "step_ms_median"});
  for (const auto& r : rows) {
    std::string ci = "-", ref = "-";
    if (r.contains("cost_ratio_median_ci95") && r["cost_ratio_median_ci95"].is_array() && r["cost_ratio_median_ci95"].size() == 2)
      ci = "[" + fixed(r["cost_ratio_median_ci95"][0].get<double>(), 4) + ", " + fixed(r["cost_ratio_median_ci95"][1].get<double>(), 4) + "]";
    if (r.contains("cost_ratio_reference_median")) ref = fixed(r.value("cost_ratio_reference_median", 0.0), 5);
    table.add({r.value("scene", std::string()), std::to_string(r.value("d", 0)), r.value("solver", std::string()),
               r.value("warm_start", false) ? "yes" : "no", engine::format_number(r.value("budget_factor", 0.0)),
               engine::format_number(r.value("evaluation_ms", 0.0)),
               std::to_string(r.value("reached", 0)) + "/" + std::to_string(r.value("seeds", 0)),
               fixed(r.value("cost_ratio_median", 0.0), 5), ci, fixed(r.value("cost_ratio_p90", 0.0), 5), ref,
               fixed(r.value("evaluations_per_step_median", 0.0), 0), fixed(r.value("step_ms_median", 0.0), 3)});
  }
  return table;
}


// The rows as Markdown, for the docs: per scene a table of solvers by budget, each cell "reached
// of seeds [95 % interval]; median cost ratio to the yardstick [95 % interval]", then the
// fastest solver by the cost of an evaluation. Only the first evaluation cost's rows are read
// (success and cost do not depend on it); --warm yes and no rows are labelled.
std::string quality_markdown(const Json& rows, const std::vector<SceneCrossover>& crossover,
                             const std::vector<SceneCrossover>& against_reference, const QualityTarget& target) {
  std::vector<std::string> scenes;
  for (const auto& r : rows)
    if (std::find(scenes.begin(), scenes.end(), r.value("scene", std::string())) == scenes.end()) scenes.push_back(r["scene"]);
  std::string out;
  auto num = [](double v, int digits) { return fixed(v, digits); };
  for (const auto& scene : scenes) {
    std::vector<double> budgets;
    std::vector<std::string> labels;
    std::map<std::string, std::map<double, const Json*>> cells;
    const Json* any = nullptr;
    std::set<bool> warms;
    for (const auto& r : rows)
      if (r.value("scene", std::string()) == scene) warms.insert(r.value("warm_start", false));
    for (const auto& r : rows) {
      if (r.value("scene", std::string()) != scene) continue;
      any = &r;
      const double k = r.value("budget_factor", 0.0);
      std::string label = r.value("solver", std::string());
      if (warms.size() > 1) label += r.value("warm_start", false) ? " (warm)" : " (cold)";
      if (std::find(budgets.begin(), budgets.end(), k) == budgets.end()) budgets.push_back(k);
      if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
      if (!cells[label].count(k)) cells[label][k] = &r;
    }
    std::sort(budgets.begin(), budgets.end());
    out += "**`" + scene + "`** (d = " + std::to_string(any->value("d", 0)) + ", " + std::to_string(any->value("seeds", 0)) +
           " seeds from " + std::to_string(any->value("first_seed", 1)) + "; yardstick " +
           num(any->value("yardstick_cost", 0.0), 1) + ", polished from " + any->value("yardstick_from", std::string("?")) +
           "; the per-step reference MPC's cost is " + num(any->value("reference_cost", 0.0) / any->value("yardstick_cost", 1.0), 4) +
           " x the yardstick)\n\n| solver |";
    for (double k : budgets) out += " " + budget_label(k) + " |";
    out += "\n|---|";
    for (std::size_t i = 0; i < budgets.size(); ++i) out += "---|";
    out += "\n";
    for (const auto& label : labels) {
      out += "| `" + label + "` |";
      for (double k : budgets) {
        const auto it = cells[label].find(k);
        if (it == cells[label].end()) {
          out += " |";
          continue;
        }
        const Json& r = *it->second;
        const auto ci = r.value("cost_ratio_median_ci95", Json::array());
        out += " " + std::to_string(r.value("reached", 0)) + "; " + num(r.value("cost_ratio_median", 0.0), 3);
        if (ci.is_array() && ci.size() == 2) out += " [" + num(ci[0].get<double>(), 3) + ", " + num(ci[1].get<double>(), 3) + "]";
        out += " |";
      }
      out += "\n";
    }
    out += "\n";
    for (const auto* list : {&crossover, &against_reference}) {
      const auto sc = std::find_if(list->begin(), list->end(), [&](const SceneCrossover& c) { return c.scene == scene; });
      if (sc == list->end()) continue;
      std::string line = describe_crossover({*sc}, target);
      line = line.substr(line.find('\n') + 1);  // the per-scene line only
      while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
      line = line.substr(line.find_first_not_of(' '));
      line = line.substr(line.find(": ") + 2);
      out += std::string(list == &crossover ? "- Fastest to the target against the yardstick: "
                                            : "- Fastest to the target against the per-step reference: ") + line + ".\n";
    }
    out += "\n";
  }
  // Who is ever the fastest, over all scenes: the summary the docs' prose rests on.
  for (const auto* list : {&crossover, &against_reference}) {
    std::map<std::string, int> fastest;
    std::vector<std::string> order;
    int none = 0;
    for (const auto& sc : *list) {
      if (sc.fastest.empty()) ++none;
      std::set<std::string> here;
      for (const auto& f : sc.fastest) here.insert(f.solver);
      for (const auto& n : here) {
        if (!fastest.count(n)) order.push_back(n);
        ++fastest[n];
      }
    }
    out += std::string(list == &crossover ? "Against the yardstick" : "Against the per-step reference") + ", of " +
           std::to_string(list->size()) + " scenes:";
    for (const auto& n : order) out += " `" + n + "` is the fastest at some evaluation cost on " + std::to_string(fastest[n]) + ";";
    out += " no solver meets the target on " + std::to_string(none) + ".\n\n";
  }
  return out;
}

}  // namespace

int bench_quality(int argc, char** argv, int first) {
  Args args("egompc bench quality [flags]",
            "Closed-loop quality, per scene, solver and budget, over --seeds seeds: success (the goal\n"
            "reached without entering a zone, with its 95 % interval), the median closed-loop cost as a\n"
            "ratio to the scene's yardstick (the best known whole run: engine/mpc/yardstick.hpp, polished\n"
            "from the reference MPC, a longer-horizon one and every run measured, so no run is below it)\n"
            "with its 95 % interval, the same against the per-step reference MPC, time to goal, and the\n"
            "time per step as the solver's own overhead plus evaluations x a modelled cost per evaluation\n"
            "(--evaluation-ms). Then, per scene, the fastest solver that meets a quality target at each\n"
            "cost of an evaluation: where EGO's fewer evaluations beat cheaper steps (--figure draws it).\n"
            "--tuned runs every solver with the options 'egompc tune' chose for it.",
            {{"--seeds", "N", "evaluation seeds per solver (default 20)"},
             {"--first-seed", "S", "the first evaluation seed (default 1: seeds S to S + N - 1)"},
             {"--scenes", "DIR", "folder of the scenes (default scenes)"},
             {"--only", "LIST", "comma-separated scene names (default the four fig2_* scenes)"},
             {"--solvers", "LIST", "comma-separated among " + engine::solver_names_text() + " (default ego-paper,ego-ml,random)"},
             {"--budgets", "LIST", "multiples of EGO's budget B = n0 + n_max + its local search (default 1; e.g. 0.25,1,10)"},
             {"--evaluation-ms", "LIST", "modelled ms per evaluation for the time columns (default: the scene's evaluation_ms)"},
             {"--warm", "no|yes|both", "warm start (default both)"},
             {"--tuned", "FILES", "tuning documents of 'egompc tune --out' (comma-separated): each solver's chosen options"},
             {"--yardstick-horizon", "F", "the yardstick also starts from the reference MPC at F x the horizon (1 to 5, default 2; 1: not)"},
             {"--yardstick-evaluations", "N", "flights of the yardstick's pattern search (default 20000)"},
             {"--yardsticks", "FILE", "write each scene's yardstick (cost, origin, its whole control sequence) to FILE (JSON)"},
             {"--target-success", "X", "the crossover's target: at least this share of seeds succeeds (default 0.9)"},
             {"--target-cost-ratio", "X", "and the median cost ratio is at most this (default 1.05)"},
             {"--target-against", "yardstick|reference", "the ratio the target reads: to the yardstick (default) or to the per-step reference MPC"},
             {"--figure", "FILE", "draw the crossover, a panel per scene (.png, .pdf or .svg)"},
             {"--from", "ROWS.json", "read the rows a previous --json run printed instead of running (for the table, crossover and figure)"},
             {"--markdown", "", "print the rows as the docs' Markdown tables (per scene: reached; median ratio [95 % interval])"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const std::string figure = figure_flag(args);
  QualityTarget target;
  target.success = args.number("--target-success", 0.9, 0.0, 1.0);
  target.cost_ratio = args.number("--target-cost-ratio", 1.05, 1.0, 1e6);
  if (args.has("--json") && args.has("--markdown")) throw UsageError("--markdown", "and --json both print the rows: give one");
  Json rows = Json::array();
  if (args.has("--from")) {
    for (const char* f : {"--seeds", "--first-seed", "--scenes", "--only", "--solvers", "--budgets", "--evaluation-ms", "--warm",
                          "--tuned", "--yardstick-horizon", "--yardstick-evaluations", "--yardsticks"})
      if (args.has(f)) throw UsageError(f, "is for a new run; --from reads the rows of one already made");
    rows = engine::read_json_file(args.value("--from"));
  } else {
    const std::string yardstick_file = args.value("--yardsticks", "");
    if (!yardstick_file.empty()) {
      const std::string folder = std::filesystem::path(yardstick_file).parent_path().string();
      check_output_folder(folder.empty() ? "." : folder, "--yardsticks");
      engine::require_output_target(yardstick_file);
    }
    Json yardsticks = Json::array();
    rows = run_quality(args, yardsticks);
    const Json machine = machine_json();
    for (auto& row : rows) row["machine"] = machine;  // what each row's step_ms was measured on
    if (!yardstick_file.empty())
      engine::write_file_atomically(yardstick_file, Json{{"format", "egompc yardsticks 1"}, {"scenes", yardsticks}}.dump(1) + "\n");
  }
  const std::string against = args.value("--target-against", "yardstick");
  if (against != "yardstick" && against != "reference")
    throw UsageError("--target-against", "expected yardstick or reference, got \"" + against + "\"");
  const std::string file = args.value("--from", "rows");
  const std::vector<SceneCrossover> crossover = compute_crossover(
      quality_rows_from_json(rows, file, against == "yardstick" ? "cost_ratio_median" : "cost_ratio_reference_median"), target);
  if (args.has("--json")) {
    std::printf("%s\n", rows.dump(2).c_str());
  } else if (args.has("--markdown")) {
    // Both readings of the target: the one computed above, and the other.
    const auto other = compute_crossover(
        quality_rows_from_json(rows, file, against == "yardstick" ? "cost_ratio_reference_median" : "cost_ratio_median"), target);
    const auto& by_yardstick = against == "yardstick" ? crossover : other;
    const auto& by_reference = against == "yardstick" ? other : crossover;
    std::printf("%s", quality_markdown(rows, by_yardstick, by_reference, target).c_str());
  } else {
    quality_table(rows).print(stdout);
    std::printf("\nsuccess: runs that reached the goal without entering a zone; cost_ratio: closed-loop cost / the\n"
                "yardstick's (the best known whole run to the goal), median with its 95 %% interval; ratio_to_ref: the\n"
                "same against the per-step reference MPC (which a myopic horizon lets other runs beat); budget:\n"
                "multiple of EGO's budget B; step_ms: the solver's wall time per step plus evaluations x eval_ms;\n"
                "warm: the previous u_h* shifted starts the next step.\n\n%s",
                describe_crossover(crossover, target).c_str());
    if (!args.has("--from")) std::printf("%s\n", machine_line().c_str());
  }
  if (!figure.empty()) {
    draw_crossover_figure(crossover, target, figure, against == "yardstick" ? "the yardstick's" : "the per-step reference's");
    std::fprintf(args.has("--json") || args.has("--markdown") ? stderr : stdout, "wrote %s\n", figure.c_str());
  }
  return 0;
}

}  // namespace egompc::app
