// Routes through narrow passages built from boxes: windows, a door, a slot, an L-shaped
// corridor, a small maze, and openings 5 mm too narrow or 5 mm wide enough. Every route is
// checked independently of the roadmap's ball cover: its legs sampled every 0.5 mm keep the
// inflation from every obstacle.
#include "geometry/routes.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace cfplan::geometry {
namespace {

constexpr double kRequired = 0.07 + 0.05;  // cf21 radius + the default clearance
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

BoxShape box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  BoxShape b;
  b.center_W = 0.5 * (lo + hi);
  b.size = hi - lo;
  return b;
}

/// A wall across y = 0 (thickness 0.1 m) filling the box lo..hi in x and z, with
/// rectangular openings given by their x and z ranges (in increasing x, not overlapping).
struct Opening {
  double x0, x1, z0, z1;
};
void addWall(CollisionWorld& world, double x_lo, double x_hi, double z_lo, double z_hi, const std::vector<Opening>& openings,
             const std::string& id) {
  constexpr double t = 0.05;
  double x = x_lo;
  int k = 0;
  for (const Opening& o : openings) {
    if (o.x0 > x) world.addBox(box({x, -t, z_lo}, {o.x0, t, z_hi}), id + "-" + std::to_string(k++));
    if (o.z0 > z_lo) world.addBox(box({o.x0, -t, z_lo}, {o.x1, t, o.z0}), id + "-" + std::to_string(k++));
    if (o.z1 < z_hi) world.addBox(box({o.x0, -t, o.z1}, {o.x1, t, z_hi}), id + "-" + std::to_string(k++));
    x = o.x1;
  }
  if (x < x_hi) world.addBox(box({x, -t, z_lo}, {x_hi, t, z_hi}), id + "-" + std::to_string(k));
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

// The case: a 0.5 x 0.6 m window in a wall across a 4 x 4 x 3 m room, the points
// on either side and the straight line between them through the wall, 1.4 m from the window.
TEST(Passages, AWindowInAWallIsFlownThrough) {
  CollisionWorld world;
  addWall(world, -2.5, 2.5, -0.5, 3.5, {{0.55, 1.05, 1.2, 1.8}}, "wall");
  const Workspace ws{{-2, -2, 0}, {2, 2, 3}};
  const std::vector<Eigen::Vector3d> points = {{-1, -1.5, 1.0}, {-0.8, 1.5, 1.3}};
  for (const RouteOptions& options : defaultAndStarved()) {
    for (double inflation : {kRequired, kRequired + kRouteMargin}) {
      const RouteMap routes = buildRoutes(world, points, inflation, ws, options);
      ASSERT_TRUE(routes.reachable(0, 1)) << "inflation " << inflation;
      if (options.free_samples == 0) {
        EXPECT_EQ(routes.stats().passages_found, 1u);
      }
      expectCertifiedRoute(world, routes, 0, 1, points, ws, inflation);
      const Eigen::Vector3d x = crossing(routes.path(0, 1));
      EXPECT_GT(x.x(), 0.55 + inflation - 1e-9);
      EXPECT_LT(x.x(), 1.05 - inflation + 1e-9);
      // No staircase: not much longer than through the window's centre.
      const Eigen::Vector3d centre(0.8, 0, 1.5);
      EXPECT_LE(routes.distance(0, 1), 1.05 * ((centre - points[0]).norm() + (points[1] - centre).norm()));
    }
  }
}

TEST(Passages, ADoorFromTheFloor) {
  // A 0.3 m door in a wall to the ceiling; the vehicle's centre keeps 0.12 m above the floor.
  CollisionWorld world;
  addWall(world, -2.5, 2.5, -0.5, 3.5, {{-1.3, -1.0, -0.5, 2.0}}, "wall");
  world.addBox(box({-2.5, -2.5, -0.5}, {2.5, 2.5, 0.0}), "floor");
  const Workspace ws{{-2, -2, kRequired}, {2, 2, 2.5}};
  const std::vector<Eigen::Vector3d> points = {{1.5, -1.2, 1.5}, {1.2, 1.4, 0.4}};
  for (const RouteOptions& options : defaultAndStarved()) {
    const RouteMap routes = buildRoutes(world, points, kRequired, ws, options);
    ASSERT_TRUE(routes.reachable(0, 1));
    if (options.free_samples == 0) {
      EXPECT_EQ(routes.stats().passages_found, 1u);
    }
    expectCertifiedRoute(world, routes, 0, 1, points, ws, kRequired);
    EXPECT_LT(crossing(routes.path(0, 1)).z(), 2.0 - kRequired + 1e-9);
  }
}

TEST(Passages, AHorizontalSlot) {
  // 1.2 m wide, 0.3 m high: the centre has 6 cm of height in it.
  CollisionWorld world;
  addWall(world, -2.5, 2.5, -0.5, 3.5, {{-0.6, 0.6, 1.35, 1.65}}, "wall");
  const Workspace ws{{-2, -2, 0.2}, {2, 2, 2.8}};
  const std::vector<Eigen::Vector3d> points = {{1.5, -1.5, 0.5}, {-1.5, 1.0, 2.5}};
  for (const RouteOptions& options : defaultAndStarved()) {
    const RouteMap routes = buildRoutes(world, points, kRequired, ws, options);
    ASSERT_TRUE(routes.reachable(0, 1));
    if (options.free_samples == 0) {
      EXPECT_EQ(routes.stats().passages_found, 1u);
    }
    expectCertifiedRoute(world, routes, 0, 1, points, ws, kRequired);
  }
}

TEST(Passages, AnLShapedCorridorUnderARoof) {
  // A tunnel 0.3 m wide and 0.3 m high: 0.25 m along x, then around a corner along y;
  // the workspace is the tunnel's surroundings (around it is too far).
  CollisionWorld world;
  const double lo = 0.85, hi = 1.15;  // the tunnel's floor and roof
  world.addBox(box({-1, -1, 0}, {3, 3, lo}), "below");
  world.addBox(box({-1, -1, hi}, {3, 3, 2}), "above");
  world.addBox(box({-1, -1, lo}, {3, -0.15, hi}), "south");      // the x leg: y in [-0.15, 0.15]
  world.addBox(box({-1, 0.15, lo}, {1.35, 3, hi}), "north-west");  // the y leg: x in [1.35, 1.65]
  world.addBox(box({1.65, -0.15, lo}, {3, 3, hi}), "east");
  const Workspace ws{{-0.6, -0.6, 0.5}, {2.0, 2.6, 1.5}};
  const std::vector<Eigen::Vector3d> points = {{-0.5, 0, 1.0}, {1.5, 2.5, 1.0}};
  for (const RouteOptions& options : defaultAndStarved()) {
    const RouteMap routes = buildRoutes(world, points, kRequired, ws, options);
    ASSERT_TRUE(routes.reachable(0, 1));
    if (options.free_samples == 0) {
      EXPECT_EQ(routes.stats().passages_found, 1u);
    }
    expectCertifiedRoute(world, routes, 0, 1, points, ws, kRequired);
    // The corner is cut no closer than the inflation: two legs at least as long as via (1.5, 0).
    const Eigen::Vector3d corner(1.5, 0, 1.0);
    EXPECT_GE(routes.distance(0, 1), 0.95 * ((corner - points[0]).norm() + (points[1] - corner).norm()));
  }
}

TEST(Passages, ASmallMaze) {
  // 3 x 3 rooms of 1 m with walls to the ceiling and 0.3 m doors (D); from the south-west
  // room to the north-east one the only way winds through six doors; room 3 has none.
  //   +---+---+---+
  //   | 6 D 7 D 8 |
  //   +---+-D-+---+
  //   | 3 | 4 D 5 |
  //   +---+---+-D-+
  //   | 0 D 1 D 2 |
  //   +---+---+---+
  CollisionWorld world;
  constexpr double t = 0.025, z0 = -0.5, z1 = 2.5, door = 0.3;
  auto wallX = [&](double y, double x0, double x1, std::optional<double> door_at, const std::string& id) {  // along x at y
    if (!door_at) {
      world.addBox(box({x0, y - t, z0}, {x1, y + t, z1}), id);
      return;
    }
    world.addBox(box({x0, y - t, z0}, {*door_at - door / 2, y + t, z1}), id + "a");
    world.addBox(box({*door_at + door / 2, y - t, z0}, {x1, y + t, z1}), id + "b");
  };
  auto wallY = [&](double x, double y0, double y1, std::optional<double> door_at, const std::string& id) {  // along y at x
    if (!door_at) {
      world.addBox(box({x - t, y0, z0}, {x + t, y1, z1}), id);
      return;
    }
    world.addBox(box({x - t, y0, z0}, {x + t, *door_at - door / 2, z1}), id + "a");
    world.addBox(box({x - t, *door_at + door / 2, z0}, {x + t, y1, z1}), id + "b");
  };
  // Horizontal walls (y = 1, 2), each split per room column; vertical walls (x = 1, 2) per row.
  wallX(1, 0, 1, std::nullopt, "h1-0");
  wallX(1, 1, 2, std::nullopt, "h1-1");
  wallX(1, 2, 3, 2.5, "h1-2");  // 2-5
  wallX(2, 0, 1, std::nullopt, "h2-0");
  wallX(2, 1, 2, 1.5, "h2-1");  // 4-7
  wallX(2, 2, 3, std::nullopt, "h2-2");
  wallY(1, 0, 1, 0.5, "v1-0");  // 0-1
  wallY(2, 0, 1, 0.5, "v2-0");  // 1-2
  wallY(1, 1, 2, std::nullopt, "v1-1");
  wallY(2, 1, 2, 1.5, "v2-1");  // 4-5
  wallY(1, 2, 3, 2.5, "v1-2");  // 6-7
  wallY(2, 2, 3, 2.5, "v2-2");  // 7-8
  const Workspace ws{{kRequired, kRequired, 0.8}, {3 - kRequired, 3 - kRequired, 1.2}};
  const std::vector<Eigen::Vector3d> points = {{0.4, 0.4, 1.0}, {2.6, 2.6, 1.0}, {0.5, 1.5, 1.0}};  // 0, 8, and room 3
  for (const RouteOptions& options : defaultAndStarved()) {
    const RouteMap routes = buildRoutes(world, points, kRequired, ws, options);
    ASSERT_TRUE(routes.reachable(0, 1));
    expectCertifiedRoute(world, routes, 0, 1, points, ws, kRequired);
    // Room 3 has no door at all.
    EXPECT_EQ(routes.unreachableFrom(0), std::vector<std::size_t>{2});
    EXPECT_EQ(routes.stats().passages_disproven, 1u);  // proven, not just missed
  }
}

// The soundness and resolution pair: two windows 0.6 m high in one wall, one 5 mm narrower
// than the sphere's diameter (straight ahead), one 5 mm wider (1.2 m aside).
TEST(Passages, AWindow5mmTooNarrowIsRefusedAndOne5mmWideEnoughIsFound) {
  constexpr double too_narrow = 2 * kRequired - 0.005, wide_enough = 2 * kRequired + 0.005;
  const Workspace ws{{-2, -2, 0.5}, {2, 2, 2.5}};
  const std::vector<Eigen::Vector3d> points = {{0, -1.0, 1.5}, {0, 1.0, 1.5}};
  {
    CollisionWorld world;
    addWall(world, -2.5, 2.5, 0, 3, {{-too_narrow / 2, too_narrow / 2, 1.2, 1.8}}, "wall");
    const RouteMap routes = buildRoutes(world, points, kRequired, ws);
    EXPECT_FALSE(routes.reachable(0, 1)) << "through a window 5 mm too narrow";
    EXPECT_EQ(routes.stats().passages_disproven, 1u);
  }
  {
    CollisionWorld world;
    addWall(world, -2.5, 2.5, 0, 3, {{-too_narrow / 2, too_narrow / 2, 1.2, 1.8}, {1.2, 1.2 + wide_enough, 1.2, 1.8}}, "wall");
    const RouteMap routes = buildRoutes(world, points, kRequired, ws);
    ASSERT_TRUE(routes.reachable(0, 1)) << "through a window 5 mm wide enough";
    expectCertifiedRoute(world, routes, 0, 1, points, ws, kRequired);
    const Eigen::Vector3d x = crossing(routes.path(0, 1));
    EXPECT_GT(x.x(), 1.2 + kRequired - 1e-9);
    EXPECT_LT(x.x(), 1.2 + wide_enough - kRequired + 1e-9);
    EXPECT_EQ(routes.stats().passages_found, 1u);
  }
}

TEST(Passages, AreTheSameForTheSameInput) {
  CollisionWorld world;
  addWall(world, -2.5, 2.5, -0.5, 3.5, {{0.55, 1.05, 1.2, 1.8}}, "wall");
  const Workspace ws{{-2, -2, 0}, {2, 2, 3}};
  const std::vector<Eigen::Vector3d> points = {{-1, -1.5, 1.0}, {-0.8, 1.5, 1.3}, {1.5, 1.0, 0.5}};
  const RouteMap a = buildRoutes(world, points, kRequired, ws);
  const RouteMap b = buildRoutes(world, points, kRequired, ws);
  EXPECT_EQ(a.distances(), b.distances());
  for (std::size_t j = 1; j < points.size(); ++j) EXPECT_EQ(a.path(0, j), b.path(0, j));
  EXPECT_EQ(a.stats().passage_cells, b.stats().passage_cells);
}

// Without a workspace the search covers the roadmap's region, which a stray far vertex does
// not stretch beyond the points' reach: a wall without an opening is refused in bounded work.
TEST(Passages, AClosedWallIsRefusedInBoundedWorkEvenWithAStrayFarVertex) {
  CollisionWorld world;
  addWall(world, -30, 30, -30, 30, {}, "wall");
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
