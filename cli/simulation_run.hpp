#pragma once
// What `cfplan simulate` and `solve --simulate` share: a mission's floor and obstacles as
// the simulator sees them, the figures as JSON and text, and the 100 Hz log as CSV.
#include <memory>
#include <string>

#include "cli/json_util.hpp"
#include "core/mission.hpp"
#include "geometry/world.hpp"
#include "sim/simulator.hpp"

namespace cfplan::cli {

/// The floor (the workspace's bottom, else z = 0) and, with obstacles, a clearance probe
/// (the vehicle's sphere to the nearest obstacle) that keeps `world` alive.
void applyMission(sim::SimulationConfig& config, const Mission& mission, std::shared_ptr<const geometry::CollisionWorld> world,
                  double vehicle_radius_m);

/// The figures of one flight under the names of `simulate --json` (files[] entries).
Json simulationFigures(const sim::SimulationResult& r);

/// The log as CSV: one row per 100 Hz sample (time, state, setpoint, reference, motors).
std::string simulationLogCsv(const sim::SimulationResult& r);

/// "max 0.02 m at t = 5.1 s, rms 0.014 m, ..." for the text summaries.
std::string simulationSummaryLine(const sim::SimulationResult& r, double tolerance_m);

}  // namespace cfplan::cli
