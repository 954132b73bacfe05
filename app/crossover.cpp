#include "app/crossover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "app/render_support.hpp"
#include "engine/mpc/trace.hpp"
#include "engine/io/error.hpp"
#include "render/canvas.hpp"
#include "render/charts.hpp"

namespace egompc::app {

using engine::InputError;
using engine::Json;

namespace {
std::string short_number(double v) { return render::format_value("%.3g", v); }
}  // namespace

std::vector<QualityRow> quality_rows_from_json(const Json& rows, const std::string& file, const std::string& ratio_key) {
  if (!rows.is_array()) throw InputError(file, "expected the JSON array that 'bench quality --json' prints, got " + engine::describe_json(rows));
  if (rows.empty()) throw InputError(file, "holds no rows");
  std::vector<QualityRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string path = file + ": [" + std::to_string(i) + "]";
    if (!rows[i].is_object()) throw InputError(path, "expected an object, got " + engine::describe_json(rows[i]));
    engine::ObjectReader r(rows[i], path);
    QualityRow q;
    r.required("scene", q.scene);
    r.required("solver", q.solver);
    r.required("warm_start", q.warm_start);
    r.required("budget_factor", q.budget_factor);
    r.required("seeds", q.seeds);
    r.required("success_rate", q.success_rate);
    r.required(ratio_key, q.cost_ratio_median);
    double other = 0;
    for (const char* k : {"cost_ratio_median", "cost_ratio_reference_median"})
      if (ratio_key != k) r.read(k, other);
    r.required("evaluations_per_step_median", q.evaluations_per_step);
    r.required("overhead_ms_median", q.overhead_ms);
    for (const char* k : {"d", "budget", "evaluation_ms", "reached", "cost_ratio_p90", "time_to_goal_median_s",
                          "closest_approach_median_m", "step_ms_median", "step_ms_p90", "machine", "first_seed",
                          "success_ci95", "cost_ratio_median_ci95", "cost_ratio_min",
                          "yardstick_cost", "yardstick_from", "reference_cost", "options"})
      r.accept(k);
    r.finish();
    auto check = [&](double v, double lo, double hi, const char* key) {
      if (!std::isfinite(v) || v < lo || v > hi)
        throw InputError(r.path_of(key), "expected a number in [" + short_number(lo) + ", " + short_number(hi) + "], got " + short_number(v));
    };
    check(q.budget_factor, 0.0, 100.0, "budget_factor");
    check(q.success_rate, 0.0, 1.0, "success_rate");
    check(q.cost_ratio_median, 0.0, 1e12, ratio_key.c_str());
    check(q.evaluations_per_step, 0.0, 1e9, "evaluations_per_step_median");
    check(q.overhead_ms, 0.0, 1e9, "overhead_ms_median");
    if (q.seeds < 1) throw InputError(r.path_of("seeds"), "expected at least 1, got " + std::to_string(q.seeds));
    out.push_back(std::move(q));
  }
  return out;
}

double SolverLine::time_ms(double c) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < budgets.size(); ++k) best = std::min(best, overhead_ms[k] + evaluations[k] * c);
  return best;
}

