#pragma once
// Pictures of trajectories for a person to judge: one self-contained HTML report (a 3-D
// scene drawn with Debian's three.js, embedded at build time, and a profile of every
// limited quantity against its limit, as inline SVG) and a static SVG (top and side views
// and the profiles) for READMEs and CI artefacts. A report loads nothing when viewed.
// Both carry a scale (ticks in metres, one scale for x, y and z), a colour a meaning with a
// legend, and speed coloured as a fraction of the velocity limit.
// Everything drawn is also in the page's data island,
// <script type="application/json" id="cfplan-data">, for tools and tests.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/feasibility.hpp"
#include "core/limits.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "core/vehicle.hpp"

namespace cfplan::report {

/// An obstacle as drawn: a primitive by its parameters, a mesh by its world triangles.
struct SceneObstacle {
  std::string id;
  std::string kind;  ///< "box", "sphere", "cylinder" or "mesh"
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();       ///< box edges
  Eigen::Vector3d rotation_rpy = Eigen::Vector3d::Zero();  ///< box
  double radius_m = 0.0;                                   ///< sphere, cylinder
  double height_m = 0.0;                                   ///< cylinder (axis along world z)
  std::vector<Eigen::Vector3d> vertices_W;                 ///< mesh
  std::vector<std::array<int, 3>> triangles;               ///< mesh
};

struct SceneWaypoint {
  std::string id;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  int priority = 1;
};

/// A leg's exact curve (a mission's shape flown as given), drawn beside its fitted pieces.
struct SceneLeg {
  std::string id;
  std::string kind;                      ///< "orbit", "line", ...
  std::vector<Eigen::Vector3d> exact_W;  ///< the exact curve, sampled
  double deviation_bound_m = 0.0;        ///< certified distance of the flight from it
};

/// The mission around the trajectories (all optional: a plot of bare files has none).
struct Scene {
  std::string mission_name;
  std::optional<Workspace> workspace;
  std::optional<Eigen::Vector3d> start_W, finish_W;
  std::vector<SceneWaypoint> waypoints;
  std::vector<SceneObstacle> obstacles;
  std::vector<std::string> order;       ///< waypoint ids in flight order
  std::vector<Eigen::Vector3d> route_W;  ///< the collision-free route polyline
  std::vector<SceneLeg> legs;
};

/// A point to mark in the scene: the minimum clearance, a violation's witness.
struct Marker {
  std::string kind;   ///< "min_clearance", "violation", "blob"
  std::string label;
  double time_s = 0.0;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
};

/// One trajectory drawn, with its certified checks.
struct Item {
  std::string label;            ///< the file or mission it came from
  std::string status;           ///< feasible, infeasible, indeterminate, tracked, ...
  Trajectory trajectory;
  std::string trajectory_json;  ///< the cfplan trajectory object (export/json_trajectory.hpp)
  FeasibilityReport report;     ///< its checks, clearance included when there are obstacles
  std::vector<double> blob_starts_s;  ///< hand-over times of a blob sequence
  std::vector<Marker> markers;  ///< beyond those the report derives from `report`
  /// Vehicle surface to the nearest obstacle at sample times (t, m); empty without obstacles.
  std::vector<std::pair<double, double>> clearance_profile;
  double required_clearance_m = 0.0;  ///< the mission's clearance (surface to obstacle)
  /// What this trajectory was checked against; the input's vehicle and limits when absent.
  std::optional<Vehicle> vehicle;
  std::optional<Limits> limits;
};

/// A closed-loop flight of the first trajectory (cfplan simulate): drawn against the plan.
struct SimulationTrace {
  std::string controller;
  std::string status;           ///< tracked, lost, crashed
  double max_position_error_m = 0.0;
  double rms_position_error_m = 0.0;
  double tolerance_m = 0.15;
  std::vector<double> t_s;      ///< 100 Hz
  std::vector<Eigen::Vector3d> flown_W;
  std::vector<double> position_error_m;
};

struct ReportInput {
  std::string title;
  std::optional<SimulationTrace> simulation;
  Vehicle vehicle;
  Limits limits;
  Scene scene;
  std::vector<Item> items;      ///< drawn in this order (a batch puts failing files first)
};

/// Round axis ticks: every multiple of `step` in [lo, hi], the step 1, 2, 2.5 or 5 times a
/// power of ten, the smallest that gives at most `max_ticks` (at least 2) values.
struct Ticks {
  double step = 1.0;
  std::vector<double> values;
};
Ticks niceTicks(double lo, double hi, int max_ticks = 8);
/// A tick's text: as many decimals as `step` needs ("2.5", "0.25", "14"), never "-0".
std::string tickLabel(double value, double step);

/// One meaning drawn in a colour of its own: waypoints by priority, start, finish, the
/// markers. Okabe-Ito and Tol colours, told apart also with the commonest colour blindness.
struct Meaning {
  std::string key;     ///< "waypoint_1".."waypoint_4", "start", "finish", "violation", ...
  std::string label;   ///< the legend's text
  std::string colour;  ///< #rrggbb
};
const std::vector<Meaning>& meanings();
/// The colour of a meaning's key ("#000000" for an unknown key).
std::string meaningColour(const std::string& key);
/// Waypoints of priority 4 and later share the fourth colour.
std::string priorityKey(int priority);
/// Several trajectories (a batch, a fleet) each get one of these, in turn.
std::string trajectoryColour(std::size_t index);
/// Speed as a fraction of the velocity limit (clamped to [0, 1]) to a colour of a
/// perceptually even, colour-blind-safe map (dark violet, blue, green, yellow).
std::string speedColour(double fraction);

/// The self-contained HTML page.
std::string htmlReport(const ReportInput& input);

/// A static SVG: top (x-y) and side (x-z) views of the scene and the trajectories at one
/// scale with ticks in metres, the legend (meanings, files and their verdicts, the speed
/// colours), and the profiles against the limits (several files overlaid, a colour each).
std::string svgPicture(const ReportInput& input);

/// The data island's JSON text (what the page draws), as htmlReport embeds it.
std::string dataIsland(const ReportInput& input);

}  // namespace cfplan::report
