// `cfplan solve MISSION`: order + optimise + verify + export.
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/check_text.hpp"
#include "cli/fleet.hpp"
#include "cli/flight_target.hpp"
#include "cli/json_util.hpp"
#include "cli/mission_reader.hpp"
#include "cli/plan_output.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/legs.hpp"
#include "planner/pipeline.hpp"
#include "cli/report_builder.hpp"
#include "cli/simulation_run.hpp"
#include "cli/text.hpp"
#include "cli/flight_advice.hpp"
#include "core/error.hpp"
#include "export/info.hpp"
#include "export/fleet_manifest.hpp"
#include "export/trajectory_io.hpp"
#include "fleet/separation.hpp"
#include "planner/allocate.hpp"

namespace cfplan::cli {
namespace {

using planner::asFlown;
using planner::Plan;

struct SolveOptions {
  std::string mission;
  std::optional<std::uint64_t> seed;
  std::string output_dir;
  std::string formats;  // comma-separated, overrides output.formats
  bool no_report = false;
  bool simulate = false;  // or output.simulate: fly the result in the simulator too
};

// A planned flight the formats cannot hold (longer than the firmware's clock, no rest to cut
// its blobs at) is the planner's failure, exit 3, not invalid input: the mission was valid.
template <typename F>
auto asPlanningFailure(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw PlanningError(std::string(e.what()) + " (the planned flight cannot be exported as it is)");
  }
}

// The planner's flight must be one the firmware's float32 clock and every reader accept.
void refuseUnexportableDuration(const Mission& mission, const Trajectory& flight) {
  if (flight.duration_s() <= kMaxFlightDuration_s) return;
  throw PlanningError(mission.file + ": the planned flight lasts " + fmt(flight.duration_s(), 6) + " s (" + fmt(flight.duration_s() / 3600.0, 3) +
                      " h) at the mission's limits, more than the " + fmt(kMaxFlightDuration_s / 3600.0, 3) +
                      " h any firmware table can hold; raise limits.velocity / limits.acceleration or bring the waypoints closer");
}

// What the stages do not cover (reading the mission, the simulation): order + trajectory +
// verify + export + other = total (routes are part of order).
double otherTime_s(const planner::StageTimes& t) {
  return std::max(0.0, t.total_s - (t.order_s + t.trajectory_s + t.verify_s + t.export_s));
}

// The compressed table's own flight (issue 21, one flight per format), or null.
Json compressedFlightJson(const Plan& plan) {
  if (!plan.compressed_flight) return nullptr;
  const auto& c = plan.compressed_flight->optimised;
  return {{"duration_s", c.trajectory.duration_s()},
          {"pieces", c.trajectory.size()},
          {"handover_stops", c.knots.handover_stops},
          {"feasible", plan.compressed_flight->certificate.report.feasible()},
          {"time_scale", c.time_scale}};
}

// A fleet: the waypoints split among the drones (min-max allocation), each drone's flight
// planned and certified as one mission's, then the separation of every pair certified;
// conflicts are resolved by start delays (a drone waits on its pad), else exit 3 naming the
// pair, the time and the place. Outputs: NAME.DRONE.FORMAT per drone, NAME.fleet.json and
// NAME.report.html, all or none.
struct DroneFlight {
  std::string id;
  std::vector<std::size_t> order;  // indices into the fleet mission's waypoints
  Mission mission;                 // the drone's own mission
  std::optional<Plan> plan;        // none: no waypoint, the drone stays on its pad
  Trajectory flown;                // what the separation is certified on (the first firmware table)
  double start_delay_s = 0.0;
};

// The smallest start delay (steps of 0.25 s, up to the other's end plus a second) that
// separates drone `later` from drone `other`, or none.
std::optional<double> delayThatSeparates(const std::vector<fleet::FleetMember>& members, std::size_t later, std::size_t other,
                                         const fleet::SeparationModel& model) {
  const double end = members[other].start_delay_s + members[other].trajectory.duration_s();
  for (double d = members[later].start_delay_s + 0.25; d <= end + 1.0; d += 0.25) {
    std::vector<fleet::FleetMember> pair = {members[later], members[other]};
    pair[0].start_delay_s = d;
    if (fleet::certifySeparation(pair, model).verdict == Verdict::kSatisfied) return d;
  }
  return std::nullopt;
}

int runFleetSolve(Mission mission, const SolveOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  // Legs are allocated as nodes (planner/legs.hpp): the allocation, the ids and the summary
  // see each as a point with its flight time; each drone then flies its share of waypoints
  // and legs in the allocation's order.
  const Mission given = mission;
  if (!given.legs.empty()) mission = planner::orderingMission(given);
  const FleetSpec& spec = *mission.fleet;
  for (const PadConflict& c : padConflicts(spec)) {
    throw InputError(o.mission + ": fleet: " + c.describe(spec) + "; move the pads apart (or shrink fleet.separation)");
  }
  if (!o.formats.empty()) mission.output.formats = parseFormats(o.formats, &mission.output.report);
  if (o.no_report) mission.output.report = false;
  const bool simulate = o.simulate || mission.output.simulate;
  const std::string dir = o.output_dir.empty() ? mission.output.directory : o.output_dir;
  {
    std::error_code ec;
    if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
      throw InputError((o.output_dir.empty() ? o.mission + ": output.directory " : std::string("-o ")) + dir +
                       ": exists and is not a folder; solve writes several files into a folder");
    }
  }
  const std::uint64_t seed = o.seed.value_or(mission.solver.seed);
  const bool progress = progressAllowed(g);
  auto say = [&](const std::string& s) {
    if (progress) err << "\r\033[K" << s << "..." << std::flush;
  };
  say("allocating the waypoints");
  const planner::MissionWorld world = planner::prepareFleetWorld(mission, seed);
  planner::AllocateOptions alloc_options;
  alloc_options.seed = o.seed;
  const planner::Allocation allocation = planner::allocateWaypoints(mission, world, alloc_options);

