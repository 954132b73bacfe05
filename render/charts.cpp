#include "render/charts.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "engine/io/statistics.hpp"

namespace egompc::render {

namespace {

// A y range over finite values, padded; [0, ...] when asked.
void y_range(const std::vector<double>& values, bool from_zero, double& y0, double& y1) {
  y0 = 1e300, y1 = -1e300;
  for (double v : values)
    if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
  if (y0 > y1) y0 = 0, y1 = 1;
  if (from_zero) y0 = std::min(0.0, y0);
  const double pad = y1 > y0 ? 0.06 * (y1 - y0) : std::max(1e-9, 0.1 * std::abs(y1));
  if (!from_zero || y0 < 0) y0 -= pad;
  y1 += pad;
}

}  // namespace

ImU32 okabe_ito(std::size_t i, int alpha) {
  static const int c[8][3] = {{0, 114, 178},  {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                              {230, 159, 0},  {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};
  const auto& k = c[i % 8];
  return rgba(k[0], k[1], k[2], alpha);
}

SeriesStyle series_style(std::size_t k) {
  static const Marker markers[8] = {Marker::FilledCircle, Marker::Square, Marker::Triangle, Marker::Diamond,
                                    Marker::Cross,        Marker::Plus,   Marker::Star,     Marker::Circle};
  return {okabe_ito(k), markers[(k / 8) % 8], k >= 8};
}

void draw_band_chart(Renderer& r, Canvas dl, Rect rect, const std::vector<BandSeries>& series, const std::string& title,
                     const std::string& xlabel, const std::string& ylabel, bool band, bool y_from_zero,
                     const std::vector<std::string>& categories) {
  Plot p(r, dl, rect);
  p.set_title(title);
  double x0 = 1e300, x1 = -1e300;
  std::vector<double> ys;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      ys.insert(ys.end(), {s.centre[i], s.lo[i], s.hi[i]});
    }
  if (x0 > x1) {
    p.set_range(0, 1, 0, 1);
    p.axes(xlabel, ylabel);
    p.note("no data");
    return;
  }
  const double xpad = !categories.empty() ? 0.5 : x1 > x0 ? 0.05 * (x1 - x0) : 0.5;
  double y0, y1;
  y_range(ys, y_from_zero, y0, y1);
  p.set_range(x0 - xpad, x1 + xpad, y0, y1);
  p.axes(xlabel, ylabel, true, categories.empty());
  if (!categories.empty()) p.category_labels(categories);
  // Whiskers of several series at one x are spread over a few pixels' worth of x.
  const double spread = band || series.size() < 2 ? 0.0 : std::min(0.3 * xpad, 10.0 / p.px_per_unit_x());
  std::vector<Plot::LegendEntry> legend;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const SeriesStyle style = series_style(k);
    const ImU32 c = style.color;
    const double dx = spread * (static_cast<double>(k) - 0.5 * static_cast<double>(series.size() - 1));
    if (band && s.x.size() > 1) p.band(s.x, s.lo, s.hi, okabe_ito(k, 55));
    std::vector<Eigen::Vector2d> line;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.centre[i])) continue;
      line.emplace_back(s.x[i] + dx, s.centre[i]);
      if (!band || s.x.size() == 1) {
        p.line({{s.x[i] + dx, s.lo[i]}, {s.x[i] + dx, s.hi[i]}}, c, 1.6f);
        const double cap = 4.0 / p.px_per_unit_x();
        p.line({{s.x[i] + dx - cap, s.lo[i]}, {s.x[i] + dx + cap, s.lo[i]}}, c, 1.6f);
        p.line({{s.x[i] + dx - cap, s.hi[i]}, {s.x[i] + dx + cap, s.hi[i]}}, c, 1.6f);
      }
      p.marker(s.x[i] + dx, s.centre[i], style.marker, c, 4.0f);
    }
    p.line(line, c, 2.0f, style.dashed);
    legend.push_back({s.label, c, style.marker, true, style.dashed});
  }
  p.legend(legend);
}

void draw_loglog_chart(Renderer& r, Canvas dl, Rect rect, const std::vector<BandSeries>& series, const std::string& title,
                       const std::string& xlabel, const std::string& ylabel, const std::vector<bool>& dashed,
                       double x_lo, double x_hi) {
  Plot p(r, dl, rect);
  p.set_title(title);
  p.log_scale(true, true);
  auto lg = [](double v) { return v > 0 && std::isfinite(v) ? std::log10(v) : std::nan(""); };
  std::vector<BandSeries> logs;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series) {
    BandSeries l;
    l.label = s.label;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = lg(s.x[i]), c = lg(s.centre[i]), lo = lg(s.lo[i]), hi = lg(s.hi[i]);
      if (!std::isfinite(x) || !std::isfinite(c)) continue;
      l.x.push_back(x), l.centre.push_back(c);
      l.lo.push_back(std::isfinite(lo) ? lo : c), l.hi.push_back(std::isfinite(hi) ? hi : c);
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min({y0, c, l.lo.back()}), y1 = std::max({y1, c, l.hi.back()});
    }
    logs.push_back(std::move(l));
  }
  if (x0 > x1) {
    p.set_range(0, 1, 0, 1);
    p.axes(xlabel, ylabel);
    p.note("no data");
    return;
  }
  if (x_lo > 0 && x_hi > x_lo && std::isfinite(x_hi)) x0 = std::log10(x_lo), x1 = std::log10(x_hi);
  const double xpad = 0.04 * std::max(x1 - x0, 0.5), ypad = 0.06 * std::max(y1 - y0, 0.5);
  p.set_range(x0 - xpad, x1 + xpad, y0 - ypad, y1 + ypad);
  p.axes(xlabel, ylabel);
  std::vector<Plot::LegendEntry> legend;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const auto& s = logs[k];
    const SeriesStyle style = series_style(k);
    const ImU32 c = style.color;
    const bool dash = (k < dashed.size() && dashed[k]) || style.dashed;
    if (s.x.size() > 1) p.band(s.x, s.lo, s.hi, okabe_ito(k, 45));
    std::vector<Eigen::Vector2d> line;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      line.emplace_back(s.x[i], s.centre[i]);
      p.marker(s.x[i], s.centre[i], style.marker, c, 4.0f);
    }
    p.line(line, c, 2.0f, dash);
    legend.push_back({s.label, c, style.marker, true, dash});
  }
  p.legend(legend, false);
}

