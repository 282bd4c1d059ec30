#include "planner/allocate.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "geometry/mission_check.hpp"

namespace cfplan::planner {
namespace {

// As the single-drone routes (planner/world.cpp): a little more than radius + clearance.
constexpr double kRouteMargin_m = 0.05;

const FleetSpec& fleetOf(const Mission& mission) {
  if (!mission.fleet) throw InputError(mission.file + ": the mission has no fleet: section");
  return *mission.fleet;
}

}  // namespace

std::vector<Eigen::Vector3d> fleetPoints(const Mission& mission) {
  const FleetSpec& f = fleetOf(mission);
  std::vector<Eigen::Vector3d> p;
  for (const FleetDrone& d : f.drones) p.push_back(d.start.position_W);
  for (const Waypoint& w : mission.waypoints) p.push_back(w.position_W);
  for (const FleetDrone& d : f.drones) {
    if (d.finish.mode == FinishMode::kFixed) p.push_back(d.finish.pose.position_W);
  }
  return p;
}

std::size_t fleetFinishPoint(const Mission& mission, std::size_t drone) {
  const FleetSpec& f = fleetOf(mission);
  std::size_t i = f.drones.size() + mission.waypoints.size();
  for (std::size_t k = 0; k < drone; ++k) {
    if (f.drones[k].finish.mode == FinishMode::kFixed) ++i;
  }
  return i;
}

MissionWorld prepareFleetWorld(const Mission& mission, std::uint64_t seed) {
  const FleetSpec& f = fleetOf(mission);
  MissionWorld mw;
  if (mission.obstacles.empty()) return mw;
  const double required = mission.requiredClearance_m();
  mw.world = geometry::CollisionWorld::fromMission(mission, &mw.warnings);
  std::string errors;
  const Diagnostics points = geometry::checkMissionPoints(mission, *mw.world);
  for (const auto& d : points.items()) {
    if (d.severity == Severity::kWarning) mw.warnings.push_back(d.format());
    else errors.append(errors.empty() ? "" : "\n").append(d.format());
  }
  // The drones' pads, which checkMissionPoints does not know.
  for (const FleetDrone& d : f.drones) {
    std::vector<std::pair<const char*, Eigen::Vector3d>> pads{{"start", d.start.position_W}};
    if (d.finish.mode == FinishMode::kFixed) pads.emplace_back("finish", d.finish.pose.position_W);
    for (const auto& [what, p] : pads) {
      const auto near = mw.world->nearest(p, 0.0);
      if (near && near->distance_m < required) {
        std::ostringstream m;
        m << mission.file << ":" << d.where.line << ":" << d.where.column << ": error: fleet.drones '" << d.id << "'." << what
          << ": the pad is " << near->distance_m << " m from obstacle '" << mw.world->info(near->obstacle).id
          << "', less than vehicle radius + clearance = " << required << " m";
        errors.append(errors.empty() ? "" : "\n").append(m.str());
      }
    }
  }
  if (!errors.empty()) throw InputError(errors);
  std::vector<Eigen::Vector3d> pts = fleetPoints(mission);
  const std::size_t k = f.drones.size(), n = mission.waypoints.size();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i < k || i >= k + n) pts[i] = mission.padExit(pts[i]);
  }
  std::optional<Workspace> interior;
  if (mission.workspace) interior = mission.workspace->shrunk(required);
  double margin = kRouteMargin_m;
  for (const auto& p : pts) {
    if (auto d = mw.world->nearest(p, 0.0)) margin = std::min(margin, 0.9 * (d->distance_m - required));
  }
  geometry::RouteOptions ro;
  ro.seed = seed;
  mw.routes = geometry::buildRoutes(*mw.world, pts, required + std::max(0.0, margin), interior, ro);
  std::vector<std::size_t> lost = mw.routes->unreachableFrom(0);
  if (!lost.empty() && margin > 0.0) {
    geometry::RouteMap bare = geometry::buildRoutes(*mw.world, pts, required, interior, ro);
    if (bare.unreachableFrom(0).empty()) {
      mw.warnings.push_back(mission.file + ": clearance: a passage leaves less than the routes' margin; the route through it keeps exactly radius + clearance from the obstacles");
      mw.routes = std::move(bare);
      lost.clear();
    }
  }
  if (!lost.empty()) {
    std::string names;
    for (std::size_t node : lost) {
      std::string name;
      if (node < k) name = "drone '" + f.drones[node].id + "' start";
      else if (node < k + n) name = "waypoint '" + mission.waypoints[node - k].id + "'";
      else name = "a drone's finish";
      names.append(names.empty() ? "" : ", ").append(name);
    }
    throw PlanningError(mission.file + ": no collision-free route reaches " + names + " from drone '" + f.drones.front().id + "' start");
  }
  return mw;
}

