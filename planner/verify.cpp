#include "planner/verify.hpp"

#include <sstream>

#include "geometry/clearance.hpp"

namespace cfplan::planner {

Certificate certifyPlan(const Mission& mission, const Trajectory& trajectory, const MissionWorld& world) {
  Certificate c;
  c.report = checkFeasibility(trajectory, mission.vehicle, mission.limits, mission.flightVolume());
  if (world.world) {
    c.report.checks.push_back(geometry::certifyClearance(trajectory, *world.world, mission.requiredClearance_m()));
    if (auto m = geometry::minimumClearance(trajectory, *world.world)) {
      c.min_clearance_m = m->distance_m - mission.vehicle.radius_m;
      c.min_clearance_time_s = m->time_s;
      c.min_clearance_obstacle = world.world->id(m->obstacle);
    }
  }
  return c;
}

std::string failedChecks(const FeasibilityReport& r) {
  std::ostringstream s;
  const char* sep = "";
  for (const auto& c : r.checks) {
    if (c.ok()) continue;
    s << sep << c.name << " " << verdictName(c.verdict) << " (" << (c.verdict == Verdict::kViolated ? c.attained : c.peak)
      << " " << c.unit << " against " << c.limit << " " << c.unit << " at t = " << c.time_s << " s)";
    sep = "; ";
  }
  return s.str();
}

}  // namespace cfplan::planner
