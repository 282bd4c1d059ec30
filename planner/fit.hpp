#pragma once
// `cfplan fit`: timed points to the fewest C3-continuous degree-7 pieces within a certified
// deviation bound (docs/fit.md states the contract).
//
// The curve the points describe is their reference interpolant R: on each interval between
// consecutive points, the degree-7 Hermite polynomial that matches the two points and the
// first three derivatives estimated there (a local least-squares degree-7 polynomial over
// up to 15 neighbouring points). R passes through every point and is C3.
//
// The fit F has its knots at sample times. Between two consecutive samples both F and R are
// one polynomial of degree 7, so F - R is one too: the distance |F(t) - R(t)| is at most the
// largest norm of its Bernstein control points on that interval (convex-hull property), and
// at the points themselves (the interval ends) the bound is the exact residual. The
// certified deviation is the largest of these bounds over all intervals, with a rounding
// margin; the same holds for yaw with its own tolerance.
#include <array>
#include <cstddef>
#include <vector>

#include "core/timed_point.hpp"
#include "core/trajectory.hpp"

namespace cfplan::planner {

struct FitOptions {
  double tolerance_m = 1e-3;          ///< certified bound on the position deviation (>= 1e-6)
  double yaw_tolerance_rad = 1e-3;    ///< certified bound on the yaw deviation (>= 1e-6)
  /// fitCurveSamples only: the fit's states at the first and the last sample are the
  /// samples' own (a leg's rests), not free in the least squares.
  bool keep_end_states = false;
  /// fitTimedPoints only, > 0: the points are smoothed first (a local least-squares cubic
  /// over this many seconds about each point gives its value and derivatives 1..3), and the
  /// fit is certified against the curve through the smoothed points, not the points: for
  /// noisy recordings, whose own interpolant follows the noise.
  double smooth_window_s = 0.0;
};

struct FitResult {
  /// The fitted flight in time from the first point (t = points.front().t_s is 0).
  Trajectory trajectory;
  /// The reference interpolant R, one piece per interval, in the same time.
  Trajectory reference;
  double start_time_s = 0.0;          ///< the first point's time, subtracted
  double deviation_bound_m = 0.0;     ///< certified: max |F - R| over the whole flight (<= the tolerance)
  double yaw_deviation_bound_rad = 0.0;
  double max_point_residual_m = 0.0;  ///< max |F(t_i) - p_i| over the points as given (evaluated)
  double rms_point_residual_m = 0.0;  ///< rms of |F(t_i) - p_i| over the points as given
  bool smoothed = false;              ///< the reference is the smoothed points' curve (smooth_window_s)
  /// The points' scatter about local degree-7 fits (m rms per axis): about the recording's
  /// noise. A fit within a tolerance not well above it follows the noise (and flies it).
  double point_scatter_rms_m = 0.0;
  std::vector<std::size_t> knots;     ///< point indices where pieces start and end (front 0, back N-1)
  bool yaw_unwrapped = false;         ///< a jump above pi between points was taken as a wrap
};

/// Fits `points` (at least 2, strictly increasing times; yaw already in radians). Yaw jumps
/// larger than pi between consecutive points are unwrapped first (mocap yaw wraps at +-pi).
/// Deterministic. Throws InputError for fewer than 2 points or non-increasing times, and for
/// a smoothing window holding fewer than 5 points about some point.
FitResult fitTimedPoints(const std::vector<TimedPoint>& points, const FitOptions& options = {});

/// One sample of a curve known exactly (a shape): derivatives 0..3 of (x, y, z, yaw) at t_s.
struct CurveSample {
  double t_s = 0.0;
  std::array<Eigen::Vector4d, 4> derivatives{};
};

/// The knot search of fitTimedPoints on a curve given by exact samples (times from 0,
/// strictly increasing): the reference is the degree-7 Hermite interpolant of the samples'
/// derivatives, so its own distance to the curve is the Hermite remainder, which the caller
/// bounds (planner/shapes). deviation_bound_m is against that reference.
FitResult fitCurveSamples(const std::vector<CurveSample>& samples, const FitOptions& options = {});

/// The certified bounds of `fit` against `reference` (both in the same time, knots of `fit`
/// at joins of `reference`): {position m, yaw rad}. What fitTimedPoints reports.
struct DeviationBound {
  double position_m = 0.0;
  double yaw_rad = 0.0;
};
DeviationBound certifiedDeviation(const Trajectory& fit, const Trajectory& reference);

}  // namespace cfplan::planner
