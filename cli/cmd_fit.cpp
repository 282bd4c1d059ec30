// `cfplan fit POINTS.csv`: timed points (a Blender or mocap export) to the fewest degree-7
// pieces within a certified deviation, then certified and exported like a solve.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/terminal.hpp"
#include "cli/flight_advice.hpp"
#include "cli/json_util.hpp"
#include "cli/limit_option.hpp"
#include "cli/mission_reader.hpp"
#include "cli/plan_output.hpp"
#include "cli/simulation_run.hpp"
#include "cli/text.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/timed_points.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/fit.hpp"
#include "planner/verify.hpp"

namespace cfplan::cli {
namespace {

struct FitOptions {
  std::string points;
  std::string output_dir;
  double tolerance_m = 1e-3;
  double yaw_tolerance_rad = 1e-3;
  std::string formats;
  bool retime = false;
  double smooth_s = 0.0;
  bool no_report = false;
  bool simulate = false;
  std::string mission;
  std::string vehicle;
  std::vector<std::string> limits;
  std::string name;
};

// Certified at this timescale: the curve and every firmware table the mission writes.
bool certifiedAt(const Trajectory& t, double scale, const Mission& m) {
  const Trajectory stretched = t.stretched(scale);
  if (!checkFeasibility(stretched, m.vehicle, m.limits, m.flightVolume()).feasible()) return false;
  try {
    return planner::firmwareFailureTimes(stretched, m).empty();
  } catch (const InputError&) {
    return false;  // a table cannot hold it at this timescale
  }
}

// The smallest uniform timescale (the same path, played slower above 1, faster below)
// whose curve and tables certify: bisection to 0.5 %, the certified end kept. Nothing when
// even the slowest flight (24 h) does not certify.
std::optional<double> fastestCertifiedScale(const Trajectory& t, const Mission& m) {
  const double max_scale = kMaxFlightDuration_s / t.duration_s();
  double hi = 1.0, lo = 1.0;
  if (certifiedAt(t, 1.0, m)) {
    for (lo = 0.5; lo > 1e-3 && certifiedAt(t, lo, m); lo *= 0.5) hi = lo;
    if (lo <= 1e-3) return hi;
  } else {
    for (hi = 2.0; !certifiedAt(t, hi, m); hi *= 2.0) {
      lo = hi;
      if (hi >= max_scale) return std::nullopt;
    }
  }
  while (hi / lo > 1.005) {
    const double mid = std::sqrt(lo * hi);
    (certifiedAt(t, mid, m) ? hi : lo) = mid;
  }
  return hi;
}

int runFit(const FitOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  // (Below a micrometre the rounding of the certificate and of the float32 tables dominates.)
  if (!(o.tolerance_m >= 1e-6) || !std::isfinite(o.tolerance_m)) throw InputError("--tolerance " + fmt(o.tolerance_m) + ": expected at least 1e-6 m");
  if (!(o.yaw_tolerance_rad >= 1e-6) || !std::isfinite(o.yaw_tolerance_rad)) {
    throw InputError("--yaw-tolerance " + fmt(o.yaw_tolerance_rad) + ": expected at least 1e-6 rad");
  }
  if (!(o.smooth_s >= 0.0) || !std::isfinite(o.smooth_s) || o.smooth_s > 60.0) {
    throw InputError("--smooth " + fmt(o.smooth_s) + ": expected a window of 0 (no smoothing) to 60 s");
  }
  // The vehicle, limits, workspace, obstacles and output settings: a mission's, else the
  // defaults (cf21) with --vehicle and --limit on top, as in check.
  Mission mission;
  if (!o.mission.empty()) {
    mission = loadMissionOrThrow(o.mission);
  } else {
    mission.vehicle = *Vehicle::fromPreset("cf21");
  }
  if (!o.vehicle.empty()) {
    auto v = Vehicle::fromPreset(o.vehicle);
    if (!v) throw InputError("--vehicle " + o.vehicle + ": unknown preset, expected cf20, cf21 or cf21bl");
    mission.vehicle = *v;
  }
  for (const auto& l : o.limits) {
    const auto [key, value] = parseLimit(l);
    applyLimit(mission.limits, key, value);
  }
  mission.file = o.points;
  mission.name = o.name.empty() ? std::filesystem::path(o.points).stem().string() : o.name;
  if (!o.formats.empty()) mission.output.formats = parseFormats(o.formats, &mission.output.report);
  if (o.no_report) mission.output.report = false;
  const std::string dir = o.output_dir.empty() ? mission.output.directory : o.output_dir;
  requireOutputFolder(dir, o.output_dir.empty() ? (o.mission.empty() ? std::string("the default output folder") : o.mission + ": output.directory")
                                                : std::string("-o"));

  const firmware::TimedPoints points = firmware::readTimedPoints(readFile(o.points), o.points);
  std::vector<std::string> warnings;
  if (!points.ignored.empty()) {
    std::string names;
    for (const std::string& n : points.ignored) names += (names.empty() ? "" : ", ") + n;
    warnings.push_back("columns not read: " + names);
  }

  const auto t_fit = std::chrono::steady_clock::now();
  planner::FitOptions fit_options{o.tolerance_m, o.yaw_tolerance_rad};
  fit_options.smooth_window_s = o.smooth_s;
  const planner::FitResult fit = planner::fitTimedPoints(points.points, fit_options);
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_fit).count();
  if (fit.yaw_unwrapped) warnings.push_back("yaw wraps at +-pi in the file: unwrapped (the flight turns the short way)");
  if (fit.start_time_s != 0.0) warnings.push_back("the first point is at t = " + fmt(fit.start_time_s, 15) + " s: the flight starts there (t = 0)");

