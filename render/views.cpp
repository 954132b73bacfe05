#include "render/views.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/io/error.hpp"
#include "engine/io/statistics.hpp"
#include "render/charts.hpp"
#include "render/map_parts.hpp"

namespace egompc::render {

using namespace egompc::engine;
using namespace egompc::render::map_parts;

namespace {

const ImU32 kFlown = rgba(31, 94, 191), kFuture = rgba(150, 170, 200), kPredicted = rgba(230, 120, 20);
const ImU32 kBound = rgba(200, 40, 40), kInitial = rgba(255, 255, 255), kEiPoint = rgba(255, 120, 30);
const ImU32 kNext = rgba(230, 20, 60), kWarm = rgba(160, 160, 160);
const ImU32 kPolish = rgba(120, 220, 255);  // the local search after the EI iterations (origin -2)

std::string subscript(int k) {
  static const char* digits[] = {"\u2080", "\u2081", "\u2082", "\u2083", "\u2084",
                                 "\u2085", "\u2086", "\u2087", "\u2088", "\u2089"};
  std::string s;
  const std::string t = std::to_string(k);
  for (char c : t) s += digits[c - '0'];
  return s;
}

std::string control_symbol(const std::string& name) {
  if (name == "omega") return "\u03C9";
  return name;
}

// The unit of control input j of a trace, as its model declared it ("" when dimensionless).
std::string control_unit(const Trace& t, int j) {
  const auto& c = t.info.controls;
  return j >= 0 && j < static_cast<int>(c.size()) ? c[static_cast<std::size_t>(j)].unit : std::string();
}

}  // namespace


std::string decision_label(const TraceInfo& info, int j) {
  const int m = std::max<int>(1, static_cast<int>(info.controls.size()));
  const std::string name = info.controls.empty() ? "u" : info.controls[static_cast<std::size_t>(j % m)].name;
  return control_symbol(name) + subscript(j / m);
}

void map_range(const Trace& t, double& rx0, double& rx1, double& ry0, double& ry1) {
  const Scene& s = t.scene;
  const Eigen::Vector2d a = planar(t, s.start), b = s.has_goal ? s.goal : a;
  double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
  double y0 = std::min(a.y(), b.y()), y1 = std::max(a.y(), b.y());
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const auto& q : t.path) grow(q[t.info.planar.x], q[t.info.planar.y]);
  for (const auto& z : s.zones) {
    if (z.shape == Zone::Shape::Box) grow(z.lo.x(), z.lo.y()), grow(z.hi.x(), z.hi.y());
    if (z.shape == Zone::Shape::Disk) grow(z.center.x() - z.radius, z.center.y() - z.radius), grow(z.center.x() + z.radius, z.center.y() + z.radius);
    for (const auto& v : z.vertices) grow(v.x(), v.y());
  }
  const double pad = 0.08 * std::max(x1 - x0, y1 - y0) + 1.0;
  rx0 = x0 - pad;
  rx1 = x1 + pad;
  ry0 = y0 - pad;
  ry1 = y1 + pad;
}


namespace {
std::vector<Eigen::Vector2d> rollout(const Trace& t, const TraceStep& st, const Model& model, const Eigen::VectorXd& u) {
  const int m = t.scene.controls.dim(), h = t.scene.horizon.h;
  std::vector<Eigen::Vector2d> out;
  StateVector x = st.state;
  out.push_back(planar(t, x));
  for (int k = 0; k < h; ++k) {
    const ControlVector uk = u.segment(k * m, m);
    x = model.advance(x, uk, t.scene.horizon.delta, t.scene.horizon.substeps, nullptr);
    out.push_back(planar(t, x));
  }
  return out;
}
}  // namespace

