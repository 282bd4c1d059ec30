// cfplan.check (as `cfplan check`), cfplan.simulate (as `cfplan simulate`) and
// cfplan.check_fleet (the separation certificate of fleet/), without the GIL.
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include "cli/fleet.hpp"
#include "cli/simulation_run.hpp"
#include "export/trajectory_io.hpp"
#include "core/feasibility.hpp"
#include "fleet/separation.hpp"
#include "geometry/clearance.hpp"
#include "geometry/world.hpp"
#include "python/src/bindings.hpp"
#include "sim/simulator.hpp"

namespace cfplan::python {
namespace {

struct Report {
  std::string status;
  std::string message;
  FeasibilityReport report;
  std::size_t pieces = 0;
  double duration_s = 0.0;
  std::string vehicle;
  std::string heading;
};

std::string statusOf(Verdict v) {
  switch (v) {
    case Verdict::kSatisfied: return "feasible";
    case Verdict::kViolated: return "infeasible";
    case Verdict::kIndeterminate: return "indeterminate";
  }
  return "?";
}

// `--limit KEY=VALUE` as keyword values, with the CLI's checks and messages.
void applyLimitOverride(Limits& l, const std::string& key, const py::handle& value) {
  double v = 0;
  try {
    v = py::cast<double>(value);
  } catch (const py::cast_error&) {
    throw InputError("limits: " + key + ": expected a positive number, got " + py::repr(value).cast<std::string>());
  }
  const std::string text = key + "=" + py::repr(value).cast<std::string>();
  if (!std::isfinite(v) || v <= 0) throw InputError("--limit " + text + ": expected a positive number after '='");
  if (key == "velocity") l.velocity_mps = v;
  else if (key == "acceleration") l.acceleration_mps2 = v;
  else if (key == "roll_pitch_rate") l.roll_pitch_rate_radps = v;
  else if (key == "yaw_rate") l.yaw_rate_radps = v;
  else if (key == "tilt") {
    if (v >= 1.5707963267948966) throw InputError("--limit " + text + ": expected a tilt below pi/2 rad");
    l.tilt_rad = v;
  } else if (key == "motor_thrust_fraction") {
    if (v > 1) throw InputError("--limit " + text + ": expected a fraction in (0, 1]");
    l.motor_thrust_fraction = v;
  } else {
    throw InputError("--limit " + text + ": unknown limit '" + key +
                     "', expected velocity, acceleration, roll_pitch_rate, yaw_rate, tilt or motor_thrust_fraction");
  }
}

Vehicle presetOrThrow(const std::string& name) {
  auto v = Vehicle::fromPreset(name);
  if (!v) throw InputError("--vehicle " + name + ": unknown preset, expected cf20, cf21 or cf21bl");
  return *v;
}

Report check(const TrajectoryHandle& t, const py::object& limits, const MissionHandle* mission, const std::optional<std::string>& heading,
             const py::object& offset, const std::optional<std::string>& vehicle_name, double timescale, bool fast) {
  if (t.trajectory.empty()) throw InputError(t.source + ": the trajectory has no pieces");
  if (!std::isfinite(timescale) || timescale <= 0) throw InputError("--timescale must be a positive number");
  if (t.format == OutputFormat::kCompressed && timescale != 1.0) {
    throw InputError(t.source + ": --timescale: the firmware starts compressed trajectories only at timescale 1 (ENOEXEC otherwise)");
  }
  // What the CLI's Setting holds: the mission's vehicle, limits, volume and obstacles, then
  // --vehicle, --heading and --limit over them; else the trajectory's own metadata.
  Vehicle vehicle = *Vehicle::fromPreset("cf21");
  std::optional<Limits> setting_limits;
  std::optional<FlightVolume> volume;
  std::shared_ptr<const geometry::CollisionWorld> world;
  double required_clearance = 0.0;
  bool vehicle_set = false;
  if (mission) {
    const Mission& m = mission->mission;
    vehicle = m.vehicle;
    vehicle_set = true;
    setting_limits = m.limits;
    volume = m.flightVolume();
    if (!m.obstacles.empty()) {
      py::gil_scoped_release release;
      world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(m));
      required_clearance = m.vehicle.radius_m + m.clearance_m;
    }
  }
  if (vehicle_name) {
    vehicle = presetOrThrow(*vehicle_name);
    vehicle_set = true;
  }
  if (!vehicle_set) {
    if (t.metadata.vehicle) vehicle = *t.metadata.vehicle;
    else if (t.metadata.vehicle_preset) {
      if (auto v = Vehicle::fromPreset(*t.metadata.vehicle_preset)) vehicle = *v;
    }
  }
  if (heading) {
    auto h = parseHeading(*heading);
    if (!h) throw InputError("--heading " + *heading + ": expected firmware (x_C, the default) or seed (y_C)");
    vehicle.heading = *h;
  }
  Limits l = setting_limits ? *setting_limits : t.metadata.limits.value_or(Limits{});
  if (!limits.is_none()) {
    if (py::isinstance<Limits>(limits)) {
      l = limits.cast<Limits>();
    } else if (py::isinstance<py::dict>(limits)) {
      for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(limits)) applyLimitOverride(l, py::str(k).cast<std::string>(), v);
    } else {
      throw InputError("limits: expected a dict of overrides ({'velocity': 1.5}) or a cfplan.Limits");
    }
  }
  const Eigen::Vector3d offset_W = offset.is_none() ? Eigen::Vector3d::Zero() : toVec3(offset, "--offset");
  Report r;
  py::gil_scoped_release release;
  Trajectory flown = timescale == 1.0 ? t.trajectory : t.trajectory.stretched(timescale);
  if (!offset_W.isZero()) flown = flown.translated(offset_W);
  r.pieces = flown.size();
  r.duration_s = flown.duration_s();
  r.vehicle = vehicle.preset;
  r.heading = headingName(vehicle.heading);
  FeasibilityOptions feasibility;
  feasibility.refine_peaks = !fast;
  r.report = checkFeasibility(flown, vehicle, l, volume, feasibility);
  if (world) r.report.checks.push_back(geometry::certifyClearance(flown, *world, required_clearance));
  if (t.manifest) {
    for (const LimitCheck& c : firmware::handoverChecks(*t.manifest, flown)) r.report.checks.push_back(c);
  }
  r.status = statusOf(r.report.overall());
  const std::string failed = r.report.failedNames();
  r.message = failed.empty() ? "every limit certified over the whole trajectory"
                             : std::string(r.status == "infeasible" ? "violated: " : "not certified: ") + failed;
  return r;
}