  // The timing: as given, or the fastest uniform timescale that certifies (--retime).
  const auto t_verify = std::chrono::steady_clock::now();
  double time_scale = 1.0;
  planner::Plan plan;
  plan.optimised.trajectory = fit.trajectory;
  planner::MissionWorld world;
  if (!mission.obstacles.empty()) world.world = geometry::CollisionWorld::fromMission(mission);
  if (o.retime) {
    const std::optional<double> scale = fastestCertifiedScale(fit.trajectory, mission);
    if (!scale) {
      throw PlanningError(o.points + ": no timescale up to 24 h certifies the path under the limits: " +
                          checkFeasibility(fit.trajectory, mission.vehicle, mission.limits, mission.flightVolume()).failedNames() +
                          " (a limit no timing can meet, e.g. the workspace)");
    }
    time_scale = *scale;
    plan.optimised.trajectory = fit.trajectory.stretched(time_scale);
  }
  const FlatState first = plan.optimised.trajectory.state(0.0);
  if (first.velocity_W.norm() > 0.05) {
    warnings.push_back("the flight starts moving (" + fmt(first.velocity_W.norm()) +
                       " m/s): the vehicle jumps to that speed when it starts; record or keyframe a rest first");
  }
  const FlatState end = plan.optimised.trajectory.state(plan.optimised.trajectory.duration_s());
  if (end.velocity_W.norm() > 0.05) {
    warnings.push_back("the flight ends moving (" + fmt(end.velocity_W.norm()) +
                       " m/s): the firmware then holds the last point and the vehicle overshoots it; record or keyframe a rest last");
  }
  plan.optimised.optimiser = "fit";
  plan.optimised.time_scale = time_scale;
  plan.certificate = planner::certifyPlan(mission, plan.optimised.trajectory, world);
  const double verify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_verify).count();
  if (!plan.certificate.report.feasible()) {
    std::string hint;
    if (!o.retime) {
      if (const auto scale = fastestCertifiedScale(fit.trajectory, mission)) {
        hint = "; --retime flies the same path in " + fmt(fit.trajectory.duration_s() * *scale) + " s (timescale " + fmt(*scale, 3) + ")";
      }
    }
    // Noisy points: a fit within a tolerance near the noise follows it, and flies it.
    const double scatter = fit.point_scatter_rms_m;
    if (scatter > 0.05 * o.tolerance_m) {
      const double suggested = std::ceil(50.0 * scatter * 1e4) / 1e4;  // 5 mm for 0.1 mm: it flew on a noisy demo recording
      hint += "; the points scatter " + fmt(scatter * 1e3, 3) + " mm rms about any smooth curve (noise?), and a fit within " +
              fmt(o.tolerance_m * 1e3, 3) + " mm follows it: try --tolerance " + fmt(std::max(suggested, 2.0 * o.tolerance_m), 3) +
              " or --smooth 0.2 (seconds: fit the smoothed points)";
    }
    throw Error(ExitCode::kInfeasible, o.points + ": the fitted flight (" + std::to_string(fit.trajectory.size()) + " pieces, " +
                                           fmt(plan.optimised.trajectory.duration_s()) + " s) is not certified: " +
                                           planner::failedChecks(plan.certificate.report) + hint + "; nothing written");
  }