std::vector<PlanPath> plan_paths(const Trace& t, int step) {
  std::vector<PlanPath> out;
  if (!t.info.builtin || step < 0 || step >= static_cast<int>(t.steps.size())) return out;
  const TraceStep& st = t.steps[static_cast<std::size_t>(step)];
  const SolveResult& r = st.solve;
  if (r.X.rows() == 0 || r.X.cols() != t.scene.decision_dim()) return out;
  const auto model = t.scene.make_model();
  const double wmax = r.weight.size() == r.X.rows() && r.weight.size() > 0 ? r.weight.maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < r.X.rows(); ++i) {
    PlanPath p;
    p.u = r.X.row(i).transpose();
    p.points = rollout(t, st, *model, p.u);
    p.cost = r.y[i];
    p.kind = r.solver == "ego" && r.origin[static_cast<std::size_t>(i)] >= 1 ? 1 : 0;
    if (wmax > 0.0) p.weight = r.weight[i] / wmax;
    if (r.X.row(i).transpose() == st.u_h) p.kind = 2;
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Eigen::Vector2d> predicted_path(const Trace& t, int step, const Eigen::VectorXd& u) {
  std::vector<Eigen::Vector2d> out;
  if (!t.info.builtin || step < 0 || step >= static_cast<int>(t.steps.size()) || u.size() != t.scene.decision_dim()) return out;
  return rollout(t, t.steps[static_cast<std::size_t>(step)], *t.scene.make_model(), u);
}

std::pair<double, double> plan_cost_range(const std::vector<PlanPath>& paths) {
  std::vector<double> c;
  for (const auto& pp : paths)
    if (std::isfinite(pp.cost)) c.push_back(pp.cost);
  if (c.empty()) return {0.0, 1.0};
  const double lo = *std::min_element(c.begin(), c.end());
  double hi = quantile(c, 0.9);
  if (!(hi > lo)) hi = lo + std::max(1e-9, 1e-9 * std::abs(lo));
  return {lo, hi};
}

void draw_map(Renderer& r, Canvas dl, Rect rect, const Trace& t, int step, bool with_plans, AxisMap* map_out) {
  Plot p(r, dl, rect);
  p.set_title(with_plans ? "Plans evaluated at this step" : "Trajectory and zones");
  const Scene& s = t.scene;
  double x0, x1, y0, y1;
  map_range(t, x0, x1, y0, y1);
  // The step's plans, rolled out once: the view is centred on them, at least 8 m across.
  const std::vector<PlanPath> paths =
      with_plans ? plan_paths(t, std::clamp(step, 0, std::max(0, static_cast<int>(t.steps.size()) - 1)))
                 : std::vector<PlanPath>{};
  // Plans coloured by their cost (but MPPI's samples, shaded by their weight), with a colour bar.
  const int kk = std::clamp(step, 0, std::max(0, static_cast<int>(t.steps.size()) - 1));
  const bool by_weight = !paths.empty() && t.steps[static_cast<std::size_t>(kk)].solve.weight.size() > 0;
  const auto [cost_lo, cost_hi] = plan_cost_range(paths);
  if (!paths.empty() && !by_weight) p.reserve_colorbar();
  if (!paths.empty()) {
    x0 = y0 = 1e300;
    x1 = y1 = -1e300;
    for (const auto& pp : paths)
      for (const auto& q : pp.points) {
        x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x()), y0 = std::min(y0, q.y()), y1 = std::max(y1, q.y());
      }
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), half = std::max({4.0, 0.65 * (x1 - x0), 0.65 * (y1 - y0)});
    x0 = cx - half, x1 = cx + half, y0 = cy - half, y1 = cy + half;
  }
  p.set_range(x0, x1, y0, y1, true);
  if (map_out) *map_out = p.axis_map();
  p.axes(state_label(t, t.info.planar.x, "x (m)"), state_label(t, t.info.planar.y, "y (m)"));
  const double levels = draw_geodesic_levels(p, s, x0, x1, y0, y1);
  draw_zones(p, s.zones);
  // The goal and the radius within which the run stops.
  if (s.has_goal) {
    std::vector<Eigen::Vector2d> ring;
    for (int k = 0; k <= 64; ++k)
      ring.emplace_back(s.goal.x() + s.goal_tolerance() * std::cos(k * M_PI / 32), s.goal.y() + s.goal_tolerance() * std::sin(k * M_PI / 32));
    p.line(ring, rgba(180, 140, 0), 1.2f, true);
  }
  // Flown so far, and the rest of the run faintly.
  const int nsteps = static_cast<int>(t.steps.size());
  // Path entries per step: the RK4 sub-steps, or one for a model with its own discrete step.
  const int sub = nsteps > 0 && t.path.size() > 1 ? static_cast<int>((t.path.size() - 1) / static_cast<std::size_t>(nsteps))
                                                  : s.horizon.substeps;
  const int k = std::clamp(step, 0, std::max(0, nsteps));
  const std::size_t upto = std::min(t.path.size(), static_cast<std::size_t>(k) * sub + 1);
  std::vector<Eigen::Vector2d> flown, future;
  for (std::size_t i = 0; i < t.path.size(); ++i) (i < upto ? flown : future).push_back(planar(t, t.path[i]));
  if (!flown.empty() && !future.empty()) future.insert(future.begin(), flown.back());
  p.line(future, kFuture, 1.5f, true);
  p.line(flown, kFlown, 2.5f);
  p.marker(planar(t, s.start).x(), planar(t, s.start).y(), Marker::Square, kStart, 5.0f);
  if (s.has_goal) p.marker(s.goal.x(), s.goal.y(), Marker::Star, kGoal, 8.0f);
  std::size_t plans_drawn = 0;
  bool weighted = false;
  if (k < nsteps && !paths.empty()) {  // every plan the solver evaluated at this step, under the applied one
    plans_drawn = paths.size();
    weighted = t.steps[static_cast<std::size_t>(k)].solve.weight.size() > 0;
    for (int pass = 0; pass < 2; ++pass)  // the design first, then the EI points over it
      for (const auto& pp : paths) {
        if ((pp.kind == 1) != (pass == 1) || pp.kind == 2) continue;
        if (weighted) {
          p.line(pp.points, rgba(0, 114, 178, static_cast<int>(25 + 230 * pp.weight)), 1.1f);
          continue;
        }
        // By cost: the initial design (or samples) faint and thin, EI points opaque and bold.
        const ImU32 c = viridis().at((pp.cost - cost_lo) / (cost_hi - cost_lo));
        const ImU32 col = pp.kind == 1 ? c : (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(110) << IM_COL32_A_SHIFT);
        p.line(pp.points, col, pp.kind == 1 ? 2.2f : 1.1f);
      }
  }
  if (k < nsteps) {
    const TraceStep& st = t.steps[static_cast<std::size_t>(k)];
    std::vector<Eigen::Vector2d> pred;
    for (const auto& q : st.predicted) pred.push_back(planar(t, q));
    p.line(pred, kPredicted, 2.5f);
    for (std::size_t i = 1; i < pred.size(); ++i) p.marker(pred[i].x(), pred[i].y(), Marker::FilledCircle, kPredicted, 3.5f);
    draw_vehicle(p, t, st.state, 26.0f);
  } else if (t.final_state.size() == s.start.size()) {
    draw_vehicle(p, t, t.final_state, 26.0f);
  }
  std::vector<Plot::LegendEntry> legend{{"flown", kFlown, Marker::FilledCircle, true},
                                        {"predicted (h = " + std::to_string(s.horizon.h) + ")", kPredicted, Marker::FilledCircle, true},
                                        };
  if (plans_drawn > 0) {
    if (weighted) {
      legend.push_back({"samples, shaded by weight (" + std::to_string(plans_drawn - 1) + ")", rgba(0, 114, 178), Marker::FilledCircle, true});
    } else {
      legend.push_back({"evaluated plans (" + std::to_string(plans_drawn) + "), by cost", viridis().at(0.5), Marker::FilledCircle, true});
      if (k < nsteps && t.steps[static_cast<std::size_t>(k)].solve.solver == "ego")
        legend.push_back({"EI points: bold", viridis().at(0.5), Marker::FilledCircle, true});
    }
  }
  if (!future.empty()) legend.push_back({"rest of the flight", kFuture, Marker::FilledCircle, true, true});
  legend.push_back(start_legend());
  if (s.has_goal) {
    legend.push_back(goal_legend());
    legend.push_back({"stop radius", rgba(180, 140, 0), Marker::FilledCircle, true, true});
  }
  if (!s.zones.empty()) legend.push_back(zone_legend());
  if (levels > 0)
    legend.push_back({"distance round the zones, every " + format_number(levels) + " m", kGeodesicLevels,
                      Marker::FilledCircle, true});
  p.legend(legend, false);
  if (plans_drawn > 0 && !weighted) p.colorbar(viridis(), cost_lo, cost_hi, "plan cost");
}

