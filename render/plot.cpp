#include "render/plot.hpp"

#include "render/contours.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

namespace egompc::render {

namespace {
Colormap make(const char* name, std::initializer_list<unsigned> hex) {
  Colormap c;
  c.name = name;
  for (unsigned h : hex) c.stops.push_back({float((h >> 16) & 255), float((h >> 8) & 255), float(h & 255)});
  return c;
}
}  // namespace

// viridis and magma: matplotlib's (van der Walt & Smith), 9 evenly spaced stops.
const Colormap& viridis() {
  static const Colormap c = make("viridis", {0x440154, 0x472D7B, 0x3B528B, 0x2C728E, 0x21908C, 0x27AD81, 0x5DC863,
                                             0xAADC32, 0xFDE725});
  return c;
}
const Colormap& magma() {
  static const Colormap c = make("magma", {0x000004, 0x1D1147, 0x51127C, 0x822681, 0xB63679, 0xE65164, 0xFB8861,
                                           0xFEC287, 0xFCFDBF});
  return c;
}
// ColorBrewer RdBu, reversed: blue for low, red for high.
const Colormap& diverging() {
  static const Colormap c = make("diverging", {0x2166AC, 0x4393C3, 0x92C5DE, 0xD1E5F0, 0xF7F7F7, 0xFDDBC7, 0xF4A582,
                                               0xD6604D, 0xB2182B});
  return c;
}
const Colormap& colormap_by_name(const std::string& name) {
  if (name == "magma") return magma();
  if (name == "diverging") return diverging();
  return viridis();
}

ImU32 Colormap::at(double t) const {
  if (!std::isfinite(t)) return rgba(200, 200, 200);
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), stops.size() - 2);
  const float f = static_cast<float>(t - static_cast<double>(i));
  const auto& a = stops[i];
  const auto& b = stops[i + 1];
  // lround for the non-negative values here (a convex mix of stops in 0..255), without the
  // call: the float widened to double plus 0.5 is exact, and truncating it is rounding half up.
  auto mix = [&](int k) { return static_cast<int>(static_cast<double>(a[k] + f * (b[k] - a[k])) + 0.5); };
  return rgba(mix(0), mix(1), mix(2));
}

std::vector<double> nice_ticks(double lo, double hi, int target, double* step_out) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  // Multiples k s of the step within [lo, hi], at most 1000 (a range below the values' own
  // resolution gives none rather than a loop that never ends).
  auto fill = [&](double s) {
    std::vector<double> out;
    const double k0 = std::ceil(lo / s - 1e-9), k1 = std::floor(hi / s + 1e-9);
    if (!(k1 - k0 < 1000.0) || !(std::abs(k0) < 1e15 && std::abs(k1) < 1e15)) return out;
    for (double k = k0; k <= k1; k += 1.0) out.push_back(k == 0.0 ? 0.0 : k * s);
    return out;
  };
  ticks = fill(step);
  // Two ticks rather than one, so that an axis reads as a scale (a zoomed slice 0.6 wide at a
  // target of 2 got a step of 0.5 and one tick): the next smaller of 1, 2, 5 times a power of
  // ten, where that gives at most target + 1 ticks (more would crowd a small plot's labels).
  for (int k = 0; k < 3 && ticks.size() < 2; ++k) {  // at most three steps down: 5 -> 2 -> 1 -> 0.5
    const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double finer = step * (m < 3.0 ? 0.5 : 0.4);  // 1 -> 0.5, 2 -> 1, 5 -> 2
    std::vector<double> more = fill(finer);
    if (more.size() <= ticks.size() || static_cast<int>(more.size()) > std::max(1, target) + 1) break;
    ticks.swap(more);
    step = finer;
  }
  if (step_out) *step_out = step;
  return ticks;
}

std::string format_value(const char* printf_format, double value) {
  char buf[96];
  std::snprintf(buf, sizeof buf, printf_format, value);
  return buf;
}

