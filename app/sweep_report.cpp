#include "app/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "app/table.hpp"
#include "engine/io/statistics.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/mpc/trace.hpp"
#include "render/charts.hpp"
#include "render/figure_views.hpp"
#include "render/views.hpp"

namespace egompc::app {

using namespace egompc::engine;
using namespace egompc::render;

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A JSON value as table text: strings bare, numbers shortest, null empty.
std::string cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return format_number(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

// The value of a grouping key for a result: its scene, its solver or a swept parameter.
// The value of a key for a result: its scene, its solver, a swept parameter, or else the value
// its base scene has at that path (a horizon that differs between scenes, say).
Json key_value(const SweepSpec& spec, const Json& result, const std::string& key) {
  if (key == "scene" || key == "solver") return result.value(key, Json(""));
  const Json& params = result.at("params");
  if (params.contains(key)) return params.at(key);
  const auto it = std::find(spec.scene_names.begin(), spec.scene_names.end(), result.value("scene", ""));
  if (it == spec.scene_names.end()) return nullptr;
  const Json* v = json_at_path(spec.scenes[static_cast<std::size_t>(it - spec.scene_names.begin())], key);
  return v ? *v : Json(nullptr);
}

double metric(const Json& result, const std::string& m) {
  if (result.value("outcome", "") != "done") return std::nan("");
  const Json& s = result.at("summary");
  if (!s.contains(m) || !s.at(m).is_number()) return std::nan("");
  return s.at(m).get<double>();
}

bool reached(const Json& result) {
  return result.value("outcome", "") == "done" && result.at("summary").value("status", "") == "goal_reached";
}

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

// A key for "the same run but for its solver": scene and parameters.
std::string pair_key(const Json& r) { return r.value("scene", "") + "|" + r.at("params").dump(); }

// Ratio of each result's closed-loop cost to its reference run's (NaN without one).
std::vector<double> cost_ratios(const SweepSpec& spec, const std::vector<Json>& results) {
  std::map<std::string, double> ref;
  for (const auto& r : results)
    if (r.value("solver", "") == spec.reference) ref[pair_key(r)] = metric(r, "closed_loop_cost");
  std::vector<double> out;
  for (const auto& r : results) {
    const auto it = ref.find(pair_key(r));
    out.push_back(it == ref.end() || r.value("solver", "") == spec.reference ? std::nan("") : metric(r, "closed_loop_cost") / it->second);
  }
  return out;
}

bool has_reference(const SweepSpec& spec) {
  return std::find(spec.solvers.begin(), spec.solvers.end(), spec.reference) != spec.solvers.end();
}

// Groups of result indices by the values of `keys`, in order of first appearance (the product's order).
std::vector<std::pair<std::vector<Json>, std::vector<std::size_t>>> group(const SweepSpec& spec, const std::vector<Json>& results,
                                                                          const std::vector<std::string>& keys) {
  std::vector<std::pair<std::vector<Json>, std::vector<std::size_t>>> groups;
  std::map<std::string, std::size_t> where;
  for (std::size_t i = 0; i < results.size(); ++i) {
    std::vector<Json> values;
    for (const auto& k : keys) values.push_back(key_value(spec, results[i], k));
    const std::string id = Json(values).dump();
    auto [it, fresh] = where.try_emplace(id, groups.size());
    if (fresh) groups.push_back({values, {}});
    groups[it->second].second.push_back(i);
  }
  return groups;
}

int seed_count(const std::vector<Json>& results) {
  std::set<std::string> seeds;
  for (const auto& r : results)
    if (r.contains("seed") && !r.at("seed").is_null()) seeds.insert(r.at("seed").dump());
  return static_cast<int>(seeds.size());
}

// " Times measured on AMD EPYC (...), 2 CPUs, Kriging kernels x86-64-v4, load average 0.4 to 1.9.":
// the machines the runs recorded (each run's "machine"), so that a time is read with its CPU.
std::string machines_caption(const std::vector<Json>& results) {
  std::set<std::string> machines;
  double lo = 1e300, hi = -1e300;
  for (const auto& r : results) {
    if (!r.contains("machine") || !r.at("machine").is_object()) continue;
    const auto& m = r.at("machine");
    std::string line = m.value("line", "");
    if (const auto at = line.find(", load average"); at != std::string::npos) line.resize(at);
    if (!line.empty()) machines.insert(line);
    if (m.contains("load_average") && m.at("load_average").is_array() && !m.at("load_average").empty() &&
        m.at("load_average")[0].is_number()) {
      lo = std::min(lo, m.at("load_average")[0].get<double>());
      hi = std::max(hi, m.at("load_average")[0].get<double>());
    }
  }
  if (machines.empty()) return "";
  std::string out = " Times measured on ";
  std::size_t k = 0;
  for (const auto& line : machines) out += (k++ ? "; " : "") + line;
  if (lo <= hi) {
    char b[96];
    std::snprintf(b, sizeof b, ", load average (1 min) %.2f to %.2f", lo, hi);
    out += b;
  }
  return out + ".";
}

}  // namespace

const std::vector<std::string>& sweep_wall_clock_columns() {
  static const std::vector<std::string> c{"step_ms_median", "step_ms_max", "modelled_step_ms_median", "wall_s"};
  return c;
}

std::string sweep_results_csv(const SweepSpec& spec, const std::vector<Json>& results) {
  std::vector<std::string> paths;  // the swept paths but the seed, which has its own column
  for (const auto& p : spec.swept_paths())
    if (p != "seed") paths.push_back(p);
  std::ostringstream c;
  c << "index,id,scene,solver,seed";
  for (const auto& p : paths) c << "," << csv_cell(p);
  c << ",outcome,status";
  for (const auto& m : sweep_metrics()) c << "," << m;
  c << ",wall_s,software,error\n";
  for (const auto& r : results) {
    c << r.at("index").get<std::size_t>() << "," << r.value("id", "") << "," << csv_cell(r.value("scene", "")) << ","
      << csv_cell(r.value("solver", "")) << "," << cell(r.value("seed", Json(nullptr)));
    for (const auto& p : paths) c << "," << csv_cell(cell(key_value(spec, r, p)));
    const bool done = r.value("outcome", "") == "done";
    c << "," << r.value("outcome", "") << "," << (done ? r.at("summary").value("status", "") : "");
    for (const auto& m : sweep_metrics()) c << "," << (done && r.at("summary").contains(m) ? cell(r.at("summary").at(m)) : "");
    c << "," << cell(r.value("wall_s", Json(nullptr))) << "," << csv_cell(r.value("software", "")) << ","
      << csv_cell(r.value("error", Json("")).is_string() ? r.value("error", "") : "") << "\n";
  }
  return c.str();
}

Json sweep_results_line(const Json& result) {
  Json j = result;
  j.erase("step_ms");
  j.erase("path");
  j.erase("controls");
  return j;
}

SweepTable default_sweep_table(const SweepSpec& spec) {
  SweepTable t;
  t.name = "summary";
  t.group_by = {"scene", "solver"};
  for (const auto& p : spec.swept_paths())
    if (p != "seed") t.group_by.push_back(p);
  t.metrics = {"closed_loop_cost", "time_to_goal", "closest_approach", "step_ms_median"};
  return t;
}

TableText sweep_table(const SweepSpec& spec, const SweepTable& table, const std::vector<Json>& results) {
  const bool ratio = has_reference(spec);
  const std::vector<double> ratios = ratio ? cost_ratios(spec, results) : std::vector<double>{};
  std::ostringstream c, m;
  for (const auto& k : table.group_by) c << csv_cell(k) << ",";
  c << "runs,failed,reached,success_rate";
  for (const auto& x : table.metrics) c << "," << x << "_median," << x << "_p10," << x << "_p90";
  if (ratio) c << ",cost_ratio_median,cost_ratio_p10,cost_ratio_p90";
  if (table.step_times) c << ",steps,step_ms_mean,step_ms_std,step_ms_pooled_median,step_ms_p05,step_ms_p95";
  c << "\n";
  m << "|";
  for (const auto& k : table.group_by) m << " " << k << " |";
  m << " runs | reached |";
  for (const auto& x : table.metrics) m << " " << x << " median [10 %, 90 %] |";
  if (ratio) m << " cost / " << spec.reference << " median [10 %, 90 %] |";
  if (table.step_times) m << " steps | ms per step, mean \u00b1 std | ms per step, median [5 %, 95 %] |";
  m << "\n|";
  for (std::size_t i = 0; i < table.group_by.size() + 2 + table.metrics.size() + (ratio ? 1 : 0) + (table.step_times ? 3 : 0); ++i) m << "---|";
  m << "\n";
  auto digits = [](double x) { return std::abs(x) >= 1000 ? 1 : std::abs(x) >= 10 ? 3 : 4; };
  for (const auto& [values, members] : group(spec, results, table.group_by)) {
    int failed = 0, ok = 0;
    for (std::size_t i : members) {
      failed += results[i].value("outcome", "") != "done";
      ok += reached(results[i]);
    }
    for (const auto& v : values) c << csv_cell(cell(v)) << ",";
    const double rate = static_cast<double>(ok) / static_cast<double>(members.size());
    c << members.size() << "," << failed << "," << ok << "," << format_number(rate);
    m << "|";
    for (const auto& v : values) m << " " << cell(v) << " |";
    m << " " << members.size() << (failed ? " (" + std::to_string(failed) + " failed)" : "") << " | " << ok << " |";
    auto stats = [&](const std::vector<double>& raw) {
      const auto v = finite(raw);
      const double q50 = median(v), q10 = quantile(v, 0.1), q90 = quantile(v, 0.9);
      c << "," << (v.empty() ? "" : format_number(q50)) << "," << (v.empty() ? "" : format_number(q10)) << ","
        << (v.empty() ? "" : format_number(q90));
      if (v.empty()) m << " - |";
      else m << " " << fixed(q50, digits(q50)) << " [" << fixed(q10, digits(q10)) << ", " << fixed(q90, digits(q90)) << "] |";
    };
    for (const auto& x : table.metrics) {
      std::vector<double> v;
      for (std::size_t i : members) v.push_back(metric(results[i], x));
      stats(v);
    }
    if (ratio) {
      std::vector<double> v;
      for (std::size_t i : members) v.push_back(ratios[i]);
      stats(v);
    }
    if (table.step_times) {
      std::vector<double> ms;
      for (std::size_t i : members)
        if (results[i].value("outcome", "") == "done" && results[i].contains("step_ms"))
          for (const auto& t : results[i].at("step_ms")) ms.push_back(t.get<double>());
      const double mu = mean(ms), sd = stddev(ms), q50 = median(ms), q05 = quantile(ms, 0.05), q95 = quantile(ms, 0.95);
      c << "," << ms.size() << "," << format_number(mu) << "," << format_number(sd) << "," << format_number(q50) << ","
        << format_number(q05) << "," << format_number(q95);
      m << " " << ms.size() << " | " << fixed(mu, 3) << " \u00b1 " << fixed(sd, 3) << " | " << fixed(q50, 3) << " [" << fixed(q05, 3)
        << ", " << fixed(q95, 3) << "] |";
    }
    c << "\n";
    m << "\n";
  }
  m << "\n" << results.size() << " runs of sweep \"" << spec.name << "\", " << seed_count(results)
    << (seed_count(results) == 1 ? " seed" : " seeds") << ". Medians and 10-90 % ranges over the runs that finished; time_to_goal over those that reached the goal.";
  if (ratio) m << " cost / " << spec.reference << ": closed-loop cost over that of the " << spec.reference
               << " solver's run with the same scene and parameters.";
  m << machines_caption(results);
  m << "\n";
  return {c.str(), m.str()};
}

namespace {

std::string metric_label(const std::string& m) {
  static const std::map<std::string, std::string> labels{
      {"closed_loop_cost", "closed-loop cost"},           {"time_to_goal", "time to goal (s)"},
      {"control_energy", "control energy"},               {"min_clearance", "least clearance to a zone (m)"},
      {"final_distance", "final distance to goal (m)"},   {"closest_approach", "closest approach to goal (m)"},
      {"evaluations", "evaluations per run"},             {"steps", "NMPC steps"},
      {"step_ms_median", "median time per step (ms)"},    {"step_ms_max", "longest step (ms)"},
      {"modelled_step_ms_median", "modelled time per step (ms)"}};
  const auto it = labels.find(m);
  return it == labels.end() ? m : it->second;
}

// A trace of a finished run to draw from its record: its scene (solver and parameters
// applied) and what the built-in model names; steps and path are the caller's to fill.
Trace rebuilt_trace(const SweepSpec& spec, const Json& res) {
  Trace t;
  SweepRun run;
  run.scene = res.value("scene", "");
  run.params = res.at("params");
  t.scene = sweep_scene(spec, run);
  const Problem p = make_problem(t.scene);
  t.info = trace_info(*p.model, *p.cost, true);
  return t;
}

// An axis label for a swept path: the quantity and its unit where we know them.
std::string path_label(const std::string& p) {
  static const std::map<std::string, std::string> labels{
      {"horizon.h", "prediction steps h"},           {"horizon.delta", "time step delta (s)"},
      {"horizon.substeps", "RK4 sub-steps per step"}, {"evaluation_ms", "modelled cost of one evaluation (ms)"},
      {"model.speed", "speed v0 (m/s)"},             {"solver.ego.iterations", "EI iterations per step"},
      {"solver.ego.initial_points", "initial design points"}, {"cost.zone_weight", "zone weight"}};
  const auto it = labels.find(p);
  return it == labels.end() ? p : it->second + " [" + p + "]";
}

// A panel with its title and axes and nothing to draw in it.
void empty_panel(Renderer& r, Canvas dl, Rect rect, const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  Plot p(r, dl, rect);
  p.set_title(title);
  p.set_range(0, 1, 0, 1);
  p.axes(xlabel, ylabel);
  p.note("no finished runs");
}

// One panel of a figure over `members` (indices into results).
void draw_panel(Renderer& r, Canvas dl, Rect rect, const SweepSpec& spec, const SweepFigure& f, const std::vector<Json>& results,
                const std::vector<std::size_t>& members, const std::string& title) {
  std::vector<Json> subset;
  for (std::size_t i : members) subset.push_back(results[i]);
  const auto series = group(spec, subset, {f.series});
  auto series_label = [&](const std::vector<Json>& v) {
    const std::string value = cell(v.front());
    return f.labels.contains(value) ? f.labels.at(value).get<std::string>() : value;
  };
  // x positions: numbers as they are, anything else as categories in order of appearance.
  std::vector<std::string> categories;
  bool numeric = !f.x.empty();
  for (const auto& res : subset) {
    const Json v = f.x.empty() ? Json("all") : key_value(spec, res, f.x);
    if (!v.is_number()) numeric = false;
    if (std::find(categories.begin(), categories.end(), cell(v)) == categories.end()) categories.push_back(cell(v));
  }
  if (numeric)  // categories of numbers (the success chart's) in increasing order
    std::sort(categories.begin(), categories.end(), [](const std::string& a, const std::string& b) { return std::stod(a) < std::stod(b); });
  // A few whole numbers (a horizon, a sample count) read better evenly spaced, each labelled.
  const bool whole = numeric && categories.size() <= 15 &&
                     std::all_of(categories.begin(), categories.end(), [](const std::string& c) { return c.find_first_of(".eE") == std::string::npos; });
  if (whole) numeric = false;
  auto category_of = [&](const Json& res) {
    const Json v = f.x.empty() ? Json("all") : key_value(spec, res, f.x);
    return static_cast<std::size_t>(std::find(categories.begin(), categories.end(), cell(v)) - categories.begin());
  };
  auto x_of = [&](const Json& res) {
    const Json v = f.x.empty() ? Json("all") : key_value(spec, res, f.x);
    return numeric ? v.get<double>() : static_cast<double>(category_of(res));
  };
  const std::string xlabel = f.x.empty() ? "" : path_label(f.x);
  if (f.kind == "line" || f.kind == "step_time") {
    const bool steps = f.kind == "step_time";
    std::vector<BandSeries> out;
    for (const auto& [values, idx] : series) {
      std::map<double, std::vector<double>> at;
      for (std::size_t i : idx) {
        const Json& res = subset[i];
        auto& v = at[x_of(res)];
        if (steps) {
          if (res.value("outcome", "") == "done" && res.contains("step_ms"))
            for (const auto& t : res.at("step_ms")) v.push_back(t.get<double>());
        } else {
          v.push_back(metric(res, f.y));
        }
      }
      BandSeries s;
      s.label = series_label(values);
      for (auto& [x, raw] : at) {
        const auto v = finite(raw);
        if (v.empty()) continue;
        s.x.push_back(x);
        s.centre.push_back(median(v));
        s.lo.push_back(quantile(v, steps ? 0.05 : 0.1));
        s.hi.push_back(quantile(v, steps ? 0.95 : 0.9));
      }
      out.push_back(s);
    }
    const std::string ylabel = steps ? "time per NMPC step (ms): median, 5-95 %" : metric_label(f.y) + ": median, 10-90 %";
    draw_band_chart(r, dl, rect, out, title, xlabel, ylabel, !steps, true, numeric ? std::vector<std::string>{} : categories);
  } else if (f.kind == "box") {
    std::vector<Distribution> d;
    for (const auto& [values, idx] : series) {
      Distribution g{series_label(values), {}};
      for (std::size_t i : idx) g.values.push_back(metric(subset[i], f.y));
      g.values = finite(g.values);
      d.push_back(g);
    }
    draw_box_strip(r, dl, rect, d, title, metric_label(f.y) + " (box 25-75 %, whiskers 10-90 %)");
  } else if (f.kind == "success") {
    std::vector<BarSeries> bars;
    for (const auto& [values, idx] : series) {
      BarSeries b{series_label(values), std::vector<double>(categories.size(), std::nan(""))};
      std::vector<int> n(categories.size(), 0), ok(categories.size(), 0);
      for (std::size_t i : idx) {
        const std::size_t c = category_of(subset[i]);
        ++n[c];
        ok[c] += reached(subset[i]);
      }
      for (std::size_t c = 0; c < categories.size(); ++c)
        if (n[c]) b.values[c] = static_cast<double>(ok[c]) / n[c];
      bars.push_back(b);
    }
    draw_grouped_bars(r, dl, rect, categories, bars, title, xlabel, "share of runs that reached the goal", 1.0);
  } else if (f.kind == "controls") {
    const Json* first = nullptr;
    for (const auto& res : subset)
      if (res.value("outcome", "") == "done" && res.contains("controls")) {
        first = &res;
        break;
      }
    if (!first) {
      empty_panel(r, dl, rect, title, "t (s)", "u");
    } else {
      Trace t = rebuilt_trace(spec, *first);
      int k = 0;
      for (const auto& u : first->at("controls")) {
        TraceStep st;
        st.index = k;
        st.time = k * t.scene.horizon.delta;
        st.control = json_vector(u, "controls");
        t.steps.push_back(std::move(st));
        ++k;
      }
      draw_controls(r, dl, rect, t, -1, title);
    }
  } else {  // trajectories
    std::vector<Trace> traces;
    std::vector<int> which;
    std::vector<std::string> labels;
    for (std::size_t k = 0; k < series.size(); ++k) {
      labels.push_back(series_label(series[k].first));
      for (std::size_t i : series[k].second) {
        const Json& res = subset[i];
        if (res.value("outcome", "") != "done" || !res.contains("path")) continue;
        Trace t = rebuilt_trace(spec, res);
        for (const auto& q : res.at("path")) {
          Eigen::VectorXd s = Eigen::VectorXd::Zero(t.scene.start.size());
          s[t.info.planar.x] = q[0].get<double>();
          s[t.info.planar.y] = q[1].get<double>();
          t.path.push_back(s);
        }
        traces.push_back(std::move(t));
        which.push_back(static_cast<int>(k));
      }
    }
    std::vector<const Trace*> ptrs;
    for (const auto& t : traces) ptrs.push_back(&t);
    if (ptrs.empty()) {
      empty_panel(r, dl, rect, title, "x (m)", "y (m)");
    } else {
      draw_trajectories(r, dl, rect, ptrs, labels, title, which);
    }
  }
}

}  // namespace

namespace {
// A panel per scene when the sweep has several and the figure compares within a scene: its
// series and x are the solver or swept paths. A key fixed per scene (the scene itself, or a
// horizon that differs between scenes) puts the scenes side by side in one panel.
bool panel_per_scene(const SweepSpec& spec, const SweepFigure& f) {
  const auto paths = spec.swept_paths();
  auto within = [&](const std::string& k) { return k.empty() || k == "solver" || std::find(paths.begin(), paths.end(), k) != paths.end(); };
  return spec.scenes.size() > 1 && within(f.series) && within(f.x);
}
std::string plural(std::size_t n, const std::string& one) { return std::to_string(n) + " " + one + (n == 1 ? "" : "s"); }
}  // namespace

std::pair<int, int> sweep_figure_size(const SweepSpec& spec, const SweepFigure& f) {
  const bool several = panel_per_scene(spec, f);
  const int panels = several ? static_cast<int>(std::min<std::size_t>(spec.scenes.size(), 3)) : 1;
  const int rows = several ? static_cast<int>((spec.scenes.size() + 2) / 3) : 1;
  return {panels == 1 ? 1000 : 620 * panels, 26 + (panels == 1 ? 700 : 520) * rows};
}

void draw_sweep_figure(Renderer& r, Canvas dl, const SweepSpec& spec, const SweepFigure& f, const std::vector<Json>& all_results,
                       int width, int height) {
  std::vector<Json> results;
  for (const auto& res : all_results) {
    bool keep = true;
    for (auto it = f.only.begin(); it != f.only.end() && keep; ++it) {
      const Json v = key_value(spec, res, it.key());
      keep = std::find(it.value().begin(), it.value().end(), v) != it.value().end();
    }
    if (keep) results.push_back(res);
  }
  // A panel per scene, unless the scene is what the figure compares.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> panels;
  if (panel_per_scene(spec, f)) {
    for (const auto& [values, idx] : group(spec, results, {"scene"})) panels.push_back({cell(values.front()), idx});
  } else {
    std::vector<std::size_t> all(results.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    panels.push_back({spec.scenes.size() == 1 ? spec.scene_names.front() : "", all});
  }
  const std::string title = !f.title.empty() ? f.title : !spec.title.empty() ? spec.title : spec.name + ": " + f.name;
  const int cols = static_cast<int>(std::min<std::size_t>(panels.size(), 3));
  const int rows = static_cast<int>((panels.size() + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols));
  const float caption = 26.0f;
  const float pw = static_cast<float>(width) / cols, ph = (static_cast<float>(height) - caption) / rows;
  {
    dl.AddRectFilled({0, 0}, {static_cast<float>(width), static_cast<float>(height)}, rgba(255, 255, 255));
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const Rect rect{pw * static_cast<float>(k % cols), ph * static_cast<float>(k / cols), pw, ph};
      const std::string t = panels.size() > 1 ? title + ": " + panels[k].first : title;
      draw_panel(r, dl, rect, spec, f, results, panels[k].second, t);
    }
    std::string software = results.empty() ? version_string() : results.front().value("software", version_string());
    draw_caption(r, dl, {0, 0, static_cast<float>(width), static_cast<float>(height)},
                 "sweep \"" + spec.name + "\", " + software + ", " + plural(results.size(), "run") + ", " +
                     plural(static_cast<std::size_t>(seed_count(results)), "seed"));
  }
}

}  // namespace egompc::app