  std::vector<DroneFlight> drones;
  planner::PlanOptions plan_options;
  plan_options.seed = o.seed;
  for (std::size_t k = 0; k < spec.drones.size(); ++k) {
    DroneFlight d;
    d.id = spec.drones[k].id;
    d.order = allocation.drones[k].order;
    planner::PlanOptions drone_options = plan_options;
    drone_options.one_flight_for_all_formats = true;  // the separation below is certified on one flight per drone
    if (given.legs.empty()) {
      d.mission = planner::droneMission(mission, allocation, k);
    } else {
      planner::DroneLegMission share = planner::droneLegMission(given, allocation, k);
      d.mission = std::move(share.mission);
      if (!d.mission.legs.empty()) drone_options.order = std::move(share.order);
    }
    if (!d.order.empty()) {
      say("planning " + d.id);
      try {
        d.plan = planner::planMission(d.mission, drone_options);
        refuseUnexportableDuration(d.mission, d.plan->trajectory());
      } catch (const Error& e) {
        throw Error(e.code(), d.id + ": " + e.what());
      }
      d.flown = d.plan->trajectory();
      for (OutputFormat f : mission.output.formats) {
        if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
        d.flown = asFlown(d.plan->trajectoryFor(f), f, d.mission);
        break;
      }
    } else {
      Segment hold;  // on its pad for the whole flight
      hold.duration_s = 1.0;
      for (int a = 0; a < 3; ++a) hold.axes[static_cast<std::size_t>(a)] = Polynomial::constant(spec.drones[k].start.position_W[a]);
      d.flown = Trajectory({hold});
    }
    drones.push_back(std::move(d));
  }
  if (progress) err << "\r\033[K" << std::flush;

  // Separation: certify, and delay the start of the drone in a conflict whose delay costs
  // least, until every pair is separated.
  fleet::SeparationModel model;
  model.radii_m = spec.radii_m;
  model.margin_m = spec.margin_m;
  std::vector<fleet::FleetMember> members;
  for (const DroneFlight& d : drones) members.push_back({d.id, d.flown, 0.0});
  fleet::SeparationCertificate cert = fleet::certifySeparation(members, model);
  for (std::size_t round = 0; cert.verdict != Verdict::kSatisfied && round < 4 * drones.size() * drones.size(); ++round) {
    const std::size_t a = cert.closest.first, b = cert.closest.second;
    // The delay that ends the later of the two flights soonest (a drone without a flight
    // cannot wait: it is on its pad throughout).
    constexpr double kNone = std::numeric_limits<double>::infinity();
    const double da = drones[a].plan ? delayThatSeparates(members, a, b, model).value_or(kNone) : kNone;
    const double db = drones[b].plan ? delayThatSeparates(members, b, a, model).value_or(kNone) : kNone;
    if (da == kNone && db == kNone) break;
    if (da + members[a].trajectory.duration_s() <= db + members[b].trajectory.duration_s()) members[a].start_delay_s = da;
    else members[b].start_delay_s = db;
    cert = fleet::certifySeparation(members, model);
  }
  if (cert.verdict != Verdict::kSatisfied) {
    const fleet::PairSeparation& c = cert.closest;
    const Eigen::Vector3d p = fleet::positionAt(members[c.first], c.time_s);
    std::ostringstream m;
    m << o.mission << ": fleet: drones '" << drones[c.first].id << "' and '" << drones[c.second].id << "' come " << fmt(c.euclidean_m)
      << " m close (scaled distance " << fmt(c.attained) << " < 2) at t = " << fmt(c.time_s) << " s near (" << fmt(p.x()) << ", " << fmt(p.y())
      << ", " << fmt(p.z()) << "), and no start delay separates them (a pad in the other's path?)";
    throw PlanningError(m.str());
  }
  for (std::size_t k = 0; k < drones.size(); ++k) drones[k].start_delay_s = members[k].start_delay_s;