struct SimRun {
  sim::SimulationResult result;
  std::string controller;
  std::string vehicle;
  double tolerance_m = 0.15;
  std::size_t pieces = 0;
  double duration_s = 0.0;
};

Array column3(const std::vector<sim::LogSample>& log, const std::function<Eigen::Vector3d(const sim::LogSample&)>& f) {
  Array a({static_cast<py::ssize_t>(log.size()), py::ssize_t{3}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < log.size(); ++i) {
    const Eigen::Vector3d x = f(log[i]);
    for (py::ssize_t k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = x[k];
  }
  return a;
}

void requirePositive(const char* flag, double v) {
  if (!std::isfinite(v) || v <= 0) throw InputError(std::string(flag) + ": expected a positive number");
}
void requireNonNegative(const char* flag, double v) {
  if (!std::isfinite(v) || v < 0) throw InputError(std::string(flag) + ": expected a number >= 0");
}

SimRun simulate(const TrajectoryHandle& t, const std::string& controller, const MissionHandle* mission, const std::optional<std::string>& vehicle_name,
                double timescale, const py::object& offset, double tolerance, std::uint64_t seed, double initial_error, double mass_scale,
                double thrust_scale, double position_noise, double velocity_noise, double latency, const std::string& motor_model,
                std::optional<double> motor_tau, bool ground_effect, const py::object& wind, bool log) {
  const auto c = sim::parseController(controller);
  if (!c) throw InputError("--controller " + controller + ": expected mellinger (Crazyswarm2's default) or lee");
  const auto mm = sim::parseMotorModel(motor_model);
  if (!mm) throw InputError("--motor-model " + motor_model + ": expected first or second");
  requirePositive("--timescale", timescale);
  requirePositive("--tolerance", tolerance);
  requirePositive("--mass-scale", mass_scale);
  requirePositive("--thrust-scale", thrust_scale);
  requireNonNegative("--initial-error", initial_error);
  requireNonNegative("--position-noise", position_noise);
  requireNonNegative("--velocity-noise", velocity_noise);
  requireNonNegative("--latency", latency);
  if (motor_tau) requirePositive("--motor-tau", *motor_tau);
  if (t.trajectory.empty()) throw InputError(t.source + ": the trajectory has no pieces");
  if (t.format == OutputFormat::kCompressed && timescale != 1.0) {
    throw InputError(t.source + ": --timescale: the firmware starts compressed trajectories only at timescale 1 (ENOEXEC otherwise)");
  }
  sim::SimulationConfig config;
  config.controller = *c;
  config.tolerance_m = tolerance;
  config.record_log = log;
  config.model.motor_model = *mm;
  if (motor_tau) config.model.motor_tau_up_s = config.model.motor_tau_down_s = *motor_tau;
  config.model.ground_effect = ground_effect;
  config.model.mass_scale = mass_scale;
  config.model.thrust_scale = thrust_scale;
  if (!wind.is_none()) config.model.wind_W_mps = toVec3(wind, "--wind");
  config.perturbations = {.seed = seed,
                          .initial_position_error_m = initial_error,
                          .position_noise_m = position_noise,
                          .velocity_noise_mps = velocity_noise,
                          .setpoint_latency_s = latency};
  const Eigen::Vector3d offset_W = offset.is_none() ? Eigen::Vector3d::Zero() : toVec3(offset, "--offset");
  std::optional<Vehicle> vehicle;
  if (vehicle_name) vehicle = presetOrThrow(*vehicle_name);
  SimRun run;
  py::gil_scoped_release release;
  if (mission) {
    const Mission& m = mission->mission;
    if (!vehicle) vehicle = m.vehicle;
    std::shared_ptr<const geometry::CollisionWorld> world;
    if (!m.obstacles.empty()) world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(m));
    cli::applyMission(config, m, world, m.vehicle.radius_m);
  }
  Vehicle v = vehicle ? *vehicle : t.metadata.vehicle.value_or(*Vehicle::fromPreset("cf21"));
  v.heading = HeadingConvention::kFirmware;  // what the controllers fly
  Trajectory flown = timescale == 1.0 ? t.trajectory : t.trajectory.stretched(timescale);
  if (!offset_W.isZero()) flown = flown.translated(offset_W);
  run.controller = sim::controllerName(*c);
  run.vehicle = v.preset;
  run.tolerance_m = tolerance;
  run.pieces = flown.size();
  run.duration_s = flown.duration_s();
  run.result = sim::simulate(flown, v, config);
  return run;
}

py::object figuresDict(const SimRun& r) {
  const std::string json = cli::simulationFigures(r.result).dump();
  return py::module_::import("json").attr("loads")(json);
}

struct FleetReport {
  fleet::SeparationCertificate certificate;
  std::vector<std::string> ids;
};

FleetReport checkFleet(const std::vector<TrajectoryHandle>& trajectories, const std::vector<double>& radii, double margin,
                       const std::optional<std::vector<double>>& start_delays, const std::optional<std::vector<std::string>>& ids) {
  fleet::SeparationModel model;
  if (radii.size() == 2) model.radii_m = {radii[0], radii[0], radii[1]};
  else if (radii.size() == 3) model.radii_m = {radii[0], radii[1], radii[2]};
  else throw InputError("radii: expected (RXY, RZ) or (RX, RY, RZ) in metres");
  for (double r : radii) {
    if (!std::isfinite(r) || r <= 0) throw InputError("radii: expected positive numbers of metres");
  }
  if (!std::isfinite(margin) || margin < 0) throw InputError("margin: expected a number of metres >= 0");
  model.margin_m = margin;
  if (start_delays && start_delays->size() != trajectories.size()) {
    throw InputError("start_delays: expected one per trajectory (" + std::to_string(trajectories.size()) + "), got " +
                     std::to_string(start_delays->size()));
  }
  if (ids && ids->size() != trajectories.size()) throw InputError("ids: expected one per trajectory");
  FleetReport r;
  std::vector<fleet::FleetMember> members;
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    r.ids.push_back(ids ? (*ids)[i] : "cf" + std::to_string(i + 1));
    members.push_back({r.ids.back(), trajectories[i].trajectory, start_delays ? (*start_delays)[i] : 0.0});
  }
  py::gil_scoped_release release;
  r.certificate = fleet::certifySeparation(members, model);
  return r;
}

