#include "engine/mpc/geodesic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/error.hpp"
#include "engine/io/rng.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/scene.hpp"

using namespace egompc::engine;

namespace {
Zone box_zone(double x0, double y0, double x1, double y1) {
  Zone z;
  z.shape = Zone::Shape::Box;
  z.lo = {x0, y0};
  z.hi = {x1, y1};
  return z;
}
}  // namespace

TEST(Zones, SegmentClearanceIsZeroWhenTheSegmentEntersAndTheGapOtherwise) {
  const Zone wall = box_zone(4, -2, 5, 2);
  Zone disk;
  disk.shape = Zone::Shape::Disk;
  disk.center = {0, 10};
  disk.radius = 1;
  const std::vector<Zone> zones{wall, disk};
  EXPECT_EQ(segment_clearance(zones, {0, 0}, {10, 0}), 0.0);      // through the wall
  EXPECT_EQ(segment_clearance(zones, {4.5, 0}, {4.6, 0.1}), 0.0);  // inside it
  EXPECT_NEAR(segment_clearance(zones, {0, 3}, {10, 3}), 1.0, 1e-12);     // 1 m above the wall
  EXPECT_NEAR(segment_clearance(zones, {-5, 7}, {5, 7}), 2.0, 1e-12);     // 3 m from the disk's centre
  EXPECT_NEAR(segment_clearance(zones, {0, 0}, {3, 0}), 1.0, 1e-12);      // ends 1 m short of the wall
  EXPECT_TRUE(std::isinf(segment_clearance({}, {0, 0}, {1, 1})));
}

TEST(Geodesic, InOpenSpaceTheDistanceIsTheStraightLines) {
  const Eigen::Vector2d goal(15, 25);
  const GeodesicField f(goal, {box_zone(40, 40, 41, 41)}, 0.25, 0.1);  // a zone far off: the grid spans both
  Rng rng(7);
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector2d p(-20 + 70 * rng.uniform(), -10 + 60 * rng.uniform());  // inside the grid and out
    if (segment_clearance({box_zone(40, 40, 41, 41)}, p, goal) <= 0.25) continue;
    const double e = (p - goal).norm();
    if (e < 1.0) continue;
    EXPECT_NEAR(f.distance(p), e, 5e-3) << p.transpose();  // bilinear interpolation of |p - g|: <= cell^2 / (4 e)
  }
  // Outside the grid, with the goal in sight: the straight line.
  const Eigen::Vector2d far(-100, 25);
  EXPECT_DOUBLE_EQ(f.distance(far), (far - goal).norm());
  // Out of sight, behind the zone: through the grid's edge, at least the straight line.
  const Eigen::Vector2d behind(60, 60);
  EXPECT_GE(f.distance(behind), (behind - goal).norm());
}

TEST(Geodesic, RoundAWallTheDistanceIsThePathRoundItsCorner) {
  // A wall across the straight line: the shortest path bends at a corner of the wall.
  const Eigen::Vector2d goal(10, 0);
  const Zone wall = box_zone(4.5, -3, 5.5, 2);
  const GeodesicField f(goal, {wall}, 0.0, 0.05);
  const Eigen::Vector2d p(0, 0), corner(5.5, 2), corner_in(4.5, 2);
  const double exact = (p - corner_in).norm() + (corner_in - corner).norm() + (corner - goal).norm();
  EXPECT_GE(f.distance(p), exact - 1e-9);
  EXPECT_LE(f.distance(p), exact + 0.15);  // the path's corners are grid nodes next to the wall's
  EXPECT_GT(f.distance(p), (p - goal).norm() + 0.5);
  // Inside the wall the field is finite. Everywhere it is at least the straight line's distance (to
  // the interpolation's error); away from the wall (two cells), neighbouring points differ by at
  // most their distance. At the wall's face it is steep: inside, the way out is through the far face.
  EXPECT_TRUE(std::isfinite(f.distance({5.0, 0.0})));
  Rng rng(3);
  for (int t = 0; t < 5000; ++t) {
    const Eigen::Vector2d a(-8 + 26 * rng.uniform(), -12 + 24 * rng.uniform());
    const Eigen::Vector2d b = a + 0.01 * Eigen::Vector2d(rng.uniform() - 0.5, rng.uniform() - 0.5);
    EXPECT_GE(f.distance(a), (a - goal).norm() - 2e-3) << a.transpose();
    if (clearance({wall}, a) > 0.1) {
      EXPECT_LE(std::abs(f.distance(a) - f.distance(b)), 1.5 * (a - b).norm() + 1e-9) << a.transpose();
    }
  }
}

