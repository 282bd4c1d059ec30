// Routes through narrow passages built from boxes (passage_scenes.hpp): windows, a door, a
// slot, an L-shaped corridor, a small maze, and openings 5 mm too narrow or 5 mm wide
// enough. Every route is checked independently of the roadmap's ball cover: its legs sampled every 0.5 mm keep the
// inflation from every obstacle.
#include "geometry/routes.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "geometry/passage_scenes.hpp"  // tests/geometry/

namespace cfplan::geometry {
namespace {

using testing::PassageScene;
constexpr double kRequired = testing::kPassageRequired;
constexpr double kRouteMargin = 0.05;      // what the pipeline adds on top for the routes
constexpr double kSampleStep = 5e-4;
/// Below the distance queries' error bound this is rounding, not a collision.
constexpr double kDistanceTolerance = 1e-7;

/// The defaults, and a roadmap that only the passage search can complete (no free samples,
/// no repair rounds, bounding-box nodes 1 m off every obstacle: never in an opening).
std::vector<RouteOptions> defaultAndStarved() {
  RouteOptions starved;
  starved.free_samples = 0;
  starved.repair_rounds = 0;
  starved.bounds_margin_m = 1.0;
  return {RouteOptions{}, starved};
}

/// The route joins the two points, stays in the workspace, and sampled densely every point
/// of every leg is at least `inflation` from every obstacle (the world's exact distance).
void expectCertifiedRoute(const CollisionWorld& world, const RouteMap& routes, std::size_t i, std::size_t j,
                          const std::vector<Eigen::Vector3d>& points, const std::optional<Workspace>& workspace, double inflation) {
  const auto line = routes.path(i, j);
  ASSERT_GE(line.size(), 2u) << i << " -> " << j << " has no route";
  EXPECT_EQ(line.front(), points[i]);
  EXPECT_EQ(line.back(), points[j]);
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Eigen::Vector3d a = line[k - 1], b = line[k];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kSampleStep)));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / steps);
      worst = std::min(worst, world.pointDistance(p));
      if (workspace) {
        EXPECT_TRUE(workspace->contains(p)) << "leg " << k << " leaves the workspace at " << p.transpose();
      }
    }
  }
  EXPECT_GE(worst, inflation - kDistanceTolerance) << "a route leg of " << i << " -> " << j << " comes too close";
}

/// Where the route crosses the plane y = 0 (the first crossing).
Eigen::Vector3d crossing(const std::vector<Eigen::Vector3d>& line) {
  for (std::size_t k = 1; k < line.size(); ++k) {
    if ((line[k - 1].y() < 0) != (line[k].y() < 0)) {
      const double s = -line[k - 1].y() / (line[k].y() - line[k - 1].y());
      return line[k - 1] + s * (line[k] - line[k - 1]);
    }
  }
  return Eigen::Vector3d::Constant(std::nan(""));
}

/// Reachable from point 0 to point 1 with both options, through the passage search where
/// the roadmap is starved (unless its bounding-box nodes, clamped into a small workspace,
/// happen to line up with the openings: `search_needed` false), and certified independently.
void expectPassageFound(const PassageScene& s, double inflation, bool search_needed = true) {
  for (const RouteOptions& options : defaultAndStarved()) {
    SCOPED_TRACE(s.name + (options.free_samples == 0 ? ", starved roadmap" : ", defaults"));
    const RouteMap routes = buildRoutes(s.world, s.points, inflation, s.workspace, options);
    ASSERT_TRUE(routes.reachable(0, 1));
    if (options.free_samples == 0 && search_needed) {
      EXPECT_EQ(routes.stats().passages_found, 1u);
    }
    expectCertifiedRoute(s.world, routes, 0, 1, s.points, s.workspace, inflation);
  }
}

TEST(Passages, AWindowInAWallIsFlownThrough) {
  const PassageScene s = testing::windowScene();
  for (double inflation : {kRequired, kRequired + kRouteMargin}) {
    expectPassageFound(s, inflation);
    const RouteMap routes = buildRoutes(s.world, s.points, inflation, s.workspace);
    const Eigen::Vector3d x = crossing(routes.path(0, 1));
    EXPECT_GT(x.x(), 0.55 + inflation - 1e-9);
    EXPECT_LT(x.x(), 1.05 - inflation + 1e-9);
    // No staircase: not much longer than through the window's centre.
    const Eigen::Vector3d centre(0.8, 0, 1.5);
    EXPECT_LE(routes.distance(0, 1), 1.05 * ((centre - s.points[0]).norm() + (s.points[1] - centre).norm()));
  }
}

TEST(Passages, ADoorFromTheFloor) {
  const PassageScene s = testing::doorScene();
  expectPassageFound(s, kRequired);
  EXPECT_LT(crossing(buildRoutes(s.world, s.points, kRequired, s.workspace).path(0, 1)).z(), 2.0 - kRequired + 1e-9);
}