void draw_controls(Renderer& r, Canvas dl, Rect rect, const Trace& t, int step, const std::string& title) {
  Plot p(r, dl, rect);
  p.set_title(title);
  const Scene& s = t.scene;
  const int m = s.controls.dim();
  const double T = std::max(1, static_cast<int>(t.steps.size())) * s.horizon.delta;
  double lo = s.controls.lo.minCoeff(), hi = s.controls.hi.maxCoeff();
  const double pad = 0.08 * (hi - lo);
  p.set_range(0.0, T, lo - pad, hi + pad);
  std::string unit = control_unit(t, 0);
  for (int j = 1; j < m; ++j) unit += ", " + control_unit(t, j);
  p.axes("t (s)", with_unit("u", unit));
  const ImU32 colors[] = {rgba(31, 94, 191), rgba(150, 60, 170), rgba(40, 150, 90)};
  std::vector<Plot::LegendEntry> legend;
  for (int j = 0; j < m; ++j) {
    p.line({{0, s.controls.lo[j]}, {T, s.controls.lo[j]}}, kBound, 1.2f, true);
    p.line({{0, s.controls.hi[j]}, {T, s.controls.hi[j]}}, kBound, 1.2f, true);
    std::vector<Eigen::Vector2d> stairs;
    for (const auto& st : t.steps) {
      stairs.emplace_back(st.time, st.control[j]);
      stairs.emplace_back(st.time + s.horizon.delta, st.control[j]);
    }
    p.line(stairs, colors[j % 3], 2.0f);
    const std::string name = j < static_cast<int>(t.info.controls.size()) ? t.info.controls[static_cast<std::size_t>(j)].name : "u";
    legend.push_back({with_unit(control_symbol(name), control_unit(t, j)), colors[j % 3], Marker::FilledCircle, true});
  }
  legend.push_back({"bounds", kBound, Marker::FilledCircle, true, /*dashed=*/true});
  if (step >= 0 && step < static_cast<int>(t.steps.size())) {
    const double tk = t.steps[static_cast<std::size_t>(step)].time;
    p.line({{tk, lo - pad}, {tk, hi + pad}}, rgba(90, 90, 90), 1.0f);
  }
  p.legend(legend);
}

namespace {
// Far from the data log EI falls like -w^2 / 2 (to -1e11 and below); the views show EI in
// decades (log10), over the top kLogEiDecades below the slice's best, where the search's choices
// are made; less EI is drawn in the floor's colour.
constexpr double kLogEiDecades = 26.0;
constexpr double kLn10 = 2.302585092994046;
}  // namespace

bool ei_on_log_scale(const SliceGrids& g, const std::string& ei_scale) {
  if (ei_scale == "log") return g.log_ei.size() > 0;
  if (ei_scale == "linear" || g.ei.size() == 0 || g.log_ei.size() == 0) return false;
  const double top = g.ei.maxCoeff();
  if (!(top > 0.0)) return true;  // EI underflowed over the whole slice
  std::vector<double> cells(g.ei.data(), g.ei.data() + g.ei.size());
  std::nth_element(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(cells.size() / 2), cells.end());
  return cells[cells.size() / 2] < 1e-6 * top;
}

namespace {
// What the EI panel adds: the criterion's value at the chosen point, and a skipped duplicate.
std::vector<std::string> ei_notes(const SliceGrids& g, bool log_scale) {
  std::vector<std::string> out;
  if (!g.has_model || g.iterations == 0) return out;
  // The slice's own largest EI, to say whether the search's best lies on this slice or off it.
  double top = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < g.log_ei.size(); ++i)
    if (std::isfinite(g.log_ei.data()[i])) top = std::max(top, g.log_ei.data()[i]);
  char b[128];
  std::snprintf(b, sizeof b, "search's best: EI %.3g = 10^%.3g", g.ei_max, g.log_ei_max / kLn10);
  out.push_back(b);
  if (g.log_ei_max > top + 1e-9 * (1.0 + std::abs(top))) out.push_back("(above every cell drawn)");
  if (log_scale) out.push_back("drawn: " + format_number(kLogEiDecades) + " decades below the top");
  if (g.skipped) out.push_back("chosen point skipped (a duplicate)");
  return out;
}
}  // namespace

std::vector<Plot::LegendEntry> slice_marks(const SliceGrids& g) {
  bool initial = false, ei = false, warm = false, polish = false;
  for (const int o : g.origin) {
    initial |= o == 0;
    ei |= o > 0;
    polish |= o == -2;
    warm |= o < 0 && o != -2;
  }
  std::vector<Plot::LegendEntry> marks;
  if (initial) marks.push_back({"initial design", kInitial, Marker::Circle});
  if (ei) marks.push_back({"EI points", kEiPoint, Marker::FilledCircle});
  if (warm) marks.push_back({"warm start", kWarm, Marker::Diamond});
  if (polish) marks.push_back({"local search", kPolish, Marker::Square});
  if (g.x_next.size()) marks.push_back({g.next_is_exploit ? "this iteration's pick (of the mean)" : "this iteration's pick", kNext, Marker::Cross});
  marks.push_back({"best plan u\u2095*", kGoal, Marker::Star});
  if (g.search_lo.size()) marks.push_back({"search region", rgba(90, 90, 90), Marker::FilledCircle, true, true});
  return marks;
}

std::string slice_holds(const Trace& t, const SliceGrids& g) {
  const int d = static_cast<int>(g.u_best.size());
  if (d <= 2 || g.dim_y < 0) return "";
  if (g.partial_samples > 0) return "the other " + std::to_string(d - 2) + " coordinates averaged over the samples";
  std::vector<std::string> others;
  for (int j = 0; j < d; ++j)
    if (j != g.dim_x && j != g.dim_y) others.push_back(decision_label(t.info, j));
  std::string names;
  if (others.size() <= 3) {
    for (std::size_t i = 0; i < others.size(); ++i) names += (i ? ", " : "") + others[i];
  } else {
    names = "the other " + std::to_string(others.size()) + " coordinates (" + others.front() + " to " + others.back() + ")";
  }
  return names + " held at u\u2095*";
}