py::object pairIds(const FleetReport& f, const fleet::PairSeparation& p) { return py::make_tuple(f.ids.at(p.first), f.ids.at(p.second)); }

/// A fleet manifest's drones, each trajectory as `cfplan check NAME.fleet.json` checks it.
struct FleetHandle {
  std::string manifest;
  fleet::SeparationModel model;
  std::vector<cli::FleetDroneInput> drones;
  std::vector<TrajectoryHandle> flown;
};

FleetHandle loadFleet(const std::string& path) {
  py::gil_scoped_release release;
  FleetHandle f;
  cli::FleetInput in = cli::fleetFromManifest(path);
  f.manifest = path;
  f.model = in.model;
  f.drones = in.drones;
  for (const cli::FleetDroneInput& d : f.drones) {
    firmware::LoadedTrajectory l = firmware::readTrajectoryFile(d.path);
    if (l.trajectory.empty()) throw InputError(d.path + ": the trajectory has no pieces");
    Trajectory t = d.timescale == 1.0 ? l.trajectory : l.trajectory.stretched(d.timescale);
    if (d.start_position_W) t = t.translated(*d.start_position_W - t.segment(0).position(0.0));
    if (d.offset_W) t = t.translated(*d.offset_W);
    TrajectoryHandle h = handleFor(t, l.metadata, l.manifest ? l.manifest->memory_bytes : 4096, d.path);
    h.format = l.format;
    f.flown.push_back(std::move(h));
  }
  return f;
}

