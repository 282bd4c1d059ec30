// `cfplan simulate TRAJ...`: fly trajectory files closed loop, as the firmware would, before
// any real flight: tracked, lost (the error exceeded the tolerance) or crashed.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/fleet.hpp"
#include "cli/flight_target.hpp"
#include "cli/json_util.hpp"
#include "cli/flight_advice.hpp"
#include "cli/mission_reader.hpp"
#include "cli/simulation_run.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/trajectory_io.hpp"
#include "geometry/world.hpp"
#include "sim/simulator.hpp"

namespace cfplan::cli {
namespace {

struct SimulateOptions {
  std::vector<std::string> files;
  std::string mission, vehicle, controller = "mellinger", offset, log, from, wind, motor_model = "first";
  double timescale = 1.0, tolerance = 0.15;
  std::uint64_t seed = 1;
  double initial_error = 0.0, mass_scale = 1.0, thrust_scale = 1.0, position_noise = 0.0, velocity_noise = 0.0, latency = 0.0;
  std::optional<double> motor_tau;
  std::optional<double> controller_mass;  // what ctrlMel.mass / ctrlLee.mass are set to on board
  bool ground_effect = false;
  // Fleets: the files fly together (or a fleet manifest names them); the flown separation is judged.
  bool fleet = false;
  std::string separation;
  std::optional<double> separation_margin;
  bool timescale_given = false;  // else a manifest's recorded timescale applies
};

void requirePositive(const char* flag, double v) {
  if (!std::isfinite(v) || v <= 0) throw InputError(std::string(flag) + ": expected a positive number");
}
// Perturbations far outside what a Crazyflie meets only make the model diverge: usage errors.
void requireWithin(const char* flag, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << flag << ": expected a number in [" << lo << ", " << hi << "], got " << v;
    throw InputError(s.str());
  }
}

struct FileRun {
  std::string file;
  std::string id;  // the fleet's name for the drone
  bool error = false;
  std::string message;
  std::string vehicle;
  std::vector<std::string> warnings;      // e.g. a file that looks relative
  std::optional<std::string> mass_advice; // the controller mass to set on board
  Json mass_json;
  std::size_t pieces = 0;
  double duration_s = 0.0;
  sim::SimulationResult result;
  TimescaleUse timescale;
};

// Where each file's log goes. One file: the path given, or NAME.log.csv inside it when it is a
// folder. Several files: a folder (existing, or written with a trailing '/') gets NAME.log.csv
// per file; a pattern with "{}" gets the file's name in place of it. Never a name derived
// from a plain file path, which could land beside it in another folder (/dev/null-0).
std::vector<std::string> logPathsFor(const std::string& log, const std::vector<FleetDroneInput>& drones) {
  std::vector<std::string> paths;
  if (log.empty()) return paths;
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool folder = log.back() == '/' || fs::is_directory(log, ec);
  const auto marker = log.find("{}");
  if (marker != std::string::npos && log.find("{}", marker + 2) != std::string::npos) throw InputError("--log " + log + ": expected one {} at most");
  if (marker != std::string::npos && log.substr(marker).find('/') != std::string::npos) {
    throw InputError("--log " + log + ": {} stands for a file name, so it must be in the last part of the path");
  }
  if (!folder && marker == std::string::npos && drones.size() > 1) {
    throw InputError("--log " + log + ": " + std::to_string(drones.size()) +
                     " files need one log each: give a folder (--log logs/) or a pattern with {} for the file's name (--log logs/{}.csv)");
  }
  for (const FleetDroneInput& d : drones) {
    std::string name = fs::path(d.path).filename().string();
    if (!d.id.empty() && d.id != d.path) name = d.id;  // a fleet manifest's drone id
    if (folder) paths.push_back((fs::path(log) / (name + ".log.csv")).string());
    else if (marker != std::string::npos) paths.push_back(log.substr(0, marker) + name + log.substr(marker + 2));
    else paths.push_back(log);
  }
  for (std::size_t a = 0; a < paths.size(); ++a) {
    for (std::size_t b = a + 1; b < paths.size(); ++b) {
      if (paths[a] == paths[b]) {
        throw InputError("--log " + log + ": " + drones[a].path + " and " + drones[b].path + " would both log to " + paths[a] +
                         "; give files with distinct names");
      }
    }
  }
  return paths;
}

int runSimulate(const SimulateOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const auto controller = sim::parseController(o.controller);
  if (!controller) throw InputError("--controller " + o.controller + ": expected mellinger (Crazyswarm2's default) or lee");
  const auto motor_model = sim::parseMotorModel(o.motor_model);
  if (!motor_model) throw InputError("--motor-model " + o.motor_model + ": expected first or second");
  requirePositive("--timescale", o.timescale);
  requirePositive("--tolerance", o.tolerance);
  requireWithin("--mass-scale", o.mass_scale, 0.2, 5.0);
  requireWithin("--thrust-scale", o.thrust_scale, 0.2, 5.0);
  requireWithin("--initial-error", o.initial_error, 0.0, 10.0);
  requireWithin("--position-noise", o.position_noise, 0.0, 1.0);
  requireWithin("--velocity-noise", o.velocity_noise, 0.0, 10.0);
  requireWithin("--latency", o.latency, 0.0, 1.0);
  if (o.motor_tau) requireWithin("--motor-tau", *o.motor_tau, 1e-4, 1.0);
  if (o.controller_mass) requireWithin("--controller-mass", *o.controller_mass, 0.005, 1.0);
  std::optional<OutputFormat> forced;
  if (!o.from.empty()) {
    forced = parseOutputFormat(o.from);
    if (!forced) throw InputError("--from " + o.from + ": unknown format, expected poly4d, compressed, csv or json");
  }
  const Eigen::Vector3d offset = o.offset.empty() ? Eigen::Vector3d::Zero() : parseVector3("--offset", o.offset);
  if (offset.lpNorm<Eigen::Infinity>() > 1e4) throw InputError("--offset " + o.offset + ": expected metres within 10 km of the origin");

  sim::SimulationConfig config;
  config.controller = *controller;
  config.tolerance_m = o.tolerance;
  config.record_log = !o.log.empty();
  config.model.motor_model = *motor_model;
  if (o.motor_tau) config.model.motor_tau_up_s = config.model.motor_tau_down_s = *o.motor_tau;
  config.model.ground_effect = o.ground_effect;
  config.model.mass_scale = o.mass_scale;
  config.model.thrust_scale = o.thrust_scale;
  if (!o.wind.empty()) config.model.wind_W_mps = parseVector3("--wind", o.wind);
  if (config.model.wind_W_mps.norm() > 50.0) throw InputError("--wind " + o.wind + ": expected at most 50 m/s");
  config.perturbations = {.seed = o.seed,
                          .initial_position_error_m = o.initial_error,
                          .position_noise_m = o.position_noise,
                          .velocity_noise_mps = o.velocity_noise,
                          .setpoint_latency_s = o.latency};

  std::optional<Vehicle> vehicle;
  std::optional<Eigen::Vector3d> mission_start;
  if (!o.mission.empty()) {
    const Mission m = loadMissionOrThrow(o.mission);
    vehicle = m.vehicle;
    mission_start = m.start.position_W;
    std::shared_ptr<const geometry::CollisionWorld> world;
    if (!m.obstacles.empty()) world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(m));
    applyMission(config, m, world, m.vehicle.radius_m);
  }
  if (!o.vehicle.empty()) {
    vehicle = Vehicle::fromPreset(o.vehicle);
    if (!vehicle) throw InputError("--vehicle " + o.vehicle + ": unknown preset, expected cf20, cf21 or cf21bl");
  }