std::string tick_label(double v, double step) {
  char buf[48];
  const double a = std::max(std::abs(v), step);
  if (a >= 1e5 || a < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  std::string s = buf;
  if (s[0] == '-') s = "\u2212" + s.substr(1);  // a real minus sign
  return s;
}

Plot::Plot(Renderer& renderer, Canvas canvas, Rect panel) : r_(renderer), dl_(canvas), panel_(panel) { layout(); }

void Plot::layout() {
  float top = 48.0f, left = 62.0f, bottom = 46.0f, right = colorbar_ ? 92.0f : 14.0f;
  if (compact_) top = 3.0f, left = y_ticks_ ? 42.0f : 3.0f, bottom = x_ticks_ ? 20.0f : 3.0f, right = 3.0f;
  area_ = {panel_.x + left, panel_.y + top, std::max(10.0f, panel_.w - left - right), std::max(10.0f, panel_.h - top - bottom)};
}

void Plot::set_range(double x0, double x1, double y0, double y1, bool equal_aspect) {
  if (!(x1 > x0)) x1 = x0 + 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  if (equal_aspect) {
    const double sx = area_.w / (x1 - x0), sy = area_.h / (y1 - y0);
    if (sx > sy) {
      const double c = 0.5 * (x0 + x1), half = 0.5 * area_.w / sy;
      x0 = c - half;
      x1 = c + half;
    } else {
      const double c = 0.5 * (y0 + y1), half = 0.5 * area_.h / sx;
      y0 = c - half;
      y1 = c + half;
    }
  }
  x0_ = x0;
  x1_ = x1;
  y0_ = y0;
  y1_ = y1;
}

ImVec2 Plot::px(double x, double y) const {
  return {static_cast<float>(area_.x + (x - x0_) / (x1_ - x0_) * area_.w),
          static_cast<float>(area_.y + (y1_ - y) / (y1_ - y0_) * area_.h)};
}

void Plot::category_labels(const std::vector<std::string>& labels) {
  ImFont* small = r_.font(FontRole::Small);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const ImVec2 p = px(static_cast<double>(i), y0_);
    const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, labels[i].c_str());
    dl_.AddText(small, small->FontSize, {p.x - ts.x / 2, area_.bottom() + 7}, rgba(40, 40, 40), labels[i].c_str());
  }
}

namespace {
// Ticks of a log10 axis over [lo, hi] (log10 units): 1, 2 and 5 times each power of ten, or the
// powers alone when there would be more than `target`; labels are the values.
std::vector<double> log_ticks(double lo, double hi, int target, std::vector<std::string>& labels) {
  std::vector<double> t;
  labels.clear();
  for (const bool all : {true, false}) {
    t.clear();
    labels.clear();
    for (int k = static_cast<int>(std::floor(lo)) - 1; k <= static_cast<int>(std::ceil(hi)); ++k)
      for (const double m : all ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
        const double v = std::log10(m) + k;
        if (v < lo - 1e-9 || v > hi + 1e-9) continue;
        t.push_back(v);
        char b[32];
        std::snprintf(b, sizeof b, "%g", m * std::pow(10.0, k));
        labels.push_back(b);
      }
    if (static_cast<int>(t.size()) <= target) break;
  }
  return t;
}
}  // namespace

