#include "render/figure_views.hpp"

#include <algorithm>

#include "render/charts.hpp"
#include "render/map_parts.hpp"
#include "render/views.hpp"

namespace egompc::render {

using namespace egompc::engine;
using namespace egompc::render::map_parts;

void draw_trajectories(Renderer& r, Canvas dl, Rect rect, const std::vector<const Trace*>& traces,
                       const std::vector<std::string>& labels, const std::string& title, const std::vector<int>& series) {
  Plot p(r, dl, rect);
  p.set_title(title);
  if (traces.empty()) return;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Trace* t : traces) {
    double a, b, c, d;
    map_range(*t, a, b, c, d);
    x0 = std::min(x0, a), x1 = std::max(x1, b), y0 = std::min(y0, c), y1 = std::max(y1, d);
  }
  p.set_range(x0, x1, y0, y1, true);
  p.axes(state_label(*traces.front(), traces.front()->info.planar.x, "x (m)"),
         state_label(*traces.front(), traces.front()->info.planar.y, "y (m)"));
  const Scene& s0 = traces.front()->scene;
  draw_zones(p, s0.zones);
  const bool grouped = series.size() == traces.size();
  const bool many = !grouped && traces.size() > 8;
  std::vector<Plot::LegendEntry> legend;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    std::vector<Eigen::Vector2d> path;
    for (const auto& q : traces[i]->path) path.push_back(planar(*traces[i], q));
    const ImU32 c = grouped ? okabe_ito(static_cast<std::size_t>(series[i]), traces.size() > 8 ? 150 : 255)
                    : many  ? okabe_ito(0, 110)
                            : okabe_ito(i);
    p.line(path, c, many || (grouped && traces.size() > 8) ? 1.5f : 2.2f);
    if (!many && !grouped && i < labels.size()) legend.push_back({labels[i], c, Marker::FilledCircle, true});
  }
  if (grouped)
    for (std::size_t k = 0; k < labels.size(); ++k) legend.push_back({labels[k], okabe_ito(k), Marker::FilledCircle, true});
  if (many && !labels.empty()) legend.push_back({labels.front(), okabe_ito(0), Marker::FilledCircle, true});
  std::vector<Eigen::Vector2d> goals;
  for (const Trace* t : traces) {
    if (!t->scene.has_goal) continue;
    const auto g = t->scene.goal;
    if (std::none_of(goals.begin(), goals.end(), [&](const Eigen::Vector2d& q) { return (q - g).norm() < 1e-9; })) goals.push_back(g);
  }
  for (const auto& g : goals) p.marker(g.x(), g.y(), Marker::Star, kGoal, 8.0f);
  const Eigen::Vector2d a = planar(*traces.front(), s0.start);
  p.marker(a.x(), a.y(), Marker::Square, kStart, 5.0f);
  draw_vehicle(p, *traces.front(), s0.start, 24.0f);
  legend.push_back(start_legend());
  if (!goals.empty()) legend.push_back(goal_legend(goals.size() > 1 ? "goals" : "goal"));
  if (!s0.zones.empty()) legend.push_back(zone_legend());
  p.legend(legend, false);
}

}  // namespace egompc::render
