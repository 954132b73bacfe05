// Statistical charts for experiments (sweeps, Fig. 5): lines of medians with percentile bands,
// medians with whiskers, box-and-strip plots and grouped bars, each one panel drawn with Plot.
// Series take their colours from the Okabe-Ito palette, which stays distinct under the common
// colour-vision deficiencies (Okabe and Ito 2008).
#pragma once

#include <string>
#include <vector>

#include "render/plot.hpp"

namespace egompc::render {

// The i-th colour of the Okabe-Ito palette, ordered for lines on white (blue, vermillion,
// bluish green, reddish purple, orange, sky blue, black, yellow), repeating after eight.
ImU32 okabe_ito(std::size_t i, int alpha = 255);
// How series k is told apart from every other of a chart: its colour okabe_ito(k); from the
// ninth series on, also a marker of its own (filled circles for the first eight, then squares,
// triangles, diamonds, ...) and a dashed line, so that 64 series are all distinct.
struct SeriesStyle {
  ImU32 color;
  Marker marker;
  bool dashed;
};
SeriesStyle series_style(std::size_t k);

// One series of a line chart: at each x, a centre value and a low-high range.
struct BandSeries {
  std::string label;
  std::vector<double> x, centre, lo, hi;
};
// A line through the centres with the low-high range as a translucent band (band = true), or
// as whiskers at each point (band = false; series are offset a little in x so whiskers do not
// overlap). y_from_zero: the y range starts at 0 (times, costs). With `categories`, x holds
// their indices 0, 1, ... and the axis is labelled by them.
void draw_band_chart(Renderer&, Canvas, Rect, const std::vector<BandSeries>&, const std::string& title,
                     const std::string& xlabel, const std::string& ylabel, bool band, bool y_from_zero,
                     const std::vector<std::string>& categories = {});

// The same on log-log axes (values > 0; the others are left out): how a time grows with a size.
// dashed[k]: series k drawn dashed (a second family beside the first, say). x_lo < x_hi, both
// > 0: the x axis spans them (panels side by side on one x scale) rather than the data drawn.
void draw_loglog_chart(Renderer&, Canvas, Rect, const std::vector<BandSeries>&, const std::string& title,
                       const std::string& xlabel, const std::string& ylabel, const std::vector<bool>& dashed = {},
                       double x_lo = 0, double x_hi = 0);

// Values per category (a solver, say): a box from the 25th to the 75th percentile, the median
// as a bar, whiskers from the 10th to the 90th, and every value a dot spread across the box.
struct Distribution {
  std::string label;
  std::vector<double> values;
};
void draw_box_strip(Renderer&, Canvas, Rect, const std::vector<Distribution>&, const std::string& title,
                    const std::string& ylabel);

// Bars per category and series: values[s][c] for series s at category c, in [0, ymax].
struct BarSeries {
  std::string label;
  std::vector<double> values;
};
void draw_grouped_bars(Renderer&, Canvas, Rect, const std::vector<std::string>& categories,
                       const std::vector<BarSeries>&, const std::string& title, const std::string& xlabel,
                       const std::string& ylabel, double ymax);

// A caption line along the bottom of `rect` (the figure's), small and grey.
void draw_caption(Renderer&, Canvas, Rect, const std::string& text);

}  // namespace egompc::render