  // A fleet: every drone flown alone, then the flown positions compared pair by pair.
  std::optional<FleetInput> fleet_in;
  const bool fleet_manifest = o.files.size() == 1 && isFleetManifestFile(o.files[0]);
  if (o.fleet || fleet_manifest) {
    for (const std::string& f : o.files) {
      if (o.files.size() > 1 && isFleetManifestFile(f)) throw InputError(f + ": a fleet manifest names every drone of its fleet: give it alone");
    }
    fleet_in = fleet_manifest ? fleetFromManifest(o.files[0]) : fleetFromFiles(o.files);
    fleet_in->model = separationFromFlags(o.separation, o.separation_margin, fleet_in->model);
    config.record_log = true;  // the flown positions, at 100 Hz
  } else if (!o.separation.empty() || o.separation_margin) {
    throw InputError("--separation and --separation-margin apply to fleets: add --fleet, or simulate a fleet manifest");
  }
  const std::vector<FleetDroneInput> drones = fleet_in ? fleet_in->drones : fleetFromFiles(o.files).drones;

  const std::vector<std::string> log_paths = logPathsFor(o.log, drones);
  std::vector<FileRun> runs;
  const bool progress = progressAllowed(g) && drones.size() > 1;
  for (std::size_t k = 0; k < drones.size(); ++k) {
    FileRun run;
    run.file = drones[k].path;
    run.id = drones[k].id;
    // A fleet manifest's timescale for its drone, like --timescale (over a blob manifest's).
    const double requested = fleet_manifest && !o.timescale_given ? drones[k].timescale : o.timescale;
    const bool requested_given = o.timescale_given || fleet_manifest;
    try {
      firmware::LoadedTrajectory loaded = firmware::readTrajectoryFile(run.file, forced);
      if (loaded.trajectory.empty()) throw InputError(run.file + ": the trajectory has no pieces");
      run.timescale = timescaleFor(loaded, requested, requested_given);
      const double timescale = run.timescale.timescale;
      if (!run.timescale.warning.empty() && !g.quiet) err << "cfplan simulate: warning: " << run.timescale.warning << "\n";
      if (loaded.format == OutputFormat::kCompressed && timescale != 1.0) {
        throw InputError(run.file + ": --timescale: the firmware starts compressed trajectories only at timescale 1 (ENOEXEC otherwise)");
      }
      Vehicle v = vehicle ? *vehicle : loaded.metadata.vehicle.value_or(*Vehicle::fromPreset("cf21"));
      if (o.controller_mass) v.controller_mass_kg = *o.controller_mass;
      // The controllers fly the firmware's heading whatever the file was planned in.
      v.heading = HeadingConvention::kFirmware;
      Trajectory flown = timescale == 1.0 ? loaded.trajectory : loaded.trajectory.stretched(timescale);
      if (drones[k].start_position_W) flown = flown.translated(*drones[k].start_position_W - flown.segment(0).position(0.0));
      if (drones[k].offset_W) flown = flown.translated(*drones[k].offset_W);
      if (!offset.isZero()) flown = flown.translated(offset);
      // Bounded work: a day at most, and at least one controller tick (2 ms) to fly.
      firmware::requireFlyableDuration(flown, run.file + " at timescale " + std::to_string(timescale));
      if (flown.duration_s() < 0.002) {
        throw InputError(run.file + ": the flight lasts " + std::to_string(flown.duration_s()) + " s at timescale " + std::to_string(timescale) +
                         ", less than one controller tick (2 ms): nothing to simulate");
      }
      run.vehicle = v.preset;
      run.pieces = flown.size();
      run.duration_s = flown.duration_s();
      if (auto w = relativeStartWarning(flown, config.floor_z_m, mission_start)) {
        run.warnings.push_back(*w);
        if (!g.json && !g.quiet) err << "cfplan simulate: warning: " << run.file << ": " << *w << "\n";  // before flying it
      }
      run.mass_advice = controllerMassAdvice(v);
      run.mass_json = controllerMassJson(v);
      run.result = sim::simulate(flown, v, config);
      if (!log_paths.empty()) writeFileAtomically(log_paths[k], simulationLogCsv(run.result));
    } catch (const InputError& e) {
      run.error = true;
      run.message = e.what();
    }
    if (progress) err << "\rsimulated " << k + 1 << "/" << drones.size() << " files" << std::flush;
    runs.push_back(std::move(run));
  }
  if (progress) err << "\r\033[K" << std::flush;