solvers::MtspProblem allocationProblem(const Mission& mission, const MissionWorld& mw) {
  const FleetSpec& f = fleetOf(mission);
  const std::vector<Eigen::Vector3d> pts = fleetPoints(mission);
  solvers::MtspProblem p;
  if (mw.routes) {
    const geometry::RouteMap& routes = *mw.routes;
    p.distances = solvers::DistanceMatrix::fromFunction(routes.size(), [&](std::size_t i, std::size_t j) { return routes.distance(i, j); });
  } else {
    p.distances = solvers::DistanceMatrix::fromPoints(pts);
  }
  const std::size_t k = f.drones.size();
  for (std::size_t d = 0; d < k; ++d) {
    solvers::MtspDrone dr;
    dr.start = d;
    switch (f.drones[d].finish.mode) {
      case FinishMode::kStart: dr.end = solvers::RouteEnd::kReturnToStart; break;
      case FinishMode::kLast: dr.end = solvers::RouteEnd::kOpen; break;
      case FinishMode::kFixed:
        dr.end = solvers::RouteEnd::kFixedFinish;
        dr.finish = fleetFinishPoint(mission, d);
        break;
    }
    p.drones.push_back(dr);
  }
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
    const Waypoint& w = mission.waypoints[i];
    p.waypoints.push_back(k + i);
    p.priorities.push_back(w.priority);
    p.holds_s.push_back(w.hold_s);
    int pin = -1;
    if (!w.drone.empty()) {
      const auto idx = f.find(w.drone);
      if (!idx) throw InputError(mission.file + ": waypoints '" + w.id + "'.drone: unknown drone id '" + w.drone + "'");
      pin = static_cast<int>(*idx);
    }
    p.pinned.push_back(pin);
  }
  p.objective = f.objective == FleetObjective::kMakespan ? solvers::MtspObjective::kMakespan : solvers::MtspObjective::kLongestRoute;
  p.v_max_mps = mission.limits.velocity_mps;
  p.a_max_mps2 = mission.limits.acceleration_mps2;
  return p;
}

Allocation allocateWaypoints(const Mission& mission, const MissionWorld& world, const AllocateOptions& options) {
  const FleetSpec& f = fleetOf(mission);
  const solvers::MtspProblem problem = allocationProblem(mission, world);
  solvers::MtspOptions o;
  o.seed = options.seed.value_or(mission.solver.seed);
  o.time_limit_s = options.time_limit_s.value_or(mission.solver.tsp.time_limit_s);
  o.population = mission.solver.tsp.population;
  o.max_generations = mission.solver.tsp.max_generations;
  o.stagnation_generations = mission.solver.tsp.stagnation_generations;  // (was ignored for fleets)
  const solvers::MtspSummary s = solvers::solveMtsp(problem, o);
  Allocation a;
  a.objective = f.objective;
  a.seed = o.seed;
  const std::size_t k = f.drones.size();
  for (std::size_t d = 0; d < k; ++d) {
    DroneOrder dr;
    dr.id = f.drones[d].id;
    for (std::size_t node : s.routes[d].order) dr.order.push_back(node - k);
    dr.length_m = s.routes[d].length_m;
    dr.flight_time_s = s.routes[d].flight_time_s;
    a.drones.push_back(std::move(dr));
  }
  a.makespan_s = s.makespan_s;
  a.longest_route_m = s.longest_route_m;
  a.total_length_m = s.total_length_m;
  a.lower_bound = s.lower_bound;
  a.lower_bound_name = s.lower_bound_name;
  a.generations = s.generations;
  a.termination = s.termination;
  if (s.termination == solvers::MtspTermination::kTimeLimit) {
    std::ostringstream m;
    m << mission.file << ": solver.tsp.time_limit: the allocation was cut by the clock after " << s.generations
      << " generations before the search stagnated; another run may give another allocation. Raise the limit for reproducible outputs";
    a.warnings.push_back(m.str());
  }
  return a;
}

Mission droneMission(const Mission& mission, const Allocation& allocation, std::size_t drone) {
  const FleetSpec& f = fleetOf(mission);
  Mission m = mission;
  const FleetDrone& d = f.drones.at(drone);
  m.fleet.reset();
  m.name = mission.name + "." + d.id;
  m.vehicle = d.vehicle;
  m.start = d.start;
  m.finish = d.finish;
  m.waypoints.clear();
  for (std::size_t i : allocation.drones.at(drone).order) {
    Waypoint w = mission.waypoints[i];
    w.drone.clear();
    m.waypoints.push_back(w);
  }
  m.solver.order = OrderMode::kAsGiven;
  return m;
}

}  // namespace cfplan::planner
