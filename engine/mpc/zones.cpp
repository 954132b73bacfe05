#include "engine/mpc/zones.hpp"

#include <algorithm>
#include <array>
#include <optional>

#include <cmath>
#include <limits>

#include "engine/io/error.hpp"

namespace egompc::engine {

std::string to_string(Zone::Shape s) {
  switch (s) {
    case Zone::Shape::Box: return "box";
    case Zone::Shape::Disk: return "disk";
    case Zone::Shape::Polygon: return "polygon";
  }
  return "box";
}

namespace {
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}
}  // namespace

bool Zone::contains(const Eigen::Vector2d& p) const {
  switch (shape) {
    case Shape::Box: return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
    case Shape::Disk: return (p - center).squaredNorm() <= radius * radius;
    case Shape::Polygon: {
      // Even-odd ray casting.
      bool in = false;
      const std::size_t n = vertices.size();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const auto& a = vertices[i];
        const auto& b = vertices[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
          in = !in;
      }
      return in;
    }
  }
  return false;
}

double Zone::signed_distance(const Eigen::Vector2d& p) const {
  switch (shape) {
    case Shape::Box: {
      const Eigen::Vector2d c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
      const Eigen::Vector2d q = (p - c).cwiseAbs() - half;
      return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
    }
    case Shape::Disk: return (p - center).norm() - radius;
    case Shape::Polygon: {
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0, j = vertices.size() - 1; i < vertices.size(); j = i++)
        d = std::min(d, segment_distance(p, vertices[j], vertices[i]));
      return contains(p) ? -d : d;
    }
  }
  return 0.0;
}

namespace {
// Orientation of the triangle (a, b, c): > 0 counter-clockwise.
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
bool on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}
bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}
}  // namespace

std::optional<std::pair<int, int>> self_intersection(const std::vector<Eigen::Vector2d>& v) {
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) return std::make_pair(i, j);
    }
  return std::nullopt;
}

void Zone::validate(const std::string& path) const {
  switch (shape) {
    case Shape::Box:
      if (!lo.allFinite() || !hi.allFinite()) throw InputError(path, "box corners must be finite");
      if (!(lo.x() < hi.x()) || !(lo.y() < hi.y()))
        throw InputError(path + ".max", "must be > min in both coordinates, got min [" + format_number(lo.x()) + ", " +
                                            format_number(lo.y()) + "] and max [" + format_number(hi.x()) + ", " +
                                            format_number(hi.y()) + "]");
      break;
    case Shape::Disk:
      if (!center.allFinite()) throw InputError(path + ".center", "must be finite");
      require_positive(radius, path + ".radius");
      require_finite(radius, path + ".radius");
      break;
    case Shape::Polygon:
      if (vertices.size() < 3)
        throw InputError(path + ".vertices", "a polygon needs at least 3 vertices, got " + std::to_string(vertices.size()));
      if (vertices.size() > static_cast<std::size_t>(kMaxPolygonVertices))
        throw InputError(path + ".vertices", "a polygon may have at most " + std::to_string(kMaxPolygonVertices) +
                                                 " vertices, got " + std::to_string(vertices.size()));
      for (std::size_t i = 0; i < vertices.size(); ++i)
        if (!vertices[i].allFinite()) throw InputError(path + ".vertices[" + std::to_string(i) + "]", "must be finite");
      if (const auto crossing = self_intersection(vertices))
        throw InputError(path + ".vertices", "the polygon crosses itself: edge " + std::to_string(crossing->first) +
                                                 " meets edge " + std::to_string(crossing->second) +
                                                 " (give the vertices in order around the boundary)");
      {
        double area2 = 0.0;
        for (std::size_t i = 0, j = vertices.size() - 1; i < vertices.size(); j = i++)
          area2 += vertices[j].x() * vertices[i].y() - vertices[i].x() * vertices[j].y();
        if (!(std::abs(area2) > 0.0)) throw InputError(path + ".vertices", "the polygon has zero area");
      }
      break;
  }
}

void validate_zones(const std::vector<Zone>& zones) {
  if (zones.size() > static_cast<std::size_t>(kMaxZones))
    throw InputError("zones", "at most " + std::to_string(kMaxZones) + " zones, got " + std::to_string(zones.size()));
  std::size_t vertices = 0;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    vertices += zones[i].vertices.size();
    if (vertices > static_cast<std::size_t>(kMaxZoneVertices))
      throw InputError("zones[" + std::to_string(i) + "].vertices",
                       "the polygons together may have at most " + std::to_string(kMaxZoneVertices) +
                           " vertices; with this one they have " + std::to_string(vertices));
  }
  for (std::size_t i = 0; i < zones.size(); ++i) zones[i].validate("zones[" + std::to_string(i) + "]");
}

