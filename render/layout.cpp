#include "render/layout.hpp"

#include <algorithm>

#include "engine/io/error.hpp"

namespace egompc::render {

using engine::InputError;
using engine::Json;
using engine::ObjectReader;
using engine::read_json_file;

Rect panel_rect(const Panel& p, int width, int height) {
  return {p.x * width, kHeaderHeight + p.y * (height - kHeaderHeight), p.w * width, p.h * (height - kHeaderHeight)};
}

std::string to_string(SliceLayer l) {
  switch (l) {
    case SliceLayer::Mean: return "mean";
    case SliceLayer::Sd: return "std";
    case SliceLayer::Truth: return "truth";
    case SliceLayer::Ei: return "ei";
  }
  return "mean";
}


const std::vector<std::pair<View, std::string>>& view_names() {
  static const std::vector<std::pair<View, std::string>> names{
      {View::Map, "map"},         {View::Plans, "plans"},   {View::Controls, "controls"},       {View::Slice, "slice"},
      {View::Matrix, "matrix"},   {View::Convergence, "convergence"}, {View::Hyper, "hyper"}};
  return names;
}

std::string to_string(View v) {
  for (const auto& [view, name] : view_names())
    if (view == v) return name;
  return "map";
}

bool Layout::needs_slices() const {
  return std::any_of(panels.begin(), panels.end(), [](const Panel& p) { return p.view == View::Slice; });
}
bool Layout::needs_matrix() const {
  return std::any_of(panels.begin(), panels.end(), [](const Panel& p) { return p.view == View::Matrix; });
}
bool Layout::needs_truth() const {
  return std::any_of(panels.begin(), panels.end(), [](const Panel& p) { return p.view == View::Slice && p.layer == SliceLayer::Truth; });
}

std::vector<std::string> layout_names() { return {"dashboard", "surrogate", "map", "plans", "kriging", "matrix"}; }

namespace {
Panel panel(View view, float x, float y, float w, float h, SliceLayer l = SliceLayer::Mean) {
  Panel p;
  p.view = view;
  p.layer = l;
  p.x = x;
  p.y = y;
  p.w = w;
  p.h = h;
  return p;
}
}  // namespace

Layout layout_from_json(const Json& j, const std::string& path) {
  Layout L;
  ObjectReader r(j, path);
  r.read("name", L.name);
  const Json* ps = r.child("panels");
  if (!ps || !ps->is_array() || ps->empty()) throw InputError(r.path_of("panels"), "expected a non-empty array of panels");
  if (ps->size() > static_cast<std::size_t>(kMaxLayoutPanels))
    throw InputError(r.path_of("panels"), "at most " + std::to_string(kMaxLayoutPanels) + " panels, got " +
                                              std::to_string(ps->size()));
  for (std::size_t i = 0; i < ps->size(); ++i) {
    const std::string pp = r.path_of("panels") + "[" + std::to_string(i) + "]";
    ObjectReader pr((*ps)[i], pp);
    Panel p;
    std::vector<std::string> views;
    for (const auto& [v, name] : view_names()) views.push_back(name);
    std::string view;
    pr.read_choice("view", view, views);
    if (view.empty()) throw InputError(pp + ".view", "is required");
    for (const auto& [v, name] : view_names())
      if (name == view) p.view = v;
    std::vector<std::string> layers;
    for (SliceLayer l : kSliceLayers) layers.push_back(to_string(l));
    std::string layer = "mean";
    pr.read_choice("layer", layer, layers);
    for (SliceLayer l : kSliceLayers)
      if (to_string(l) == layer) p.layer = l;
    Eigen::VectorXd rect;
    pr.required("rect", rect);
    if (rect.size() != 4 || (rect.array() < 0).any() || rect[0] + rect[2] > 1.0001 || rect[1] + rect[3] > 1.0001 ||
        rect[2] <= 0 || rect[3] <= 0)
      throw InputError(pp + ".rect", "expected [x, y, w, h] as fractions of the frame, inside [0, 1]");
    p.x = static_cast<float>(rect[0]);
    p.y = static_cast<float>(rect[1]);
    p.w = static_cast<float>(rect[2]);
    p.h = static_cast<float>(rect[3]);
    pr.finish();
    L.panels.push_back(p);
  }
  r.finish();
  return L;
}

Layout layout_by_name_or_file(const std::string& name) {
  Layout L;
  L.name = name;
  if (name == "dashboard") {
    L.panels = {panel(View::Map, 0.0f, 0.0f, 0.36f, 0.6f), panel(View::Controls, 0.0f, 0.6f, 0.36f, 0.4f),
                panel(View::Slice, 0.36f, 0.0f, 0.32f, 0.5f, SliceLayer::Mean), panel(View::Slice, 0.68f, 0.0f, 0.32f, 0.5f, SliceLayer::Sd),
                panel(View::Slice, 0.36f, 0.5f, 0.32f, 0.5f, SliceLayer::Ei), panel(View::Convergence, 0.68f, 0.5f, 0.32f, 0.5f)};
  } else if (name == "surrogate") {
    L.panels = {panel(View::Slice, 0.0f, 0.0f, 0.5f, 0.5f, SliceLayer::Mean), panel(View::Slice, 0.5f, 0.0f, 0.5f, 0.5f, SliceLayer::Truth),
                panel(View::Slice, 0.0f, 0.5f, 0.5f, 0.5f, SliceLayer::Sd), panel(View::Slice, 0.5f, 0.5f, 0.5f, 0.5f, SliceLayer::Ei)};
  } else if (name == "map") {
    L.panels = {panel(View::Map, 0.0f, 0.0f, 1.0f, 1.0f)};
  } else if (name == "matrix") {
    L.panels = {panel(View::Matrix, 0.0f, 0.0f, 1.0f, 1.0f, SliceLayer::Mean)};
  } else if (name == "kriging") {
    L.panels = {panel(View::Slice, 0.0f, 0.0f, 0.34f, 0.5f, SliceLayer::Mean), panel(View::Slice, 0.0f, 0.5f, 0.34f, 0.5f, SliceLayer::Ei),
                panel(View::Convergence, 0.34f, 0.0f, 0.26f, 1.0f), panel(View::Hyper, 0.6f, 0.0f, 0.4f, 1.0f)};
  } else if (name == "plans") {
    L.panels = {panel(View::Plans, 0.0f, 0.0f, 0.62f, 1.0f), panel(View::Controls, 0.62f, 0.0f, 0.38f, 0.5f),
                panel(View::Convergence, 0.62f, 0.5f, 0.38f, 0.5f)};
  } else {
    if (name.size() < 5 || name.substr(name.size() - 5) != ".json") {
      std::string names;
      for (const auto& n : layout_names()) names += n + ", ";
      throw InputError("--layout", "expected " + names + "or a .json file, got \"" + name + "\"");
    }
    L = layout_from_json(read_json_file(name), name);
  }
  return L;
}

}  // namespace egompc::render