void draw_box_strip(Renderer& r, Canvas dl, Rect rect, const std::vector<Distribution>& groups, const std::string& title,
                    const std::string& ylabel) {
  Plot p(r, dl, rect);
  p.set_title(title);
  std::vector<double> all;
  for (const auto& g : groups) all.insert(all.end(), g.values.begin(), g.values.end());
  double y0, y1;
  y_range(all, false, y0, y1);
  p.set_range(-0.6, static_cast<double>(groups.size()) - 0.4, y0, y1);
  p.axes("", ylabel, true, false);
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto& g = groups[k];
    labels.push_back(g.label + " (" + std::to_string(g.values.size()) + ")");
    std::vector<double> v;
    for (double x : g.values)
      if (std::isfinite(x)) v.push_back(x);
    if (v.empty()) continue;
    const double x = static_cast<double>(k), w = 0.28;
    const ImU32 c = okabe_ito(k);
    const double q10 = engine::quantile(v, 0.1), q25 = engine::quantile(v, 0.25), q50 = engine::median(v),
                 q75 = engine::quantile(v, 0.75), q90 = engine::quantile(v, 0.9);
    p.line({{x, q10}, {x, q25}}, c, 1.5f);
    p.line({{x, q75}, {x, q90}}, c, 1.5f);
    p.line({{x - w / 2, q10}, {x + w / 2, q10}}, c, 1.5f);
    p.line({{x - w / 2, q90}, {x + w / 2, q90}}, c, 1.5f);
    p.polygon({{x - w, q25}, {x + w, q25}, {x + w, q75}, {x - w, q75}}, okabe_ito(k, 45), c, 1.5f);
    p.line({{x - w, q50}, {x + w, q50}}, c, 3.0f);
    // Every value a dot, spread across the box by its rank (deterministic, no jitter draw).
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      const double t = sorted.size() == 1 ? 0.0 : (static_cast<double>((i * 7) % sorted.size()) / (sorted.size() - 1) - 0.5);
      p.marker(x + 1.6 * w * t, sorted[i], Marker::FilledCircle, okabe_ito(k, 170), 2.6f);
    }
  }
  p.category_labels(labels);
}

void draw_grouped_bars(Renderer& r, Canvas dl, Rect rect, const std::vector<std::string>& categories,
                       const std::vector<BarSeries>& series, const std::string& title, const std::string& xlabel,
                       const std::string& ylabel, double ymax) {
  Plot p(r, dl, rect);
  p.set_title(title);
  p.set_range(-0.6, static_cast<double>(categories.size()) - 0.4, 0.0, ymax * (1.0 + 0.09 * static_cast<double>(series.size() + 1)));  // room for the legend
  p.axes(xlabel, ylabel, true, false);
  p.category_labels(categories);
  const double group = 0.8, w = group / static_cast<double>(std::max<std::size_t>(series.size(), 1));
  std::vector<Plot::LegendEntry> legend;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const ImU32 c = okabe_ito(s);
    for (std::size_t k = 0; k < categories.size() && k < series[s].values.size(); ++k) {
      const double v = series[s].values[k];
      if (!std::isfinite(v)) continue;
      const double x0 = static_cast<double>(k) - group / 2 + w * static_cast<double>(s);
      p.polygon({{x0 + 0.05 * w, 0}, {x0 + 0.95 * w, 0}, {x0 + 0.95 * w, v}, {x0 + 0.05 * w, v}}, okabe_ito(s, 200), c, 1.0f);
    }
    legend.push_back({series[s].label, c});
  }
  p.legend(legend);
}

void draw_caption(Renderer& r, Canvas dl, Rect rect, const std::string& text) {
  ImFont* f = r.font(FontRole::Small);
  const ImVec2 ts = f->CalcTextSizeA(f->FontSize, FLT_MAX, 0, text.c_str());
  dl.AddText(f, f->FontSize, {rect.x + 10, rect.bottom() - ts.y - 6}, rgba(100, 100, 100), text.c_str());
}

}  // namespace egompc::render
