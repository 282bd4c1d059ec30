#pragma once
// What the planning pipeline produces, stage by stage. Each stage's result is a value of
// its own, so that a stage can be run, tested and printed alone (planner/stages.hpp).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/feasibility.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "geometry/routes.hpp"
#include "geometry/world.hpp"
#include "planner/shapes.hpp"
#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"

namespace cfplan::planner {

/// Called with a short status line while a stage runs (for a TTY progress display).
using ProgressFn = std::function<void(const std::string&)>;

struct PlanOptions {
  std::optional<std::uint64_t> seed;  ///< overrides solver.seed
  ProgressFn progress;
  /// With legs: the flight order of the nodes (waypoints 0..N-1, then legs), as a fleet's
  /// allocation gives it; nothing: ordered by the mission's solver.order.
  std::optional<std::vector<std::size_t>> order;
  /// Every file holds the same flight, compressed too (a fleet: the drones' separation is
  /// certified on one flight each); false: the compressed table may hold a flight of its own.
  bool one_flight_for_all_formats = false;
};

struct StageTimes {
  double routes_s = 0.0;   ///< obstacle-aware distances (part of order_s)
  double order_s = 0.0;
  double trajectory_s = 0.0;
  double verify_s = 0.0;
  double export_s = 0.0;   ///< filled in by whoever writes the files
  double total_s = 0.0;
};

/// Stage 1: the obstacles of a mission as a collision world with routes between its points
/// (start = 0, waypoints 1..N, fixed finish N + 1), or nothing without obstacles.
struct MissionWorld {
  std::optional<geometry::CollisionWorld> world;
  std::optional<geometry::RouteMap> routes;
  std::vector<std::string> warnings;
};

/// Stage 2: the flight order.
struct Ordering {
  /// Indices into mission.waypoints, in flight order; with legs, index
  /// mission.waypoints.size() + i is mission.legs[i] (planner/legs.hpp, nodeId).
  std::vector<std::size_t> order;
  double length_m = 0.0;           ///< route length start -> order -> finish
  std::vector<std::string> warnings;  ///< a search cut by the clock
};

/// Stage 3: the knots the trajectory passes through.
struct KnotPlan {
  std::vector<solvers::Knot> knots;
  std::size_t handover_stops = 0;  ///< knots made rests so that every blob hand-over is at rest
};

/// One certified candidate of stage 4: a name and its stretched trajectory.
struct Candidate {
  std::string name;
  solvers::StretchResult result;
  bool in_parts = false;  ///< its long runs stretched part by part (the name then ends so)
};

/// The chosen flight slowed for one table format alone (the same path and knots).
struct SlowedFlight {
  Trajectory trajectory;
  double time_scale = 1.0;
  std::string optimiser;
};

/// Stages 4 and 5: the chosen trajectory, collision-free after repair and playable from the
/// firmware tables.
struct OptimisedTrajectory {
  Trajectory trajectory;
  std::string optimiser;      ///< which path produced the trajectory, one line
  double time_scale = 1.0;    ///< stretch applied after optimisation to certify it
  std::size_t repair_rounds = 0;  ///< rounds of knots added where a curve came too close
  KnotPlan knots;             ///< the knots after repair and hand-over stops
  std::vector<std::string> warnings;  ///< fallbacks taken, and why
  /// With TableFlights::kCompressedOfItsOwn: the flight the compressed table holds when its
  /// rounding (millimetres, which short pieces amplify) needs it slower than the other
  /// formats do; nothing when the compressed table of `trajectory` certifies.
  std::optional<SlowedFlight> compressed;
};

/// Stage 6: the certificate of the whole curve.
struct Certificate {
  FeasibilityReport report;               ///< certified, peaks refined, clearance included
  std::optional<double> min_clearance_m;  ///< vehicle surface to the nearest obstacle; none without obstacles
  double min_clearance_time_s = 0.0;
  std::string min_clearance_obstacle;
};

/// A flight of its own for one table format (stages 4 to 6 again).
struct FormatFlight {
  OptimisedTrajectory optimised;
  Certificate certificate;
};

/// A leg as flown (planner/legs.hpp): fitted against its exact curve, from rest to rest.
struct PlannedLeg {
  std::size_t leg = 0;            ///< index into mission.legs
  bool reversed = false;          ///< flown from its end to its start
  double time_scale = 1.0;        ///< >= 1: slowed as a whole to keep the limits
  double ramp_s = 0.0;            ///< speed ramps at both ends (at time scale 1)
  double deviation_bound_m = 0.0; ///< certified |fit - exact curve| (the same at any time scale)
  double yaw_deviation_bound_rad = 0.0;
  double length_m = 0.0;          ///< path length (sampled)
  std::size_t parts = 1;          ///< flown in this many parts, at rest between them (longer than a blob)
  Trajectory trajectory;          ///< the fitted pieces at time_scale, from t = 0
  double start_time_s = 0.0;      ///< where the leg begins in the flight
};

struct Plan {
  Ordering ordering;
  /// One per mission leg, in mission order (empty without legs).
  std::vector<PlannedLeg> legs;
  OptimisedTrajectory optimised;
  Certificate certificate;
  /// The compressed table's own flight, when the mission also writes other formats and
  /// either (a) the compressed table's rounding needs the flight slower than the others do,
  /// or (b) the poly4d tables need hand-over stops and compressed alone holds the flight in
  /// one blob (its pieces are smaller). It is planned for compressed alone (for (a) only
  /// when the whole NLP plans it) and kept when certified and shorter; for (a) it is else
  /// the same path slowed for compressed alone. Nothing: every format holds trajectory().
  std::optional<FormatFlight> compressed_flight;
  std::vector<std::string> warnings;  ///< every stage's
  StageTimes times;

  const Trajectory& trajectory() const { return optimised.trajectory; }
  /// What the file of `format` holds: compressed_flight's for compressed when there is
  /// one, else trajectory().
  const Trajectory& trajectoryFor(OutputFormat format) const {
    return format == OutputFormat::kCompressed && compressed_flight ? compressed_flight->optimised.trajectory : trajectory();
  }
  /// The knots' polyline: the route flown through.
  std::vector<Eigen::Vector3d> routeW() const;
};

}  // namespace cfplan::planner
