#include "engine/mpc/zones.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/io/error.hpp"

using namespace egompc::engine;

TEST(Zones, MembershipAndSignedDistanceForEachShape) {
  Zone box;
  box.shape = Zone::Shape::Box;
  box.lo = {7, 12};
  box.hi = {10, 16};
  EXPECT_TRUE(box.contains({8.5, 14}));
  EXPECT_FALSE(box.contains({6.9, 14}));
  EXPECT_NEAR(box.signed_distance({8.5, 14}), -1.5, 1e-12);
  EXPECT_NEAR(box.signed_distance({5, 14}), 2.0, 1e-12);
  EXPECT_NEAR(box.signed_distance({13, 20}), 5.0, 1e-12);  // to the corner (10, 16)

  Zone disk;
  disk.shape = Zone::Shape::Disk;
  disk.center = {8.5, 14};
  disk.radius = 2.5;
  EXPECT_TRUE(disk.contains({8.5, 16.4}));
  EXPECT_NEAR(disk.signed_distance({8.5, 20}), 3.5, 1e-12);

  Zone tri;  // clockwise on purpose
  tri.shape = Zone::Shape::Polygon;
  tri.vertices = {{0, 0}, {0, 4}, {4, 0}};
  EXPECT_TRUE(tri.contains({1, 1}));
  EXPECT_FALSE(tri.contains({3, 3}));
  EXPECT_NEAR(tri.signed_distance({1, 1}), -1.0, 1e-12);
  EXPECT_NEAR(tri.signed_distance({-2, 1}), 2.0, 1e-12);

  const std::vector<Zone> zones{box, disk, tri};
  EXPECT_NEAR(clearance(zones, {5, 14}), 1.0, 1e-12);  // the disk is nearer than the box
  EXPECT_TRUE(inside_any(zones, {1, 1}));
}

TEST(Zones, JsonRoundTripAndValidation) {
  for (const char* text : {R"({"shape": "box", "name": "a", "min": [1, 2], "max": [3, 4]})",
                           R"({"shape": "disk", "center": [1, 2], "radius": 0.5})",
                           R"({"shape": "polygon", "vertices": [[0, 0], [1, 0], [0, 1]]})"}) {
    const Json j = Json::parse(text);
    EXPECT_EQ(to_json(zone_from_json(j, "zones[0]")), j) << text;
  }
  EXPECT_THROW(zone_from_json(Json::parse(R"({"shape": "box", "min": [3, 2], "max": [1, 4]})"), "z"), InputError);
  EXPECT_THROW(zone_from_json(Json::parse(R"({"shape": "polygon", "vertices": [[0, 0], [1, 1], [2, 2]]})"), "z"),
               InputError);  // zero area
  EXPECT_THROW(zone_from_json(Json::parse(R"({"shape": "disk", "center": [0, 0]})"), "z"), InputError);
}

TEST(Zones, WithinMarginAnswersAsTheClearanceDoes) {
  // A U of 8 vertices, a box and a disk; points over a square round them, on a grid fine
  // enough to land within a hair of the margin, and margins from negative (deep inside) to 2 m.
  Zone u;
  u.shape = Zone::Shape::Polygon;
  u.vertices = {{0, 0}, {6, 0}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 6}, {0, 6}};
  Zone box;
  box.lo = {9, 1};
  box.hi = {11, 3};
  Zone disk;
  disk.shape = Zone::Shape::Disk;
  disk.center = {3, 10};
  disk.radius = 1.5;
  const std::vector<std::vector<Zone>> sets = {{u}, {u, box, disk}, {box}, {}};
  int near = 0, far = 0;
  for (const auto& zones : sets)
    for (double margin : {-0.5, 0.0, 0.25, 1.0, 2.0})
      for (double x = -3.0; x <= 14.0; x += 0.125)
        for (double y = -3.0; y <= 13.0; y += 0.125) {
          const Eigen::Vector2d p(x, y);
          const bool expected = clearance(zones, p) <= margin;
          EXPECT_EQ(within_margin(zones, p, margin), expected) << "p " << p.transpose() << " margin " << margin;
          (expected ? near : far)++;
        }
  EXPECT_GT(near, 1000);  // both answers are exercised
  EXPECT_GT(far, 1000);
  // Exactly the margin away from the polygon's bounds, along an axis: the exact test decides.
  EXPECT_TRUE(within_margin({u}, {-0.25, 3.0}, 0.25));
  EXPECT_FALSE(within_margin({u}, {-0.25 - 1e-6, 3.0}, 0.25));
}

// The totals a scene's zones may not pass: the self-crossing check is O(n^2) per polygon, so a
// polygon has at most kMaxPolygonVertices vertices and all of them together kMaxZoneVertices.
TEST(Zones, VertexTotalsAreBoundedAcrossZones) {
  auto ring = [](int n, double cx) {
    Zone z;
    z.shape = Zone::Shape::Polygon;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * 3.14159265358979 * i / n;
      z.vertices.push_back({cx + std::cos(a), std::sin(a)});
    }
    return z;
  };
  std::vector<Zone> zones(5, ring(kMaxPolygonVertices, 0.0));
  EXPECT_NO_THROW(validate_zones(zones));  // 5 x 2000 = 10,000 vertices: the most
  zones.push_back(ring(3, 10.0));
  try {
    validate_zones(zones);
    ADD_FAILURE() << "10,003 vertices accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "zones[5].vertices");
    EXPECT_NE(std::string(e.what()).find("at most 10000 vertices; with this one they have 10003"), std::string::npos)
        << e.what();
  }
  try {
    validate_zones({ring(kMaxPolygonVertices + 1, 0.0)});
    ADD_FAILURE() << "a polygon of 2001 vertices accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 2000 vertices, got 2001"), std::string::npos) << e.what();
  }
  Zone disk;
  disk.shape = Zone::Shape::Disk;
  disk.radius = 1.0;
  EXPECT_THROW(validate_zones(std::vector<Zone>(kMaxZones + 1, disk)), InputError);
}
