#pragma once
// The mission model: what a mission file (format v1) describes, in SI units.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "core/diagnostics.hpp"
#include "core/firmware_version.hpp"
#include "core/leg.hpp"
#include "core/limits.hpp"
#include "core/vehicle.hpp"

namespace cfplan {

struct Waypoint {
  std::string id;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  int priority = 1;                    ///< all priority-1 points are flown before any priority 2
  std::optional<double> yaw_rad;       ///< free when absent
  double hold_s = 0.0;                 ///< hover time at the point (v = a = j = 0 there)
  std::string drone;                   ///< fleet missions: pinned to this drone's id; empty = any drone
  SourceLocation where;
};

/// A triangle mesh from a file, placed by scale, then rotation, then translation.
struct MeshShape {
  std::string path;                    ///< resolved against the mission file's folder
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rpy = Eigen::Vector3d::Zero();  ///< R = Rz(yaw) Ry(pitch) Rx(roll)
};

struct BoxShape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();          ///< full edge lengths, m
  Eigen::Vector3d rotation_rpy = Eigen::Vector3d::Zero();
};

struct SphereShape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

/// Axis along world z, `height` in total, centred at `center_W`.
struct CylinderShape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double height_m = 0.0;
};

using ObstacleShape = std::variant<MeshShape, BoxShape, SphereShape, CylinderShape>;

struct Obstacle {
  std::string id;                      ///< given, or "obstacles[i]"
  ObstacleShape shape;
  SourceLocation where;
};

/// Axis-aligned box: the room the whole flight stays in (its faces are the floor, the
/// ceiling and the walls), or a part of it.
struct Workspace {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_W.array()).all() && (p.array() <= max_W.array()).all();
  }
  /// The box moved inwards by `margin_m` on every face (empty when max < min somewhere).
  Workspace shrunk(double margin_m) const {
    return {min_W.array() + margin_m, max_W.array() - margin_m};
  }
  bool empty() const { return (max_W.array() < min_W.array()).any(); }
  /// The nearest point of the box.
  Eigen::Vector3d clamp(const Eigen::Vector3d& p) const { return p.cwiseMax(min_W).cwiseMin(max_W); }
};

/// A face of a workspace box by axis and side: "floor (z min)", "wall x max", ...
std::string faceName(int axis, bool max_side);

/// Where the vehicle's centre may be: the interior (the workspace shrunk by the vehicle's
/// radius plus the clearance, so the vehicle keeps that from every face, as from an
/// obstacle) and the pads: a start or finish closer than that to a face (a take-off or
/// landing pad on the floor) is left and reached along the face's normal, inside the box
/// from the point to its nearest interior point.
struct FlightVolume {
  Workspace interior;
  std::vector<Workspace> pads;
  FlightVolume() = default;
  /// A plain box without pads (the centre's bounds given directly).
  explicit FlightVolume(const Workspace& box) : interior(box) {}
  bool contains(const Eigen::Vector3d& p) const {
    if (interior.contains(p)) return true;
    return std::any_of(pads.begin(), pads.end(), [&](const Workspace& w) { return w.contains(p); });
  }
};

struct Pose {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  SourceLocation where;                ///< of its position in the mission file, when read from one
};

enum class FinishMode {
  kStart,  ///< return to the start (default)
  kLast,   ///< end at the last waypoint visited
  kFixed,  ///< a fixed landing pose
};

/// "start", "last" or "fixed", as the mission file and the JSON outputs write them.
const char* finishModeName(FinishMode mode);

struct Finish {
  FinishMode mode = FinishMode::kStart;
  Pose pose;                           ///< used when mode == kFixed
};

enum class OrderMode {
  kOptimize,  ///< priority TSP
  kAsGiven,   ///< fly the list as written
};

