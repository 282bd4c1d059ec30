#pragma once
// Certified clearance of a trajectory from the obstacles, over the whole curve rather than
// at samples, by branch and bound over time: the distance d(t) to the nearest obstacle is
// 1-Lipschitz in position, so a certified speed bound (Bernstein enclosure of |v|^2) turns
// one distance query at an interval's middle into a lower bound over the interval.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/feasibility.hpp"
#include "core/trajectory.hpp"
#include "geometry/world.hpp"

namespace cfplan::geometry {

/// Bounds the error of one distance query: closed forms for boxes, spheres and cylinders,
/// FCL's sphere-triangle distance for meshes, all in double precision (the tests compare
/// both with independent exact formulas). Subtracted from every certified lower bound.
inline constexpr double kDistanceErrorBound_m = 1e-7;

struct ClearanceOptions {
  /// Distances this far below the requirement still meet it; keeps the search from
  /// splitting forever where the curve touches the requirement exactly.
  double tolerance_m = 1e-6;
  /// certifyClearance: the reported minimum (attained) is within this of the true minimum,
  /// and the certified bound (peak) within this below it.
  double minimum_tolerance_m = 1e-4;
  /// Distance queries for the whole trajectory before the verdict is indeterminate.
  std::size_t max_queries = 200000;
};

/// The check named "clearance" (unit "m"): the distance from the vehicle centre to the
/// nearest obstacle surface (negative inside) must stay >= `required_clearance_m` (vehicle
/// radius + mission clearance). `limit` is the requirement; `peak` is a certified lower
/// bound of the distance over the whole curve (never above the true minimum), `attained`
/// the true minimum within options.minimum_tolerance_m, at `time_s` in `segment`: the
/// deepest point when violated, not the first. An empty world is satisfied with peak +inf.
LimitCheck certifyClearance(const Trajectory& trajectory, const CollisionWorld& world, double required_clearance_m,
                            const ClearanceOptions& options = {});

/// The same, one check per segment, for an optimiser that adds knots where the curve
/// collides: each stops once its verdict is known, so `peak` is a certified lower bound
/// but may be loose, and `attained` is the first witness of a violation.
std::vector<LimitCheck> certifyClearanceBySegment(const Trajectory& trajectory, const CollisionWorld& world,
                                                  double required_clearance_m, const ClearanceOptions& options = {});

/// The smallest distance from the vehicle centre to any obstacle along the trajectory.
struct ClearanceMinimum {
  double distance_m = 0.0;        ///< attained at time_s (centre to surface; subtract the radius for the gap)
  double lower_bound_m = 0.0;     ///< certified: no point of the curve is nearer than this
  double time_s = 0.0;            ///< absolute time
  std::size_t segment = 0;
  std::size_t obstacle = 0;       ///< index in the world
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  bool converged = false;         ///< distance_m - lower_bound_m <= the tolerance asked for
};

/// Branch and bound over time with the same Lipschitz bound: the minimum within
/// `tolerance_m`, or the best found with its bound after `max_queries`. Nothing for an empty
/// world or trajectory.
std::optional<ClearanceMinimum> minimumClearance(const Trajectory& trajectory, const CollisionWorld& world,
                                                 double tolerance_m = 1e-3, std::size_t max_queries = 100000);

}  // namespace cfplan::geometry
