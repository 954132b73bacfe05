// Forbidden zones of the plane (paper section 3.4, the set S of eq. 17): axis-aligned boxes,
// disks and simple polygons, with membership and signed distance (clearance) to the boundary.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/json_io.hpp"

namespace egompc::engine {

constexpr int kMaxPolygonVertices = 2000;   // one polygon (its self-crossing check is O(n^2))
constexpr int kMaxZoneVertices = 10000;     // all the polygons of a scene together
constexpr int kMaxZones = 1000;

struct Zone {
  enum class Shape { Box, Disk, Polygon };
  Shape shape = Shape::Box;
  std::string name;                         // optional label, for views
  Eigen::Vector2d lo{0, 0}, hi{0, 0};       // Box corners (m)
  Eigen::Vector2d center{0, 0};             // Disk center (m)
  double radius = 0.0;                      // Disk radius (m, > 0)
  std::vector<Eigen::Vector2d> vertices;    // Polygon, >= 3 vertices, either orientation

  bool contains(const Eigen::Vector2d& p) const;
  // Distance to the boundary, negative inside (m).
  double signed_distance(const Eigen::Vector2d& p) const;
  void validate(const std::string& path) const;
  // The distance from the segment [a, b] to the zone, 0 when the segment enters it (m).
  double segment_clearance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // The smallest axis-aligned box holding the zone: {min corner, max corner} (m).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds() const;
};
std::string to_string(Zone::Shape);
// Each zone's validate(), as "zones[i]", then the totals: at most kMaxZones zones and
// kMaxZoneVertices polygon vertices over all of them.
void validate_zones(const std::vector<Zone>& zones);
Json to_json(const Zone&);
Zone zone_from_json(const Json&, const std::string& path);

// The first pair of non-adjacent edges (i: v[i]-v[i+1]) that meet, if the polygon crosses itself
// (O(n^2) for n <= kMaxPolygonVertices).
std::optional<std::pair<int, int>> self_intersection(const std::vector<Eigen::Vector2d>& vertices);

// Smallest signed distance from p to any zone (+inf when there are none).
double clearance(const std::vector<Zone>& zones, const Eigen::Vector2d& p);
// clearance(zones, p) <= margin, the same answer sooner: a polygon whose bounds lie farther than
// margin from p (by more than 1e-9 m) is not measured edge by edge.
bool within_margin(const std::vector<Zone>& zones, const Eigen::Vector2d& p, double margin);
bool inside_any(const std::vector<Zone>& zones, const Eigen::Vector2d& p);
// The smallest distance from the segment [a, b] to any zone, 0 when it enters one or crosses a
// boundary (+inf without zones).
double segment_clearance(const std::vector<Zone>& zones, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

}  // namespace egompc::engine
