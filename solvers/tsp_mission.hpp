#pragma once
// A mission's waypoint-ordering problem: which matrix node is what, and the GA settings the
// mission asks for (`solver.seed`, `solver.tsp`).
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"
#include "solvers/distance_matrix.hpp"
#include "solvers/tsp.hpp"

namespace cfplan::solvers {

/// Matrix nodes of a mission: 0 = start, 1..N = waypoints in file order, N + 1 = the fixed
/// finish (only with `finish: {position: ...}`).
std::vector<Eigen::Vector3d> missionPoints(const Mission& mission);

/// The priority TSP over `distances` (laid out as missionPoints; obstacle-aware distances
/// from the geometry stage plug in here).
TspProblem missionProblem(const Mission& mission, DistanceMatrix distances);
/// The same with straight-line distances.
TspProblem missionProblem(const Mission& mission);

/// Seed and `solver.tsp` settings of the mission; zeros keep the GA's own defaults.
TspOptions missionOptions(const Mission& mission);

}  // namespace cfplan::solvers
