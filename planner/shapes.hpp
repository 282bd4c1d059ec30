#pragma once
// Shapes flown as given (issue 25's legs, core/leg.hpp): their exact curves, and their fit
// into degree-7 pieces with a certified bound on the deviation from the exact curve.
//
// fitShape fits the shape at its own speed. Its certificate: the curve is sampled, and its
// exact derivatives 0..3 at the samples give a degree-7 Hermite interpolant H. On an
// interval of length h, |curve - H| is at most M8 (h/2)^8 / 8! per axis, where M8 bounds
// the axis' 8th derivative (the interpolation remainder: the error is f^(8)(xi)/8!
// (t - t0)^4 (t - t1)^4). The fit F is certified against H as in planner/fit.hpp
// (Bernstein enclosure of F - H). The bound on |F - curve| is the sum of the two.
//
// fitLeg fits the leg a mission flies: the same path, entered and left at rest. Its speed
// along the path ramps from 0 to the shape's speed over ramp_s (and back at the end) by the
// degree-7 smoothstep, so v = a = j = 0 at both ends and the leg joins the transitions C3
// whatever they do. Its remainder |curve - H| on an interval of length h is bounded by
// h^2 / 8 sup |curve'' - H''| (both vanish at the interval's ends): |curve''| from the
// shape's speed and acceleration bounds and the ramp's, |H''| from H's coefficients.
#include <vector>

#include <Eigen/Core>

#include "core/flat_state.hpp"
#include "core/leg.hpp"
#include "planner/fit.hpp"

namespace cfplan::planner {

using Shape = LegShape;
using cfplan::BezierShape;
using cfplan::Figure8Shape;
using cfplan::LineShape;
using cfplan::OrbitShape;
using cfplan::OrbitYaw;
using cfplan::SinusoidShape;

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

/// Bounds on the shape's speed (m/s) and acceleration (m/s^2) and its yaw rate (rad/s) at
/// its own speed, over the whole shape.
struct ShapeBounds {
  double speed_mps = 0.0;
  double acceleration_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
};
ShapeBounds shapeBounds(const Shape& shape);

/// How the leg is flown: ramps at both ends, and which way.
struct LegTiming {
  double ramp_s = 0.5;    ///< speed from 0 to the shape's over this time (> 0)
  bool reversed = false;  ///< flown from its end to its start (yaw along the flight turned by pi)
  /// The part of the shape flown, in the shape's own time: [from_s, to_s] (to_s < 0: to
  /// its end). A long leg is flown in parts, each from rest to rest.
  double from_s = 0.0;
  double to_s = -1.0;
};

/// How long the leg lasts: the duration of the shape (or of its part) plus one ramp, or
/// 35/16 of it when shorter than the ramp (then it is one smoothstep, never at speed).
double legDuration_s(const Shape& shape, const LegTiming& timing);

/// The leg's exact state at t in [0, legDuration_s] (derivatives 0..3; yaw 0..3).
FlatState legState(const Shape& shape, const LegTiming& timing, double t_s);

/// Fits the leg within `options`, its end states exact (at rest). The bounds include the
/// remainder above.
ShapeFit fitLeg(const Shape& shape, const LegTiming& timing, const FitOptions& options = {});

}  // namespace cfplan::planner
