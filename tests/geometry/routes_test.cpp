#include "geometry/routes.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace cfplan::geometry {
namespace {

constexpr double kInflation = 0.12;  // cf21 radius 0.07 + clearance 0.05

/// Routes pulled taut, for the tests that bound their lengths.
RouteOptions taut() {
  RouteOptions o;
  o.relax_passes = 20;
  return o;
}

BoxShape box(Eigen::Vector3d center, Eigen::Vector3d size) {
  BoxShape b;
  b.center_W = center;
  b.size = size;
  return b;
}

double length(const std::vector<Eigen::Vector3d>& line) {
  double l = 0;
  for (std::size_t k = 1; k < line.size(); ++k) l += (line[k] - line[k - 1]).norm();
  return l;
}

/// Every leg of the route is free for the inflated sphere, and it joins the two points.
void expectValidRoute(const CollisionWorld& world, const RouteMap& routes, std::size_t i, std::size_t j,
                      const std::vector<Eigen::Vector3d>& points, const std::optional<Workspace>& workspace) {
  const auto line = routes.path(i, j);
  ASSERT_GE(line.size(), 2u);
  EXPECT_EQ(line.front(), points[i]);
  EXPECT_EQ(line.back(), points[j]);
  EXPECT_NEAR(length(line), routes.distance(i, j), 1e-9);
  for (std::size_t k = 1; k < line.size(); ++k) {
    EXPECT_TRUE(segmentFree(world, line[k - 1], line[k], kInflation)) << "leg " << k << " of " << i << "->" << j;
    if (workspace) {
      EXPECT_TRUE(workspace->contains(line[k]));
    }
  }
}

TEST(Routes, WithoutObstaclesAreStraightLines) {
  CollisionWorld world;
  const std::vector<Eigen::Vector3d> points = {{0, 0, 1}, {3, 4, 1}, {-1, 0, 2}};
  const RouteMap routes = buildRoutes(world, points, kInflation, std::nullopt);
  ASSERT_EQ(routes.size(), 3u);
  EXPECT_DOUBLE_EQ(routes.distance(0, 1), 5.0);
  EXPECT_DOUBLE_EQ(routes.distance(1, 0), 5.0);
  EXPECT_EQ(routes.path(0, 1).size(), 2u);
  EXPECT_EQ(routes.distance(2, 2), 0.0);
  EXPECT_TRUE(routes.unreachableFrom(0).empty());
}

TEST(Routes, GoAroundAWallThatTheStraightLineHits) {
  CollisionWorld world;
  world.addBox(box({0, 0, 1.5}, {2.0, 0.2, 3.0}), "wall");  // floor to ceiling
  const Workspace ws{{-3, -3, 0}, {3, 3, 3}};
  const std::vector<Eigen::Vector3d> points = {{0, -1, 1}, {0, 1, 1}};
  EXPECT_FALSE(segmentFree(world, points[0], points[1], kInflation));
  const RouteMap routes = buildRoutes(world, points, kInflation, ws, taut());
  ASSERT_TRUE(routes.reachable(0, 1));
  expectValidRoute(world, routes, 0, 1, points, ws);
  // Any route crosses the wall's plane beyond its inflated end, |x| >= 1 + r.
  const double lower = 2.0 * std::hypot(1.0 + kInflation, 1.0);
  EXPECT_GE(routes.distance(0, 1), lower - 1e-9);
  // A route hugging the inflated wall end: nearly the shortest.
  const double hugging = 2.0 * std::hypot(1.0 + kInflation, 0.9) + 0.2;
  EXPECT_LE(routes.distance(0, 1), 1.1 * hugging);
}

TEST(Routes, PassThroughANarrowGap) {
  // narrow_gap.yaml with the start moved so that the straight line hits the left wall.
  CollisionWorld world;
  world.addBox(box({-1.1, 0, 0.8}, {1.8, 0.2, 1.6}), "left-wall");
  world.addBox(box({1.1, 0, 0.8}, {1.8, 0.2, 1.6}), "right-wall");
  const Workspace ws{{-2, -2, 0}, {2, 2, 1.6}};
  const std::vector<Eigen::Vector3d> points = {{-1, -1.5, 0.5}, {0.8, 1.5, 0.8}};
  EXPECT_FALSE(segmentFree(world, points[0], points[1], kInflation));
  const RouteMap routes = buildRoutes(world, points, kInflation, ws, taut());
  ASSERT_TRUE(routes.reachable(0, 1));
  expectValidRoute(world, routes, 0, 1, points, ws);
  // It crosses y = 0 inside the 0.4 m gap, and no longer than via the gap's centre.
  const auto line = routes.path(0, 1);
  for (std::size_t k = 1; k < line.size(); ++k) {
    if ((line[k - 1].y() < 0) != (line[k].y() < 0)) {
      const double s = -line[k - 1].y() / (line[k].y() - line[k - 1].y());
      EXPECT_LT(std::abs(line[k - 1].x() + s * (line[k].x() - line[k - 1].x())), 0.2 - kInflation + 1e-9);
    }
  }
  const Eigen::Vector3d gap(0, 0, 0.65);
  EXPECT_LE(routes.distance(0, 1), 1.05 * ((gap - points[0]).norm() + (points[1] - gap).norm()));
}

TEST(Routes, FollowAnLShapedCorridor) {
  // A corridor 0.6 m wide up x = 0.3, then 0.5 m wide along y = 3.75; walls to the ceiling.
  CollisionWorld world;
  world.addBox(box({-0.1, 2.0, 1}, {0.2, 4.4, 2}), "outer-west");
  world.addBox(box({2.2, 4.1, 1}, {4.4, 0.2, 2}), "outer-north");
  world.addBox(box({2.55, 1.45, 1}, {3.9, 4.1, 2}), "inner-block");
  const Workspace ws{{-0.2, -0.2, 0}, {4.4, 4.2, 2}};
  const std::vector<Eigen::Vector3d> points = {{0.3, 0.0, 1}, {4.2, 3.75, 1}};
  EXPECT_FALSE(segmentFree(world, points[0], points[1], kInflation));
  const RouteMap routes = buildRoutes(world, points, kInflation, ws, taut());
  ASSERT_TRUE(routes.reachable(0, 1));
  expectValidRoute(world, routes, 0, 1, points, ws);
  // Around the inner corner at (0.6, 3.5) inflated: at least the two legs through it.
  const Eigen::Vector3d corner(0.6 - kInflation, 3.5 + kInflation, 1);
  const double through_corner = (corner - points[0]).norm() + (points[1] - corner).norm();
  EXPECT_GE(routes.distance(0, 1), through_corner - 0.05);
  EXPECT_LE(routes.distance(0, 1), 1.1 * through_corner);
}

TEST(Routes, RunAroundTheEndsOfShelves) {
  // inventory.yaml's racks: 10 m long, 2.2 m high, aisles 2.4 m wide, a 3 m ceiling.
  CollisionWorld world;
  for (double y : {2.0, 5.0, 8.0}) world.addBox(box({6.0, y, 1.1}, {10.0, 0.6, 2.2}), "rack");
  const Workspace ws{{-1, -1, 0}, {13, 9, 3}};
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0.4}, {6, 3.5, 1.0}, {6, 6.5, 1.0}, {11, 3.5, 2.0}};
  const RouteMap routes = buildRoutes(world, points, kInflation, ws, taut());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      ASSERT_TRUE(routes.reachable(i, j)) << i << "->" << j;
      expectValidRoute(world, routes, i, j, points, ws);
      EXPECT_GE(routes.distance(i, j), (points[j] - points[i]).norm() - 1e-12);
    }
  }
  // Aisle to aisle: over the 2.2 m rack, under the 3 m ceiling (shorter than round the ends).
  // Any such route crosses y = 5 above the inflated rack top.
  const double over = 2 * std::hypot(1.5, 2.2 + kInflation - 1.0);
  EXPECT_GE(routes.distance(1, 2), over - 1e-6);
  EXPECT_LE(routes.distance(1, 2), 1.1 * over);
}