Json to_json(const Zone& z) {
  Json j{{"shape", to_string(z.shape)}};
  if (!z.name.empty()) j["name"] = z.name;
  switch (z.shape) {
    case Zone::Shape::Box:
      j["min"] = {z.lo.x(), z.lo.y()};
      j["max"] = {z.hi.x(), z.hi.y()};
      break;
    case Zone::Shape::Disk:
      j["center"] = {z.center.x(), z.center.y()};
      j["radius"] = z.radius;
      break;
    case Zone::Shape::Polygon: {
      Json v = Json::array();
      for (const auto& p : z.vertices) v.push_back({p.x(), p.y()});
      j["vertices"] = v;
      break;
    }
  }
  return j;
}

namespace {
Eigen::Vector2d point2(const Json& j, const std::string& path) {
  const Eigen::VectorXd v = json_vector(j, path);
  if (v.size() != 2) throw InputError(path, "expected [x, y], got an array of " + std::to_string(v.size()));
  return {v[0], v[1]};
}
}  // namespace

Zone zone_from_json(const Json& j, const std::string& path) {
  Zone z;
  ObjectReader r(j, path);
  std::string shape = "box";
  if (!r.has("shape")) throw InputError(path + ".shape", "is required: one of \"box\", \"disk\", \"polygon\"");
  r.read_choice("shape", shape, {"box", "disk", "polygon"});
  r.read("name", z.name);
  if (shape == "box") {
    z.shape = Zone::Shape::Box;
    for (const char* k : {"min", "max"})
      if (!r.has(k)) throw InputError(r.path_of(k), "is required for a box zone");
    z.lo = point2(*r.child("min"), r.path_of("min"));
    z.hi = point2(*r.child("max"), r.path_of("max"));
  } else if (shape == "disk") {
    z.shape = Zone::Shape::Disk;
    if (!r.has("center")) throw InputError(r.path_of("center"), "is required for a disk zone");
    z.center = point2(*r.child("center"), r.path_of("center"));
    r.required("radius", z.radius);
  } else {
    z.shape = Zone::Shape::Polygon;
    const Json* v = r.child("vertices");
    if (!v) throw InputError(r.path_of("vertices"), "is required for a polygon zone");
    if (!v->is_array()) throw InputError(r.path_of("vertices"), "expected an array of [x, y], got " + describe_json(*v));
    for (std::size_t i = 0; i < v->size(); ++i)
      z.vertices.push_back(point2((*v)[i], r.path_of("vertices") + "[" + std::to_string(i) + "]"));
  }
  r.finish();
  z.validate(path);
  return z;
}

double clearance(const std::vector<Zone>& zones, const Eigen::Vector2d& p) {
  double c = std::numeric_limits<double>::infinity();
  for (const auto& z : zones) c = std::min(c, z.signed_distance(p));
  return c;
}

bool within_margin(const std::vector<Zone>& zones, const Eigen::Vector2d& p, double margin) {
  for (const auto& z : zones) {
    if (z.shape == Zone::Shape::Polygon) {
      // The distance to a polygon is at least the distance to its bounds; the slack keeps a
      // point whose distance rounds to the margin for the exact test.
      const auto [lo, hi] = z.bounds();
      const double reach = margin + 1e-9;
      if (p.x() < lo.x() - reach || p.x() > hi.x() + reach || p.y() < lo.y() - reach || p.y() > hi.y() + reach)
        continue;
    }
    if (z.signed_distance(p) <= margin) return true;
  }
  return false;
}

double Zone::segment_clearance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (shape == Shape::Disk) return std::max(0.0, segment_distance(center, a, b) - radius);
  const std::array<Eigen::Vector2d, 4> corners{lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  const bool is_box = shape == Shape::Box;
  const Eigen::Vector2d* v = is_box ? corners.data() : vertices.data();
  const std::size_t n = is_box ? corners.size() : vertices.size();
  if (contains(a) || contains(b)) return 0.0;
  double c = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (segments_meet(a, b, v[j], v[i])) return 0.0;
    c = std::min({c, segment_distance(a, v[j], v[i]), segment_distance(b, v[j], v[i]), segment_distance(v[i], a, b)});
  }
  return c;
}

double segment_clearance(const std::vector<Zone>& zones, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double c = std::numeric_limits<double>::infinity();
  for (const auto& z : zones) c = std::min(c, z.segment_clearance(a, b));
  return c;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> Zone::bounds() const {
  switch (shape) {
    case Shape::Box: return {lo, hi};
    case Shape::Disk: return {center.array() - radius, center.array() + radius};
    case Shape::Polygon: {
      Eigen::Vector2d l = vertices.front(), u = vertices.front();
      for (const auto& v : vertices) l = l.cwiseMin(v), u = u.cwiseMax(v);
      return {l, u};
    }
  }
  return {lo, hi};
}

bool inside_any(const std::vector<Zone>& zones, const Eigen::Vector2d& p) {
  for (const auto& z : zones)
    if (z.contains(p)) return true;
  return false;
}

}  // namespace egompc::engine
