#pragma once
// Stage 2: the flight order, a priority TSP over obstacle-aware distances.
#include <optional>

#include "core/mission.hpp"
#include "planner/plan.hpp"
#include "solvers/tsp.hpp"

namespace cfplan::planner {

/// The priority TSP of the mission: obstacle-aware route lengths when there are routes,
/// straight lines otherwise.
solvers::TspProblem orderingProblem(const Mission& mission, const MissionWorld& world);

/// The mission's order (as given, or the GA's, seeded by `seed` or solver.seed).
Ordering orderWaypoints(const Mission& mission, const MissionWorld& world, std::optional<std::uint64_t> seed);

/// Throws PlanningError when no timing can make the flight feasible or sensible: hovering
/// outside the motors' allowed range, or a route that takes more than a day at the speed
/// limit (a mistake in the limits or units, which would only fail minutes later).
void refuseImpossibleFlight(const Mission& mission, const Ordering& ordering);

}  // namespace cfplan::planner
