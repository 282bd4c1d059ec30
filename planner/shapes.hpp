#pragma once
// Shapes flown as given (issue 25's legs): a line at constant speed, a horizontal orbit and
// a figure-8, each known exactly, and their fit into degree-7 pieces with a certified bound
// on the deviation from the exact curve. Not yet read from missions: this is the part of a
// leg that does not depend on the ordering and the transitions.
//
// The certificate: the curve is sampled, and its exact derivatives 0..3 at the samples give
// a degree-7 Hermite interpolant H. On an interval of length h, |curve - H| is at most
// M8 (h/2)^8 / 8! per axis, where M8 bounds the axis' 8th derivative (the interpolation
// remainder: the error is f^(8)(xi)/8! (t - t0)^4 (t - t1)^4). The fit F is certified
// against H as in planner/fit.hpp (Bernstein enclosure of F - H). The bound on
// |F - curve| is the sum of the two; the sample spacing (at most 50 ms, where the knots
// may go) keeps the remainder at 1 % of the tolerance at most.
#include <variant>

#include <Eigen/Core>

#include "core/flat_state.hpp"
#include "planner/fit.hpp"

namespace cfplan::planner {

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
/// about the centre, w = 2 pi / period, for `turns` periods; yaw 0.
struct Figure8Shape {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double size_m = 2.0;
  double period_s = 8.0;
  double turns = 1.0;
};

using Shape = std::variant<LineShape, OrbitShape, Figure8Shape>;

/// How long the shape is flown (s). Throws InputError for non-positive radii, speeds,
/// sizes, periods, turns of 0, or a line of zero length.
double shapeDuration_s(const Shape& shape);

/// The exact state at time t in [0, shapeDuration_s] (derivatives up to snap; yaw with its
/// rate and acceleration).
FlatState shapeState(const Shape& shape, double t_s);

struct ShapeFit {
  FitResult fit;                       ///< the pieces; fit.deviation_bound_m is against H
  double remainder_bound_m = 0.0;      ///< |curve - H|, the Hermite remainder
  double deviation_bound_m = 0.0;      ///< certified |F - curve| = the two above summed
  double yaw_deviation_bound_rad = 0.0;
};

/// Fits the shape within `options` (the bounds above include the remainder).
ShapeFit fitShape(const Shape& shape, const FitOptions& options = {});

}  // namespace cfplan::planner