void Plot::axes(const std::string& xlabel, const std::string& ylabel, bool grid, bool x_ticks) {
  ImFont* small = r_.font(FontRole::Small);
  ImFont* normal = r_.font(FontRole::Normal);
  ImFont* title = r_.font(FontRole::Title);
  const ImU32 ink = rgba(40, 40, 40), grey = rgba(225, 225, 225);
  double sx = 1, sy = 1;
  std::vector<std::string> xlabels, ylabels;
  const auto xt = log_x_ ? log_ticks(x0_, x1_, std::max(2, static_cast<int>(area_.w / 50)), xlabels)
                         : nice_ticks(x0_, x1_, std::max(2, static_cast<int>(area_.w / 90)), &sx);
  const auto yt = log_y_ ? log_ticks(y0_, y1_, std::max(2, static_cast<int>(area_.h / 30)), ylabels)
                         : nice_ticks(y0_, y1_, std::max(2, static_cast<int>(area_.h / 55)), &sy);
  if (compact_) x_ticks = x_ticks && x_ticks_;
  // On a log axis of at most two decades, light unlabelled lines at 3, 4, 6, 7, 8 and 9 times
  // each power of ten between the labelled 1, 2 and 5 (d = 3 and 4 on a d axis from 1 to 20).
  if (grid && !compact_) {
    const ImU32 faint = rgba(240, 240, 240);
    auto minor = [&](double lo, double hi, auto&& draw) {
      if (hi - lo > 2.0) return;
      for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::ceil(hi)); ++k)
        for (const double m : {3.0, 4.0, 6.0, 7.0, 8.0, 9.0}) {
          const double v = std::log10(m) + k;
          if (v > lo && v < hi) draw(v);
        }
    };
    if (log_x_ && x_ticks)
      minor(x0_, x1_, [&](double v) {
        const float x = px(v, y0_).x;
        dl_.AddLine({x, area_.y}, {x, area_.bottom()}, faint);
      });
    if (log_y_)
      minor(y0_, y1_, [&](double v) {
        const float y = px(x0_, v).y;
        dl_.AddLine({area_.x, y}, {area_.right(), y}, faint);
      });
  }
  // Every tick is marked; where their labels would touch (a small plot, a zoomed slice's
  // longer numbers), every second (third, ...) one is labelled.
  // The labels, once: a log axis has its own from log_ticks.
  if (!log_x_)
    for (const double v : xt) xlabels.push_back(tick_label(v, sx));
  if (!log_y_)
    for (const double v : yt) ylabels.push_back(tick_label(v, sy));
  auto label_stride = [&](const std::vector<double>& ticks, const std::vector<std::string>& labels, bool x) {
    // Each label's extent along the axis, where it is drawn (compact plots keep edge labels inside).
    std::vector<std::pair<float, float>> spans;
    const float lo = x ? area_.x : area_.y, hi = x ? area_.right() : area_.bottom();
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, labels[i].c_str());
      const ImVec2 p = x ? px(ticks[i], y0_) : px(x0_, ticks[i]);
      const float w = x ? ts.x : ts.y;
      float a = (x ? p.x : p.y) - w / 2;
      if (compact_) a = std::clamp(a, lo, std::max(lo, hi - w));
      spans.emplace_back(a, a + w);
    }
    std::size_t stride = 1;
    for (; stride < std::max<std::size_t>(1, spans.size()); ++stride) {
      bool clear = true;
      for (std::size_t i = 0; i + stride < spans.size(); i += stride) {
        const auto [a0, a1] = spans[i];
        const auto [b0, b1] = spans[i + stride];
        if (std::min(a1, b1) + 4.0f > std::max(a0, b0)) clear = false;  // less than 4 px apart
      }
      if (clear) break;
    }
    return stride;
  };
  const std::size_t x_stride = label_stride(xt, xlabels, true), y_stride = label_stride(yt, ylabels, false);
  for (std::size_t i = 0; i < (x_ticks ? xt.size() : 0); ++i) {
    const double v = xt[i];
    const ImVec2 p = px(v, y0_);
    if (grid) dl_.AddLine({p.x, area_.y}, {p.x, area_.bottom()}, grey);
    dl_.AddLine({p.x, area_.bottom()}, {p.x, area_.bottom() + 5}, ink, 1.2f);
    if (i % x_stride != 0) continue;
    const std::string& s = xlabels[i];
    const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, s.c_str());
    // Compact plots sit side by side (the slice matrix): a label at an edge stays within its own
    // plot's width rather than running into the next plot's.
    const float tx = compact_ ? std::clamp(p.x - ts.x / 2, area_.x, std::max(area_.x, area_.right() - ts.x)) : p.x - ts.x / 2;
    dl_.AddText(small, small->FontSize, {tx, area_.bottom() + 7}, ink, s.c_str());
  }
  for (std::size_t i = 0; i < (!compact_ || y_ticks_ ? yt.size() : 0); ++i) {
    const double v = yt[i];
    const ImVec2 p = px(x0_, v);
    if (grid) dl_.AddLine({area_.x, p.y}, {area_.right(), p.y}, grey);
    dl_.AddLine({area_.x - 5, p.y}, {area_.x, p.y}, ink, 1.2f);
    if (i % y_stride != 0) continue;
    const std::string& s = ylabels[i];
    const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, s.c_str());
    const float ty = compact_ ? std::clamp(p.y - ts.y / 2, area_.y, std::max(area_.y, area_.bottom() - ts.y)) : p.y - ts.y / 2;
    dl_.AddText(small, small->FontSize, {area_.x - 8 - ts.x, ty}, ink, s.c_str());
  }
  dl_.AddRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, ink, 0.0f, 0, 1.2f);
  if (compact_) return;
  if (!xlabel.empty()) {
    const ImVec2 ts = normal->CalcTextSizeA(normal->FontSize, FLT_MAX, 0, xlabel.c_str());
    dl_.AddText(normal, normal->FontSize, {area_.x + area_.w / 2 - ts.x / 2, area_.bottom() + 24}, ink, xlabel.c_str());
  }
  if (!ylabel.empty())  // above the axis, left-aligned: readable without rotated text
    dl_.AddText(normal, normal->FontSize, {panel_.x + 8, area_.y - normal->FontSize - 4}, ink, ylabel.c_str());
  if (!title_.empty()) {
    const ImVec2 ts = title->CalcTextSizeA(title->FontSize, FLT_MAX, 0, title_.c_str());
    dl_.AddText(title, title->FontSize, {panel_.x + panel_.w / 2 - ts.x / 2, panel_.y + 4}, rgba(10, 10, 10), title_.c_str());
  }
}

