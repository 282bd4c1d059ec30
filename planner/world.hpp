#pragma once
// Stage 1: the collision world of a mission's obstacles and the routes between its points.
#include <cstdint>

#include "core/mission.hpp"
#include "planner/plan.hpp"

namespace cfplan::planner {

/// Builds the world and routes (nothing without obstacles). Throws InputError (exit 2)
/// when a mission point lies in or too near an obstacle and PlanningError (exit 3) when a
/// point cannot be reached.
MissionWorld prepareWorld(const Mission& mission, std::uint64_t seed);

}  // namespace cfplan::planner
