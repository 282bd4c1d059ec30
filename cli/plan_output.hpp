#pragma once
// The outputs of one certified flight, shared by `solve` and `fit`: the firmware tables
// certified again after their rounding, every format (blob sequences and manifests), the
// simulation and the report, all staged and committed together (all or none).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cli/json_util.hpp"
#include "core/mission.hpp"
#include "export/trajectory_io.hpp"
#include "planner/plan.hpp"
#include "sim/simulator.hpp"
#include "report/report.hpp"

namespace cfplan::cli {

/// The flight as the Crazyflie flies it (the first firmware table written, else the curve),
/// with Mellinger, Crazyswarm2's default, and no perturbation.
struct PlanSimulation {
  std::string table;
  sim::SimulationResult result;
};

/// The flight as the Crazyflie flies it (the first firmware table written, else the curve),
/// with Mellinger, Crazyswarm2's default, and no perturbation; `record_log` keeps the 100 Hz
/// states (the report's flown path, a fleet's flown separation).
PlanSimulation simulatePlan(const planner::Plan& plan, const Mission& mission, bool record_log);

struct PlanOutputs {
  firmware::WriteOptions write;                ///< metadata, memory and header symbol used
  std::vector<firmware::WriteResult> written;  ///< one per format, in the mission's order
  Json exported_checks = Json::array();        ///< {"format", "feasible"} per firmware table
  std::optional<std::string> report_path;
  std::optional<std::string> format_advice;    ///< fits one compressed blob but not one poly4d blob
  std::optional<PlanSimulation> simulation;
  double simulate_s = 0.0;                     ///< the simulation's time: not export, "other"
};

/// A written table's late blob starts (firmware::lateStartNote) as "FORMAT: note", what solve
/// and fit print in their summary and JSON warnings; empty when there are none.
std::string uploadWarning(const firmware::WriteResult& written);

/// What the report shows beside the flight (the route, the points a fit follows).
struct PlanReportScene {
  std::vector<std::size_t> order;        ///< waypoint indices in flight order
  std::vector<Eigen::Vector3d> route_W;  ///< polyline drawn with the flight
  std::vector<report::SceneLeg> legs;    ///< the legs' exact curves
};

/// File stem from the mission name: ASCII letters, digits, '-', '_' and '.', never a leading
/// '.', at most 100 bytes; "trajectory" when nothing is left.
std::string stemFor(const Mission& mission);
/// The extension of a format's file (".poly4d", ".compressed", ".csv", ".json", ".h").
const char* extensionOf(OutputFormat format);
/// `--formats` ("poly4d, csv,report"): the formats, and whether "report" was named.
std::vector<OutputFormat> parseFormats(const std::string& list, bool* report);
/// InputError (exit 2, before any work) when `dir` exists and is not a folder. `what` names
/// where the folder came from ("-o" or "MISSION: output.directory").
void requireOutputFolder(const std::string& dir, const std::string& what);

/// Certifies the decoded firmware tables (PlanningError naming `source` when one is not
/// certified after its rounding), then stages every format of mission.output.formats as
/// DIR/STEM.EXT, the simulation (when `simulate`) and the report (mission.output.report) and
/// commits them all. `seed` goes into the metadata. With `planner_flight`, a format that
/// cannot hold the flight is the planner's failure (PlanningError, exit 3: the mission was
/// valid); otherwise it stays InputError (exit 2: the input gave that flight).
PlanOutputs writePlanOutputs(const planner::Plan& plan, const Mission& mission, const std::string& source, const std::string& dir,
                             std::uint64_t seed, bool simulate, const PlanReportScene& scene, bool planner_flight);

}  // namespace cfplan::cli
