#include "cli/plan_output.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/app.hpp"
#include "cli/report_builder.hpp"
#include "cli/simulation_run.hpp"
#include "core/error.hpp"
#include "export/info.hpp"
#include "planner/firmware_tables.hpp"

namespace cfplan::cli {

using planner::asFlown;
using planner::Plan;

PlanSimulation simulatePlan(const Plan& plan, const Mission& mission, bool record_log) {
  PlanSimulation s{"trajectory", {}};
  Trajectory flown = plan.trajectory();
  for (OutputFormat f : mission.output.formats) {
    if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
    flown = asFlown(plan.trajectoryFor(f), f, mission);
    s.table = formatName(f);
    break;
  }
  sim::SimulationConfig config;
  config.record_log = record_log;
  std::shared_ptr<const geometry::CollisionWorld> world;
  if (!mission.obstacles.empty()) world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(mission));
  applyMission(config, mission, world, mission.vehicle.radius_m);
  Vehicle v = mission.vehicle;
  v.heading = HeadingConvention::kFirmware;  // what the controllers fly
  s.result = sim::simulate(flown, v, config);
  return s;
}

const char* extensionOf(OutputFormat f) {
  switch (f) {
    case OutputFormat::kPoly4d: return ".poly4d";
    case OutputFormat::kCompressed: return ".compressed";
    case OutputFormat::kCsv: return ".csv";
    case OutputFormat::kJson: return ".json";
    case OutputFormat::kHeader: return ".h";
  }
  return "";
}

// (Name '../../x' gave the hidden '.._.._x'; at most 100 bytes so that
// NAME-<k>.compressed.manifest.json stays far below the 255-byte file name limit.)
std::string stemFor(const Mission& m) {
  constexpr std::size_t kMaxStem = 100;
  std::string s;
  for (char c : m.name) {
    const auto u = static_cast<unsigned char>(c);
    s += (u < 0x80 && (std::isalnum(u) || c == '-' || c == '_' || c == '.')) ? c : '_';
  }
  if (s.size() > kMaxStem) s.resize(kMaxStem);
  if (!s.empty() && s[0] == '.') s[0] = '_';
  return s.empty() ? "trajectory" : s;
}

std::vector<OutputFormat> parseFormats(const std::string& list, bool* report) {
  std::vector<OutputFormat> out;
  std::stringstream ss(list);
  std::string item;
  *report = false;
  while (std::getline(ss, item, ',')) {
    // 'poly4d, csv' as a shell user types it: spaces around the names do not matter.
    const auto first = item.find_first_not_of(" \t"), last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? std::string() : item.substr(first, last - first + 1);
    if (item == "report") {
      *report = true;
      continue;
    }
    auto f = parseOutputFormat(item);
    if (!f) throw InputError("--formats: unknown format '" + item + "', expected poly4d, compressed, csv, json, header or report");
    if (std::find(out.begin(), out.end(), *f) == out.end()) out.push_back(*f);
  }
  if (out.empty() && !*report) throw InputError("--formats: expected at least one format");
  return out;
}

void requireOutputFolder(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw InputError(what + " " + dir + ": exists and is not a folder; the outputs are several files in a folder");
  }
}

std::string uploadWarning(const firmware::WriteResult& written) {
  return written.upload_note.empty() ? std::string() : std::string(formatName(written.files.front().format)) + ": " + written.upload_note;
}