  const auto t_export = std::chrono::steady_clock::now();
  PlanReportScene scene;
  const std::size_t step = std::max<std::size_t>(1, points.points.size() / 2000);  // the points, thinned for the picture
  for (std::size_t i = 0; i < points.points.size(); i += step) scene.route_W.push_back(points.points[i].p_W);
  if (scene.route_W.back() != points.points.back().p_W) scene.route_W.push_back(points.points.back().p_W);
  const PlanOutputs written = writePlanOutputs(plan, mission, o.points, dir, mission.solver.seed, o.simulate, scene, /*planner_flight=*/false);
  const double export_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_export).count();
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (g.json) {
    Json checks = Json::array();
    for (const auto& c : plan.certificate.report.checks) checks.push_back(toJson(c));
    Json outputs = Json::array();
    for (const firmware::WriteResult& r : written.written) {
      for (const auto& f : r.files) outputs.push_back({{"format", formatName(f.format)}, {"path", f.path}, {"bytes", f.bytes}});
      if (r.manifest_path) outputs.push_back({{"format", "manifest"}, {"path", *r.manifest_path}, {"bytes", std::filesystem::file_size(*r.manifest_path)}});
    }
    if (written.report_path) outputs.push_back({{"format", "report"}, {"path", *written.report_path}, {"bytes", std::filesystem::file_size(*written.report_path)}});
    for (const firmware::WriteResult& r : written.written) {
      if (const std::string w = uploadWarning(r); !w.empty()) warnings.push_back(w);
    }
    Json doc = {{"input", o.points},
                {"points", points.points.size()},
                {"has_yaw", points.has_yaw},
                {"pieces", plan.trajectory().size()},
                {"duration_s", plan.trajectory().duration_s()},
                {"start_time_s", fit.start_time_s},
                {"time_scale", time_scale},
                {"tolerance_m", o.tolerance_m},
                {"yaw_tolerance_rad", o.yaw_tolerance_rad},
                {"deviation_bound_m", fit.deviation_bound_m},
                {"yaw_deviation_bound_rad", fit.yaw_deviation_bound_rad},
                {"max_point_residual_m", fit.max_point_residual_m},
                {"rms_point_residual_m", fit.rms_point_residual_m},
                {"smooth_window_s", o.smooth_s > 0 ? Json(o.smooth_s) : Json(nullptr)},
                {"point_scatter_rms_m", fit.point_scatter_rms_m},
                {"feasible", plan.certificate.report.feasible()},
                {"checks", checks},
                {"min_clearance_m", plan.certificate.min_clearance_m ? Json(*plan.certificate.min_clearance_m) : Json(nullptr)},
                {"outputs", outputs},
                {"exported_checks", written.exported_checks},
                {"format_advice", written.format_advice ? Json(*written.format_advice) : Json(nullptr)},
                {"warnings", warnings},
                {"timings_s", {{"fit", fit_s}, {"verify", verify_s}, {"export", export_s}, {"total", total_s}}}};
    if (written.simulation) {
      Json sim_json = simulationFigures(written.simulation->result);
      sim_json["controller"] = "mellinger";
      sim_json["table"] = written.simulation->table;
      doc["simulation"] = sim_json;
    }
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  if (g.quiet) return 0;
  for (const std::string& w : warnings) err << "cfplan: warning: " << w << "\n";
  out << o.points << ": fitted and certified over the whole trajectory\n";
  out << "  points     " << points.points.size() << (points.has_yaw ? " (t, x, y, z, yaw)" : " (t, x, y, z; yaw 0)") << "\n";
  out << "  fit        " << plan.trajectory().size() << " pieces of degree 7 (C3 joins), deviation <= " << fmt(fit.deviation_bound_m * 1e3)
      << " mm certified against the tolerance " << fmt(o.tolerance_m * 1e3) << " mm" << (fit.smoothed ? " (from the smoothed points)" : "");
  if (points.has_yaw) out << "; yaw <= " << fmt(fit.yaw_deviation_bound_rad) << " rad";
  if (fit.smoothed) {
    out << "\n" << wrapText("  smoothed   ", "over " + fmt(o.smooth_s) + " s: the points lie within " + fmt(fit.max_point_residual_m * 1e3) +
                                             " mm of the fit (rms " + fmt(fit.rms_point_residual_m * 1e3) + " mm; their scatter " +
                                             fmt(fit.point_scatter_rms_m * 1e3) + " mm rms)");
  }
  out << "\n  timing     " << fmt(plan.trajectory().duration_s()) << " s"
      << (o.retime ? " (retimed: timescale " + fmt(time_scale, 3) + " of the given " + fmt(fit.trajectory.duration_s()) + " s)" : " as given") << "\n";
  out << "  peaks      ";
  const char* sep = "";
  for (const auto& c : plan.certificate.report.checks) {
    if (c.name == "continuity" || c.name == "workspace") continue;
    out << sep << c.name << " " << fmt(c.peak) << (c.lowerBound() ? " >= " : " <= ") << fmt(c.limit) << " " << c.unit;
    sep = ", ";
  }
  out << "\n  outputs   ";
  for (const auto& r : written.written) {
    for (const auto& f : r.files) out << " " << f.path << " (" << f.bytes << " B)";
    if (r.manifest_path) out << " " << *r.manifest_path;
  }
  if (written.report_path) out << " " << *written.report_path;
  if (const auto mass = controllerMassAdvice(mission.vehicle)) out << "\n  on board   " << *mass;
  if (written.format_advice) out << "\n  choice     " << *written.format_advice;
  for (const auto& r : written.written) {
    if (r.requires_firmware) out << "\n  firmware   " << formatName(r.files.front().format) << " " << r.firmware_note;
    if (const std::string w = uploadWarning(r); !w.empty()) out << "\n  warning    " << w;
  }
  if (written.simulation) {
    out << "\n  simulation " << sim::flightStatusName(written.simulation->result.status) << " (mellinger, " << written.simulation->table
        << "): " << simulationSummaryLine(written.simulation->result, 0.15);
    if (!written.simulation->result.message.empty()) out << "; " << written.simulation->result.message;
  }
  out << "\n  time       fit " << fmt(fit_s, 3) << " s, verify " << fmt(verify_s, 3) << " s, export " << fmt(export_s, 3) << " s, total "
      << fmt(total_s, 3) << " s\n";
  return 0;
}

}  // namespace