TEST(Geodesic, InsideTheUTrapsCupTheWayOutIsThroughItsMouth) {
  const Scene s = load_scene(EGOMPC_SOURCE_DIR "/scenes/zone_u_trap.json");
  const GeodesicField f(s.goal, s.zones, s.cost.zone_margin, 0.1);
  // The cup's bottom, inside, 1 m above the bottom wall on the line from the start to the goal.
  const Eigen::Vector2d start(s.start[0], s.start[1]);
  const Eigen::Vector2d dir = (s.goal - start).normalized();
  Eigen::Vector2d in_cup = start;
  for (double t = 0; t < (s.goal - start).norm(); t += 0.01) {
    const Eigen::Vector2d q = start + t * dir;
    if (clearance(s.zones, q) <= 0) break;
    in_cup = q;
  }
  in_cup -= dir;  // 1 m back from where the line meets the cup's bottom
  const double straight = (in_cup - s.goal).norm();
  // Out of a cup 7 m deep and back round a wall: well over 10 m more than the straight line.
  EXPECT_GT(f.distance(in_cup), straight + 10.0);
  // At the start the detour is round the cup's outer corner: longer than the straight line, by less.
  const double d0 = f.distance(start);
  EXPECT_GT(d0, (start - s.goal).norm() + 0.5);
  EXPECT_LT(d0, f.distance(in_cup) + (in_cup - start).norm());
}

TEST(Geodesic, TheGridsSizeIsBoundedAndNamed) {
  try {
    GeodesicField::check_size({0, 0}, {box_zone(0, 0, 1000, 1000)}, 0.0, 0.1);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "cost.geodesic_cell");
    EXPECT_NE(e.message().find("4000000"), std::string::npos) << e.message();
  }
  EXPECT_THROW(GeodesicField({0, 0}, {}, 0.0, 0.0), InputError);
  EXPECT_THROW(GeodesicField({0, 0}, {}, 0.0, std::nan("")), InputError);
  EXPECT_NO_THROW(GeodesicField::check_size({0, 0}, {box_zone(0, 0, 100, 100)}, 0.0, 0.1));
  // A polygon of many edges: the line-of-sight tests' work is bounded too.
  Zone round;
  round.shape = Zone::Shape::Polygon;
  for (int k = 0; k < 5000; ++k)
    round.vertices.emplace_back(20 + 5 * std::cos(2 * M_PI * k / 5000), 20 + 5 * std::sin(2 * M_PI * k / 5000));
  try {
    GeodesicField::check_size({0, 0}, {round}, 0.0, 0.1);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "cost.geodesic_cell");
    EXPECT_NE(e.message().find("zone edges"), std::string::npos) << e.message();
  }
  EXPECT_NO_THROW(GeodesicField::check_size({0, 0}, {round}, 0.0, 1.0));
}

