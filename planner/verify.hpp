#pragma once
// Stage 6: the certificate of the whole curve, with refined peaks and clearance.
#include <string>

#include "core/mission.hpp"
#include "planner/plan.hpp"

namespace cfplan::planner {

/// Certifies every limit, the flight volume and (with a world) the clearance.
Certificate certifyPlan(const Mission& mission, const Trajectory& trajectory, const MissionWorld& world);

/// The failed checks of a report, one clause each ("velocity violated (1.6 m/s against …)").
std::string failedChecks(const FeasibilityReport& report);

}  // namespace cfplan::planner