std::vector<SceneCrossover> compute_crossover(const std::vector<QualityRow>& rows, const QualityTarget& target) {
  // Label a solver "(warm)" / "(cold)" only where both appear.
  std::map<std::string, std::set<bool>> warm_kinds;
  for (const auto& r : rows) warm_kinds[r.solver].insert(r.warm_start);
  auto label = [&](const QualityRow& r) {
    if (warm_kinds[r.solver].size() < 2) return r.solver;
    return r.solver + (r.warm_start ? " (warm)" : " (cold)");
  };
  std::vector<SceneCrossover> out;
  for (const auto& r : rows) {
    auto sc = std::find_if(out.begin(), out.end(), [&](const SceneCrossover& s) { return s.scene == r.scene; });
    if (sc == out.end()) {
      out.push_back(SceneCrossover{r.scene, r.seeds, {}, {}, {}});
      sc = out.end() - 1;
    }
    sc->seeds = std::min(sc->seeds, r.seeds);
    const std::string name = label(r);
    auto line = std::find_if(sc->lines.begin(), sc->lines.end(), [&](const SolverLine& l) { return l.solver == name; });
    if (line == sc->lines.end()) {
      sc->lines.push_back(SolverLine{name, {}, {}, {}});
      line = sc->lines.end() - 1;
    }
    // Only a budget that meets the target, and each budget once (rows repeat it per evaluation cost).
    const bool meets = r.success_rate >= target.success && r.cost_ratio_median <= target.cost_ratio;
    if (!meets || std::find(line->budgets.begin(), line->budgets.end(), r.budget_factor) != line->budgets.end()) continue;
    line->budgets.push_back(r.budget_factor);
    line->overhead_ms.push_back(r.overhead_ms);
    line->evaluations.push_back(r.evaluations_per_step);
  }
  for (auto& sc : out) {
    std::vector<SolverLine> kept;
    for (auto& l : sc.lines) (l.budgets.empty() ? (void)sc.never.push_back(l.solver) : kept.push_back(std::move(l)));
    sc.lines = std::move(kept);
    if (sc.lines.empty()) continue;
    // The fastest solver changes only where two of the (overhead, evaluations) lines cross.
    std::vector<double> cuts{0.0};
    std::vector<std::pair<double, double>> pieces;
    for (const auto& l : sc.lines)
      for (std::size_t k = 0; k < l.budgets.size(); ++k) pieces.emplace_back(l.overhead_ms[k], l.evaluations[k]);
    for (std::size_t i = 0; i < pieces.size(); ++i)
      for (std::size_t j = i + 1; j < pieces.size(); ++j) {
        const double de = pieces[j].second - pieces[i].second;
        if (de == 0.0) continue;
        const double c = (pieces[i].first - pieces[j].first) / de;
        if (c > 0.0 && std::isfinite(c)) cuts.push_back(c);
      }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    cuts.push_back(std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double a = cuts[i], b = cuts[i + 1];
      const double probe = std::isinf(b) ? 2.0 * a + 1.0 : 0.5 * (a + b);
      std::size_t best = 0;
      for (std::size_t s = 1; s < sc.lines.size(); ++s)
        if (sc.lines[s].time_ms(probe) < sc.lines[best].time_ms(probe)) best = s;
      if (!sc.fastest.empty() && sc.fastest.back().solver == sc.lines[best].solver) sc.fastest.back().to_ms = b;
      else sc.fastest.push_back(FastestSpan{a, b, sc.lines[best].solver});
    }
  }
  return out;
}

std::string describe_crossover(const std::vector<SceneCrossover>& scenes, const QualityTarget& target) {
  std::string s = "fastest solver per step that meets the target (success >= " + short_number(target.success) +
                  ", median cost ratio <= " + short_number(target.cost_ratio) + "), by the cost of one evaluation:\n";
  for (const auto& sc : scenes) {
    s += "  " + sc.scene + ": ";
    if (sc.fastest.empty()) s += "no solver meets the target at any budget measured";
    for (std::size_t i = 0; i < sc.fastest.size(); ++i) {
      const auto& f = sc.fastest[i];
      if (i > 0) s += ", ";
      s += f.solver;
      if (sc.fastest.size() == 1) s += " at every cost";
      else if (i == 0) s += " below " + short_number(f.to_ms) + " ms";
      else if (std::isinf(f.to_ms)) s += " from " + short_number(f.from_ms) + " ms";
      else s += " from " + short_number(f.from_ms) + " to " + short_number(f.to_ms) + " ms";
    }
    if (!sc.never.empty()) {
      s += "; never meet it:";
      for (const auto& n : sc.never) s += " " + n;
    }
    s += "\n";
  }
  return s;
}