TEST(Geodesic, GoalCostUsesItInTheDistanceAndTerminalTermsAndTheScenesSayIt) {
  Scene s = load_scene(EGOMPC_SOURCE_DIR "/scenes/zone_u_trap.json");
  s.cost.metric = CostWeights::Metric::Geodesic;
  s.cost.terminal = 2.0;
  const GoalCost geo(s.goal, s.cost, s.zones, 1, false);
  ASSERT_NE(geo.geodesic(), nullptr);
  CostWeights plain_w = s.cost;
  plain_w.metric = CostWeights::Metric::Euclidean;
  const GoalCost plain(s.goal, plain_w, s.zones, 1, false);
  EXPECT_EQ(plain.geodesic(), nullptr);
  const Eigen::Vector2d start(s.start[0], s.start[1]);
  EXPECT_DOUBLE_EQ(plain.goal_distance(start), (start - s.goal).norm());
  EXPECT_DOUBLE_EQ(geo.goal_distance(start), geo.geodesic()->distance(start));

  const auto model = s.make_model();
  const HorizonCost y(*model, geo, s.start, 0.0, s.horizon);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(s.horizon.h);
  const CostTerms t = y.terms(u);
  const auto states = y.predict(u);
  double distance = 0;
  for (int k = 1; k <= s.horizon.h; ++k) {
    const Eigen::Vector2d pk(states[k][0], states[k][1]);
    distance += std::pow(geo.geodesic()->distance(pk), 2);
  }
  EXPECT_NEAR(t.values[0], distance, 1e-9 * distance);
  const Eigen::Vector2d last(states.back()[0], states.back()[1]);
  EXPECT_NEAR(t.values[2], 2.0 * std::pow(geo.geodesic()->distance(last), 2), 1e-9);

  // The scene round trip keeps the metric and its grid; a bad one names the field.
  const Scene back = scene_from_json(to_json(s));
  EXPECT_EQ(back.cost.metric, CostWeights::Metric::Geodesic);
  EXPECT_EQ(back.cost.geodesic_cell, s.cost.geodesic_cell);
  Json j = to_json(s);
  j["cost"]["distance_metric"] = "manhattan";
  try {
    scene_from_json(j);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "cost.distance_metric");
  }
  j = to_json(s);
  j["cost"]["geodesic_cell"] = 0.0001;
  EXPECT_THROW(scene_from_json(j), InputError);
  j["cost"]["geodesic_cell"] = 0.1;
  j["cost"]["geodesic_clearance"] = -1;
  try {
    scene_from_json(j);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "cost.geodesic_clearance");
  }
}

TEST(Geodesic, CostsWithTheSameGoalZonesAndCellShareOneFieldBuiltOnce) {
  const Scene s = load_scene(EGOMPC_SOURCE_DIR "/scenes/zone_u_trap.json");
  ASSERT_EQ(s.cost.metric, CostWeights::Metric::Geodesic);
  // A goal no other test uses, so the first cost below misses the process's cache.
  const Eigen::Vector2d goal = s.goal + Eigen::Vector2d(0.0123, 0);
  const long before = geodesic_fields_built();
  const GoalCost a(goal, s.cost, s.zones, 1, false);
  const GoalCost b(goal, s.cost, s.zones, 1, false);
  EXPECT_EQ(geodesic_fields_built(), before + 1);
  EXPECT_EQ(a.geodesic(), b.geodesic());  // the same field, not a copy
  // The same as a field built on its own, to the bit.
  const GeodesicField own(goal, s.zones, s.cost.zone_margin + s.cost.geodesic_clearance, s.cost.geodesic_cell);
  ASSERT_EQ(own.cols(), a.geodesic()->cols());
  ASSERT_EQ(own.rows(), a.geodesic()->rows());
  for (int j = 0; j < own.rows(); j += 7)
    for (int i = 0; i < own.cols(); i += 7) ASSERT_EQ(own.node_distance(i, j), a.geodesic()->node_distance(i, j));
  // Any change of the key builds another: the cell, the clearance, a zone.
  CostWeights finer = s.cost;
  finer.geodesic_cell = 0.2;
  const GoalCost c(goal, finer, s.zones, 1, false);
  EXPECT_NE(c.geodesic(), a.geodesic());
  std::vector<Zone> moved = s.zones;
  ASSERT_EQ(moved[0].shape, Zone::Shape::Polygon);
  for (auto& v : moved[0].vertices) v.x() += 0.5;
  const GoalCost e(goal, s.cost, moved, 1, false);
  EXPECT_NE(e.geodesic(), a.geodesic());
  CostWeights wider = s.cost;
  wider.geodesic_clearance += 0.1;
  const GoalCost w(goal, wider, s.zones, 1, false);
  EXPECT_NE(w.geodesic(), a.geodesic());
  EXPECT_EQ(geodesic_fields_built(), before + 4);
  // The cache keeps the last kGeodesicCacheEntries (4) fields: a is still in it.
  static_assert(kGeodesicCacheEntries == 4);
  const GoalCost again(goal, s.cost, s.zones, 1, false);
  EXPECT_EQ(again.geodesic(), a.geodesic());
  EXPECT_EQ(geodesic_fields_built(), before + 4);
}
