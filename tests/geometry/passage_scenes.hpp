#pragma once
// The narrow passages of tests/geometry/passages_test.cpp, shared with bench_geometry: each
// scene is a world of boxes, the centre's workspace and the mission points; the route from
// point 0 to point 1 passes an opening (or, for the closed ones, cannot).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"
#include "geometry/world.hpp"

namespace cfplan::testing {

inline constexpr double kPassageRequired = 0.07 + 0.05;  // cf21 radius + the default clearance

struct PassageScene {
  std::string name;
  geometry::CollisionWorld world;
  Workspace workspace;
  std::vector<Eigen::Vector3d> points;
};

inline BoxShape boxBetween(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  BoxShape b;
  b.center_W = 0.5 * (lo + hi);
  b.size = hi - lo;
  return b;
}

/// A wall across y = 0 (0.1 m thick) over x_lo..x_hi and z_lo..z_hi, with rectangular
/// openings given by their x and z ranges (in increasing x, not overlapping).
struct Opening {
  double x0, x1, z0, z1;
};
inline void addWall(geometry::CollisionWorld& world, double x_lo, double x_hi, double z_lo, double z_hi,
                    const std::vector<Opening>& openings, const std::string& id) {
  constexpr double t = 0.05;
  double x = x_lo;
  int k = 0;
  for (const Opening& o : openings) {
    if (o.x0 > x) world.addBox(boxBetween({x, -t, z_lo}, {o.x0, t, z_hi}), id + "-" + std::to_string(k++));
    if (o.z0 > z_lo) world.addBox(boxBetween({o.x0, -t, z_lo}, {o.x1, t, o.z0}), id + "-" + std::to_string(k++));
    if (o.z1 < z_hi) world.addBox(boxBetween({o.x0, -t, o.z1}, {o.x1, t, z_hi}), id + "-" + std::to_string(k++));
    x = o.x1;
  }
  if (x < x_hi) world.addBox(boxBetween({x, -t, z_lo}, {x_hi, t, z_hi}), id + "-" + std::to_string(k));
}

/// The case: a 0.5 x 0.6 m window in a wall across a 4 x 4 x 3 m room, the straight
/// line between the points through the wall 1.4 m from the window.
inline PassageScene windowScene() {
  PassageScene s{"window 0.5 x 0.6 m", {}, {{-2, -2, 0}, {2, 2, 3}}, {{-1, -1.5, 1.0}, {-0.8, 1.5, 1.3}}};
  addWall(s.world, -2.5, 2.5, -0.5, 3.5, {{0.55, 1.05, 1.2, 1.8}}, "wall");
  return s;
}

/// A 0.3 m door in a wall to the ceiling, 2.5 m aside; the centre keeps 0.12 m above the floor.
inline PassageScene doorScene() {
  PassageScene s{"door 0.3 m", {}, {{-2, -2, kPassageRequired}, {2, 2, 2.5}}, {{1.5, -1.2, 1.5}, {1.2, 1.4, 0.4}}};
  addWall(s.world, -2.5, 2.5, -0.5, 3.5, {{-1.3, -1.0, -0.5, 2.0}}, "wall");
  s.world.addBox(boxBetween({-2.5, -2.5, -0.5}, {2.5, 2.5, 0.0}), "floor");
  return s;
}

/// A horizontal slot 1.2 m wide, 0.3 m high: the centre has 6 cm of height in it.
inline PassageScene slotScene() {
  PassageScene s{"slot 1.2 x 0.3 m", {}, {{-2, -2, 0.2}, {2, 2, 2.8}}, {{1.5, -1.5, 0.5}, {-1.5, 1.0, 2.5}}};
  addWall(s.world, -2.5, 2.5, -0.5, 3.5, {{-0.6, 0.6, 1.35, 1.65}}, "wall");
  return s;
}

/// A tunnel 0.3 m wide and 0.3 m high: along x, then around a corner along y; the workspace
/// is the tunnel's surroundings.
inline PassageScene corridorScene() {
  PassageScene s{"L corridor 0.3 x 0.3 m", {}, {{-0.6, -0.6, 0.5}, {2.0, 2.6, 1.5}}, {{-0.5, 0, 1.0}, {1.5, 2.5, 1.0}}};
  const double lo = 0.85, hi = 1.15;  // the tunnel's floor and roof
  s.world.addBox(boxBetween({-1, -1, 0}, {3, 3, lo}), "below");
  s.world.addBox(boxBetween({-1, -1, hi}, {3, 3, 2}), "above");
  s.world.addBox(boxBetween({-1, -1, lo}, {3, -0.15, hi}), "south");      // the x leg: y in [-0.15, 0.15]
  s.world.addBox(boxBetween({-1, 0.15, lo}, {1.35, 3, hi}), "north-west");  // the y leg: x in [1.35, 1.65]
  s.world.addBox(boxBetween({1.65, -0.15, lo}, {3, 3, hi}), "east");
  return s;
}

/// 3 x 3 rooms of 1 m with walls to the ceiling and 0.3 m doors (D); from the south-west
/// room (point 0) to the north-east one (point 1) the only way winds through six doors;
/// room 3 (point 2) has none.
///   +---+---+---+
///   | 6 D 7 D 8 |
///   +---+-D-+---+
///   | 3 | 4 D 5 |
///   +---+---+-D-+
///   | 0 D 1 D 2 |
///   +---+---+---+
inline PassageScene mazeScene() {
  const double r = kPassageRequired;
  PassageScene s{"maze 3 x 3, 0.3 m doors", {}, {{r, r, 0.8}, {3 - r, 3 - r, 1.2}}, {{0.4, 0.4, 1.0}, {2.6, 2.6, 1.0}, {0.5, 1.5, 1.0}}};
  constexpr double t = 0.025, z0 = -0.5, z1 = 2.5, door = 0.3;
  // A wall at `at` across `axis` (0: along x at y = at, 1: along y at x = at) from u0 to u1,
  // with a door centred at `door_at` when given.
  auto wall = [&](int axis, double at, double u0, double u1, std::optional<double> door_at, const std::string& id) {
    auto add = [&](double a, double b, const std::string& part) {
      const Eigen::Vector3d lo = axis == 0 ? Eigen::Vector3d(a, at - t, z0) : Eigen::Vector3d(at - t, a, z0);
      const Eigen::Vector3d hi = axis == 0 ? Eigen::Vector3d(b, at + t, z1) : Eigen::Vector3d(at + t, b, z1);
      s.world.addBox(boxBetween(lo, hi), id + part);
    };
    if (!door_at) {
      add(u0, u1, "");
      return;
    }
    add(u0, *door_at - door / 2, "a");
    add(*door_at + door / 2, u1, "b");
  };
  wall(0, 1, 0, 1, std::nullopt, "h1-0");
  wall(0, 1, 1, 2, std::nullopt, "h1-1");
  wall(0, 1, 2, 3, 2.5, "h1-2");  // 2-5
  wall(0, 2, 0, 1, std::nullopt, "h2-0");
  wall(0, 2, 1, 2, 1.5, "h2-1");  // 4-7
  wall(0, 2, 2, 3, std::nullopt, "h2-2");
  wall(1, 1, 0, 1, 0.5, "v1-0");  // 0-1
  wall(1, 2, 0, 1, 0.5, "v2-0");  // 1-2
  wall(1, 1, 1, 2, std::nullopt, "v1-1");
  wall(1, 2, 1, 2, 1.5, "v2-1");  // 4-5
  wall(1, 1, 2, 3, 2.5, "v1-2");  // 6-7
  wall(1, 2, 2, 3, 2.5, "v2-2");  // 7-8
  return s;
}

/// Windows 0.6 m high: one 5 mm narrower than the sphere's diameter straight ahead, and
/// (with `wide_one`) one 5 mm wider 1.2 m aside.
inline PassageScene millimetreScene(bool wide_one) {
  constexpr double too_narrow = 2 * kPassageRequired - 0.005, wide_enough = 2 * kPassageRequired + 0.005;
  PassageScene s{wide_one ? "windows -5 mm and +5 mm" : "window -5 mm", {}, {{-2, -2, 0.5}, {2, 2, 2.5}}, {{0, -1.0, 1.5}, {0, 1.0, 1.5}}};
  std::vector<Opening> openings{{-too_narrow / 2, too_narrow / 2, 1.2, 1.8}};
  if (wide_one) openings.push_back({1.2, 1.2 + wide_enough, 1.2, 1.8});
  addWall(s.world, -2.5, 2.5, 0, 3, openings, "wall");
  return s;
}

}  // namespace cfplan::testing
