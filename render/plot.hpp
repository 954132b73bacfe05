// 2-D plotting on a Canvas (an ImGui draw list, or a PDF or SVG page): one Plot is one panel with axes, ticks chosen by the 1-2-5
// rule, labels, a title, an optional colorbar and legend, and data drawn in its coordinates
// (polylines, markers, arrows, shapes, heatmaps as textures, contour lines). Views build on it.
#pragma once

#include <imgui.h>

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "render/canvas.hpp"
#include "render/renderer.hpp"

namespace egompc::render {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;  // pixels, y down
  float right() const { return x + w; }
  float bottom() const { return y + h; }
};

constexpr ImU32 rgba(int r, int g, int b, int a = 255) {
  return IM_COL32(r, g, b, a);
}

// A colormap: stops evenly spaced on [0, 1], interpolated linearly in sRGB.
struct Colormap {
  std::string name;
  std::vector<std::array<float, 3>> stops;  // 0..255
  ImU32 at(double t) const;
};
const Colormap& viridis();    // perceptually uniform, for mean, std, true cost
const Colormap& magma();      // for EI
const Colormap& diverging();  // blue - white - red
const Colormap& colormap_by_name(const std::string& name);  // "viridis", "magma", "diverging"

// Tick positions covering [lo, hi] with about `target` steps of 1, 2 or 5 times a power of 10.
std::vector<double> nice_ticks(double lo, double hi, int target, double* step = nullptr);
std::string tick_label(double value, double step);
// One number through a printf format that takes one double ("%.3g", "%.2f s"): labels and captions.
std::string format_value(const char* printf_format, double value);

enum class Marker { Circle, FilledCircle, Square, Diamond, Cross, Plus, Star, Triangle };

// A plot's mapping between data and frame pixels, as plain numbers: it outlives the frame it was
// drawn in (what a mouse position over a drawn view means, in the window).
struct AxisMap {
  Rect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  ImVec2 px(double x, double y) const {
    return {static_cast<float>(area.x + (x - x0) / (x1 - x0) * area.w), static_cast<float>(area.y + (y1 - y) / (y1 - y0) * area.h)};
  }
  Eigen::Vector2d data(float px_x, float px_y) const {
    return {x0 + (px_x - area.x) / area.w * (x1 - x0), y1 - (px_y - area.y) / area.h * (y1 - y0)};
  }
  bool contains(float x, float y) const { return x >= area.x && x <= area.right() && y >= area.y && y <= area.bottom(); }
};

class Plot {
public:
  Plot(Renderer& renderer, Canvas canvas, Rect panel);

  // Call before set_range: room for a colorbar at the right.
  void reserve_colorbar() { colorbar_ = true; layout(); }
  // Call before set_range: a cell of a grid of plots (the slice matrix), with small margins and
  // tick labels only where asked; axes() then draws no axis labels (the grid labels its rows
  // and columns).
  void compact(bool x_ticks, bool y_ticks) { compact_ = true, x_ticks_ = x_ticks, y_ticks_ = y_ticks; layout(); }
  void set_title(const std::string& t) { title_ = t; }
  // Log axes: the caller passes log10 of its values on that axis, and axes() ticks and labels
  // the values themselves (1, 2, 5, 10, 20, ...; decades alone when those would crowd).
  void log_scale(bool x, bool y) { log_x_ = x, log_y_ = y; }
  // equal_aspect: widen one range so that one unit has the same length on both axes.
  void set_range(double x0, double x1, double y0, double y1, bool equal_aspect = false);
  ImVec2 px(double x, double y) const;
  double px_per_unit_x() const { return area_.w / (x1_ - x0_); }
  // Inverse of px.
  Eigen::Vector2d data(float px_x, float px_y) const {
    return {x0_ + (px_x - area_.x) / area_.w * (x1_ - x0_), y1_ - (px_y - area_.y) / area_.h * (y1_ - y0_)};
  }
  const Rect& area() const { return area_; }
  AxisMap axis_map() const { return {area_, x0_, x1_, y0_, y1_}; }

  // x_ticks = false: no numeric ticks on x (a chart of categories labels them itself, category_labels).
  void axes(const std::string& xlabel, const std::string& ylabel, bool grid = true, bool x_ticks = true);
  // Labels centred under the area at data x = 0, 1, 2, ...
  void category_labels(const std::vector<std::string>& labels);
  void line(const std::vector<Eigen::Vector2d>& pts, ImU32 color, float width = 2.0f, bool dashed = false);
  void marker(double x, double y, Marker m, ImU32 color, float size = 5.0f);
  void arrow(double x, double y, double angle, float length_px, ImU32 color, float width = 2.0f);
  void polygon(const std::vector<Eigen::Vector2d>& pts, ImU32 fill, ImU32 outline, float width = 1.5f);
  void circle(double cx, double cy, double r, ImU32 fill, ImU32 outline, float width = 1.5f);
  void band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi, ImU32 fill);
  // values(r, c) at (xs[c], ys[r]); cell-centred texture stretched over the data extent.
  void heatmap(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& values, double vmin,
               double vmax, const Colormap& cmap);
  void contours(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& values,
                const std::vector<double>& levels, ImU32 color, float width = 1.0f);
  void colorbar(const Colormap& cmap, double vmin, double vmax, const std::string& label);
  struct LegendEntry {
    std::string label;
    ImU32 color;
    Marker marker = Marker::FilledCircle;
    bool is_line = false;
    bool dashed = false;  // a line drawn dashed in the plot is dashed here too
    bool area = false;    // a filled swatch with its edge in `edge` (a zone), not a marker
    ImU32 edge = 0;
  };
  void legend(const std::vector<LegendEntry>& entries, bool top_right = true);

  void note(const std::string& text, ImU32 color = rgba(90, 90, 90));  // centred in the area
  // Small lines at the bottom left of the area, on a translucent white box (nothing if empty).
  void annotate(const std::vector<std::string>& lines);
  void text(double x, double y, const std::string& s, ImU32 color, FontRole role = FontRole::Small);

private:
  void layout();

  Renderer& r_;
  Canvas dl_;
  Rect panel_, area_;
  std::string title_;
  bool colorbar_ = false;
  bool compact_ = false, x_ticks_ = true, y_ticks_ = true;
  bool log_x_ = false, log_y_ = false;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
};

// A marker centred on a frame pixel, as Plot::marker draws it.
void draw_marker(Canvas, ImVec2 centre, Marker, ImU32 color, float size);

// A key strip: entries in a row, on as many rows as `width` needs, then `note` in grey; each
// entry shows the mark as a plot draws it (on a grey chip, so that white rings show), a line
// (dashed if it is), or a filled swatch. key_strip_height is the height it takes; draw_key_strip
// draws it in `strip` (its top-left corner, and its width).
float key_strip_height(Renderer&, const std::vector<Plot::LegendEntry>&, const std::string& note, float width);
void draw_key_strip(Renderer&, Canvas, Rect strip, const std::vector<Plot::LegendEntry>&, const std::string& note);

}  // namespace egompc::render