FleetReport checkLoadedFleet(const FleetHandle& f) {
  FleetReport r;
  std::vector<fleet::FleetMember> members;
  for (std::size_t i = 0; i < f.drones.size(); ++i) {
    r.ids.push_back(f.drones[i].id);
    members.push_back({f.drones[i].id, f.flown[i].trajectory, f.drones[i].start_delay_s});
  }
  py::gil_scoped_release release;
  r.certificate = fleet::certifySeparation(members, f.model);
  return r;
}

}  // namespace

void bindAnalysis(py::module_& m) {
  py::class_<Report>(m, "Report", "What cfplan.check() returns: `cfplan check --json`'s entry for one file.")
      .def_readonly("status", &Report::status, "'feasible', 'infeasible' or 'indeterminate'")
      .def_readonly("message", &Report::message)
      .def_property_readonly("checks", [](const Report& r) { return r.report.checks; })
      .def_property_readonly("feasible", [](const Report& r) { return r.report.feasible(); })
      .def_readonly("pieces", &Report::pieces)
      .def_readonly("duration_s", &Report::duration_s)
      .def_readonly("vehicle", &Report::vehicle)
      .def_readonly("heading", &Report::heading)
      .def("__getitem__", [](const Report& r, const std::string& name) {
        for (const LimitCheck& c : r.report.checks) {
          if (c.name == name) return c;
        }
        throw py::key_error(name);
      }, py::arg("name"))
      .def("__bool__", [](const Report& r) { return r.report.feasible(); })
      .def("__repr__", [](const Report& r) {
        std::ostringstream s;
        s << std::setprecision(4) << "<cfplan.Report " << r.status << " (" << r.pieces << " pieces, " << r.duration_s << " s, vehicle "
          << r.vehicle << ", heading " << r.heading << "): " << r.message << ">";
        return s.str();
      });

  m.def(
      "check",
      [](const TrajectoryHandle& t, const py::object& limits, const MissionHandle* mission, const std::optional<std::string>& heading,
         const py::object& offset, const std::optional<std::string>& vehicle, double timescale, bool fast) {
        return check(t, limits, mission, heading, offset, vehicle, timescale, fast);
      },
      py::arg("trajectory"), py::arg("limits") = py::none(), py::arg("mission") = py::none(), py::arg("heading") = "firmware",
      py::arg("offset") = py::none(), py::arg("vehicle") = py::none(), py::arg("timescale") = 1.0, py::arg("fast") = false,
      "Certified feasibility as `cfplan check` gives it. The vehicle, limits, workspace and obstacles come from `mission`,\n"
      "else from the trajectory's own metadata (a plan's or a JSON file's), else cf21 and the default limits. `limits`: a\n"
      "dict of overrides ({'velocity': 1.5}, as --limit) or a cfplan.Limits. `heading`: 'firmware' or 'seed' (None: the\n"
      "vehicle's own). `offset`: (x, y, z) m, a relative start. A manifest's hand-overs are checked too.");

  py::class_<SimRun>(m, "SimResult",
                     "What cfplan.simulate() returns: the figures of `cfplan simulate --json` as attributes (and figures()),\n"
                     "and the 100 Hz log as arrays (t, position, velocity, quaternion, omega, setpoint_*, reference, motors).")
      .def_property_readonly("status", [](const SimRun& r) { return std::string(sim::flightStatusName(r.result.status)); },
                             "'tracked', 'lost' or 'crashed'")
      .def_property_readonly("message", [](const SimRun& r) { return r.result.message; })
      .def_property_readonly("simulated_s", [](const SimRun& r) { return r.result.simulated_s; })
      .def_property_readonly("max_position_error_m", [](const SimRun& r) { return r.result.max_position_error_m; })
      .def_property_readonly("max_position_error_time_s", [](const SimRun& r) { return r.result.max_position_error_time_s; })
      .def_property_readonly("rms_position_error_m", [](const SimRun& r) { return r.result.rms_position_error_m; })
      .def_property_readonly("samples_over_tolerance_fraction", [](const SimRun& r) { return r.result.samples_over_tolerance_fraction; })
      .def_property_readonly("max_attitude_error_rad", [](const SimRun& r) { return r.result.max_attitude_error_rad; })
      .def_property_readonly("max_yaw_error_rad", [](const SimRun& r) { return r.result.max_yaw_error_rad; })
      .def_property_readonly("max_motor_thrust_N", [](const SimRun& r) { return r.result.max_motor_thrust_N; })
      .def_property_readonly("motor_capped_s", [](const SimRun& r) { return r.result.motor_capped_s; })
      .def_property_readonly("min_clearance_m", [](const SimRun& r) { return r.result.min_clearance_m; })
      .def_property_readonly("min_height_m", [](const SimRun& r) { return r.result.min_height_m; })
      .def_readonly("controller", &SimRun::controller)
      .def_readonly("vehicle", &SimRun::vehicle)
      .def_readonly("pieces", &SimRun::pieces)
      .def_readonly("duration_s", &SimRun::duration_s)
      .def("figures", &figuresDict, "The figures under the names of `cfplan simulate --json`.")
      .def("log_csv", [](const SimRun& r) { return cli::simulationLogCsv(r.result); }, "The 100 Hz log as `simulate --log` writes it.")
      .def_property_readonly("t", [](const SimRun& r) {
        Array a(static_cast<py::ssize_t>(r.result.log.size()));
        auto v = a.mutable_unchecked<1>();
        for (std::size_t i = 0; i < r.result.log.size(); ++i) v(static_cast<py::ssize_t>(i)) = r.result.log[i].t_s;
        return a;
      }, "log times, s (100 Hz; empty with log=False)")
      .def_property_readonly("position", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.state.p_W; }); })
      .def_property_readonly("velocity", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.state.v_W; }); })
      .def_property_readonly("omega", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.state.omega_B; }); },
                             "body rates, rad/s")
      .def_property_readonly("quaternion", [](const SimRun& r) {
        Array a({static_cast<py::ssize_t>(r.result.log.size()), py::ssize_t{4}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.result.log.size(); ++i) {
          const Eigen::Quaterniond& q = r.result.log[i].state.q_WB;
          const auto row = static_cast<py::ssize_t>(i);
          v(row, 0) = q.w();
          v(row, 1) = q.x();
          v(row, 2) = q.y();
          v(row, 3) = q.z();
        }
        return a;
      }, "(N, 4) body to world, w x y z")
      .def_property_readonly("setpoint_position", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.setpoint.position_W; }); })
      .def_property_readonly("setpoint_velocity", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.setpoint.velocity_W; }); })
      .def_property_readonly("reference", [](const SimRun& r) { return column3(r.result.log, [](const sim::LogSample& l) { return l.reference_W; }); },
                             "the trajectory at t (double precision)")
      .def_property_readonly("motors", [](const SimRun& r) {
        Array a({static_cast<py::ssize_t>(r.result.log.size()), py::ssize_t{4}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.result.log.size(); ++i) {
          for (py::ssize_t k = 0; k < 4; ++k) v(static_cast<py::ssize_t>(i), k) = r.result.log[i].command_N[k];
        }
        return a;
      }, "(N, 4) motor commands M1..M4, N")
      .def("__repr__", [](const SimRun& r) {
        std::ostringstream s;
        s << std::setprecision(4) << "<cfplan.SimResult " << sim::flightStatusName(r.result.status) << " (" << r.controller << ", vehicle "
          << r.vehicle << "): max " << r.result.max_position_error_m << " m, rms " << r.result.rms_position_error_m << " m>";
        return s.str();
      });

  m.def(
      "simulate",
      [](const TrajectoryHandle& t, const std::string& controller, const MissionHandle* mission, const std::optional<std::string>& vehicle,
         double timescale, const py::object& offset, double tolerance, std::uint64_t seed, double initial_error, double mass_scale,
         double thrust_scale, double position_noise, double velocity_noise, double latency, const std::string& motor_model,
         std::optional<double> motor_tau, bool ground_effect, const py::object& wind, bool log) {
        return simulate(t, controller, mission, vehicle, timescale, offset, tolerance, seed, initial_error, mass_scale, thrust_scale,
                        position_noise, velocity_noise, latency, motor_model, motor_tau, ground_effect, wind, log);
      },
      py::arg("trajectory"), py::arg("controller") = "mellinger", py::kw_only(), py::arg("mission") = py::none(),
      py::arg("vehicle") = py::none(), py::arg("timescale") = 1.0, py::arg("offset") = py::none(), py::arg("tolerance") = 0.15,
      py::arg("seed") = 1, py::arg("initial_error") = 0.0, py::arg("mass_scale") = 1.0, py::arg("thrust_scale") = 1.0,
      py::arg("position_noise") = 0.0, py::arg("velocity_noise") = 0.0, py::arg("latency") = 0.0, py::arg("motor_model") = "first",
      py::arg("motor_tau") = py::none(), py::arg("ground_effect") = false, py::arg("wind") = py::none(), py::arg("log") = true,
      "Flies the trajectory closed loop as `cfplan simulate` does (1 kHz loop, Mellinger or Lee, seeded perturbations),\n"
      "with the same options under the flags' names. `mission` gives the vehicle, the floor and the obstacles.\n"
      "Deterministic: the same input and seed give the same result.");

  py::class_<fleet::PairSeparation>(m, "PairSeparation", "The closest approach of one pair (scaled distance; >= 2 is separated).")
      .def_property_readonly("verdict", [](const fleet::PairSeparation& p) { return std::string(verdictName(p.verdict)); })
      .def_readonly("peak", &fleet::PairSeparation::lower_bound, "certified lower bound of the scaled distance")
      .def_readonly("attained", &fleet::PairSeparation::attained, "the smallest scaled distance found, at time_s")
      .def_readonly("time_s", &fleet::PairSeparation::time_s)
      .def_readonly("euclidean_m", &fleet::PairSeparation::euclidean_m)
      .def_readonly("first", &fleet::PairSeparation::first, "index of the first drone")
      .def_readonly("second", &fleet::PairSeparation::second);

  py::class_<FleetReport>(m, "FleetReport", "What cfplan.check_fleet() returns: `cfplan check --fleet --json`'s fleet part.")
      .def_property_readonly("status", [](const FleetReport& f) { return std::string(cli::fleetStatusName(f.certificate.verdict)); })
      .def_property_readonly("verdict", [](const FleetReport& f) { return std::string(verdictName(f.certificate.verdict)); })
      .def_property_readonly("separated", [](const FleetReport& f) { return f.certificate.verdict == Verdict::kSatisfied; })
      .def_property_readonly("peak", [](const FleetReport& f) -> py::object {
        return f.certificate.has_pair ? py::object(py::float_(f.certificate.closest.lower_bound)) : py::none();
      }, "certified lower bound of the closest pair's scaled distance")
      .def_property_readonly("attained", [](const FleetReport& f) -> py::object {
        return f.certificate.has_pair ? py::object(py::float_(f.certificate.closest.attained)) : py::none();
      })
      .def_property_readonly("limit", [](const FleetReport&) { return fleet::kSeparationLimit; })
      .def_property_readonly("time_s", [](const FleetReport& f) -> py::object {
        return f.certificate.has_pair ? py::object(py::float_(f.certificate.closest.time_s)) : py::none();
      })
      .def_property_readonly("pair", [](const FleetReport& f) -> py::object {
        return f.certificate.has_pair ? pairIds(f, f.certificate.closest) : py::none();
      }, "ids of the closest pair")
      .def_property_readonly("euclidean_m", [](const FleetReport& f) -> py::object {
        return f.certificate.has_pair ? py::object(py::float_(f.certificate.closest.euclidean_m)) : py::none();
      })
      .def_property_readonly("radii_m", [](const FleetReport& f) { return vec3(f.certificate.model.radii_m); })
      .def_property_readonly("margin_m", [](const FleetReport& f) { return f.certificate.model.margin_m; })
      .def_property_readonly("duration_s", [](const FleetReport& f) { return f.certificate.duration_s; })
      .def_property_readonly("pairs_total", [](const FleetReport& f) { return f.certificate.pairs_total; })
      .def_property_readonly("pairs_pruned", [](const FleetReport& f) { return f.certificate.pairs_pruned; })
      .def_property_readonly("ids", [](const FleetReport& f) { return f.ids; })
      .def_property_readonly("pairs", [](const FleetReport& f) {
        py::list l;
        for (const fleet::PairSeparation& p : f.certificate.pairs) {
          py::dict d;
          d["pair"] = pairIds(f, p);
          d["verdict"] = verdictName(p.verdict);
          d["peak"] = p.lower_bound;
          d["attained"] = p.attained;
          d["time_s"] = p.time_s;
          d["euclidean_m"] = p.euclidean_m;
          l.append(d);
        }
        return l;
      }, "every pair closer than 3 (scaled), closest first, as the JSON's pairs[]")
      .def("__bool__", [](const FleetReport& f) { return f.certificate.verdict == Verdict::kSatisfied; })
      .def("__repr__", [](const FleetReport& f) {
        std::ostringstream s;
        s << std::setprecision(5) << "<cfplan.FleetReport " << cli::fleetStatusName(f.certificate.verdict) << ", " << f.ids.size() << " drones";
        if (f.certificate.has_pair) {
          s << ", closest " << f.ids[f.certificate.closest.first] << "/" << f.ids[f.certificate.closest.second] << " scaled "
            << f.certificate.closest.attained << " at t = " << f.certificate.closest.time_s << " s";
        }
        s << ">";
        return s.str();
      });

  m.def("check_fleet", &checkFleet, py::arg("trajectories"), py::arg("radii") = std::vector<double>{0.12, 0.12, 0.30},
        py::arg("margin") = 0.0, py::arg("start_delays") = py::none(), py::arg("ids") = py::none(),
        "Certified separation of drones flying together (fleet/separation.hpp): each drone an ellipsoid with `radii`\n"
        "(RX, RY, RZ or RXY, RZ) plus `margin`, separated while the scaled distance stays >= 2, over the whole flight.\n"
        "`start_delays`: seconds after the fleet's start per drone. Trajectories as flown (offsets applied).");

  py::class_<FleetHandle>(m, "Fleet", "The drones of a fleet manifest (NAME.fleet.json), each as flown: its timescale and relative start applied.")
      .def_property_readonly("manifest", [](const FleetHandle& f) { return f.manifest; })
      .def_property_readonly("ids", [](const FleetHandle& f) {
        std::vector<std::string> ids;
        for (const auto& d : f.drones) ids.push_back(d.id);
        return ids;
      })
      .def_property_readonly("trajectories", [](const FleetHandle& f) { return f.flown; }, "as flown, in the manifest's order")
      .def_property_readonly("start_delays", [](const FleetHandle& f) {
        std::vector<double> s;
        for (const auto& d : f.drones) s.push_back(d.start_delay_s);
        return s;
      }, "s after the broadcast start")
      .def_property_readonly("group_masks", [](const FleetHandle& f) {
        std::vector<int> g;
        for (const auto& d : f.drones) g.push_back(d.group_mask);
        return g;
      })
      .def_property_readonly("files", [](const FleetHandle& f) {
        std::vector<std::string> p;
        for (const auto& d : f.drones) p.push_back(d.path);
        return p;
      }, "the file each drone flies")
      .def_property_readonly("radii_m", [](const FleetHandle& f) { return vec3(f.model.radii_m); })
      .def_property_readonly("margin_m", [](const FleetHandle& f) { return f.model.margin_m; })
      .def("check", &checkLoadedFleet, "The separation certificate with the manifest's model, as `cfplan check NAME.fleet.json`.")
      .def("__len__", [](const FleetHandle& f) { return f.drones.size(); })
      .def("__repr__", [](const FleetHandle& f) { return "<cfplan.Fleet " + f.manifest + ": " + std::to_string(f.drones.size()) + " drones>"; });

  m.def("load_fleet", &loadFleet, py::arg("path"), "Reads a fleet manifest (NAME.fleet.json) and the file each of its drones flies.");
}

}  // namespace cfplan::python
