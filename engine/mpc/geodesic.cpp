#include "engine/mpc/geodesic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <list>
#include <mutex>
#include <queue>
#include <string>

#include "engine/io/error.hpp"

namespace egompc::engine {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kNeighbours[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
using Entry = std::pair<double, std::size_t>;  // distance, node
using MinHeap = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;

struct GridBox {
  Eigen::Vector2d lo, hi;
  double nx, ny;
};
GridBox grid_box(const Eigen::Vector2d& goal, const std::vector<Zone>& zones, double inflate, double cell) {
  GridBox g{goal, goal, 0, 0};
  for (const auto& z : zones) {
    const auto [zl, zh] = z.bounds();
    g.lo = g.lo.cwiseMin(zl);
    g.hi = g.hi.cwiseMax(zh);
  }
  g.lo.array() -= kGeodesicPad + inflate;
  g.hi.array() += kGeodesicPad + inflate;
  g.nx = std::ceil((g.hi.x() - g.lo.x()) / cell) + 1;
  g.ny = std::ceil((g.hi.y() - g.lo.y()) / cell) + 1;
  return g;
}

// The zones' edges (a disk counts one): the build's line-of-sight tests cost this much each.
double zone_edges(const std::vector<Zone>& zones) {
  double e = 0;
  for (const auto& z : zones)
    e += z.shape == Zone::Shape::Polygon ? static_cast<double>(z.vertices.size()) : z.shape == Zone::Shape::Box ? 4 : 1;
  return e;
}

// Whether the segment [a, b] keeps more than `margin` from every zone; a zone whose bounding box,
// grown by the margin, misses the segment's is not tested.
bool segment_clear(const std::vector<Zone>& zones, const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& bounds,
                   const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin) {
  const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const auto& [zl, zh] = bounds[i];
    if (lo.x() > zh.x() + margin || hi.x() < zl.x() - margin || lo.y() > zh.y() + margin || hi.y() < zl.y() - margin)
      continue;
    if (zones[i].segment_clearance(a, b) <= margin) return false;
  }
  return true;
}
}  // namespace

void GeodesicField::check_size(const Eigen::Vector2d& goal, const std::vector<Zone>& zones, double inflate,
                               double cell) {
  if (!(cell >= kMinGeodesicCell) || !std::isfinite(cell))
    throw InputError("cost.geodesic_cell", "expected a finite cell of at least " + format_number(kMinGeodesicCell) +
                                               " m, got " + format_number(cell));
  const GridBox g = grid_box(goal, zones, inflate, cell);
  if (!(g.nx * g.ny <= static_cast<double>(kMaxGeodesicNodes)))
    throw InputError("cost.geodesic_cell",
                     "a cell of " + format_number(cell) + " m gives " + format_number(g.nx) + " x " +
                         format_number(g.ny) + " nodes over the zones' and the goal's box, more than " +
                         std::to_string(kMaxGeodesicNodes) + ": expected a larger cell");
  const double work = g.nx * g.ny * zone_edges(zones);
  if (!(work <= kMaxGeodesicWork))
    throw InputError("cost.geodesic_cell", "a cell of " + format_number(cell) + " m gives " +
                                               format_number(g.nx * g.ny) + " nodes, times " +
                                               format_number(zone_edges(zones)) + " zone edges: " + format_number(work) +
                                               ", more than " + format_number(kMaxGeodesicWork) +
                                               ": expected a larger cell or zones of fewer edges");
}