SliceRanges slice_ranges(const SliceGrids& g) {
  SliceRanges out;
  const Eigen::MatrixXd* layers[] = {&g.mean, &g.sd, &g.truth, &g.ei, &g.log_ei};
  for (int k = 0; k < 5; ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const Eigen::MatrixXd& m = *layers[k];
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (std::isfinite(m.data()[i])) lo = std::min(lo, m.data()[i]), hi = std::max(hi, m.data()[i]);
    if (k == 4 && hi >= lo) lo /= kLn10, hi /= kLn10, lo = std::max(lo, hi - kLogEiDecades);  // log10 EI, the part drawn
    if (hi >= lo) out.lo[k] = lo, out.hi[k] = hi;
  }
  return out;
}

void widen(SliceRanges& a, const SliceRanges& b) {
  for (int k = 0; k < 5; ++k) {
    if (!(b.hi[k] >= b.lo[k])) continue;
    if (!(a.hi[k] >= a.lo[k])) a.lo[k] = b.lo[k], a.hi[k] = b.hi[k];
    else a.lo[k] = std::min(a.lo[k], b.lo[k]), a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
}

void draw_slice(Renderer& r, Canvas dl, Rect rect, const Trace& t, const SliceGrids& g, SliceLayer layer,
                const std::string& colormap, const std::string& ei_scale, std::vector<SliceRegion>* regions,
                const SliceRanges* fixed) {
  const bool log_ei = layer == SliceLayer::Ei && ei_on_log_scale(g, ei_scale);
  const char* titles[] = {"Kriging mean", "Kriging std. deviation", "True cost y(u\u2095)", "Expected improvement"};
  const std::string title = std::string(log_ei ? "Expected improvement, log scale" : titles[static_cast<int>(layer)]) +
                            (g.partial_samples > 0 ? ", partial dependence (" + std::to_string(g.partial_samples) + " samples)" : "") +
                            (g.zoomed ? ", zoomed" : "");
  // log EI: cells where EI is exactly 0 (log -inf) are drawn as missing, grey.
  Eigen::MatrixXd log_cells;
  if (log_ei) {
    double top = -std::numeric_limits<double>::infinity();  // the slice's own top: the search's may lie between cells
    for (Eigen::Index i = 0; i < g.log_ei.size(); ++i)
      if (std::isfinite(g.log_ei.data()[i])) top = std::max(top, g.log_ei.data()[i]);
    top /= kLn10;
    log_cells = g.log_ei.unaryExpr([&](double x) { return std::isfinite(x) ? std::max(x / kLn10, top - kLogEiDecades) : std::nan(""); });
  }
  const Eigen::MatrixXd& v = log_ei ? log_cells
                             : layer == SliceLayer::Mean ? g.mean : layer == SliceLayer::Sd ? g.sd : layer == SliceLayer::Truth ? g.truth : g.ei;
  auto finite_min = [](const Eigen::MatrixXd& m) {
    double lo = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (std::isfinite(m.data()[i])) lo = std::min(lo, m.data()[i]);
    return lo;
  };
  auto finite_max = [](const Eigen::MatrixXd& m) {
    double hi = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (std::isfinite(m.data()[i])) hi = std::max(hi, m.data()[i]);
    return hi;
  };
  const Colormap& cmap = !colormap.empty() ? colormap_by_name(colormap) : layer == SliceLayer::Ei ? magma() : viridis();
  const std::string xl = decision_label(t.info, g.dim_x);

  if (g.dim_y < 0) {  // m*h = 1, or a 1-D slice along dim_x: each layer as a curve
    Plot p(r, dl, rect);
    p.set_title(title);
    const std::string unit = control_unit(t, g.dim_x % t.scene.controls.dim());
    if (v.size() == 0) {
      p.set_range(g.xs[0], g.xs[g.xs.size() - 1], 0, 1);
      p.axes(with_unit(xl, unit), "");
      p.note(g.has_model ? "true cost not computed" : "no Kriging model (solver: " + g.solver + ")");
      return;
    }
    std::vector<double> xs(g.xs.data(), g.xs.data() + g.xs.size()), lo, hi;
    double y0 = finite_min(v), y1 = finite_max(v);
    if (!std::isfinite(y0)) y0 = -1.0, y1 = 0.0;  // log EI -inf everywhere: nothing to draw but the axes
    const bool with_samples = layer == SliceLayer::Mean || layer == SliceLayer::Truth;
    if (layer == SliceLayer::Mean) {
      for (Eigen::Index i = 0; i < g.xs.size(); ++i) {
        lo.push_back(g.mean(0, i) - 2 * g.sd(0, i));
        hi.push_back(g.mean(0, i) + 2 * g.sd(0, i));
        y0 = std::min(y0, lo.back());
        y1 = std::max(y1, hi.back());
      }
    }
    if (with_samples)
      for (Eigen::Index i = 0; i < g.point_values.size(); ++i) y0 = std::min(y0, g.point_values[i]), y1 = std::max(y1, g.point_values[i]);
    if ((layer == SliceLayer::Ei && !log_ei) || layer == SliceLayer::Sd) y0 = 0.0;
    const double pad = 0.06 * (y1 - y0) + 1e-300;
    p.set_range(g.xs[0], g.xs[g.xs.size() - 1], y0 - (y0 == 0.0 ? 0.0 : pad), y1 + pad);
    if (regions) regions->push_back({p.axis_map(), g.dim_x, -1});
    p.axes(with_unit(xl, unit), layer == SliceLayer::Sd ? "\u03C3 (cost)" : log_ei ? "log\u2081\u2080 EI (EI in cost units)" : layer == SliceLayer::Ei ? "EI (cost)" : "cost");
    std::vector<Plot::LegendEntry> legend;
    if (layer == SliceLayer::Mean) {
      p.band(xs, lo, hi, rgba(31, 94, 191, 60));
      legend.push_back({"mean \u00B1 2\u03C3", kFlown, Marker::FilledCircle, true});
      if (g.truth.size()) {
        std::vector<Eigen::Vector2d> tl;
        for (Eigen::Index i = 0; i < g.xs.size(); ++i) tl.emplace_back(g.xs[i], g.truth(0, i));
        p.line(tl, rgba(30, 30, 30), 1.5f, true);
        legend.push_back({"true cost", rgba(30, 30, 30), Marker::FilledCircle, true});
      }
    }
    // The curve, broken where log EI is -inf (EI exactly 0).
    const ImU32 color = layer == SliceLayer::Ei ? rgba(180, 50, 120) : layer == SliceLayer::Truth ? rgba(30, 30, 30) : kFlown;
    std::vector<Eigen::Vector2d> curve;
    for (Eigen::Index i = 0; i <= g.xs.size(); ++i) {
      if (i < g.xs.size() && std::isfinite(v(0, i))) {
        curve.emplace_back(g.xs[i], v(0, i));
        continue;
      }
      p.line(curve, color, 2.0f);
      curve.clear();
    }
    if (with_samples) {
      for (Eigen::Index i = 0; i < g.points.rows(); ++i)
        p.marker(g.points(i, g.dim_x), g.point_values[i], g.origin[static_cast<std::size_t>(i)] > 0 ? Marker::FilledCircle : Marker::Circle,
                 g.origin[static_cast<std::size_t>(i)] > 0 ? kEiPoint : rgba(20, 20, 20), 4.0f);
      legend.push_back({"samples (initial, EI)", kEiPoint});
    }
    if (g.x_next.size())
      p.marker(g.x_next[g.dim_x], y0, Marker::Triangle, kNext, 6.0f);  // on the axis
    if (g.search_lo.size()) {  // the trust region the criterion was searched in
      for (const double x : {g.search_lo[g.dim_x], g.search_hi[g.dim_x]})
        p.line({{x, y0 - pad}, {x, y1 + pad}}, rgba(90, 90, 90, 200), 1.2f, true);
      legend.push_back({"search region", rgba(90, 90, 90), Marker::FilledCircle, true});
    }
    p.legend(legend);
    if (layer == SliceLayer::Ei) p.annotate(ei_notes(g, log_ei));
    return;
  }

  Plot p(r, dl, rect);
  p.set_title(title);
  p.reserve_colorbar();
  p.set_range(g.xs[0], g.xs[g.xs.size() - 1], g.ys[0], g.ys[g.ys.size() - 1]);
  if (regions) regions->push_back({p.axis_map(), g.dim_x, g.dim_y});
  const std::string unit = control_unit(t, g.dim_x % t.scene.controls.dim());
  if (v.size() == 0) {
    p.axes(xl, decision_label(t.info, g.dim_y));
    p.note(g.has_model ? "true cost not computed" : "no Kriging model (solver: " + g.solver + ")");
    return;
  }
  double vmin = finite_min(v), vmax = finite_max(v);
  const int range_index = log_ei ? 4 : static_cast<int>(layer);
  if (fixed && fixed->hi[range_index] >= fixed->lo[range_index])  // one scale for a sequence's frames
    vmin = fixed->lo[range_index], vmax = fixed->hi[range_index];
  if (!std::isfinite(vmin)) vmin = -1.0, vmax = 0.0;  // log EI -inf everywhere
  if (vmax <= vmin) vmax = vmin + 1e-12 * std::max(1.0, std::abs(vmin));
  p.heatmap(g.xs, g.ys, v, vmin, vmax, cmap);
  if (layer == SliceLayer::Mean || layer == SliceLayer::Truth) {
    double step = 1;
    std::vector<double> levels = nice_ticks(vmin, vmax, 8, &step);
    p.contours(g.xs, g.ys, v, levels, rgba(255, 255, 255, 110), 1.0f);
  }
  p.axes(with_unit(xl, unit), with_unit(decision_label(t.info, g.dim_y), control_unit(t, g.dim_y % t.scene.controls.dim())), false);
  for (Eigen::Index i = 0; i < g.points.rows(); ++i) {
    const int o = g.origin[static_cast<std::size_t>(i)];
    const double px = g.points(i, g.dim_x), py = g.points(i, g.dim_y);
    if (o == 0) p.marker(px, py, Marker::Circle, kInitial, 3.5f);
    else if (o == -2) p.marker(px, py, Marker::Square, kPolish, 3.0f);
    else if (o < 0) p.marker(px, py, Marker::Diamond, kWarm, 4.0f);
    else p.marker(px, py, Marker::FilledCircle, kEiPoint, 4.5f);
  }
  if (g.search_lo.size()) {  // the trust region the criterion was searched in, projected on the slice
    const double x0 = g.search_lo[g.dim_x], x1 = g.search_hi[g.dim_x], y0 = g.search_lo[g.dim_y], y1 = g.search_hi[g.dim_y];
    p.line({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}, rgba(255, 255, 255, 220), 1.5f, true);
  }
  if (g.x_next.size()) p.marker(g.x_next[g.dim_x], g.x_next[g.dim_y], Marker::Cross, kNext, 6.0f);
  p.marker(g.u_best[g.dim_x], g.u_best[g.dim_y], Marker::Star, kGoal, 7.0f);
  const std::string cb = layer == SliceLayer::Sd ? "\u03C3 (cost)" : log_ei ? "log\u2081\u2080 EI" : layer == SliceLayer::Ei ? "EI (cost)" : "cost";
  p.colorbar(cmap, vmin, vmax, cb);
  if (layer == SliceLayer::Ei) p.annotate(ei_notes(g, log_ei));
}

namespace {
// Series of log10 hyper-parameters from a sequence of HyperRecord at x = xs[i].
std::vector<HyperSeries> hyper_series(const Trace& t, const std::vector<double>& xs, const std::vector<HyperRecord>& hs) {
  std::vector<HyperSeries> out;
  std::size_t d = 0;
  for (const auto& h : hs)
    if (h.present) d = std::max<std::size_t>(d, static_cast<std::size_t>(h.length_scales.size()));
  auto lg = [](double v) { return v > 0 && std::isfinite(v) ? std::log10(v) : std::nan(""); };
  for (std::size_t j = 0; j < d + 3; ++j) {
    HyperSeries s;
    s.label = j < d ? "length-scale " + decision_label(t.info, static_cast<int>(j)) : j == d ? "\u03C3\u00B2" : j == d + 1 ? "nugget" : "jitter";
    for (std::size_t i = 0; i < hs.size(); ++i) {
      if (!hs[i].present) continue;
      const HyperRecord& h = hs[i];
      const double v = j < d ? (static_cast<Eigen::Index>(j) < h.length_scales.size() ? h.length_scales[static_cast<Eigen::Index>(j)] : 0.0)
                       : j == d ? h.sigma2 : j == d + 1 ? h.nugget : h.jitter;
      s.x.push_back(xs[i]);
      s.log10_value.push_back(lg(v));
    }
    out.push_back(std::move(s));
  }
  return out;
}

void draw_hyper_plot(Renderer& r, Canvas dl, Rect rect, const std::vector<HyperSeries>& series, const std::string& title,
                     const std::string& xlabel, double mark_x) {
  Plot p(r, dl, rect);
  p.set_title(title);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.log10_value[i])) y0 = std::min(y0, s.log10_value[i]), y1 = std::max(y1, s.log10_value[i]);
    }
  if (x0 > x1 || y0 > y1) {
    p.set_range(0, 1, 0, 1);
    p.axes(xlabel, "log\u2081\u2080 value");
    p.note("no Kriging model here");
    return;
  }
  if (x1 == x0) x0 -= 0.5, x1 += 0.5;
  const double pad = std::max(0.25, 0.08 * (y1 - y0));
  p.set_range(x0, x1, y0 - pad, y1 + pad);
  p.axes(xlabel, "log\u2081\u2080 value");
  if (std::isfinite(mark_x)) p.line({{mark_x, y0 - pad}, {mark_x, y1 + pad}}, rgba(90, 90, 90), 1.0f);
  std::vector<Plot::LegendEntry> legend;
  std::vector<std::string> absent;
  // Past six length-scales (h >= 7 with one input) one legend row each would overflow the plot:
  // they are drawn dark to light along viridis, under one row; sigma^2 is black, the nugget and
  // the jitter keep their colours.
  const std::size_t n_ls = series.size() >= 3 ? series.size() - 3 : 0;
  const bool gradient = n_ls > 6;
  const auto name = [](const std::string& label) {
    const std::string prefix = "length-scale ";
    return label.rfind(prefix, 0) == 0 ? label.substr(prefix.size()) : label;
  };
  bool any_ls = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const bool ls = gradient && k < n_ls;
    const ImU32 c = ls ? viridis().at(0.85 * static_cast<double>(k) / static_cast<double>(n_ls - 1))
                       : gradient ? (k == n_ls ? rgba(30, 30, 30) : okabe_ito(k - n_ls))  // sigma^2 black, off viridis
                                  : okabe_ito(k);
    std::vector<Eigen::Vector2d> line;
    bool any = false;
    for (std::size_t i = 0; i <= s.x.size(); ++i) {
      if (i < s.x.size() && std::isfinite(s.log10_value[i])) {
        line.emplace_back(s.x[i], s.log10_value[i]);
        any = true;
        continue;
      }
      p.line(line, c, 1.8f, k + 2 >= series.size());  // nugget and jitter dashed
      if (line.size() == 1) p.marker(line[0].x(), line[0].y(), Marker::FilledCircle, c, 3.0f);
      line.clear();
    }
    if (ls) {
      if (any && !any_ls)
        legend.push_back({"length-scales " + name(series[0].label) + " (dark) to " + name(series[n_ls - 1].label) + " (light)",
                          viridis().at(0.4), Marker::FilledCircle, true});
      any_ls = any_ls || any;
      if (!any) absent.push_back(s.label);
      continue;
    }
    if (any) legend.push_back({s.label, c, Marker::FilledCircle, true, k + 2 >= series.size()});
    else absent.push_back(s.label);
  }
  p.legend(legend);
  if (!absent.empty()) {
    std::string a;
    for (const auto& x : absent) a += (a.empty() ? "" : ", ") + x;
    p.annotate({a + ": 0 throughout"});
  }
}
}  // namespace

