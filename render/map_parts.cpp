#include "render/map_parts.hpp"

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

}  // namespace egompc::render::map_parts