TEST(Routes, ReportAnEnclosedPointAsUnreachable) {
  CollisionWorld world;
  // A closed room of six walls around (5, 0, 1).
  world.addBox(box({5, 0, 0}, {2, 2, 0.1}), "floor");
  world.addBox(box({5, 0, 2}, {2, 2, 0.1}), "roof");
  world.addBox(box({4, 0, 1}, {0.1, 2, 2}), "west");
  world.addBox(box({6, 0, 1}, {0.1, 2, 2}), "east");
  world.addBox(box({5, -1, 1}, {2, 0.1, 2}), "south");
  world.addBox(box({5, 1, 1}, {2, 0.1, 2}), "north");
  const std::vector<Eigen::Vector3d> points = {{0, 0, 1}, {5, 0, 1}, {0, 3, 1}};
  const RouteMap routes = buildRoutes(world, points, kInflation, std::nullopt);
  EXPECT_EQ(routes.unreachableFrom(0), std::vector<std::size_t>{1});
  EXPECT_TRUE(std::isinf(routes.distance(0, 1)));
  EXPECT_TRUE(routes.path(1, 2).empty());
  EXPECT_TRUE(routes.reachable(0, 2));
  EXPECT_EQ(routes.unreachableFrom(1), (std::vector<std::size_t>{0, 2}));
}