  // Outputs, all or none.
  StagedFiles staged;
  const std::string stem = stemFor(mission);
  firmware::FleetManifest manifest;
  manifest.name = mission.name;
  manifest.separation_radii_m = model.radii_m;
  manifest.separation_margin_m = model.margin_m;
  Json drone_json = Json::array();
  std::vector<std::string> written_paths;
  report::ReportInput in;
  in.title = "cfplan: " + mission.name + " (" + std::to_string(drones.size()) + " drones)";
  in.vehicle = mission.vehicle;
  in.limits = mission.limits;
  std::vector<std::size_t> all_order;
  for (const DroneFlight& d : drones) all_order.insert(all_order.end(), d.order.begin(), d.order.end());
  in.scene = sceneOf(mission, all_order);
  if (!given.legs.empty()) in.scene.legs = sceneOf(given).legs;  // the exact curves
  std::optional<geometry::CollisionWorld> collision;
  if (!mission.obstacles.empty()) collision = geometry::CollisionWorld::fromMission(mission);
  std::vector<fleet::SampledFlight> flown_flights;  // with --simulate
  std::vector<std::optional<PlanSimulation>> simulations(drones.size());
  for (std::size_t k = 0; k < drones.size(); ++k) {
    const DroneFlight& d = drones[k];
    Json order = Json::array();
    for (std::size_t i : d.order) order.push_back(mission.waypoints[i].id);
    Json e = {{"id", d.id}, {"order", order}, {"start_delay_s", d.start_delay_s}};
    if (!d.plan) {
      e["duration_s"] = 0.0;
      e["outputs"] = Json::array();
      e["note"] = "no waypoint: stays on its pad";
      drone_json.push_back(e);
      const Eigen::Vector3d pad = spec.drones[k].start.position_W;
      if (simulate) flown_flights.push_back({d.id, 0.0, {0.0, kMaxFlightDuration_s}, {pad, pad}});
      continue;
    }
    firmware::FleetDrone fd;
    fd.id = d.id;
    fd.start_delay_s = d.start_delay_s;
    const int group = spec.drones[k].group;
    fd.group_mask = static_cast<std::uint8_t>(group > 0 ? 1u << (group - 1) : 0u);
    firmware::WriteOptions w;
    w.metadata.mission_name = d.mission.name;
    w.metadata.vehicle_preset = d.mission.vehicle.preset;
    w.metadata.vehicle = d.mission.vehicle;
    w.metadata.limits = d.mission.limits;
    w.metadata.seed = seed;
    w.memory.memory_bytes = mission.output.memory_bytes;
    w.memory.source = o.mission;
    w.memory.firmware = mission.output.firmware;
    w.header_symbol = "cfplan_" + stem + "_" + d.id;
    for (char& c : w.header_symbol) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    Json outputs = Json::array();
    Mission named = d.mission;
    named.name = d.id;
    const std::string drone_stem = stem + "." + stemFor(named);
    for (OutputFormat f : mission.output.formats) {
      const std::string path = (std::filesystem::path(dir) / (drone_stem + extensionOf(f))).string();
      const firmware::WriteResult r =
          asPlanningFailure([&] { return withFileContext(o.mission, path, [&] { return firmware::stageTrajectoryFile(staged, path, d.plan->trajectoryFor(f), f, w); }); });
      for (const auto& file : r.files) outputs.push_back({{"format", formatName(f)}, {"path", file.path}, {"bytes", file.bytes}});
      if (!r.upload_note.empty()) {
        // A late start shifts this drone's flight against the others' certified timeline.
        const std::string note = d.id + " (" + formatName(f) + "): " + r.upload_note;
        err << warningText(note);
        e["warnings"].push_back(note);
      }
      if (f != OutputFormat::kHeader) {
        const std::string named_file = r.manifest_path ? *r.manifest_path : r.files.front().path;
        fd.files[formatName(f)] = std::filesystem::path(named_file).filename().string();
      }
    }
    if (!fd.files.empty()) {
      for (const std::string& f : firmware::fleetFlyPreference()) {
        if (fd.files.count(f)) {
          fd.fly = f;
          break;
        }
      }
      manifest.drones.push_back(fd);
    }
    e["duration_s"] = d.plan->trajectory().duration_s();
    e["pieces"] = d.plan->trajectory().size();
    e["length_m"] = d.plan->ordering.length_m;
    e["feasible"] = d.plan->certificate.report.feasible();
    Json checks = Json::array();
    for (const auto& c : d.plan->certificate.report.checks) checks.push_back(toJson(c));
    e["checks"] = checks;
    e["min_clearance_m"] = d.plan->certificate.min_clearance_m ? Json(*d.plan->certificate.min_clearance_m) : Json(nullptr);
    e["outputs"] = outputs;
    if (simulate) {
      // Each drone flown as its table says, at its delay: the fleet's flown separation below.
      say("simulating " + d.id);
      PlanSimulation s = simulatePlan(*d.plan, d.mission, true);
      Json figures = simulationFigures(s.result);
      figures["controller"] = "mellinger";
      figures["table"] = s.table;
      e["simulation"] = figures;
      fleet::SampledFlight f{d.id, d.start_delay_s, {}, {}};
      for (const sim::LogSample& l : s.result.log) {
        f.t_s.push_back(l.t_s);
        f.position_W.push_back(l.state.p_W);
      }
      flown_flights.push_back(std::move(f));
      simulations[k] = std::move(s);
    }
    drone_json.push_back(e);
    report::Item item = reportItem(d.id, "feasible", d.plan->trajectory(), d.plan->certificate.report, w.metadata, d.mission.vehicle,
                                   collision ? &*collision : nullptr, mission.clearance_m, {});
    if (cert.has_pair && (k == cert.closest.first || k == cert.closest.second)) {
      item.markers.push_back({"closest_approach", "closest approach: " + drones[cert.closest.first].id + " / " + drones[cert.closest.second].id,
                              cert.closest.time_s - d.start_delay_s, fleet::positionAt(members[k], cert.closest.time_s)});
    }
    in.items.push_back(std::move(item));
  }
  const std::string manifest_path = (std::filesystem::path(dir) / (stem + ".fleet.json")).string();
  if (!manifest.drones.empty()) staged.stage(manifest_path, firmware::fleetManifestJson(manifest));
  std::optional<std::string> report_path;
  if (mission.output.report && !in.items.empty()) {
    report_path = (std::filesystem::path(dir) / (stem + ".report.html")).string();
    withFileContext(o.mission, *report_path, [&] { stageReport(staged, *report_path, in); });
  }
  try {
    staged.commit();
  } catch (const Error& e) {
    throw Error(e.code(), o.mission + ": " + e.what());
  }
  if (progress) err << "\r\033[K" << std::flush;
  double makespan = 0.0;
  for (const DroneFlight& d : drones) {
    if (d.plan) makespan = std::max(makespan, d.start_delay_s + d.plan->trajectory().duration_s());
  }
  // The flown separation: certified plans leave no room for tracking error between drones.
  std::optional<fleet::SampledSeparation> flown;
  if (simulate) flown = fleet::sampledSeparation(flown_flights, model);
  auto flownJson = [&]() -> Json {
    if (!flown) return nullptr;
    Json j = {{"status", flown->has_pair && !(flown->minimum >= fleet::kSeparationLimit) ? "too_close" : "separated"},
              {"limit", fleet::kSeparationLimit}};
    if (flown->has_pair) {
      j["minimum"] = flown->minimum;
      j["time_s"] = flown->time_s;
      j["pair"] = {drones[flown->first].id, drones[flown->second].id};
      j["euclidean_m"] = flown->euclidean_m;
    }
    return j;
  };
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> names;
  for (const DroneFlight& d : drones) names.push_back(d.id);
  if (g.json) {
    const Json sep = separationJson(cert, names);
    Json doc = {{"mission", mission.name},
                {"feasible", true},
                {"drones", drone_json},
                {"makespan_s", makespan},
                {"allocation", {{"makespan_estimate_s", allocation.makespan_s},
                                {"lower_bound", allocation.lower_bound},
                                {"lower_bound_name", allocation.lower_bound_name},
                                {"ratio", allocation.lower_bound > 0 ? Json(makespan / allocation.lower_bound) : Json(nullptr)}}},
                {"separation", sep["separation"]},
                {"pairs", sep["pairs"]},
                {"manifest", manifest.drones.empty() ? Json(nullptr) : Json(manifest_path)},
                {"report", report_path ? Json(*report_path) : Json(nullptr)},
                {"seed", seed},
                {"flown_separation", flownJson()},
                {"timings_s", {{"total", total_s}}}};
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  if (g.quiet) return 0;
  const Terminal& term = g.terminal;
  out << o.mission << ": " << drones.size() << " drones, every flight certified and the fleet separated\n";
  for (const DroneFlight& d : drones) {
    out << "  " << d.id << ": ";
    if (!d.plan) {
      out << "no waypoint, stays on its pad\n";
      continue;
    }
    const std::size_t legs = d.mission.legs.size(), points = d.order.size() - legs;
    out << points << (points == 1 ? " waypoint" : " waypoints") << (legs ? " and " + std::to_string(legs) + (legs == 1 ? " leg" : " legs") : std::string())
        << ", " << fmt(d.plan->trajectory().duration_s()) << " s";
    if (d.start_delay_s > 0) out << ", starts " << fmt(d.start_delay_s) << " s late";
    // Its order (the first ids of a long one: --json has them all) and its certified peaks.
    constexpr std::size_t kIdsShown = 12;
    out << "\n      order  ";
    for (std::size_t i = 0; i < d.order.size() && i < kIdsShown; ++i) out << (i ? " " : "") << mission.waypoints[d.order[i]].id;
    if (d.order.size() > kIdsShown) out << " ... (" << d.order.size() - kIdsShown << " more, see --json)";
    out << "\n      peaks  ";
    const char* sep = "";
    for (const auto& c : d.plan->certificate.report.checks) {
      if (c.name != "velocity" && c.name != "acceleration" && c.name != "tilt" && c.name != "motor_thrust_max") continue;
      out << sep << c.name << " " << fmt(c.peak) << (c.lowerBound() ? " >= " : " <= ") << fmt(c.limit) << " " << c.unit;
      sep = ", ";
    }
    if (d.plan->certificate.min_clearance_m) out << sep << "clearance " << fmt(*d.plan->certificate.min_clearance_m) << " m";
    out << "\n";
    if (const auto& flew = simulations[static_cast<std::size_t>(&d - drones.data())]) {
      std::string line = paintStatus(sim::flightStatusName(flew->result.status), term) + " (mellinger, " + flew->table +
                         "): " + simulationSummaryLine(flew->result, 0.15);
      if (!flew->result.message.empty()) line += "; " + flew->result.message;
      out << wrapText("      flown  ", line) << "\n";
    }
  }
  out << "  makespan   " << fmt(makespan) << " s";
  if (allocation.lower_bound > 0 && allocation.objective == FleetObjective::kMakespan) {
    out << " (" << fmt(makespan / allocation.lower_bound, 3) << " x the lower bound " << fmt(allocation.lower_bound) << " s, "
        << allocation.lower_bound_name << ")";
  }
  out << "\n";
  printSeparation(out, cert, names);
  if (flown && flown->has_pair) {
    const bool close = !(flown->minimum >= fleet::kSeparationLimit);
    out << wrapText("  flown      ", paintStatus(close ? "too_close" : "separated", term) + ": closest " + drones[flown->first].id + " / " +
                                           drones[flown->second].id + " at t = " + fmt(flown->time_s) + " s, scaled " + fmt(flown->minimum, 5) +
                                           " (planned minimum " + fmt(cert.closest.attained, 5) + "), " + fmt(flown->euclidean_m) +
                                           " m apart, as simulated at 100 Hz")
        << "\n";
  }
  if (!manifest.drones.empty()) out << "  manifest   " << manifest_path << "\n";
  if (report_path) out << "  report     " << *report_path << "\n";
  out << "  time       " << fmt(total_s, 3) << " s\n";
  return 0;
}

// The certificate is about the planned curve; a flown drone lags it (rotor drag: 2 to 5 cm
// on the bundled missions), so with 5 cm of clearance it can touch what the plan clears.
// Where the simulated flight does not track, or comes nearer an obstacle than the
// clearance, the whole flight is slowed and certified again, up to kFlownRounds times.
constexpr double kFlownSlowdown = 1.3;
constexpr int kFlownRounds = 3;
void keepFlownClearance(Plan& plan, const Mission& mission) {
  for (int round = 0; round < kFlownRounds; ++round) {
    const PlanSimulation s = simulatePlan(plan, mission, false);
    const bool close = s.result.min_clearance_m && *s.result.min_clearance_m < mission.clearance_m;
    if (s.result.status == sim::FlightStatus::kTracked && !close) return;
    std::ostringstream w;
    w << std::setprecision(4) << mission.file << ": the simulated flight (mellinger, " << s.table << ") ";
    if (s.result.status != sim::FlightStatus::kTracked) w << "was " << sim::flightStatusName(s.result.status) << " (" << s.result.message << ")";
    else w << "came " << *s.result.min_clearance_m << " m from an obstacle, nearer than the clearance of " << mission.clearance_m << " m";
    w << ": flown " << kFlownSlowdown << " times slower and certified again";
    plan = planner::slowedPlan(plan, mission, kFlownSlowdown);
    plan.warnings.push_back(w.str());
  }
}

int runSolve(const SolveOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  // The mission's warnings (a yaw in degrees, a mesh in millimetres) are said here too, not
  // only by validate: solve is often the first command run on a new mission.
  MissionReadResult read = readMission(o.mission);
  if (!read.mission) throw InputError(read.diagnostics.format());
  if (!g.json && !g.quiet) {
    for (const Diagnostic& d : read.diagnostics.items()) err << d.format() << "\n";
  }
  Mission mission = std::move(*read.mission);
  if (mission.fleet) return runFleetSolve(std::move(mission), o, g, out, err);
  if (!o.formats.empty()) mission.output.formats = parseFormats(o.formats, &mission.output.report);
  if (o.no_report) mission.output.report = false;
  refuseUnflyableMission(mission);  // before minutes of planning
  const std::string dir = o.output_dir.empty() ? mission.output.directory : o.output_dir;
  // Refused before planning (exit 2, like any unusable argument): an existing file where the
  // output folder should be would only fail at the end, after minutes of solving.
  requireOutputFolder(dir, o.output_dir.empty() ? o.mission + ": output.directory" : std::string("-o"));

  planner::PlanOptions plan_options;
  plan_options.seed = o.seed;
  const bool progress = progressAllowed(g);
  if (progress) plan_options.progress = [&err](const std::string& s) { err << "\r\033[K" << s << "..." << std::flush; };
  Plan plan = planner::planMission(mission, plan_options);
  if (progress) err << "\r\033[K" << std::flush;
  refuseUnexportableDuration(mission, plan.trajectory());
  if (o.simulate || mission.output.simulate) keepFlownClearance(plan, mission);
  if (!g.json && !g.quiet) {
    for (const auto& warning : plan.warnings) err << warningText(warning);
  }

  const auto t_export = std::chrono::steady_clock::now();
  const PlanOutputs outputs_written =
      writePlanOutputs(plan, mission, o.mission, dir, o.seed.value_or(mission.solver.seed), o.simulate || mission.output.simulate,
                       {plan.ordering.order, plan.routeW(), sceneLegs(mission, plan.legs)}, /*planner_flight=*/true);
  const std::vector<firmware::WriteResult>& written = outputs_written.written;
  const Json& exported_checks = outputs_written.exported_checks;
  const std::optional<std::string>& report_path = outputs_written.report_path;
  const std::optional<std::string>& advice = outputs_written.format_advice;
  const std::optional<PlanSimulation>& simulation = outputs_written.simulation;
  plan.times.export_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_export).count() - outputs_written.simulate_s;