void draw_crossover_figure(const std::vector<SceneCrossover>& scenes, const QualityTarget& target, const std::string& file,
                           const std::string& against) {
  using namespace egompc::render;
  if (scenes.empty()) throw InputError("--figure", "no rows to draw");
  const int n = static_cast<int>(scenes.size());
  const int cols = n == 1 ? 1 : 2, rows = (n + cols - 1) / cols;
  const int w = cols == 1 ? 800 : 1400, panel_h = 560, h = rows * panel_h + 40;
  // c from 1 us to 100 ms per evaluation, 4 points per decade.
  std::vector<double> cs;
  for (int k = -12; k <= 8; ++k) cs.push_back(std::pow(10.0, k / 4.0));
  const std::unique_ptr<GlContext> ctx = offscreen_context_for_flag("auto");
  Renderer r(*ctx);
  auto draw = [&](Canvas c) {
    c.AddRectFilled({0, 0}, {static_cast<float>(w), static_cast<float>(h)}, rgba(255, 255, 255));
    // Every solver in every panel, in one order, so that a solver keeps its colour; one that meets
    // the target at no budget is a legend entry without a line.
    std::vector<std::string> order;
    for (const auto& sc : scenes) {
      for (const auto& l : sc.lines)
        if (std::find(order.begin(), order.end(), l.solver) == order.end()) order.push_back(l.solver);
      for (const auto& nv : sc.never)
        if (std::find(order.begin(), order.end(), nv) == order.end()) order.push_back(nv);
    }
    for (int i = 0; i < n; ++i) {
      const SceneCrossover& sc = scenes[i];
      std::vector<BandSeries> series;
      for (const auto& name : order) {
        BandSeries b;
        auto l = std::find_if(sc.lines.begin(), sc.lines.end(), [&](const SolverLine& x) { return x.solver == name; });
        if (l == sc.lines.end()) {
          if (std::find(sc.never.begin(), sc.never.end(), name) == sc.never.end()) continue;  // not run on this scene
          b.label = name + ": never meets the target";
        } else {
          b.label = name;
          for (double x : cs) {
            const double t = l->time_ms(x);
            b.x.push_back(x), b.centre.push_back(t), b.lo.push_back(t), b.hi.push_back(t);
          }
        }
        series.push_back(std::move(b));
      }
      std::string title = sc.scene + ": ";
      if (sc.fastest.empty()) title += "no solver meets the target";
      else if (sc.fastest.size() == 1) title += sc.fastest.front().solver + " fastest at every cost";
      else title += "fastest " + sc.fastest.front().solver + ", then " + sc.fastest.back().solver + " from " +
                    short_number(sc.fastest.back().from_ms) + " ms";
      const float x0 = static_cast<float>((i % cols) * (w / cols)), y0 = static_cast<float>((i / cols) * panel_h);
      const Rect panel{x0, y0, static_cast<float>(w / cols), static_cast<float>(panel_h)};
      if (sc.lines.empty()) {
        // No line to draw: the same axes as the other panels, saying so, and who was measured.
        Plot p(r, c, panel);
        p.set_title(title);
        p.log_scale(true, true);
        p.set_range(-3.2, 2.2, -1.2, 4.2);
        p.axes("ms per evaluation of the cost", "ms per step (overhead + evaluations)");
        p.note("no solver meets the target at any budget measured");
        std::vector<Plot::LegendEntry> legend;
        for (std::size_t k = 0; k < series.size(); ++k) {
          const SeriesStyle st = series_style(k);
          legend.push_back({series[k].label, st.color, st.marker, true, st.dashed});
        }
        p.legend(legend, false);
      } else {
        draw_loglog_chart(r, c, panel, series, title, "ms per evaluation of the cost", "ms per step (overhead + evaluations)", {},
                          cs.front(), cs.back());
      }
    }
    draw_caption(r, c, {0, 0, static_cast<float>(w), static_cast<float>(h)},
                 "egompc bench quality: the target is >= " + short_number(100 * target.success) +
                     " % of " + std::to_string(scenes.front().seeds) + " seeds succeeding, median cost <= " +
                     short_number(target.cost_ratio) + " x " + against + "; a line is the cheapest budget that meets it");
  };
  write_figure(r, file, w, h, draw);
}

}  // namespace egompc::app