void Plot::line(const std::vector<Eigen::Vector2d>& pts, ImU32 color, float width, bool dashed) {
  if (pts.size() < 2) return;
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  if (!dashed) {
    std::vector<ImVec2> p;
    p.reserve(pts.size());
    for (const auto& q : pts) p.push_back(px(q.x(), q.y()));
    dl_.AddPolyline(p.data(), static_cast<int>(p.size()), color, 0, width);
  } else {
    // Dashes of 8 px every 13 px, by arc length, so the pattern runs on across segments.
    float arc = 0.0f;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const ImVec2 a = px(pts[i - 1].x(), pts[i - 1].y()), b = px(pts[i].x(), pts[i].y());
      const float len = std::hypot(b.x - a.x, b.y - a.y);
      for (float t = 0.0f; t < len;) {
        const float phase = std::fmod(arc + t, 13.0f);
        if (phase < 8.0f) {
          const float e = std::min(len, t + 8.0f - phase);
          dl_.AddLine({a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len},
                      {a.x + (b.x - a.x) * e / len, a.y + (b.y - a.y) * e / len}, color, width);
          t = e;
        } else {
          t += 13.0f - phase;
        }
      }
      arc += len;
    }
  }
  dl_.PopClipRect();
}

void Plot::marker(double x, double y, Marker m, ImU32 color, float s) {
  const ImVec2 c = px(x, y);
  if (c.x < area_.x - 1 || c.x > area_.right() + 1 || c.y < area_.y - 1 || c.y > area_.bottom() + 1) return;
  draw_marker(dl_, c, m, color, s);
}