/// Genetic-algorithm settings (`solver.tsp`).
struct TspSettings {
  static constexpr int kMaxPopulation = 10000;  ///< the solver's bound, checked by the reader too
  /// A safety net, like the trajectory's: the stagnation rule ends the search (same mission
  /// and seed, same order), and a run cut by this clock may differ (solve warns).
  double time_limit_s = 60.0;
  int population = 0;                  ///< 0 = chosen from the problem size; at most kMaxPopulation
  int max_generations = 0;             ///< 0 = until stagnation or the time limit
  int stagnation_generations = 0;      ///< 0 = chosen from the problem size
};

enum class TrajectoryObjective {
  kFastest,   ///< fastest trajectory within the limits plus a small snap term
  kWeighted,  ///< snap + time_weight * total time
};

enum class TrajectoryBackend { kIpopt, kNlopt };

/// Optimiser settings (`solver.trajectory`).
struct TrajectorySettings {
  TrajectoryObjective objective = TrajectoryObjective::kFastest;
  /// NLopt (augmented Lagrangian over L-BFGS) by default: on the bundled missions it reaches
  /// the same or shorter flights as Ipopt in a tenth of the time (README, "Solver settings").
  TrajectoryBackend backend = TrajectoryBackend::kNlopt;
  double time_weight = 500.0;          ///< weighted objective: J = snap + time_weight * T
  /// Safety net only: the NLP stops at max_iterations, which keeps outputs byte-identical
  /// across machines; a run cut by this clock may differ from run to run.
  double time_limit_s = 30.0;
  /// NLP iterations (Ipopt) or objective evaluations (NLopt); absent: the backend's default.
  std::optional<int> max_iterations;
  static constexpr int kIpoptIterations = 60;
  static constexpr int kNloptEvaluations = 3000;
  int maxIterations() const {
    return max_iterations.value_or(backend == TrajectoryBackend::kIpopt ? kIpoptIterations : kNloptEvaluations);
  }
  /// The fastest objective also runs the constrained NLP (times and knot derivatives, limits
  /// at collocation points) when the trajectory has at most this many knots; above it the
  /// segment-wise time refinement alone is used (an evaluation costs O(knots)). 0 = never.
  int nlp_max_knots = 200;
  /// The optimiser aims this fraction inside every limit, so that the firmware formats'
  /// rounding (float32, compressed millimetres) cannot push a peak over it.
  double limit_margin = 0.01;
};

struct SolverSettings {
  std::uint64_t seed = 1;
  OrderMode order = OrderMode::kOptimize;
  TspSettings tsp;
  TrajectorySettings trajectory;
};

enum class OutputFormat { kPoly4d, kCompressed, kCsv, kJson, kHeader };
const char* formatName(OutputFormat f);
std::optional<OutputFormat> parseOutputFormat(std::string_view name);
std::vector<OutputFormat> allOutputFormats();

struct OutputSettings {
  std::string directory = "out";
  std::vector<OutputFormat> formats = allOutputFormats();
  bool writes(OutputFormat f) const;   ///< whether `formats` holds f
  std::size_t memory_bytes = 4096;     ///< trajectory memory per blob
  /// Two 132-byte poly4d pieces: a flight longer than the memory is double-buffered, and
  /// each half must hold a piece. Checked by the mission reader and the CLI alike.
  static constexpr std::size_t kMinMemoryBytes = 264;
  static constexpr std::size_t kMaxMemoryBytes = std::size_t{1} << 30;
  bool report = true;                  ///< solve writes NAME.report.html (formats: [..., report])
  bool simulate = false;               ///< `solve` also flies the result in the simulator
  /// output.firmware: the Crazyflie firmware release the tables are for (default: the
  /// current one); solve refuses what it cannot fly.
  FirmwareVersion firmware = kCurrentFirmware;
};

/// One drone of a fleet (`fleet.drones[i]`): its own pads, group and vehicle.
struct FleetDrone {
  std::string id;
  Pose start;
  Finish finish;                       ///< kStart (default): back to its own start
  int group = 0;                       ///< 1..8: hlCommander group bit (group - 1); 0 = none given
  Vehicle vehicle;                     ///< the mission's vehicle with this drone's overrides
  SourceLocation where;

