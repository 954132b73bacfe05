// Public header. The shortest-path distance to the goal around the zones (ours, not the paper's):
// a cost-to-go for horizons too short to see round a zone. With the straight-line distance of
// eq. 16 a plan that is best over its horizon can lead where no plan avoids the zones a step
// later (a U-shaped trap in front of the goal, README "Scenes"); the distance along the shortest
// collision-free path does not pull a plan into a dead end. GoalCost uses it when a scene says
// "cost": {"distance_metric": "geodesic"}.
//
// How it is computed: on a grid of nodes `cell` m apart over the zones' and the goal's bounding
// box, padded by kGeodesicPad m, a node is free when its clearance from every zone is more than
// `inflate` m. Dijkstra's algorithm from the goal over the free nodes, in the any-angle form of
// Theta* (Nash et al. 2007): a node reached from a neighbour whose own path's last corner it can
// see (the segment between them keeps more than `inflate` m from every zone, tested exactly, not
// on the grid) takes that corner as its own, so in open space the distance is the straight
// line's, to rounding. Zone-enclosed nodes then get the distance through the zone from the
// nearest free node (8 neighbours), so the field is finite everywhere and continuous over the grid.
// distance(p) interpolates the four nodes round p bilinearly. Outside the box it is the straight
// line when that keeps clear of the zones, else the distance to the box plus the field at the
// nearest point of the box (an upper bound of the shortest path, the one approximation far out).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/mpc/zones.hpp"

namespace egompc::engine {

constexpr double kGeodesicPad = 10.0;              // m round the zones and the goal
constexpr std::int64_t kMaxGeodesicNodes = 4'000'000;
constexpr double kMinGeodesicCell = 1e-3;          // m
constexpr double kMaxGeodesicWork = 2e8;           // nodes x zone edges (a polygon's vertices, a box's 4, a disk's 1)

class GeodesicField {
public:
  // InputError (field cost.geodesic_cell) when the cell is below kMinGeodesicCell, the grid would
  // exceed kMaxGeodesicNodes nodes, or its nodes times the zones' edges kMaxGeodesicWork (the
  // build's line-of-sight tests: 0.16 s for zone_u_trap's 108,704 nodes x 8 edges).
  GeodesicField(const Eigen::Vector2d& goal, const std::vector<Zone>& zones, double inflate, double cell);
  // The constructor's checks, without building the grid.
  static void check_size(const Eigen::Vector2d& goal, const std::vector<Zone>& zones, double inflate, double cell);

  // The shortest-path distance from p to the goal (m), finite everywhere.
  double distance(const Eigen::Vector2d& p) const;

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const Eigen::Vector2d& origin() const { return origin_; }  // node (0, 0)
  double cell() const { return cell_; }
  double node_distance(int i, int j) const { return dist_[index(i, j)]; }
  bool node_free(int i, int j) const { return free_[index(i, j)] != 0; }

private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(cols_) + i; }
  Eigen::Vector2d node(int i, int j) const { return origin_ + cell_ * Eigen::Vector2d(i, j); }
  double grid_value(const Eigen::Vector2d& p) const;  // p inside the box

  Eigen::Vector2d goal_;
  std::vector<Zone> zones_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> bounds_;  // each zone's bounding box
  double inflate_ = 0.0;
  Eigen::Vector2d origin_;
  double cell_ = 0.1;
  int cols_ = 0, rows_ = 0;
  std::vector<double> dist_;
  std::vector<std::uint8_t> free_;
};

// The field for these arguments, built once and shared: the process keeps the last
// kGeodesicCacheEntries fields built (at most 36 MB each, at kMaxGeodesicNodes), so the runs of a
// sweep and the frames of a view that share a goal, zones and cell build it once. Thread-safe;
// the key is exact (the zones' JSON, the doubles' bits). Throws as the constructor.
constexpr int kGeodesicCacheEntries = 4;
std::shared_ptr<const GeodesicField> shared_geodesic_field(const Eigen::Vector2d& goal, const std::vector<Zone>& zones,
                                                           double inflate, double cell);
// Fields built by shared_geodesic_field since the process started (a cache miss each): for tests.
long geodesic_fields_built();

}  // namespace egompc::engine