void draw_marker(Canvas dl, ImVec2 c, Marker m, ImU32 color, float s) {
  const ImU32 edge = rgba(20, 20, 20);
  switch (m) {
    case Marker::Circle: dl.AddCircle(c, s, color, 0, 2.0f); break;
    case Marker::FilledCircle:
      dl.AddCircleFilled(c, s, color, 0);
      dl.AddCircle(c, s, edge, 0, 1.0f);
      break;
    case Marker::Square:
      dl.AddRectFilled({c.x - s, c.y - s}, {c.x + s, c.y + s}, color);
      dl.AddRect({c.x - s, c.y - s}, {c.x + s, c.y + s}, edge);
      break;
    case Marker::Diamond:
      dl.AddQuadFilled({c.x, c.y - s * 1.3f}, {c.x + s * 1.3f, c.y}, {c.x, c.y + s * 1.3f}, {c.x - s * 1.3f, c.y}, color);
      dl.AddQuad({c.x, c.y - s * 1.3f}, {c.x + s * 1.3f, c.y}, {c.x, c.y + s * 1.3f}, {c.x - s * 1.3f, c.y}, edge);
      break;
    case Marker::Cross:
      dl.AddLine({c.x - s, c.y - s}, {c.x + s, c.y + s}, color, 2.5f);
      dl.AddLine({c.x - s, c.y + s}, {c.x + s, c.y - s}, color, 2.5f);
      break;
    case Marker::Plus:
      dl.AddLine({c.x - s, c.y}, {c.x + s, c.y}, color, 2.5f);
      dl.AddLine({c.x, c.y - s}, {c.x, c.y + s}, color, 2.5f);
      break;
    case Marker::Triangle:
      dl.AddTriangleFilled({c.x, c.y - s * 1.2f}, {c.x + s, c.y + s * 0.8f}, {c.x - s, c.y + s * 0.8f}, color);
      dl.AddTriangle({c.x, c.y - s * 1.2f}, {c.x + s, c.y + s * 0.8f}, {c.x - s, c.y + s * 0.8f}, edge);
      break;
    case Marker::Star: {
      ImVec2 p[10];
      for (int k = 0; k < 10; ++k) {
        const float rad = (k % 2 ? 0.45f : 1.0f) * s * 1.5f;
        const float a = static_cast<float>(-M_PI / 2 + k * M_PI / 5);
        p[k] = {c.x + rad * std::cos(a), c.y + rad * std::sin(a)};
      }
      for (int k = 0; k < 10; k += 2) dl.AddTriangleFilled(c, p[k], p[(k + 1) % 10], color), dl.AddTriangleFilled(c, p[(k + 9) % 10], p[k], color);
      dl.AddPolyline(p, 10, edge, ImDrawFlags_Closed, 1.0f);
      break;
    }
  }
}

void Plot::arrow(double x, double y, double angle, float len, ImU32 color, float width) {
  const ImVec2 a = px(x, y);
  const ImVec2 d{static_cast<float>(std::cos(angle)), static_cast<float>(-std::sin(angle))};  // y up in data
  const ImVec2 b{a.x + d.x * len, a.y + d.y * len};
  dl_.AddLine(a, b, color, width);
  const ImVec2 n{-d.y, d.x};
  const float h = 4.0f + 2.5f * width;
  dl_.AddTriangleFilled(b, {b.x - d.x * h + n.x * h * 0.6f, b.y - d.y * h + n.y * h * 0.6f},
                        {b.x - d.x * h - n.x * h * 0.6f, b.y - d.y * h - n.y * h * 0.6f}, color);
}

void Plot::polygon(const std::vector<Eigen::Vector2d>& pts, ImU32 fill, ImU32 outline, float width) {
  if (pts.size() < 3) return;
  std::vector<ImVec2> p;
  for (const auto& q : pts) p.push_back(px(q.x(), q.y()));
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  // One convex fill (no seams); a concave polygon is filled approximately, its outline exact.
  dl_.AddConvexPolyFilled(p.data(), static_cast<int>(p.size()), fill);
  dl_.AddPolyline(p.data(), static_cast<int>(p.size()), outline, ImDrawFlags_Closed, width);
  dl_.PopClipRect();
}