  // The flown separation: a plan certified at the limit leaves no room for tracking error.
  std::optional<fleet::SampledSeparation> flown_separation;
  if (fleet_in) {
    std::vector<fleet::SampledFlight> flights;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].error || runs[k].result.log.empty()) continue;
      fleet::SampledFlight f{runs[k].id, drones[k].start_delay_s, {}, {}};
      for (const sim::LogSample& s : runs[k].result.log) {
        f.t_s.push_back(s.t_s);
        f.position_W.push_back(s.state.p_W);
      }
      flights.push_back(std::move(f));
    }
    if (flights.size() == runs.size()) flown_separation = fleet::sampledSeparation(flights, fleet_in->model);
  }
  const bool too_close = flown_separation && flown_separation->has_pair && !(flown_separation->minimum >= fleet::kSeparationLimit);
  auto fleetStatus = [&]() -> std::string {
    if (!flown_separation) return "error";
    return too_close ? "too_close" : "separated";
  };

  int tracked = 0, lost = 0, crashed = 0, errors = 0;
  for (const auto& r : runs) {
    if (r.error) ++errors;
    else if (r.result.status == sim::FlightStatus::kTracked) ++tracked;
    else if (r.result.status == sim::FlightStatus::kLost) ++lost;
    else ++crashed;
  }
  if (g.json) {
    Json files = Json::array();
    for (const auto& r : runs) {
      Json f = {{"file", r.file}};
      if (fleet_manifest) f["id"] = r.id;
      if (r.error) {
        f["status"] = "error";
        f["message"] = r.message;
      } else {
        const Json figures = simulationFigures(r.result);
        for (auto it = figures.begin(); it != figures.end(); ++it) f[it.key()] = *it;
        f["vehicle"] = r.vehicle;
        f["pieces"] = r.pieces;
        f["duration_s"] = r.duration_s;
        addTimescaleJson(f, r.timescale);
      }
      if (!r.error) f["controller_mass_advice"] = r.mass_json;
      // One list: the timescale's warning (addTimescaleJson) and the file's own.
      Json warnings = f.contains("warnings") ? f["warnings"] : Json::array();
      for (const std::string& w : r.warnings) warnings.push_back(w);
      f["warnings"] = warnings;
      files.push_back(f);
    }
    Json doc = {{"files", files},
                {"summary",
                 {{"files", runs.size()},
                  {"tracked", tracked},
                  {"lost", lost},
                  {"crashed", crashed},
                  {"error", errors},
                  {"controller", sim::controllerName(config.controller)},
                  {"tolerance_m", o.tolerance},
                  {"timescale", o.timescale},
                  {"offset_m", toJson(offset)},
                  {"seed", o.seed}}}};
    if (fleet_in) {
      const Eigen::Vector3d radii = fleet_in->model.radii_m;
      Json fl = {{"status", fleetStatus()}, {"drones", runs.size()}, {"radii_m", toJson(radii)}, {"margin_m", fleet_in->model.margin_m},
                 {"limit", fleet::kSeparationLimit}};
      if (flown_separation && flown_separation->has_pair) {
        const fleet::SampledSeparation& s = *flown_separation;
        auto finite = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
        fl["flown_separation"] = {{"minimum", finite(s.minimum)},
                                  {"time_s", s.time_s},
                                  {"pair", Json::array({runs[s.first].id, runs[s.second].id})},
                                  {"euclidean_m", finite(s.euclidean_m)}};
      }
      doc["fleet"] = fl;
    }
    out << doc.dump(2) << "\n";
  } else {
    for (const auto& r : runs) {
      if (r.error) {
        err << "cfplan simulate: error: " << r.message << "\n";
        if (!g.quiet) out << r.file << ": error\n  " << r.message << "\n";
        continue;
      }
      if (g.quiet) continue;
      const sim::SimulationResult& s = r.result;
      out << std::setprecision(4) << r.file << ": " << sim::flightStatusName(s.status) << " (" << sim::controllerName(config.controller)
          << ", vehicle " << r.vehicle << ", " << r.pieces << " pieces, " << r.duration_s << " s)\n";
      for (const auto& w : r.warnings) out << "  warning    " << w << "\n";
      if (r.mass_advice) out << "  on board   " << *r.mass_advice << "\n";
      if (!s.message.empty()) out << "  why        " << s.message << "\n";
      out << "  position   max " << s.max_position_error_m << " m at t = " << s.max_position_error_time_s << " s, rms "
          << s.rms_position_error_m << " m, " << 100.0 * s.samples_over_tolerance_fraction << " % of samples above " << o.tolerance
          << " m\n";
      out << "  attitude   max " << s.max_attitude_error_rad << " rad, yaw " << s.max_yaw_error_rad << " rad\n";
      out << "  motors     max " << s.max_motor_thrust_N << " N, at the cap for " << s.motor_capped_s << " s\n";
      if (s.min_clearance_m) out << "  clearance  min " << *s.min_clearance_m << " m from the vehicle's surface to the nearest obstacle\n";
      else out << "  clearance  no obstacles\n";
      out << "  height     min " << s.min_height_m << " m above the floor\n";
      if (r.timescale.manifest_timescale || r.timescale.timescale != 1.0) out << "  " << timescaleLine(r.timescale) << "\n";
    }
    if (!g.quiet && fleet_in) {
      out << std::setprecision(4) << "fleet: " << fleetStatus();
      if (flown_separation && flown_separation->has_pair) {
        const fleet::SampledSeparation& s = *flown_separation;
        out << ": flown separation min " << s.minimum << " (scaled, limit 2) between " << runs[s.first].id << " and " << runs[s.second].id
            << " at t = " << s.time_s << " s, " << s.euclidean_m << " m apart";
      } else if (!flown_separation) {
        out << ": a drone could not be flown";
      }
      out << "\n";
    }
    if (!g.quiet && runs.size() > 1) {
      out << runs.size() << " files: " << tracked << " tracked, " << lost << " lost, " << crashed << " crashed, " << errors << " error"
          << (errors == 1 ? "" : "s") << "\n";
    }
  }
  if (errors > 0) return static_cast<int>(ExitCode::kInvalidInput);
  if (lost + crashed > 0 || too_close) return static_cast<int>(ExitCode::kInfeasible);
  return 0;
}

}  // namespace