std::vector<HyperSeries> hyper_series_of_step(const Trace& t, int step) {
  std::vector<double> xs;
  std::vector<HyperRecord> hs;
  if (step >= 0 && step < static_cast<int>(t.steps.size()))
    for (const auto& it : t.steps[static_cast<std::size_t>(step)].solve.iterations) {
      xs.push_back(it.iteration);
      hs.push_back(hyper_of(it));
    }
  return hyper_series(t, xs, hs);
}

std::vector<HyperSeries> hyper_series_of_run(const Trace& t) {
  std::vector<double> xs;
  std::vector<HyperRecord> hs;
  for (const auto& st : t.steps) {
    xs.push_back(st.index);
    hs.push_back(step_hyper(st));
  }
  return hyper_series(t, xs, hs);
}

void draw_hyperparameters(Renderer& r, Canvas dl, Rect rect, const Trace& t, int step, int iteration) {
  const Rect top{rect.x, rect.y, rect.w, rect.h * 0.5f}, bottom{rect.x, rect.y + rect.h * 0.5f, rect.w, rect.h * 0.5f};
  const int n = step >= 0 && step < static_cast<int>(t.steps.size()) ? static_cast<int>(t.steps[static_cast<std::size_t>(step)].solve.iterations.size()) : 0;
  const int shown = iteration < 0 ? n : iteration + 1;  // EgoIteration::iteration is 1-based
  draw_hyper_plot(r, dl, top, hyper_series_of_step(t, step), "Kriging hyper-parameters, step " + std::to_string(step), "EGO iteration",
                  n > 0 ? static_cast<double>(shown) : std::nan(""));
  draw_hyper_plot(r, dl, bottom, hyper_series_of_run(t), "The same at each step's last iteration", "NMPC step", static_cast<double>(step));
}