void Plot::circle(double cx, double cy, double r, ImU32 fill, ImU32 outline, float width) {
  const ImVec2 c = px(cx, cy);
  const float rp = static_cast<float>(r * px_per_unit_x());
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  dl_.AddCircleFilled(c, rp, fill, 64);
  dl_.AddCircle(c, rp, outline, 64, width);
  dl_.PopClipRect();
}

void Plot::band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi, ImU32 fill) {
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  std::vector<ImVec2> lower, upper;
  for (std::size_t i = 0; i < xs.size(); ++i) lower.push_back(px(xs[i], lo[i])), upper.push_back(px(xs[i], hi[i]));
  dl_.AddBandFilled(lower, upper, fill);
  dl_.PopClipRect();
}

void Plot::heatmap(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& v, double vmin,
                   double vmax, const Colormap& cmap) {
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size());
  Image img(nx, ny);
  const double span = vmax > vmin ? vmax - vmin : 1.0;
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c) {
      const ImU32 col = cmap.at((v(r, c) - vmin) / span);
      std::uint8_t* p = img.pixel(c, ny - 1 - r);  // image row 0 is the top: the largest y
      p[0] = col & 255;
      p[1] = (col >> 8) & 255;
      p[2] = (col >> 16) & 255;
      p[3] = 255;
    }
  }
  // Cells are centred on the grid points, so the image extends half a cell beyond them.
  const double hx = nx > 1 ? 0.5 * (xs[nx - 1] - xs[0]) / (nx - 1) : 0.5;
  const double hy = ny > 1 ? 0.5 * (ys[ny - 1] - ys[0]) / (ny - 1) : 0.5;
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  dl_.AddImage(r_, img, px(xs[0] - hx, ys[ny - 1] + hy), px(xs[nx - 1] + hx, ys[0] - hy), true);
  dl_.PopClipRect();
}

void Plot::contours(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& v,
                    const std::vector<double>& levels, ImU32 color, float width) {
  dl_.PushClipRect({area_.x, area_.y}, {area_.right(), area_.bottom()}, true);
  std::vector<Eigen::Vector2d> pixels;
  std::vector<ImVec2> drawn;
  for (const double L : levels) {
    for (const ContourLine& line : contour_lines(xs, ys, v, L)) {
      pixels.clear();
      for (const Eigen::Vector2d& q : line.points) {
        const ImVec2 p = px(q.x(), q.y());
        pixels.emplace_back(p.x, p.y);
      }
      // A tenth of a pixel: the points a 1 px antialiased line can show.
      const std::vector<Eigen::Vector2d> kept = simplify_polyline(pixels, line.closed, 0.1);
      if (kept.size() < 2) continue;
      drawn.clear();
      for (const Eigen::Vector2d& q : kept) drawn.push_back({static_cast<float>(q.x()), static_cast<float>(q.y())});
      dl_.AddPolyline(drawn.data(), static_cast<int>(drawn.size()), color, line.closed ? ImDrawFlags_Closed : 0, width);
    }
  }
  dl_.PopClipRect();
}

void Plot::colorbar(const Colormap& cmap, double vmin, double vmax, const std::string& label) {
  ImFont* small = r_.font(FontRole::Small);
  const float x = area_.right() + 14, w = 14, y0 = area_.y, y1 = area_.bottom();
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    const float a = y1 - (y1 - y0) * i / n, b = y1 - (y1 - y0) * (i + 1) / n;
    dl_.AddRectFilled({x, b}, {x + w, a + 0.5f}, cmap.at((i + 0.5) / n));
  }
  dl_.AddRect({x, y0}, {x + w, y1}, rgba(40, 40, 40));
  double step = 1;
  const double span = vmax > vmin ? vmax - vmin : 1.0;
  for (double v : nice_ticks(vmin, vmin + span, std::max(2, static_cast<int>((y1 - y0) / 45)), &step)) {
    const float y = static_cast<float>(y1 - (v - vmin) / span * (y1 - y0));
    // The tick inside the bar, dark over light and light over dark, and the label clear of the
    // bar: a tick beside the label read as a minus sign ("-5000" for 5000).
    dl_.AddLine({x + w - 5, y}, {x + w, y}, rgba(20, 20, 20), 1.5f);
    dl_.AddLine({x, y}, {x + 5, y}, rgba(255, 255, 255), 1.5f);
    const std::string s = tick_label(v, step);
    dl_.AddText(small, small->FontSize, {x + w + 5, y - small->FontSize / 2}, rgba(40, 40, 40), s.c_str());
  }
  if (!label.empty()) {
    const ImVec2 ts = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, label.c_str());
    dl_.AddText(small, small->FontSize, {x + w / 2 - ts.x / 2, y0 - small->FontSize - 4}, rgba(40, 40, 40), label.c_str());
  }
}