void setupSimulate(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "fly trajectory files closed loop as the firmware would (Mellinger or Lee at 500 Hz)");
  cmd->add_option("TRAJ", o->files, "trajectory files: .csv, .poly4d/.bin, .compressed/.cbin, .json, blob manifests (.manifest.json)")->required();
  cmd->add_option("--mission", o->mission, "vehicle, floor and obstacles from this mission file");
  cmd->add_option("--vehicle", o->vehicle, "vehicle preset: cf20, cf21 (default) or cf21bl");
  cmd->add_option("--controller", o->controller, "mellinger (default, as Crazyswarm2) or lee");
  cmd->add_option("--offset", o->offset, "fly the trajectory moved by X,Y,Z metres (the firmware's relative start)");
  CLI::Option* timescale =
      cmd->add_option("--timescale", o->timescale, "the firmware's timescale (> 1 slower, < 1 faster; default 1, or a manifest's recorded timescale)");
  cmd->add_option("--tolerance", o->tolerance, "lost when the position error exceeds this, m (default 0.15, Crazyswarm2's system tests)");
  cmd->add_option("--log", o->log, "write states, setpoints and motor commands at 100 Hz to this CSV file; for several files a FOLDER/ (NAME.log.csv each) or a pattern with {} for the file's name");
  cmd->add_option("--from", o->from, "read every file in this format: poly4d, compressed, csv or json");
  cmd->add_option("--seed", o->seed, "seed of the perturbations (default 1)");
  cmd->add_option("--initial-error", o->initial_error, "start this far (m) from the trajectory, in a seeded random direction");
  cmd->add_option("--mass-scale", o->mass_scale, "the body's mass / the vehicle's (the controller keeps its controller mass)");
  cmd->add_option("--controller-mass", o->controller_mass,
                  "kg the controllers believe, as ctrlMel.mass / ctrlLee.mass are set on board (default: vehicle.controller_mass, "
                  "else the firmware's CF_MASS, 0.029 for cf20/cf21)");
  cmd->add_option("--thrust-scale", o->thrust_scale, "true motor thrust / commanded");
  cmd->add_option("--position-noise", o->position_noise, "standard deviation of the position estimate, m per axis");
  cmd->add_option("--velocity-noise", o->velocity_noise, "standard deviation of the velocity estimate, m/s per axis");
  cmd->add_option("--wind", o->wind, "constant wind X,Y,Z in m/s (acts through rotor drag)");
  cmd->add_option("--latency", o->latency, "setpoint latency, s: the commander evaluates the trajectory this much late");
  cmd->add_option("--motor-tau", o->motor_tau, "motor time constant, s, up and down (default 0.0125 up, 0.025 down)");
  cmd->add_option("--motor-model", o->motor_model, "first (default) or second order motor thrust dynamics");
  cmd->add_flag("--ground-effect", o->ground_effect, "model ground effect (+15 % thrust at 5 cm)");
  cmd->add_flag("--fleet", o->fleet,
                "the files are one fleet flying together: also report the flown separation (too_close, exit 1, below 2); a fleet "
                "manifest (.fleet.json) is a fleet without this flag");
  cmd->add_option("--separation", o->separation, "RXY,RZ or RX,RY,RZ: each drone's ellipsoid radii in metres (default 0.12,0.30)");
  cmd->add_option("--separation-margin", o->separation_margin, "metres added to every separation radius (default 0)");
  cmd->callback([o, timescale, &state, &out, &err] {
    o->timescale_given = timescale->count() > 0;
    state.exit_code = runSimulate(*o, state.global, out, err);
  });
}

}  // namespace cfplan::cli
