#pragma once
// The planning pipeline behind `cfplan solve`: order the waypoints, optimise the
// trajectory, certify it, and say what each stage cost. Composes solvers/, geometry/ and
// core/; printing and files stay in the subcommands.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/feasibility.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "geometry/routes.hpp"
#include "geometry/world.hpp"
#include "solvers/tsp.hpp"

namespace cfplan::cli {

struct PlanOptions {
  std::optional<std::uint64_t> seed;  ///< overrides solver.seed
  /// Called with a short status line while a stage runs (for a TTY progress display).
  std::function<void(const std::string&)> progress;
};

struct StageTimes {
  double routes_s = 0.0;   ///< obstacle-aware distances (part of order_s)
  double order_s = 0.0;
  double trajectory_s = 0.0;
  double verify_s = 0.0;
  double export_s = 0.0;
  double total_s = 0.0;
};

struct Plan {
  std::vector<std::size_t> order;      ///< indices into mission.waypoints, in flight order
  double length_m = 0.0;               ///< route length start -> order -> finish
  Trajectory trajectory;
  FeasibilityReport report;            ///< certified, peaks refined
  std::optional<double> min_clearance_m;  ///< vehicle surface to the nearest obstacle; none without obstacles
  double min_clearance_time_s = 0.0;
  std::string min_clearance_obstacle;
  std::size_t repair_rounds = 0;          ///< knots added where a curve came too close to an obstacle
  std::size_t knots = 0;
  std::vector<Eigen::Vector3d> route_W;  ///< the knots' polyline: the route flown through
  std::size_t handover_stops = 0;         ///< knots made rests so that every blob hand-over is at rest
  std::vector<std::string> warnings;
  std::string optimiser;               ///< which path produced the trajectory, one line
  double time_scale = 1.0;             ///< stretch applied after optimisation to certify it
  StageTimes times;
};

/// The obstacles of a mission as a collision world with routes between its points
/// (start = 0, waypoints 1..N, fixed finish N + 1), or nothing without obstacles.
struct MissionWorld {
  std::optional<geometry::CollisionWorld> world;
  std::optional<geometry::RouteMap> routes;
  std::vector<std::string> warnings;
};

/// Builds the world and routes. Throws InputError (exit 2) when a mission point lies in or
/// too near an obstacle and PlanningError (exit 3) when a point cannot be reached.
MissionWorld prepareWorld(const Mission& mission, std::uint64_t seed);

/// The priority TSP of the mission: obstacle-aware route lengths when there are routes,
/// straight lines otherwise.
solvers::TspProblem orderingProblem(const Mission& mission, const MissionWorld& world);

/// The poly4d or compressed table of `trajectory` as the firmware decodes it (with the
/// mission's memory size), so that what the Crazyflie flies is what gets certified. Throws
/// InputError when the format cannot hold the trajectory.
Trajectory asFlown(const Trajectory& trajectory, OutputFormat format, const Mission& mission);

/// Orders, optimises and certifies. Throws PlanningError (exit 3) when no certified
/// feasible trajectory is found within the budget, naming the limits that failed.
Plan planMission(const Mission& mission, const PlanOptions& options);

}  // namespace cfplan::cli