TEST(Routes, TreatAPointInsideAnObstacleAsUnreachable) {
  CollisionWorld world;
  world.addSphere({{2, 0, 1}, 0.5}, "ball");
  const RouteMap routes = buildRoutes(world, {{0, 0, 1}, {2, 0.1, 1}}, kInflation, std::nullopt);
  EXPECT_EQ(routes.unreachableFrom(0), std::vector<std::size_t>{1});
}

TEST(Routes, AreTheSameForTheSameInputWhateverTheThreads) {
  CollisionWorld world;
  world.addBox(box({0, 0, 1}, {2.0, 0.2, 2.0}), "wall");
  world.addMesh(icosphere({2, 2, 1}, 0.5, 2), "ball");
  world.addCylinder({{-2, 1, 1}, 0.3, 2.0}, "post");
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 12; ++k) points.emplace_back(-3 + 0.5 * k, k % 2 ? 2.5 : -2.5, 0.5 + 0.1 * k);
  RouteOptions one;
  one.threads = 1;
  RouteOptions two;
  two.threads = 2;
  const RouteMap a = buildRoutes(world, points, kInflation, std::nullopt, one);
  const RouteMap b = buildRoutes(world, points, kInflation, std::nullopt, two);
  EXPECT_EQ(a.distances(), b.distances());
  EXPECT_EQ(a.path(0, 11), b.path(0, 11));
  EXPECT_EQ(a.distances(), a.distances().transpose());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j) EXPECT_GE(a.distance(i, j), (points[i] - points[j]).norm() - 1e-12);
  }
}

TEST(SegmentFree, IsFalseThroughAnObstacleAndWhenGrazingTooClose) {
  CollisionWorld world;
  world.addSphere({{0, 0, 0}, 1.0}, "ball");
  EXPECT_FALSE(segmentFree(world, {-2, 0, 0}, {2, 0, 0}, 0.1));
  EXPECT_FALSE(segmentFree(world, {-2, 1.05, 0}, {2, 1.05, 0}, 0.1));
  EXPECT_TRUE(segmentFree(world, {-2, 1.15, 0}, {2, 1.15, 0}, 0.1));
}

}  // namespace
}  // namespace cfplan::geometry

namespace cfplan::geometry {
namespace {

// One stray vertex at -32769 m (a mesh exported in the wrong units, or a typo) made the
// obstacle's bounds 32 km long: 82 000 bounds nodes and a roadmap that ran for over a minute.
TEST(Routes, AStrayFarVertexDoesNotBlowUpTheRoadmap) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}, {-32769, 0.1, 0.1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 1, 4}};
  CollisionWorld world;
  world.addMesh(mesh, "stray");
  const std::vector<Eigen::Vector3d> points = {{-1, -1, 1}, {1, 1, 1}, {1.5, -1, 0.5}};
  for (const std::optional<Workspace>& ws : {std::optional<Workspace>{}, std::optional<Workspace>{Workspace{{-3, -3, 0}, {3, 3, 2.5}}}}) {
    const RouteMap routes = buildRoutes(world, points, kInflation, ws);
    EXPECT_LT(routes.stats().nodes, 3000u) << (ws ? "with" : "without") << " a workspace";
    EXPECT_TRUE(routes.unreachableFrom(0).empty());
  }
}

}  // namespace
}  // namespace cfplan::geometry
