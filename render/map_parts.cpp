#include "render/map_parts.hpp"

#include <memory>

#include "engine/io/error.hpp"
#include "engine/mpc/geodesic.hpp"

namespace egompc::render::map_parts {

using namespace egompc::engine;

std::string with_unit(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " (" + unit + ")";
}

// Where the map finds the vehicle in a state: the model's planar() indices, recorded in the trace.
Eigen::Vector2d planar(const Trace& t, const Eigen::VectorXd& x) {
  return {x[t.info.planar.x], x[t.info.planar.y]};
}
// "px (m)": state component i as its model named it, or `fallback` for an older trace.
std::string state_label(const Trace& t, int i, const std::string& fallback) {
  if (i < 0 || i >= static_cast<int>(t.info.states.size())) return fallback;
  const Variable& v = t.info.states[static_cast<std::size_t>(i)];
  return with_unit(v.name, v.unit);
}
// An arrow along the heading where the model has one, else a dot.
void draw_vehicle(Plot& p, const Trace& t, const Eigen::VectorXd& x, float length) {
  const Eigen::Vector2d q = planar(t, x);
  if (t.info.planar.heading >= 0 && t.info.planar.heading < x.size())
    p.arrow(q.x(), q.y(), x[t.info.planar.heading], length, rgba(20, 20, 20), 2.5f);
  else
    p.marker(q.x(), q.y(), Marker::FilledCircle, rgba(20, 20, 20), 5.0f);
}

void draw_zones(Plot& p, const std::vector<Zone>& zones) {
  for (const auto& z : zones) {
    switch (z.shape) {
      case Zone::Shape::Box:
        p.polygon({{z.lo.x(), z.lo.y()}, {z.hi.x(), z.lo.y()}, {z.hi.x(), z.hi.y()}, {z.lo.x(), z.hi.y()}}, kZoneFill, kZoneEdge, 2.0f);
        break;
      case Zone::Shape::Disk: p.circle(z.center.x(), z.center.y(), z.radius, kZoneFill, kZoneEdge, 2.0f); break;
      case Zone::Shape::Polygon:
        p.polygon(std::vector<Eigen::Vector2d>(z.vertices.begin(), z.vertices.end()), kZoneFill, kZoneEdge, 2.0f);
        break;
    }
  }
}

double draw_geodesic_levels(Plot& p, const Scene& s, double x0, double x1, double y0, double y1) {
  if (s.cost.metric != CostWeights::Metric::Geodesic || !s.has_goal) return 0.0;
  const double inflate = s.cost.zone_margin + s.cost.geodesic_clearance;
  std::shared_ptr<const GeodesicField> field;  // built once for the trace's goal and zones (shared_geodesic_field)
  try {
    field = shared_geodesic_field(s.goal, s.zones, inflate, s.cost.geodesic_cell);
  } catch (const InputError&) {
    return 0.0;  // a grid beyond its bounds (a scene that was not validated): no level lines
  }
  const double span = std::max(x1 - x0, y1 - y0);
  double spacing = 0.5;
  for (double c : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    spacing = c;
    if (span / c <= 15.0) break;
  }
  constexpr int n = 160;
  Eigen::VectorXd xs(n), ys(n);
  for (int i = 0; i < n; ++i) {
    xs[i] = x0 + (x1 - x0) * i / (n - 1);
    ys[i] = y0 + (y1 - y0) * i / (n - 1);
  }
  Eigen::MatrixXd d(n, n);
  double hi = 0.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) hi = std::max(hi, d(r, c) = field->distance({xs[c], ys[r]}));
  std::vector<double> levels;
  for (double v = spacing; v < hi && levels.size() < 200; v += spacing) levels.push_back(v);
  p.contours(xs, ys, d, levels, kGeodesicLevels, 1.0f);
  return spacing;
}

Plot::LegendEntry start_legend() { return {"start", kStart, Marker::Square}; }
Plot::LegendEntry goal_legend(const std::string& label) { return {label, kGoal, Marker::Star}; }
Plot::LegendEntry zone_legend() { return {"forbidden zone", kZoneFill, Marker::FilledCircle, false, false, true, kZoneEdge}; }

}  // namespace egompc::render::map_parts
