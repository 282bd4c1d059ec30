#pragma once
// Missions with legs (core/leg.hpp): shapes flown as given, ordered with the waypoints.
//
// - Each leg is fitted into degree-7 pieces against its exact curve (planner/shapes,
//   fitLeg), entered and left at rest, with its speed ramped up and down along the path.
//   Where the leg alone breaks a limit at the given speed it is slowed as a whole (a time
//   stretch: the same path, the same certified deviation), with a warning.
// - In the ordering a leg is one node of the priority TSP, placed at its middle; afterwards
//   each reversible leg is turned the way that makes its joins shorter.
// - The flight is cut at the legs into transitions, each planned as a flight of its own
//   from rest to rest (the whole-flight optimum decouples at rests anyway), and the pieces
//   are joined: transition, leg, transition, ... The whole is certified as one flight.
#include <cstddef>
#include <vector>

#include "core/mission.hpp"
#include "planner/allocate.hpp"
#include "planner/plan.hpp"

namespace cfplan::planner {

/// The ordering nodes of a mission with legs: its waypoints, then one point per leg (at the
/// middle of the leg's flight, with the leg's id and priority, and the leg's duration as
/// its hold, which a fleet's allocation counts). Ordering.order indexes this list: indices
/// >= mission.waypoints.size() are legs.
Mission orderingMission(const Mission& mission);

/// One drone's share of a fleet mission with legs: its mission (its waypoints and legs)
/// and the allocation's order of them, for PlanOptions::order. `allocation` indexes
/// orderingMission(mission)'s nodes.
struct DroneLegMission {
  Mission mission;
  std::vector<std::size_t> order;
};
DroneLegMission droneLegMission(const Mission& mission, const Allocation& allocation, std::size_t drone);

/// The id of ordering node `node` (a waypoint's or a leg's).
const std::string& nodeId(const Mission& mission, std::size_t node);

/// Fits every leg of the mission (entry and exit at rest, slowed to the limits), in
/// mission order, unreversed. Throws InputError naming the leg when it leaves the
/// workspace or comes too close to an obstacle.
std::vector<PlannedLeg> fitMissionLegs(const Mission& mission, std::vector<std::string>& warnings);

/// The plan of a mission with legs (planMission calls it when mission.legs is not empty).
Plan planMissionWithLegs(const Mission& mission, const PlanOptions& options);

}  // namespace cfplan::planner