void draw_slice_matrix(Renderer& r, Canvas dl, Rect rect, const Trace& t, const SliceMatrix& m, SliceLayer layer,
                       const std::string& colormap, const std::string& ei_scale, std::vector<SliceRegion>* regions) {
  const int d = m.d;
  if (d <= 0 || static_cast<int>(m.diagonal.size()) != d) return;
  const char* names[] = {"Kriging mean", "Kriging std. deviation", "true cost", "expected improvement"};
  const bool log_ei = layer == SliceLayer::Ei && !m.pairs.empty() &&
                      std::all_of(m.pairs.begin(), m.pairs.end(), [&](const SliceGrids& g) { return ei_on_log_scale(g, ei_scale); });
  auto values = [&](const SliceGrids& g) -> Eigen::MatrixXd {
    if (log_ei) return g.log_ei.unaryExpr([](double x) { return std::isfinite(x) ? x / kLn10 : std::nan(""); });
    return layer == SliceLayer::Mean ? g.mean : layer == SliceLayer::Sd ? g.sd : layer == SliceLayer::Truth ? g.truth : g.ei;
  };
  ImFont* title = r.font(FontRole::Title);
  ImFont* small = r.font(FontRole::Small);
  const int pd = m.diagonal.front().partial_samples;
  const std::string heading =
      std::string(log_ei ? "log\u2081\u2080 expected improvement" : names[static_cast<int>(layer)]) +
      (pd > 0 ? " on every pair of u\u2095's coordinates, and the mean \u00b1 2\u03c3 along each: partial dependence, averaged over " +
                    std::to_string(pd) + " samples of the others"
              : " on every pair of u\u2095's coordinates, and the mean \u00b1 2\u03c3 along each (the others at u\u2095*)") +
      (m.diagonal.front().zoomed ? ", zoomed to the samples" : "");
  dl.AddText(title, title->FontSize, {rect.x + 10, rect.y + 4}, rgba(10, 10, 10), heading.c_str());
  // The grid: room on the left and below for the coordinates' names, and a colour bar at the right.
  // The first column and the last row carry the tick labels: their cells are wider (taller) by
  // the labels' margin, so that every plot area has the same size (Plot::compact: 42 and 20
  // pixels with labels, 3 without).
  const float tick_w = 39.0f, tick_h = 17.0f;
  const float top = rect.y + title->FontSize + 14, left = rect.x + 30 + tick_w, bottom = rect.bottom() - 22 - tick_h,
              right = rect.right() - 110;
  const float cw = (right - left) / d, ch = (bottom - top) / d;
  // One colour scale for every pair.
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (const auto& g : m.pairs) {
    const Eigen::MatrixXd v = values(g);
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v.data()[i])) vmin = std::min(vmin, v.data()[i]), vmax = std::max(vmax, v.data()[i]);
  }
  if (log_ei && std::isfinite(vmax)) vmin = std::max(vmin, vmax - kLogEiDecades);
  if (!(vmax > vmin)) vmax = vmin + 1.0;
  const Colormap& cmap = !colormap.empty() ? colormap_by_name(colormap) : layer == SliceLayer::Ei ? magma() : viridis();
  for (int i = 0; i < d; ++i) {
    // Row and column names.
    const std::string name = decision_label(t.info, i);
    const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, name.c_str());
    dl.AddText(small, small->FontSize, {rect.x + 4, top + ch * (i + 0.5f) - ts.y / 2}, rgba(30, 30, 30), name.c_str());
    dl.AddText(small, small->FontSize, {left + cw * (i + 0.5f) - ts.x / 2, rect.bottom() - small->FontSize - 2}, rgba(30, 30, 30), name.c_str());
    for (int j = 0; j <= i; ++j) {
      const Rect cell{left + cw * j - (j == 0 ? tick_w : 0.0f), top + ch * i, cw + (j == 0 ? tick_w : 0.0f),
                      ch + (i == d - 1 ? tick_h : 0.0f)};
      Plot p(r, dl, cell);
      p.compact(i == d - 1, j == 0);
      if (i == j) {  // the 1-D slice along coordinate i
        const SliceGrids& g = m.diagonal[static_cast<std::size_t>(i)];
        if (g.mean.size() == 0) {
          p.set_range(g.xs[0], g.xs[g.xs.size() - 1], 0, 1);
          p.axes("", "");
          continue;
        }
        std::vector<double> xs(g.xs.data(), g.xs.data() + g.xs.size()), lo, hi;
        double y0 = 1e300, y1 = -1e300;
        for (Eigen::Index k = 0; k < g.xs.size(); ++k) {
          lo.push_back(g.mean(0, k) - 2 * g.sd(0, k));
          hi.push_back(g.mean(0, k) + 2 * g.sd(0, k));
          y0 = std::min(y0, lo.back()), y1 = std::max(y1, hi.back());
          if (g.truth.size()) y0 = std::min(y0, g.truth(0, k)), y1 = std::max(y1, g.truth(0, k));
        }
        const double pad = 0.05 * (y1 - y0) + 1e-12;
        p.set_range(g.xs[0], g.xs[g.xs.size() - 1], y0 - pad, y1 + pad);
        if (regions) regions->push_back({p.axis_map(), i, -1});
        p.axes("", "", false);
        p.band(xs, lo, hi, rgba(31, 94, 191, 60));
        std::vector<Eigen::Vector2d> mean, truth;
        for (Eigen::Index k = 0; k < g.xs.size(); ++k) {
          mean.emplace_back(g.xs[k], g.mean(0, k));
          if (g.truth.size()) truth.emplace_back(g.xs[k], g.truth(0, k));
        }
        p.line(truth, rgba(30, 30, 30), 1.2f, true);
        p.line(mean, kFlown, 1.8f);
        p.line({{g.u_best[i], y0 - pad}, {g.u_best[i], y1 + pad}}, kGoal, 1.2f);
        continue;
      }
      const SliceGrids& g = m.pair(i, j);  // x: coordinate j, y: coordinate i
      p.set_range(g.xs[0], g.xs[g.xs.size() - 1], g.ys[0], g.ys[g.ys.size() - 1]);
      if (regions) regions->push_back({p.axis_map(), j, i});
      const Eigen::MatrixXd v = values(g);
      if (v.size()) p.heatmap(g.xs, g.ys, v.unaryExpr([&](double x) { return std::isfinite(x) ? std::max(x, vmin) : x; }), vmin, vmax, cmap);
      p.axes("", "", false);
      for (Eigen::Index k = 0; k < g.points.rows(); ++k) {
        const int o = g.origin[static_cast<std::size_t>(k)];
        if (o == -2) p.marker(g.points(k, j), g.points(k, i), Marker::Square, kPolish, 2.0f);
        else p.marker(g.points(k, j), g.points(k, i), o > 0 ? Marker::FilledCircle : Marker::Circle, o > 0 ? kEiPoint : kInitial, o > 0 ? 2.8f : 2.2f);
      }
      if (g.x_next.size()) p.marker(g.x_next[j], g.x_next[i], Marker::Cross, kNext, 4.5f);
      p.marker(g.u_best[j], g.u_best[i], Marker::Star, kGoal, 5.0f);
    }
  }
  // The colour bar, and what the diagonal shows, in the empty upper right.
  Plot bar(r, dl, {right - 80, top, 190, std::min(bottom - top, std::max(3 * ch, 180.0f))});  // its bar lands right of `right`
  bar.reserve_colorbar();
  bar.set_range(0, 1, 0, 1);
  bar.colorbar(cmap, vmin, vmax, log_ei ? "log\u2081\u2080 EI" : layer == SliceLayer::Sd ? "\u03C3" : layer == SliceLayer::Ei ? "EI" : "cost");
  if (d > 1) {
    Plot key(r, dl, {left + cw * (d - 1) * 0.55f, top, cw * (d - 1) * 0.45f, ch});
    key.compact(false, false);
    key.set_range(0, 1, 0, 1);
    key.legend({{"mean (diagonal)", kFlown, Marker::FilledCircle, true},
                {"\u00b1 2\u03c3", rgba(31, 94, 191, 120)},
                {"true cost", rgba(30, 30, 30), Marker::FilledCircle, true, true},
                {"u\u2095*", kGoal},
                {"initial design, EI points", kEiPoint}});
  }
}