TEST(Passages, AHorizontalSlot) { expectPassageFound(testing::slotScene(), kRequired); }

TEST(Passages, AnLShapedCorridorUnderARoof) {
  const PassageScene s = testing::corridorScene();
  expectPassageFound(s, kRequired);
  // The corner is cut no closer than the inflation: about as long as via (1.5, 0).
  const Eigen::Vector3d corner(1.5, 0, 1.0);
  EXPECT_GE(buildRoutes(s.world, s.points, kRequired, s.workspace).distance(0, 1),
            0.95 * ((corner - s.points[0]).norm() + (s.points[1] - corner).norm()));
}

TEST(Passages, ASmallMaze) {
  const PassageScene s = testing::mazeScene();
  expectPassageFound(s, kRequired, false);
  const RouteMap routes = buildRoutes(s.world, s.points, kRequired, s.workspace);
  EXPECT_EQ(routes.unreachableFrom(0), std::vector<std::size_t>{2});  // room 3 has no door
  EXPECT_EQ(routes.stats().passages_disproven, 1u);                   // proven, not just missed
}

// The soundness and resolution pair: a window 5 mm narrower than the sphere's diameter
// (straight ahead) is refused, proven; one 5 mm wider (1.2 m aside) is found.
TEST(Passages, AWindow5mmTooNarrowIsRefusedAndOne5mmWideEnoughIsFound) {
  const PassageScene narrow = testing::millimetreScene(false);
  const RouteMap refused = buildRoutes(narrow.world, narrow.points, kRequired, narrow.workspace);
  EXPECT_FALSE(refused.reachable(0, 1)) << "through a window 5 mm too narrow";
  EXPECT_EQ(refused.stats().passages_disproven, 1u);

  const PassageScene both = testing::millimetreScene(true);
  expectPassageFound(both, kRequired);
  const RouteMap routes = buildRoutes(both.world, both.points, kRequired, both.workspace);
  const Eigen::Vector3d x = crossing(routes.path(0, 1));
  EXPECT_GT(x.x(), 1.2 + kRequired - 1e-9);
  EXPECT_LT(x.x(), 1.2 + 2 * kRequired + 0.005 - kRequired + 1e-9);
}

TEST(Passages, JoinEachStrandedGroupOfPoints) {
  // In the maze, points 1 and 3 in the closed room 3, points 2 and 4 in the north-east room:
  // the groups alternate, so components are renumbered between the searches.
  PassageScene s = testing::mazeScene();
  s.points = {{0.4, 0.4, 1.0}, {0.5, 1.5, 1.0}, {2.6, 2.6, 1.0}, {0.6, 1.4, 1.0}, {2.5, 2.4, 1.1}};
  const RouteMap routes = buildRoutes(s.world, s.points, kRequired, s.workspace, defaultAndStarved().back());
  EXPECT_EQ(routes.unreachableFrom(0), (std::vector<std::size_t>{1, 3}));
  for (std::size_t j : {2u, 4u}) expectCertifiedRoute(s.world, routes, 0, j, s.points, s.workspace, kRequired);
  EXPECT_EQ(routes.stats().passages_disproven, 1u);
}

TEST(Passages, AreTheSameForTheSameInput) {
  PassageScene s = testing::windowScene();
  s.points.emplace_back(1.5, 1.0, 0.5);
  const RouteMap a = buildRoutes(s.world, s.points, kRequired, s.workspace);
  const RouteMap b = buildRoutes(s.world, s.points, kRequired, s.workspace);
  EXPECT_EQ(a.distances(), b.distances());
  for (std::size_t j = 1; j < s.points.size(); ++j) EXPECT_EQ(a.path(0, j), b.path(0, j));
  EXPECT_EQ(a.stats().passage_cells, b.stats().passage_cells);
}

// Without a workspace the search covers the roadmap's region, which a stray far vertex does
// not stretch beyond the points' reach: a wall without an opening is refused in bounded work.
TEST(Passages, AClosedWallIsRefusedInBoundedWorkEvenWithAStrayFarVertex) {
  CollisionWorld world;
  testing::addWall(world, -30, 30, -30, 30, {}, "wall");
  TriangleMesh stray;
  stray.vertices = {{3, 0, 0}, {3.5, 0, 0}, {3, 0.5, 0}, {3, 0, 0.5}, {-32769, 0.1, 0.1}};
  stray.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 1, 4}};
  world.addMesh(stray, "stray");
  const std::vector<Eigen::Vector3d> points = {{0, -1, 1}, {0, 1, 1}};
  const RouteMap routes = buildRoutes(world, points, kRequired, std::nullopt);
  EXPECT_FALSE(routes.reachable(0, 1));
  EXPECT_EQ(routes.stats().passage_searches, 1u);
  EXPECT_LE(routes.stats().passage_cells, RouteOptions{}.passage_max_cells);
}

}  // namespace
}  // namespace cfplan::geometry
