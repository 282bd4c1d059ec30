#include "planner/world.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "geometry/mission_check.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::planner {
namespace {

// Routes keep this much more than vehicle radius + clearance from the obstacles.
constexpr double kRouteMargin_m = 0.05;

}  // namespace

MissionWorld prepareWorld(const Mission& mission, std::uint64_t seed) {
  MissionWorld mw;
  if (mission.obstacles.empty()) return mw;
  const double required = mission.vehicle.radius_m + mission.clearance_m;
  mw.world = geometry::CollisionWorld::fromMission(mission, &mw.warnings);
  const Diagnostics points = geometry::checkMissionPoints(mission, *mw.world);
  std::string errors;
  for (const auto& d : points.items()) {
    if (d.severity == Severity::kWarning) mw.warnings.push_back(d.format());
    else errors.append(errors.empty() ? "" : "\n").append(d.format());
  }
  if (!errors.empty()) throw InputError(errors);
  // Routes keep a little more than the required clearance, so that the smooth curve around
  // them has room before it touches the requirement; the margin shrinks when a mission point
  // is closer than that (it still meets the requirement, or the check above refused it).
  // Routes run between the points where the flight has room: a start or finish on a pad
  // is joined to its pad exit by the straight take-off or landing (knotsFor).
  std::vector<Eigen::Vector3d> route_points = solvers::missionPoints(mission);
  route_points.front() = mission.padExit(route_points.front());
  if (mission.finish.mode == FinishMode::kFixed) route_points.back() = mission.padExit(route_points.back());
  std::optional<Workspace> interior;
  if (mission.workspace) interior = mission.workspace->shrunk(required);
  double margin = kRouteMargin_m;
  for (const auto& p : route_points) {
    if (auto d = mw.world->nearest(p, 0.0)) margin = std::min(margin, 0.9 * (d->distance_m - required));
  }
  geometry::RouteOptions ro;
  ro.seed = seed;
  mw.routes = geometry::buildRoutes(*mw.world, route_points, required + std::max(0.0, margin), interior, ro);
  std::vector<std::size_t> lost = mw.routes->unreachableFrom(0);
  if (!lost.empty() && margin > 0.0) {
    // The vehicle fits where radius + clearance fit: a passage that leaves no room for the
    // margin is flown with the bare requirement (the curve then meets it through more
    // repair knots, or by stopping at the route's corners).
    geometry::RouteMap bare = geometry::buildRoutes(*mw.world, route_points, required, interior, ro);
    if (bare.unreachableFrom(0).empty()) {
      std::ostringstream m;
      m << mission.file << ": clearance: a passage leaves less than the routes' margin of " << margin
        << " m beyond radius + clearance; the route through it keeps exactly " << required << " m from the obstacles";
      mw.warnings.push_back(m.str());
      mw.routes = std::move(bare);
      lost.clear();
    }
  }
  if (!lost.empty()) {
    std::string names;
    for (std::size_t node : lost) {
      const std::string name = node <= mission.waypoints.size() ? "waypoint '" + mission.waypoints[node - 1].id + "'" : "the finish";
      names.append(names.empty() ? "" : ", ").append(name);
    }
    std::ostringstream m;
    m << mission.file << ": no collision-free route reaches " << names << " from the start (vehicle radius "
      << mission.vehicle.radius_m << " m + clearance " << mission.clearance_m << " m)";
    throw PlanningError(m.str());
  }
  return mw;
}

}  // namespace cfplan::planner