  /// Where the drone lands when that is known before the allocation (not for kLast).
  std::optional<Eigen::Vector3d> finishPosition() const;
};

/// What the allocation minimises (`fleet.objective`).
enum class FleetObjective {
  kMakespan,      ///< the last drone's estimated flight time (default); ties by total length
  kLongestRoute,  ///< the longest route in metres (mTSPLib's min-max objective)
};

const char* fleetObjectiveName(FleetObjective o);

/// The `fleet:` section: K drones share the mission's waypoints (issue 22).
struct FleetSpec {
  Eigen::Vector3d radii_m{0.12, 0.12, 0.30};  ///< one drone's ellipsoid (x, y, z radii)
  double margin_m = 0.05;                     ///< added to every radius
  FleetObjective objective = FleetObjective::kMakespan;
  std::vector<FleetDrone> drones;

  Eigen::Vector3d effectiveRadii_m() const { return radii_m.array() + margin_m; }
  /// ‖Λ⁻¹ d‖, Λ = diag(radii + margin): two drones are separated while this is >= 2.
  double scaledDistance(const Eigen::Vector3d& d_W) const { return d_W.cwiseQuotient(effectiveRadii_m()).norm(); }
  /// Index of the drone with this id, if any.
  std::optional<std::size_t> find(const std::string& id) const;
};

/// Two drones whose take-off (or landing) pads are closer than the separation.
struct PadConflict {
  std::size_t first = 0, second = 0;   ///< drone indices, first < second
  bool at_finish = false;              ///< false: the start pads; true: the landing pads
  double scaled_distance = 0.0;        ///< ‖Λ⁻¹Δp‖ < 2
  double distance_m = 0.0;
  /// "drones 'cf1' and 'cf2' start 0.1 m apart (scaled distance 0.59 < 2 under ...)".
  std::string describe(const FleetSpec& fleet) const;
};

/// Every pair of drones that start, or land (fixed finishes and returns to the start), closer
/// than the separation allows. `validate` warns, `solve` refuses, `order` allocates anyway.
std::vector<PadConflict> padConflicts(const FleetSpec& fleet);

struct Mission {
  /// The largest mission cfplan plans: the ordering keeps a dense matrix of obstacle-aware
  /// distances (10000² doubles, 0.8 GB), and a Crazyflie's battery flies minutes.
  static constexpr std::size_t kMaxWaypoints = 10000;

  std::string file;                    ///< the mission file it was read from
  std::string name;
  Vehicle vehicle;
  Limits limits;
  std::optional<Workspace> workspace;
  double clearance_m = 0.05;           ///< kept between the vehicle radius and every obstacle
  Pose start;
  Finish finish;
  std::vector<Waypoint> waypoints;
  /// Shapes flown as given, each ordered with the waypoints as one node (core/leg.hpp).
  std::vector<Leg> legs;
  std::vector<Obstacle> obstacles;
  SolverSettings solver;
  OutputSettings output;
  /// Several drones share the waypoints; absent: one drone flies them all (as before fleets).
  std::optional<FleetSpec> fleet;

  /// Distinct priorities in ascending order.
  std::vector<int> priorityClasses() const;
  /// Vehicle radius + clearance: what the vehicle keeps from obstacles and from the
  /// workspace's faces.
  double requiredClearance_m() const { return vehicle.radius_m + clearance_m; }
  /// The workspace shrunk by requiredClearance_m(), with a pad at the start and at a fixed
  /// finish (for a fleet, every drone's) when they lie in that margin; nothing without a
  /// workspace.
  std::optional<FlightVolume> flightVolume() const;
  /// Where the flight has room after leaving `p` (a start or finish) along the faces'
  /// normals: the nearest interior point; `p` itself without a workspace.
  Eigen::Vector3d padExit(const Eigen::Vector3d& p) const;
  /// Where the flight ends: the start, the last waypoint of `order`, or the fixed pose.
  /// `last_waypoint` is the index of the last waypoint visited (ignored unless kLast).
  Pose finishPose(std::size_t last_waypoint) const;
};

}  // namespace cfplan
