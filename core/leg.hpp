#pragma once
// Legs: shapes flown as given (a scan line, an orbit, a figure-8, a sinusoid, a Bézier
// curve), each one node of the waypoint ordering with an entry and an exit. Mission v1,
// top-level `legs:` (see the README's mission format). SI units throughout.
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "core/diagnostics.hpp"

namespace cfplan {

/// From `from_W` to `to_W` at `speed_mps` throughout, yaw fixed at `yaw_rad`.
struct LineShape {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::Zero();
  double speed_mps = 0.5;
  double yaw_rad = 0.0;
};

enum class OrbitYaw {
  kFacingCenter,  ///< the body x axis points at the centre
  kTangent,       ///< along the direction of flight
  kFixed,         ///< OrbitShape::fixed_yaw_rad throughout
};

/// A horizontal circle at the centre's height, counter-clockwise seen from above (clockwise
/// for negative turns), from start_angle (0: the +x side of the centre) at constant speed.
struct OrbitShape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double radius_m = 1.0;
  double turns = 1.0;
  double speed_mps = 0.5;
  double start_angle_rad = 0.0;
  OrbitYaw yaw = OrbitYaw::kFacingCenter;
  double fixed_yaw_rad = 0.0;
};

/// Crazyswarm's figure-8 (a lemniscate of Gerono): x = size/2 sin(w t), y = size/4 sin(2 w t)
/// about the centre, w = 2 pi / period, for `turns` periods; yaw fixed at `yaw_rad`.
struct Figure8Shape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double size_m = 2.0;
  double period_s = 8.0;
  double turns = 1.0;
  double yaw_rad = 0.0;
};

/// Along the line from `from_W` towards `to_W` at `speed_mps` (along the line), swinging
/// amplitude_m sin(2 pi d / wavelength_m) along `normal_W` at the distance d flown. The
/// normal is made perpendicular to the line; zero: horizontal and perpendicular to it (the
/// world x axis for a vertical line). Ends at `to_W` when the distance is a whole number of
/// half wavelengths.
struct SinusoidShape {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::Zero();
  double amplitude_m = 0.2;
  double wavelength_m = 1.0;
  double speed_mps = 0.5;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

/// A Bézier curve of degree 1..7 (2..8 control points) in its parameter u = t / duration.
struct BezierShape {
  std::vector<Eigen::Vector3d> control_points_W;
  double duration_s = 1.0;
  double yaw_rad = 0.0;
};

using LegShape = std::variant<LineShape, OrbitShape, Figure8Shape, SinusoidShape, BezierShape>;

/// Which way a leg may be flown.
enum class LegDirection {
  kEither,  ///< the ordering may fly it reversed (entry and exit swapped)
  kFixed,   ///< as given
};

struct Leg {
  std::string id;
  int priority = 1;
  LegDirection direction = LegDirection::kEither;
  LegShape shape;
  std::string drone;  ///< fleet missions: pinned to this drone's id; empty = any drone
  SourceLocation where;
};

/// The length of a Bézier curve (m, from 2000 chords): the duration of a curve given by
/// its speed.
double bezierLength_m(const std::vector<Eigen::Vector3d>& control_points_W);

/// The key a shape kind has in the mission file ("line", "orbit", ...).
const char* legKindName(const LegShape& shape);

}  // namespace cfplan