  plan.times.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (g.json) {
    Json order = Json::array();
    for (std::size_t node : plan.ordering.order) order.push_back(planner::nodeId(mission, node));
    Json legs = Json::array();
    for (const planner::PlannedLeg& l : plan.legs) {
      const Leg& leg = mission.legs[l.leg];
      legs.push_back({{"id", leg.id},
                      {"kind", legKindName(leg.shape)},
                      {"reversed", l.reversed},
                      {"start_time_s", l.start_time_s},
                      {"duration_s", l.trajectory.duration_s()},
                      {"pieces", l.trajectory.size()},
                      {"parts", l.parts},
                      {"time_scale", l.time_scale},
                      {"ramp_s", l.ramp_s * l.time_scale},
                      {"length_m", l.length_m},
                      {"deviation_bound_m", l.deviation_bound_m},
                      {"yaw_deviation_bound_rad", l.yaw_deviation_bound_rad}});
    }
    Json checks = Json::array();
    for (const auto& c : plan.certificate.report.checks) checks.push_back(toJson(c));
    std::vector<std::string> warnings = plan.warnings;  // and each table's late blob starts
    Json outputs = Json::array();
    for (std::size_t k = 0; k < written.size(); ++k) {
      for (const auto& f : written[k].files) {
        // Which flight the file holds, and the firmware it needs (null: any release).
        outputs.push_back({{"format", formatName(f.format)},
                           {"path", f.path},
                           {"bytes", f.bytes},
                           {"duration_s", plan.trajectoryFor(f.format).duration_s()},
                           {"requires_firmware", written[k].requires_firmware ? Json(written[k].requires_firmware->text()) : Json(nullptr)}});
      }
      if (written[k].manifest_path) {
        outputs.push_back({{"format", "manifest"}, {"path", *written[k].manifest_path}, {"bytes", std::filesystem::file_size(*written[k].manifest_path)}});
      }
      if (const std::string w = uploadWarning(written[k]); !w.empty()) warnings.push_back(w);
    }
    if (report_path) outputs.push_back({{"format", "report"}, {"path", *report_path}, {"bytes", std::filesystem::file_size(*report_path)}});
    Json doc = {{"mission", mission.name},
                {"order", order},
                {"legs", legs},
                {"length_m", plan.ordering.length_m},
                {"duration_s", plan.trajectory().duration_s()},
                {"pieces", plan.trajectory().size()},
                {"feasible", plan.certificate.report.feasible()},
                {"checks", checks},
                {"min_clearance_m", plan.certificate.min_clearance_m ? Json(*plan.certificate.min_clearance_m) : Json(nullptr)},
                {"min_clearance", plan.certificate.min_clearance_m ? Json{{"time_s", plan.certificate.min_clearance_time_s}, {"obstacle", plan.certificate.min_clearance_obstacle}}
                                                       : Json(nullptr)},
                {"firmware_target", mission.output.firmware.text()},
                {"compressed_flight", compressedFlightJson(plan)},
                {"knots", plan.optimised.knots.knots.size()},
                {"handover_stops", plan.optimised.knots.handover_stops},
                {"repair_rounds", plan.optimised.repair_rounds},
                {"warnings", warnings},
                {"timings_s",
                 {{"routes", plan.times.routes_s},
                  {"order", plan.times.order_s},
                  {"trajectory", plan.times.trajectory_s},
                  {"verify", plan.times.verify_s},
                  {"export", plan.times.export_s},
                  {"other", otherTime_s(plan.times)},
                  {"total", plan.times.total_s}}},
                {"outputs", outputs},
                {"exported_checks", exported_checks},
                {"format_advice", advice ? Json(*advice) : Json(nullptr)},
                {"seed", o.seed.value_or(mission.solver.seed)},
                {"optimiser", plan.optimised.optimiser},
                {"time_scale", plan.optimised.time_scale},
                {"controller_mass_advice", controllerMassJson(mission.vehicle)}};
    if (simulation) {
      Json sim_json = simulationFigures(simulation->result);
      sim_json["controller"] = "mellinger";
      sim_json["table"] = simulation->table;
      doc["simulation"] = sim_json;
    }
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  if (g.quiet) return 0;
  const Terminal& term = g.terminal;
  out << o.mission << ": " << paintStatus("feasible", term) << ", certified over the whole trajectory\n";
  std::vector<std::string> ids;
  for (std::size_t node : plan.ordering.order) ids.push_back(planner::nodeId(mission, node));
  out << listLines("  order      ", ids, term, "ids");
  for (const planner::PlannedLeg& l : plan.legs) {
    const Leg& leg = mission.legs[l.leg];
    std::ostringstream s;
    s << leg.id << " (" << legKindName(leg.shape) << (l.reversed ? ", reversed" : "") << "): " << l.trajectory.size() << " pieces, "
      << fmt(l.trajectory.duration_s()) << " s from t = " << fmt(l.start_time_s) << " s, within " << fmt(l.deviation_bound_m * 1000)
      << " mm of the exact curve (certified)"
      << (l.parts > 1 ? ", in " + std::to_string(l.parts) + " parts with rests between (blobs change there)" : "") << (l.time_scale > 1.0 ? ", flown " + fmt(l.time_scale) + "x slower than given" : "");
    out << "\n" << wrapText("  leg        ", s.str());
  }
  out << "\n  route      " << fmt(plan.ordering.length_m) << " m" << (mission.obstacles.empty() ? "" : " (around the obstacles)") << "\n";
  out << "  trajectory " << plan.trajectory().size() << " pieces, " << fmt(plan.trajectory().duration_s()) << " s";
  if (plan.optimised.knots.handover_stops > 0) out << " (" << plan.optimised.knots.handover_stops << " stops added for blob hand-overs at rest)";
  out << "\n";
  if (plan.compressed_flight) {
    const auto& c = plan.compressed_flight->optimised;
    std::string others;
    for (OutputFormat f : mission.output.formats) {
      if (f != OutputFormat::kCompressed) others += std::string(others.empty() ? "" : ", ") + formatName(f);
    }
    // Faster without the poly4d tables' hand-over stops, or slower where its millimetres
    // needed it (short pieces) and the others' rounding did not.
    const bool faster = c.trajectory.duration_s() < plan.trajectory().duration_s();
    out << wrapText("  flights    ", std::string("the compressed table holds its own, ") +
                                        (faster ? "faster flight: " : "slower flight (its millimetre rounding needed it): ") +
                                        std::to_string(c.trajectory.size()) + " pieces, " +
                                        fmt(c.trajectory.duration_s()) + " s, " + std::to_string(c.knots.handover_stops) + " hand-over stops; " +
                                        (others.empty() ? "the report" : others) + (others.empty() ? "" : " and the report") +
                                        " hold the flight above")
        << "\n";
  } else if (plan.optimised.knots.handover_stops > 0 && mission.output.writes(OutputFormat::kCompressed)) {
    out << wrapText("  flights    ", "every file holds this flight, the compressed one too, with its " +
                                        std::to_string(plan.optimised.knots.handover_stops) + " hand-over stops")
        << "\n";
  }
  std::vector<std::string> peaks;
  for (const auto& raw : plan.certificate.report.checks) {
    if (raw.name == "continuity" || raw.name == "workspace") continue;
    const LimitCheck c = forDisplay(raw, mission.vehicle);  // thrust_min in newtons, as its name says
    peaks.push_back(c.name + " " + fmt(c.peak) + (c.lowerBound() ? " >= " : " <= ") + fmt(c.limit) + " " + c.unit);
  }
  out << listLines("  peaks      ", peaks, term, "limits", ", ");
  if (plan.certificate.min_clearance_m) {
    out << "\n"
        << wrapText("  clearance  ", fmt(*plan.certificate.min_clearance_m) + " m from the vehicle's surface to " + plan.certificate.min_clearance_obstacle +
                                         " at t = " + fmt(plan.certificate.min_clearance_time_s) + " s (required " + fmt(mission.clearance_m) + " m, certified)" +
                                         (simulation && simulation->result.min_clearance_m
                                              ? "; flown " + fmt(*simulation->result.min_clearance_m) + " m (simulated)"
                                              : std::string()));
  }
  std::vector<std::string> files;
  for (const auto& r : written) {
    for (const auto& f : r.files) files.push_back(f.path + " (" + std::to_string(f.bytes) + " B)");
    if (r.manifest_path) files.push_back(*r.manifest_path);
  }
  if (report_path) files.push_back(*report_path);
  out << "\n" << listLines("  outputs    ", files, term, "files");
  if (const auto mass = controllerMassAdvice(mission.vehicle)) out << "\n" << wrapText("  on board   ", *mass);
  if (advice) out << "\n" << wrapText("  choice     ", *advice);
  for (const auto& r : written) {
    if (r.requires_firmware) out << "\n" << wrapText("  firmware   ", std::string(formatName(r.files.front().format)) + " " + r.firmware_note);
    if (const std::string w = uploadWarning(r); !w.empty()) out << "\n" << wrapText("  warning    ", w);
  }
  if (simulation) {
    std::string line = paintStatus(sim::flightStatusName(simulation->result.status), term) + " (mellinger, " + simulation->table +
                       "): " + simulationSummaryLine(simulation->result, 0.15);
    if (!simulation->result.message.empty()) line += "; " + simulation->result.message;
    out << "\n" << wrapText("  simulation ", line);
  }
  // Additive: order (of which routes), trajectory, verify, export and the rest (reading the
  // mission, simulating) add up to the total.
  out << "\n  time       order " << fmt(plan.times.order_s, 3) << " s (routes " << fmt(plan.times.routes_s, 3) << " s of it), trajectory "
      << fmt(plan.times.trajectory_s, 3) << " s, verify " << fmt(plan.times.verify_s, 3) << " s, export " << fmt(plan.times.export_s, 3)
      << " s, other " << fmt(otherTime_s(plan.times), 3) << " s, total " << fmt(plan.times.total_s, 3) << " s\n";
  return 0;
}

}  // namespace

void setupSolve(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* cmd = app.add_subcommand("solve", "order + optimise + verify + export a mission");
  cmd->add_option("MISSION", o->mission, "mission file (YAML, cfplan: 1)")->required();
  cmd->add_option("--seed", o->seed, "random seed, an integer >= 0 (default: solver.seed)")->check(CLI::Validator(checkNonNegativeInteger, "UINT"));
  cmd->add_option("-o,--output", o->output_dir, "output folder (default: output.directory)");
  cmd->add_option("--formats", o->formats, "comma-separated formats, e.g. poly4d,csv,report (default: output.formats)");
  cmd->add_flag("--no-report", o->no_report, "do not write NAME.report.html (the HTML report of the flight)");
  cmd->add_flag("--simulate", o->simulate, "also fly the result closed loop (Mellinger) and report it (or output.simulate: true)");
  cmd->callback([o, &state, &out, &err] { state.exit_code = runSolve(*o, state.global, out, err); });
}

}  // namespace cfplan::cli