void Plot::legend(const std::vector<LegendEntry>& entries, bool top_right) {
  if (entries.empty()) return;
  ImFont* small = r_.font(FontRole::Small);
  float w = 0;
  for (const auto& e : entries) w = std::max(w, small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, e.label.c_str()).x);
  const float row = small->FontSize + 5, bw = w + 40, bh = row * entries.size() + 8;
  const float x = top_right ? area_.right() - bw - 6 : area_.x + 6, y = area_.y + 6;
  dl_.AddRectFilled({x, y}, {x + bw, y + bh}, rgba(255, 255, 255, 225), 3.0f);
  dl_.AddRect({x, y}, {x + bw, y + bh}, rgba(150, 150, 150), 3.0f);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const float cy = y + 4 + row * i + row / 2;
    if (e.is_line && e.dashed) {
      for (float a = x + 6; a < x + 26; a += 7) dl_.AddLine({a, cy}, {std::min(a + 4, x + 26), cy}, e.color, 2.0f);
    } else if (e.is_line) {
      dl_.AddLine({x + 6, cy}, {x + 26, cy}, e.color, 2.5f);
    }
    if (e.is_line) {
      // A series told apart by its marker as well (the ninth on: render/charts.hpp) shows it here.
      if (e.marker != Marker::FilledCircle) draw_marker(dl_, {x + 16, cy}, e.marker, e.color, 4.0f);
    } else if (e.area) {  // the swatch is the mark: a filled patch with its edge
      dl_.AddRectFilled({x + 8, cy - 5}, {x + 24, cy + 5}, e.color);
      dl_.AddRect({x + 8, cy - 5}, {x + 24, cy + 5}, e.edge ? e.edge : rgba(20, 20, 20), 0.0f, 0, 1.5f);
    } else if (e.marker == Marker::Square) {
      dl_.AddRectFilled({x + 12, cy - 4}, {x + 20, cy + 4}, e.color);
      dl_.AddRect({x + 12, cy - 4}, {x + 20, cy + 4}, rgba(20, 20, 20));
    } else if (e.marker != Marker::FilledCircle) {  // the marker the plot draws (a star for a goal, ...)
      draw_marker(dl_, {x + 16, cy}, e.marker, e.color, 5.0f);
    } else {
      const ImVec2 c{x + 16, cy};
      dl_.AddCircleFilled(c, 4.5f, e.color);
      dl_.AddCircle(c, 4.5f, rgba(20, 20, 20));
    }
    dl_.AddText(small, small->FontSize, {x + 32, cy - small->FontSize / 2}, rgba(30, 30, 30), e.label.c_str());
  }
}

void Plot::note(const std::string& text, ImU32 color) {
  ImFont* f = r_.font(FontRole::Normal);
  const ImVec2 ts = f->CalcTextSizeA(f->FontSize, FLT_MAX, 0, text.c_str());
  dl_.AddText(f, f->FontSize, {area_.x + area_.w / 2 - ts.x / 2, area_.y + area_.h / 2 - ts.y / 2}, color, text.c_str());
}