void setupFit(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* cmd = app.add_subcommand("fit", "fit timed points (t,x,y,z[,yaw] CSV) with the fewest degree-7 pieces, certify and export");
  cmd->add_option("POINTS", o->points, "timed points: CSV with a header t,x,y,z[,yaw] (seconds, metres, radians)")->required();
  cmd->add_option("-o,--output", o->output_dir, "output folder (default: the mission's output.directory, else out)");
  cmd->add_option("--tolerance", o->tolerance_m, "certified bound on the deviation from the points and the curve through them, m (default 0.001)")
      ->check(CLI::Validator(checkPositiveNumber, "M"));
  cmd->add_option("--yaw-tolerance", o->yaw_tolerance_rad, "certified bound on the yaw deviation, rad (default 0.001)")
      ->check(CLI::Validator(checkPositiveNumber, "RAD"));
  cmd->add_option("--formats", o->formats, "comma-separated formats, e.g. poly4d,csv,report (default: output.formats)");
  cmd->add_flag("--retime", o->retime, "keep the path, fly it at the fastest uniform timescale the limits certify");
  cmd->add_option("--smooth", o->smooth_s,
                  "noisy recordings: smooth the points over this many seconds first (local cubic), and certify the fit against the "
                  "smoothed curve; the residuals to the points are reported")
      ->option_text("SECONDS");
  cmd->add_flag("--no-report", o->no_report, "do not write report.html");
  cmd->add_flag("--simulate", o->simulate, "also fly the result closed loop (Mellinger) and report it");
  cmd->add_option("--mission", o->mission, "take vehicle, limits, workspace, obstacles and output settings from this mission file");
  cmd->add_option("--vehicle", o->vehicle, "vehicle preset: cf20, cf21 (default) or cf21bl");
  cmd->add_option("--limit", o->limits, "override a limit, KEY=VALUE with keys as in the mission's limits: (repeatable)");
  cmd->add_option("--name", o->name, "name of the flight and stem of the output files (default: the points file's stem)");
  cmd->callback([o, &state, &out, &err] { state.exit_code = runFit(*o, state.global, out, err); });
}

}  // namespace cfplan::cli
