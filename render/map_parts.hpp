// What the dashboard's map (views.cpp) and the figures' maps (figure_views.cpp) draw alike: the
// vehicle, the zones, the axis labels a model names, and their colours. The render library's own.
#pragma once

#include <string>
#include <vector>

#include "engine/mpc/trace.hpp"
#include "render/plot.hpp"

namespace egompc::render::map_parts {

inline constexpr ImU32 kGoal = rgba(250, 190, 20), kZoneFill = rgba(60, 170, 80, 80), kZoneEdge = rgba(30, 120, 50);

// "u (rad/s)": a label and its unit ("" leaves the label alone).
std::string with_unit(const std::string& label, const std::string& unit);
// Where the map finds the vehicle in a state: the model's planar() indices, recorded in the trace.
Eigen::Vector2d planar(const engine::Trace& t, const Eigen::VectorXd& x);
// "px (m)": state component i as its model named it, or `fallback` for an older trace.
std::string state_label(const engine::Trace& t, int i, const std::string& fallback);
// An arrow along the heading where the model has one, else a dot.
void draw_vehicle(Plot& p, const engine::Trace& t, const Eigen::VectorXd& x, float length);
void draw_zones(Plot& p, const std::vector<engine::Zone>& zones);
// The legend entries of what the maps draw of a scene, each shown by its mark: the start's grey
// square, the goal's star, the zones' filled patch with their edge.
inline constexpr ImU32 kStart = rgba(120, 120, 120);
Plot::LegendEntry start_legend();
Plot::LegendEntry goal_legend(const std::string& label = "goal");
Plot::LegendEntry zone_legend();
// When the scene's cost measures the distance to the goal round the zones (cost.distance_metric
// "geodesic"), its level lines over the plot's range [x0, x1] x [y0, y1], at a round spacing of
// about a fifteenth of the range: the cost-to-go the horizon is scored by. Returns the spacing
// (m), 0 when the scene's distance is the straight line. The field is built once per scene
// (a cache of one per thread).
inline constexpr ImU32 kGeodesicLevels = rgba(110, 110, 160, 150);
double draw_geodesic_levels(Plot& p, const engine::Scene& s, double x0, double x1, double y0, double y1);

}  // namespace egompc::render::map_parts
