#pragma once
// Stage 5: the fastest certified candidate that keeps its clearance, with knots added on
// the routes where a curve came too close, then slowed where the firmware tables' rounding
// breaks a limit.
#include "core/mission.hpp"
#include "planner/plan.hpp"

namespace cfplan::planner {

/// Which formats' rounding the chosen flight is slowed for.
enum class TableFlights {
  kShared,              ///< one flight for every table the mission writes
  kCompressedOfItsOwn,  ///< the others' tables; the compressed table's in OptimisedTrajectory::compressed
};

/// Runs the candidates (stage 4) on the knots, repairing collisions by knot insertion for
/// up to 8 rounds. The result may be uncertified when nothing is feasible: the
/// verification stage says why.
OptimisedTrajectory optimiseTrajectory(const Mission& mission, KnotPlan knots, const MissionWorld& world,
                                       const ProgressFn& progress, TableFlights tables = TableFlights::kShared);

}  // namespace cfplan::planner