GeodesicField::GeodesicField(const Eigen::Vector2d& goal, const std::vector<Zone>& zones, double inflate, double cell)
    : goal_(goal), zones_(zones), inflate_(inflate), cell_(cell) {
  check_size(goal, zones, inflate, cell);
  const GridBox g = grid_box(goal, zones, inflate, cell);
  origin_ = g.lo;
  cols_ = static_cast<int>(g.nx);
  rows_ = static_cast<int>(g.ny);
  const std::size_t n = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  dist_.assign(n, kInf);
  free_.assign(n, 0);
  for (int j = 0; j < rows_; ++j)
    for (int i = 0; i < cols_; ++i) free_[index(i, j)] = within_margin(zones, node(i, j), inflate) ? 0 : 1;

  // Pass 1: any-angle Dijkstra (Theta*) over the free nodes. Each node keeps the last corner of
  // its path (a node, or the goal itself) and that corner's distance.
  std::vector<Eigen::Vector2d> corner(n, goal);
  std::vector<double> corner_dist(n, 0.0);
  std::vector<std::uint8_t> closed(n, 0);
  bounds_.clear();
  for (const auto& z : zones) bounds_.push_back(z.bounds());
  const auto sees = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return segment_clear(zones, bounds_, a, b, inflate);
  };
  MinHeap heap;
  {
    // Seed the nodes of the goal's cell and its neighbours that see the goal.
    const int gi = static_cast<int>(std::floor((goal.x() - origin_.x()) / cell_));
    const int gj = static_cast<int>(std::floor((goal.y() - origin_.y()) / cell_));
    for (int j = gj - 1; j <= gj + 2; ++j)
      for (int i = gi - 1; i <= gi + 2; ++i) {
        if (i < 0 || j < 0 || i >= cols_ || j >= rows_) continue;
        const std::size_t k = index(i, j);
        if (!free_[k] || !sees(node(i, j), goal)) continue;
        dist_[k] = (node(i, j) - goal).norm();
        heap.emplace(dist_[k], k);
      }
  }
  while (!heap.empty()) {
    const auto [d, k] = heap.top();
    heap.pop();
    if (closed[k] || d > dist_[k]) continue;
    closed[k] = 1;
    const int i = static_cast<int>(k % static_cast<std::size_t>(cols_)), j = static_cast<int>(k / static_cast<std::size_t>(cols_));
    for (const auto& o : kNeighbours) {
      const int a = i + o[0], b = j + o[1];
      if (a < 0 || b < 0 || a >= cols_ || b >= rows_) continue;
      const std::size_t m = index(a, b);
      if (closed[m] || !free_[m]) continue;
      const Eigen::Vector2d q = node(a, b);
      Eigen::Vector2d c;
      double cd;
      if (sees(q, corner[k])) {
        c = corner[k];
        cd = corner_dist[k];
      } else if (sees(q, node(i, j))) {
        c = node(i, j);
        cd = dist_[k];
      } else {
        continue;
      }
      const double nd = cd + (q - c).norm();
      if (nd < dist_[m]) {
        dist_[m] = nd;
        corner[m] = c;
        corner_dist[m] = cd;
        heap.emplace(nd, m);
      }
    }
  }

  // Pass 2: the nodes pass 1 did not reach (inside or too near a zone, or enclosed) take the
  // distance through the zones from the nearest reached node, over 8 neighbours. If pass 1
  // reached none (the goal itself within `inflate` of a zone), the straight line from the goal.
  bool any = false;
  for (std::size_t k = 0; k < n; ++k)
    if (closed[k]) {
      heap.emplace(dist_[k], k);
      any = true;
    }
  if (!any) {
    const int gi = std::clamp(static_cast<int>(std::floor((goal.x() - origin_.x()) / cell_)), 0, cols_ - 2);
    const int gj = std::clamp(static_cast<int>(std::floor((goal.y() - origin_.y()) / cell_)), 0, rows_ - 2);
    for (int j = gj; j <= gj + 1; ++j)
      for (int i = gi; i <= gi + 1; ++i) {
        dist_[index(i, j)] = (node(i, j) - goal).norm();
        heap.emplace(dist_[index(i, j)], index(i, j));
      }
  }
  std::vector<std::uint8_t> done(closed);
  while (!heap.empty()) {
    const auto [d, k] = heap.top();
    heap.pop();
    if (d > dist_[k]) continue;
    const int i = static_cast<int>(k % static_cast<std::size_t>(cols_)), j = static_cast<int>(k / static_cast<std::size_t>(cols_));
    for (const auto& o : kNeighbours) {
      const int a = i + o[0], b = j + o[1];
      if (a < 0 || b < 0 || a >= cols_ || b >= rows_) continue;
      const std::size_t m = index(a, b);
      if (done[m]) continue;
      const double nd = d + cell_ * std::hypot(o[0], o[1]);
      if (nd < dist_[m]) {
        dist_[m] = nd;
        heap.emplace(nd, m);
      }
    }
  }
}

double GeodesicField::grid_value(const Eigen::Vector2d& p) const {
  const double fx = (p.x() - origin_.x()) / cell_, fy = (p.y() - origin_.y()) / cell_;
  const int i = std::clamp(static_cast<int>(std::floor(fx)), 0, cols_ - 2);
  const int j = std::clamp(static_cast<int>(std::floor(fy)), 0, rows_ - 2);
  const double tx = std::clamp(fx - i, 0.0, 1.0), ty = std::clamp(fy - j, 0.0, 1.0);
  const double d00 = dist_[index(i, j)], d10 = dist_[index(i + 1, j)];
  const double d01 = dist_[index(i, j + 1)], d11 = dist_[index(i + 1, j + 1)];
  return (1 - ty) * ((1 - tx) * d00 + tx * d10) + ty * ((1 - tx) * d01 + tx * d11);
}

double GeodesicField::distance(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d hi = origin_ + cell_ * Eigen::Vector2d(cols_ - 1, rows_ - 1);
  const Eigen::Vector2d q = p.cwiseMax(origin_).cwiseMin(hi);
  if (q == p) return grid_value(p);
  // Outside the grid: through the nearest point of the grid, or straight to the goal when the
  // segment is clear (both bound the shortest path from above; the second is it).
  const double via = grid_value(q) + (p - q).norm();
  return segment_clear(zones_, bounds_, p, goal_, inflate_) ? std::min(via, (p - goal_).norm()) : via;
}

namespace {
struct FieldCache {
  std::mutex mutex;
  std::list<std::pair<std::string, std::shared_ptr<const GeodesicField>>> entries;  // most recent first
  long built = 0;
};
FieldCache& field_cache() {
  static FieldCache cache;
  return cache;
}
}  // namespace

std::shared_ptr<const GeodesicField> shared_geodesic_field(const Eigen::Vector2d& goal, const std::vector<Zone>& zones,
                                                           double inflate, double cell) {
  Json key = Json::array();
  for (const auto& z : zones) key.push_back(to_json(z));
  key.push_back({goal.x(), goal.y(), inflate, cell});
  const std::string k = key.dump();
  FieldCache& c = field_cache();
  {
    const std::lock_guard<std::mutex> lock(c.mutex);
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it)
      if (it->first == k) {
        c.entries.splice(c.entries.begin(), c.entries, it);
        return c.entries.front().second;
      }
  }
  // Built outside the lock: two threads missing at once both build, and the second's is kept.
  auto field = std::make_shared<const GeodesicField>(goal, zones, inflate, cell);
  const std::lock_guard<std::mutex> lock(c.mutex);
  ++c.built;
  c.entries.emplace_front(k, field);
  while (c.entries.size() > static_cast<std::size_t>(kGeodesicCacheEntries)) c.entries.pop_back();
  return field;
}

long geodesic_fields_built() {
  FieldCache& c = field_cache();
  const std::lock_guard<std::mutex> lock(c.mutex);
  return c.built;
}

}  // namespace egompc::engine