void Plot::annotate(const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  ImFont* small = r_.font(FontRole::Small);
  float w = 0;
  for (const auto& l : lines) w = std::max(w, small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, l.c_str()).x);
  const float row = small->FontSize + 3, h = row * static_cast<float>(lines.size()) + 6;
  const float x = area_.x + 6, y = area_.bottom() - h - 6;
  dl_.AddRectFilled({x, y}, {x + w + 10, y + h}, rgba(255, 255, 255, 215), 3.0f);
  for (std::size_t i = 0; i < lines.size(); ++i)
    dl_.AddText(small, small->FontSize, {x + 5, y + 3 + row * static_cast<float>(i)}, rgba(30, 30, 30), lines[i].c_str());
}

void Plot::text(double x, double y, const std::string& s, ImU32 color, FontRole role) {
  ImFont* f = r_.font(role);
  dl_.AddText(f, f->FontSize, px(x, y), color, s.c_str());
}

}  // namespace egompc::render

namespace egompc::render {

namespace {
// One entry of a key strip at (x, cy): its width; drawn only when `draw`.
float key_item(Renderer& r, Canvas* canvas, float x, float cy, const Plot::LegendEntry& e) {
  ImFont* small = r.font(FontRole::Small);
  const float w = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, e.label.c_str()).x;
  if (canvas) {
    Canvas& dl = *canvas;
    if (e.is_line && e.dashed) {
      for (float a = x; a < x + 18; a += 6) dl.AddLine({a, cy}, {std::min(a + 3.5f, x + 18), cy}, e.color, 1.8f);
    } else if (e.is_line) {
      dl.AddLine({x, cy}, {x + 18, cy}, e.color, 2.2f);
    } else if (e.area) {
      dl.AddRectFilled({x + 1, cy - 5}, {x + 17, cy + 5}, e.color);
      dl.AddRect({x + 1, cy - 5}, {x + 17, cy + 5}, e.edge ? e.edge : rgba(20, 20, 20), 0.0f, 0, 1.5f);
    } else {
      dl.AddRectFilled({x + 1, cy - 8}, {x + 17, cy + 8}, rgba(150, 150, 150), 3.0f);
      draw_marker(dl, {x + 9, cy}, e.marker, e.color, 4.0f);
    }
    dl.AddText(small, small->FontSize, {x + 22, cy - small->FontSize / 2}, rgba(30, 30, 30), e.label.c_str());
  }
  return 22 + w + 14;
}

// Lays the strip out (and draws it when `draw`): its height.
float key_strip(Renderer& r, Canvas* dl, Rect strip, const std::vector<Plot::LegendEntry>& entries, const std::string& note) {
  if (entries.empty() && note.empty()) return 0.0f;
  ImFont* small = r.font(FontRole::Small);
  const float row = small->FontSize + 8.0f, width = strip.w - 16;
  float x = 0, y = strip.y + row / 2 + 2;
  for (const auto& e : entries) {
    const float w = key_item(r, nullptr, 0, 0, e);
    if (x > 0 && x + w > width) x = 0, y += row;
    key_item(r, dl, strip.x + 8 + x, y, e);
    x += w;
  }
  if (!note.empty()) {
    const float w = small->CalcTextSizeA(small->FontSize, FLT_MAX, 0, note.c_str()).x;
    if (x > 0 && x + w > width) x = 0, y += row;
    if (dl) dl->AddText(small, small->FontSize, {strip.x + 8 + x, y - small->FontSize / 2}, rgba(90, 90, 90), note.c_str());
  }
  return y + row / 2 + 2 - strip.y;
}
}  // namespace

float key_strip_height(Renderer& r, const std::vector<Plot::LegendEntry>& entries, const std::string& note, float width) {
  return key_strip(r, nullptr, {0, 0, width, 0}, entries, note);
}

void draw_key_strip(Renderer& r, Canvas dl, Rect strip, const std::vector<Plot::LegendEntry>& entries, const std::string& note) {
  key_strip(r, &dl, strip, entries, note);
}

}  // namespace egompc::render
