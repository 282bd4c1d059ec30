#pragma once
// The planning pipeline behind `cfplan solve`: the stages of planner/ in order. Printing
// and files stay with the caller.
#include "core/mission.hpp"
#include "planner/plan.hpp"

namespace cfplan::planner {

/// World and routes, order, knots, optimised trajectory, certificate. Throws InputError
/// (exit 2) for mission points in obstacles and PlanningError (exit 3) when no certified
/// feasible trajectory is found within the budget, naming the limits that failed.
Plan planMission(const Mission& mission, const PlanOptions& options);

/// The same flight `scale` (> 1) times slower, certified again: the same path, every
/// speed divided by `scale` (what solve --simulate does when the flown path comes too close).
/// The compressed table's own flight is slowed alike, and dropped when that does not certify.
Plan slowedPlan(const Plan& plan, const Mission& mission, double scale);

}  // namespace cfplan::planner
