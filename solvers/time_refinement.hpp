#pragma once
// Segment-wise time refinement: a fast route to a near-fastest min-snap trajectory.
// Each moving piece is lengthened where it exceeds a limit and shortened where it has
// room, by the power of its peak-to-limit ratio that undoes the limit's time scaling
// (speed ~ 1/T, acceleration and tilt ~ 1/T^2, roll/pitch rate ~ 1/T^3, differential motor
// thrust ~ 1/T^4), then the min-snap problem is re-solved, until every piece touches its
// binding limit. Peaks are sampled here; the caller certifies the result and stretches it
// uniformly to absorb what sampling missed (solvers/time_allocation.hpp).
#include <span>
#include <vector>

#include "core/limits.hpp"
#include "core/vehicle.hpp"
#include "solvers/minsnap.hpp"

namespace cfplan::solvers {

struct RefineOptions {
  int iterations = 40;
  int samples_per_piece = 24;
  /// Pieces aim at this fraction of each limit (room for peaks between samples).
  double target_ratio = 0.98;
  /// Largest change of one piece's duration per iteration (factor and 1 / factor).
  double max_step = 1.6;
  double min_duration_s = 0.05;
};

struct RefineResult {
  std::vector<double> durations_s;
  MinSnapSolution solution;
  double worst_ratio = 0.0;  ///< sampled peak / limit over the whole result
  int iterations = 0;
};

/// Refines `initial` durations of `problem` against the limits of `limits` and `vehicle`.
RefineResult refineTimesPerSegment(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                   const Limits& limits, const Vehicle& vehicle, const RefineOptions& options = {});

}  // namespace cfplan::solvers