PlanOutputs writePlanOutputs(const Plan& plan, const Mission& mission, const std::string& source, const std::string& dir, std::uint64_t seed,
                             bool simulate, const PlanReportScene& scene, bool planner_flight) {
  // A planned flight the formats cannot hold (longer than the firmware's clock, no rest to
  // cut its blobs at) is the planner's failure, not invalid input.
  auto exporting = [planner_flight](auto&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const InputError& e) {
      if (!planner_flight) throw;
      throw PlanningError(std::string(e.what()) + " (the planned flight cannot be exported as it is)");
    }
  };
  PlanOutputs o;
  firmware::WriteOptions& w = o.write;
  w.metadata.mission_name = mission.name;
  w.metadata.vehicle_preset = mission.vehicle.preset;
  w.metadata.vehicle = mission.vehicle;
  w.metadata.limits = mission.limits;
  w.metadata.seed = seed;
  w.memory.memory_bytes = mission.output.memory_bytes;
  w.memory.source = source;  // a refused split names the input
  w.memory.firmware = mission.output.firmware;
  w.header_symbol = "cfplan_" + stemFor(mission);
  for (char& c : w.header_symbol) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const std::string stem = stemFor(mission);
  // What the Crazyflie flies is the firmware table, not the double-precision trajectory:
  // decode each firmware format as the firmware would and certify that too.
  for (OutputFormat f : mission.output.formats) {
    if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
    // (Clearance is a property of the path, which the rounding moves by the certified
    // quantisation bound at most; the dynamic limits are re-certified here.)
    const std::string path = (std::filesystem::path(dir) / (stem + extensionOf(f))).string();
    const FeasibilityReport r = checkFeasibility(exporting([&] { return withFileContext(source, path, [&] { return asFlown(plan.trajectoryFor(f), f, mission); }); }),
                                                 mission.vehicle, mission.limits, mission.flightVolume());
    o.exported_checks.push_back({{"format", formatName(f)}, {"feasible", r.feasible()}});
    if (!r.feasible()) {
      const std::string failed = r.failedNames();
      // A fit's pieces are the user's timing: there is no planner margin to raise.
      const std::string remedy = planner_flight ? "raise solver.trajectory.limit_margin"
                                                : "leave " + std::string(formatName(f)) + " out of --formats, or fit with a larger --tolerance or --retime";
      throw PlanningError(source + ": the " + formatName(f) + " table is not certified after the format's rounding (" + failed + "); " + remedy);
    }
  }
  // All outputs or none: every file (formats, blobs, manifests, the report) is staged
  // beside its target first and renamed only when all are staged; a failure on any
  // leaves the previous run's outputs as they were.
  StagedFiles staged;
  for (OutputFormat f : mission.output.formats) {
    const std::string path = (std::filesystem::path(dir) / (stem + extensionOf(f))).string();
    o.written.push_back(
        exporting([&] { return withFileContext(source, path, [&] { return firmware::stageTrajectoryFile(staged, path, plan.trajectoryFor(f), f, w); }); }));
  }
  if (simulate) {
    const auto t_sim = std::chrono::steady_clock::now();
    o.simulation = simulatePlan(plan, mission, mission.output.report);  // the report draws the flown path
    o.simulate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sim).count();
  }
  // The pictures: the scene, the route and the profiles against the certified peaks (and
  // the simulated flight against the plan).
  if (mission.output.report) {
    // NAME.report.html (was report.html, which the next mission solved into the folder overwrote).
    o.report_path = (std::filesystem::path(dir) / (stem + ".report.html")).string();
    report::ReportInput in;
    in.title = "cfplan: " + mission.name;
    in.vehicle = mission.vehicle;
    in.limits = mission.limits;
    in.scene = sceneOf(mission, scene.order, scene.route_W);
    if (!scene.legs.empty()) in.scene.legs = scene.legs;  // with their certified bounds
    std::optional<geometry::CollisionWorld> world;
    if (!mission.obstacles.empty()) world = geometry::CollisionWorld::fromMission(mission);
    std::vector<double> blob_starts;
    for (const firmware::WriteResult& r : o.written) {
      if (r.blobs > 1 && blob_starts.empty()) {
        for (const auto& b : r.blob_starts_s) blob_starts.push_back(b);
      }
    }
    in.items.push_back(reportItem(mission.name, "feasible", plan.trajectory(), plan.certificate.report, w.metadata, mission.vehicle,
                                  world ? &*world : nullptr, mission.clearance_m, blob_starts));
    if (o.simulation) {
      report::SimulationTrace t;
      t.controller = "mellinger";
      t.status = sim::flightStatusName(o.simulation->result.status);
      t.max_position_error_m = o.simulation->result.max_position_error_m;
      t.rms_position_error_m = o.simulation->result.rms_position_error_m;
      for (const sim::LogSample& l : o.simulation->result.log) {
        t.t_s.push_back(l.t_s);
        t.flown_W.push_back(l.state.p_W);
        t.position_error_m.push_back((l.state.p_W - l.reference_W).norm());
      }
      in.simulation = std::move(t);
    }
    withFileContext(source, *o.report_path, [&] { stageReport(staged, *o.report_path, in); });
  }
  try {
    staged.commit();
  } catch (const Error& e) {
    throw Error(e.code(), source + ": " + e.what());  // the message names the output
  }
  // Says so when the flight fits one compressed blob but not one poly4d blob.
  o.format_advice = firmware::computeInfo(plan.trajectory(), w.memory).format_advice;
  return o;
}

}  // namespace cfplan::cli
