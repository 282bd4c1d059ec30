#pragma once
// From cfplan's models to the report library's picture inputs: a mission's scene (meshes
// read and placed), and one drawn item per trajectory with its checks and clearance.
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/feasibility.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/json_trajectory.hpp"
#include "geometry/world.hpp"
#include "planner/plan.hpp"
#include "report/report.hpp"

namespace cfplan::cli {

/// The mission around the trajectories; `order` (indices into the waypoints) and `route`
/// when a plan gives them.
report::Scene sceneOf(const Mission& mission, const std::vector<std::size_t>& order = {},
                      const std::vector<Eigen::Vector3d>& route_W = {});

/// The exact curves of a plan's legs, sampled where they are flown (reversed or not).
std::vector<report::SceneLeg> sceneLegs(const Mission& mission, const std::vector<planner::PlannedLeg>& legs);

/// One drawn trajectory: its cfplan JSON object, its checks, the clearance profile and the
/// nearest point when `world` has obstacles, and the hand-over times of a blob sequence.
report::Item reportItem(const std::string& label, const std::string& status, const Trajectory& trajectory,
                        const FeasibilityReport& report, const firmware::TrajectoryMetadata& metadata, const Vehicle& vehicle,
                        const geometry::CollisionWorld* world, double clearance_m, std::vector<double> blob_starts_s = {});

/// Writes the HTML report, or the static SVG picture when `path` ends in .svg, atomically.
void writeReport(const std::string& path, const report::ReportInput& input);
/// The same, staged with the other outputs that appear together with it.
void stageReport(StagedFiles& staged, const std::string& path, const report::ReportInput& input);

}  // namespace cfplan::cli
