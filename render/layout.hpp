// Layouts: which views a frame shows, and where (a panel is a view in a rectangle of the frame,
// in fractions of it). Named layouts, or a layout file; the frame itself is composed in
// render/frame.hpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/io/json_io.hpp"
#include "render/plot.hpp"

namespace egompc::render {

enum class SliceLayer { Mean, Sd, Truth, Ei };
inline constexpr SliceLayer kSliceLayers[] = {SliceLayer::Mean, SliceLayer::Sd, SliceLayer::Truth, SliceLayer::Ei};
std::string to_string(SliceLayer);  // "mean", "std", "truth", "ei"

// The views a panel can show, with the one name each has in layout files and messages.
enum class View { Map, Plans, Controls, Slice, Matrix, Convergence, Hyper };
const std::vector<std::pair<View, std::string>>& view_names();
std::string to_string(View);

// The most panels a layout file may have (each draws a view of its own: a slice panel computes
// a grid of resolution^2 predictions).
constexpr int kMaxLayoutPanels = 64;

struct Panel {
  View view = View::Map;
  SliceLayer layer = SliceLayer::Mean;
  float x = 0, y = 0, w = 1, h = 1;  // fractions of the frame below its header
};
struct Layout {
  std::string name;
  std::vector<Panel> panels;
  bool needs_slices() const;
  bool needs_truth() const;
  bool needs_matrix() const;
};
// "dashboard" (map, controls, mean, std, EI, convergence), "surrogate" (mean, std, truth, EI),
// "map", "plans", "kriging" (mean, EI, convergence and the hyper-parameters), "matrix" (the
// slice matrix of the mean); or a JSON file {"name": ..., "panels": [{"view": "slice", "layer": "ei", "rect": [x, y, w, h]}]}.
Layout layout_by_name_or_file(const std::string& name_or_file);
Layout layout_from_json(const engine::Json&, const std::string& path = "layout");
std::vector<std::string> layout_names();

constexpr float kHeaderHeight = 34.0f;  // the frame's title line, pixels
// Where a panel lands in a frame of width x height.
Rect panel_rect(const Panel&, int width, int height);

}  // namespace egompc::render