std::size_t convergence_shown(const SolveResult& s, int iteration) {
  const std::size_t n = static_cast<std::size_t>(s.y.size());
  // The last iteration's frame is the step's end: its local search too, if it had one.
  if (iteration < 0 || iteration + 1 >= static_cast<int>(s.iterations.size())) return n;
  // Evaluations are in order: the design (origin 0, warm -1), then EI iteration k's point (k),
  // then the local search (-2). A skipped iteration evaluated nothing.
  std::size_t shown = 0;
  for (std::size_t i = 0; i < n && i < s.origin.size(); ++i) {
    const int o = s.origin[i];
    if (o == -2 || o > iteration + 1) break;
    shown = i + 1;
  }
  return std::max<std::size_t>(shown, std::min<std::size_t>(n, 1));
}

void draw_convergence(Renderer& r, Canvas dl, Rect rect, const Trace& t, int step, int iteration) {
  Plot p(r, dl, rect);
  const bool ego = step >= 0 && step < static_cast<int>(t.steps.size()) &&
                   t.steps[static_cast<std::size_t>(step)].solve.solver == "ego";
  const std::string solver = step >= 0 && step < static_cast<int>(t.steps.size())
                                 ? t.steps[static_cast<std::size_t>(step)].solve.solver : std::string("EGO");
  p.set_title((ego ? std::string("EGO") : solver) + " convergence, step " + std::to_string(step));
  if (step < 0 || step >= static_cast<int>(t.steps.size())) {
    p.set_range(0, 1, 0, 1);
    p.axes("evaluations", "best cost");
    return;
  }
  const SolveResult& s = t.steps[static_cast<std::size_t>(step)].solve;
  const Eigen::Index n = s.y.size();
  std::vector<Eigen::Vector2d> best;
  double b = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    b = std::min(b, s.y[i]);
    best.emplace_back(static_cast<double>(i + 1), b);
  }
  // Show the part of the curve that moves: from the best of the first fifth of the initial
  // design down to the final best. When that range is tiny next to the values, the axis shows
  // the difference to a round offset instead of unreadable digits.
  int n0 = 0;
  for (int o : s.origin) n0 += o == 0 || o == -1;  // the design and the warm start (-2: the local search, last)
  const Eigen::Index from = std::clamp<Eigen::Index>(std::max(1, n0 / 5), 1, n) - 1;
  const double top = best[static_cast<std::size_t>(from)].y(), low = best.back().y();
  // A flat curve (no improvement after the first points) gets a window of 1% of its value, in
  // plain numbers, rather than an offset with ten digits.
  const bool flat = top - low <= 1e-9 * (1.0 + std::abs(low));
  const double range = flat ? 0.01 * (1.0 + std::abs(low)) : top - low;
  double offset = 0.0;
  std::string ylabel = "best cost";
  if (range < 1e-3 * std::abs(low)) {  // the excess over the step's final best, which ends at 0
    offset = low;
    ylabel = "best so far \u2212 final best";
  }
  for (auto& q : best) q.y() -= offset;
  const double pad = flat ? 0.5 * range : 0.08 * range;
  p.set_range(0.5, n + 0.5, low - offset - pad, top - offset + pad);
  p.axes("evaluations", ylabel);
  if (n0 > 0) p.line({{n0 + 0.5, low - offset - pad}, {n0 + 0.5, top - offset + pad}}, rgba(120, 120, 120), 1.0f, true);
  // At an EGO iteration, only what had happened by then: the design and the EI points up to this
  // iteration's pick (the axes stay the step's, so that a sequence of frames does not rescale).
  const std::size_t shown = convergence_shown(s, ego ? iteration : -1);
  p.line(std::vector<Eigen::Vector2d>(best.begin(), best.begin() + static_cast<std::ptrdiff_t>(shown)), kFlown, 2.0f);
  if (!ego) {  // origin is a round or a start there, not an EI iteration
    p.legend({{"best so far", kFlown, Marker::FilledCircle, true}}, true);
    return;
  }
  bool polished = false;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(shown); ++i) {
    const int o = s.origin[static_cast<std::size_t>(i)];
    if (o > 0) p.marker(static_cast<double>(i + 1), s.y[i] - offset, Marker::FilledCircle, o - 1 == iteration || iteration < 0 ? kNext : kEiPoint, 4.0f);
    if (o == -2) {
      polished = true;
      p.marker(static_cast<double>(i + 1), s.y[i] - offset, Marker::Square, kPolish, 2.5f);  // clipped to the plot, as the EI points
    }
  }
  std::vector<Plot::LegendEntry> legend = {{"best so far", kFlown, Marker::FilledCircle, true}, {"EI points", kEiPoint}};
  if (polished) legend.push_back({"local search", kPolish, Marker::Square});
  p.legend(legend, true);
}

}  // namespace egompc::render
