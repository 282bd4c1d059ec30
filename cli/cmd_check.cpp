// `cfplan check TRAJ...`: certified feasibility of trajectory files, for people and for CI.
// A blob manifest is checked as the one flight its blobs make, plus its hand-overs.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <mutex>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/check_text.hpp"
#include "cli/flight_target.hpp"
#include "cli/report_builder.hpp"
#include "cli/fleet.hpp"
#include "cli/json_util.hpp"
#include "cli/text.hpp"
#include "cli/limit_option.hpp"
#include "cli/mission_reader.hpp"
#include "cli/flight_advice.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/feasibility.hpp"
#include "core/parallel.hpp"
#include "export/memory_plan.hpp"
#include "export/trajectory_io.hpp"
#include "geometry/clearance.hpp"
#include "geometry/world.hpp"

namespace cfplan::cli {
namespace {

struct CheckOptions {
  std::vector<std::string> files;
  std::string mission;
  std::string vehicle;
  std::string heading;
  std::vector<std::string> limits;  // KEY=VALUE
  std::string junit;
  std::string report;
  std::string from;
  int jobs = 0;
  double timescale = 1.0;
  bool timescale_given = false;  // else a manifest's recorded timescale applies
  std::string firmware;          // --firmware: the release it will be flown on
  std::string offset;  // X,Y,Z: check the trajectory as flown with a relative start there
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();
  std::string shard;   // K/N: check only this CI job's share of the files
  bool fast = false;   // verdicts only: peaks are looser upper bounds
  // Fleets: the files are drones flying together (or one fleet manifest names them).
  bool fleet = false;
  std::string separation;                 // RXY,RZ or RX,RY,RZ
  std::optional<double> separation_margin;
  std::optional<Eigen::Vector3d> start_position_W;  // a fleet drone's relative start from this point
};

/// Shard K of N (K 1-based, as CI matrices count).
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
};

Shard parseShard(const std::string& text) {
  const std::string usage = "--shard " + text + ": expected K/N with whole numbers 1 <= K <= N (K counts from 1, as CI matrices do), e.g. --shard 2/4";
  const auto slash = text.find('/');
  auto number = [&](const std::string& digits) {
    // Digits only: stoul would take "+2", " 2" and "-1" (as a huge number).
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) throw InputError(usage);
    return static_cast<std::size_t>(std::stoul(digits));
  };
  if (slash == std::string::npos) throw InputError(usage);
  const Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.index < 1 || s.index > s.count) throw InputError(usage);
  return s;
}

// Which files shard K/N checks: the given paths sorted byte-wise, then every index i with
// i mod N == K - 1, returned in the order given. Sorting makes the split independent of
// how the shell ordered the glob (locale, file system) and of the machine, as long as
// every job is given the same paths; round-robin over the sorted list gives every shard
// floor or ceil of files/N. A hash of the path would keep a file's shard when others are
// added, but its shard sizes vary binomially (several files apart for small fleets), and
// a CI matrix reruns every shard anyway.
std::vector<std::string> shardOf(const std::vector<std::string>& files, const Shard& shard) {
  std::vector<std::size_t> order(files.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return files[a] < files[b]; });
  std::vector<bool> mine(files.size(), false);
  for (std::size_t rank = 0; rank < order.size(); ++rank) mine[order[rank]] = rank % shard.count == shard.index - 1;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (mine[i]) out.push_back(files[i]);
  }
  return out;
}

enum class FileStatus { kFeasible, kInfeasible, kIndeterminate, kError };

const char* statusName(FileStatus s) {
  switch (s) {
    case FileStatus::kFeasible: return "feasible";
    case FileStatus::kInfeasible: return "infeasible";
    case FileStatus::kIndeterminate: return "indeterminate";
    case FileStatus::kError: return "error";
  }
  return "?";
}

struct FileResult {
  std::string file;
  FileStatus status = FileStatus::kError;
  std::string message;
  FeasibilityReport report;
  std::size_t pieces = 0;
  double duration_s = 0.0;
  double seconds = 0.0;  // wall time of the check, for JUnit
  std::string vehicle;
  std::string heading;
  // How to fix it, and what looks wrong (cli/flight_advice.hpp).
  TimescaleAdvice timescale_fix;
  bool compressed = false;
  bool blob_sequence = false;
  std::string limit_summary;
  std::vector<std::string> warnings;
  // For --report: what was checked.
  Trajectory flown;
  firmware::TrajectoryMetadata metadata;
  Vehicle vehicle_used;
  Limits limits_used;
  std::vector<double> blob_starts_s;
  TimescaleUse timescale;
  FirmwareUse firmware;
};

// What every file is checked against; fixed before any file is read, except that a cfplan
// JSON trajectory's own vehicle and limits apply when the command line names neither.
struct Setting {
  std::optional<Vehicle> vehicle;
  std::optional<HeadingConvention> heading;  ///< --heading, over any vehicle's own
  std::optional<Limits> limits;
  std::optional<FlightVolume> workspace;  ///< the mission's, faces kept at radius + clearance
  double floor_z_m = 0.0;                 ///< the mission's workspace floor, else z = 0
  std::optional<Eigen::Vector3d> mission_start_W;
  std::vector<std::pair<std::string, double>> limit_overrides;
  std::shared_ptr<const geometry::CollisionWorld> world;  ///< the mission's obstacles
  double required_clearance_m = 0.0;                       ///< vehicle radius + clearance
  std::optional<FirmwareVersion> firmware;                 ///< --firmware
};



FileResult checkOne(const std::string& path, const Setting& setting, const CheckOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  FileResult r;
  r.file = path;
  try {
    std::optional<OutputFormat> forced;
    if (!o.from.empty()) forced = parseOutputFormat(o.from);
    firmware::LoadedTrajectory loaded = firmware::readTrajectoryFile(path, forced);
    if (loaded.trajectory.empty()) throw InputError(path + ": the trajectory has no pieces");
    r.timescale = timescaleFor(loaded, o.timescale, o.timescale_given);
    const double timescale = r.timescale.timescale;
    if (loaded.format == OutputFormat::kCompressed && timescale != 1.0) {
      throw InputError(path + ": --timescale: the firmware starts compressed trajectories only at timescale 1 (ENOEXEC otherwise)");
    }
    Vehicle vehicle = setting.vehicle ? *setting.vehicle : *Vehicle::fromPreset("cf21");
    if (!setting.vehicle && loaded.metadata.vehicle) {
      vehicle = *loaded.metadata.vehicle;  // as planned: the mission's overrides and heading
    } else if (!setting.vehicle && loaded.metadata.vehicle_preset) {
      if (auto v = Vehicle::fromPreset(*loaded.metadata.vehicle_preset)) vehicle = *v;
    }
    if (setting.heading) vehicle.heading = *setting.heading;
    Limits limits = setting.limits ? *setting.limits : loaded.metadata.limits.value_or(Limits{});
    for (const auto& [k, v] : setting.limit_overrides) applyLimit(limits, k, v);
    Trajectory flown = timescale == 1.0 ? loaded.trajectory : loaded.trajectory.stretched(timescale);
    if (o.start_position_W) flown = flown.translated(*o.start_position_W - flown.segment(0).position(0.0));
    if (!o.offset_W.isZero()) flown = flown.translated(o.offset_W);
    firmware::requireFlyableDuration(flown, path + " at timescale " + fmt(timescale, 6));
    r.pieces = flown.size();
    r.duration_s = flown.duration_s();
    r.vehicle = vehicle.preset;
    r.heading = headingName(vehicle.heading);
    FeasibilityOptions feasibility;
    feasibility.refine_peaks = !o.fast;
    r.report = checkFeasibility(flown, vehicle, limits, setting.workspace, feasibility);
    r.flown = flown;
    r.metadata = loaded.metadata;
    r.vehicle_used = vehicle;
    r.limits_used = limits;
    if (loaded.manifest) {
      // Manifest times are at its recorded timescale.
      for (const auto& b : loaded.manifest->blobs) r.blob_starts_s.push_back(b.start_time_s / loaded.manifest->timescale * timescale);
      const std::string late = firmware::lateStartNote(firmware::lateStarts(r.blob_starts_s, loaded.manifest->upload_margin_s),
                                                       loaded.manifest->upload_margin_s);
      if (!late.empty()) r.warnings.push_back(late);
    }
    if (setting.world) r.report.checks.push_back(geometry::certifyClearance(flown, *setting.world, setting.required_clearance_m));
    if (loaded.manifest) {
      for (const LimitCheck& c : firmware::handoverChecks(*loaded.manifest, flown)) r.report.checks.push_back(c);
    }
    r.firmware = firmwareFor(loaded, setting.firmware);
    if (r.firmware.failed) {
      LimitCheck c = *r.firmware.failed;
      c.time_s *= timescale;
      r.report.checks.push_back(c);
    }
    switch (r.report.overall()) {
      case Verdict::kSatisfied: r.status = FileStatus::kFeasible; break;
      case Verdict::kViolated: r.status = FileStatus::kInfeasible; break;
      case Verdict::kIndeterminate: r.status = FileStatus::kIndeterminate; break;
    }
    if (r.status != FileStatus::kFeasible) {
      // The timescale it was checked at, whichever set it (--timescale, a manifest), and the
      // flight at timescale 1 where it flies (offset applied).
      const double checked = flown.duration_s() / loaded.trajectory.duration_s();
      const Trajectory as_written = checked == 1.0 ? flown : flown.stretched(1.0 / checked);
      r.timescale_fix = minTimescale(as_written, vehicle, limits, setting.workspace, r.report, checked);
    }
    r.compressed = loaded.format == OutputFormat::kCompressed;
    r.blob_sequence = loaded.manifest.has_value();
    r.limit_summary = limitKindSummary(r.report);
    if (auto w = relativeStartWarning(flown, setting.floor_z_m, setting.mission_start_W)) r.warnings.push_back(*w);
    const std::string failed = r.report.failedNames();
    r.message = failed.empty() ? "every limit certified over the whole trajectory"
                               : std::string(r.status == FileStatus::kInfeasible ? "violated: " : "not certified: ") + failed;
    if (r.firmware.failed) r.message += "; " + r.firmware.problem;
  } catch (const Error& e) {
    r.status = FileStatus::kError;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = FileStatus::kError;
    r.message = std::string("cannot check: ") + e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string describeFailure(const LimitCheck& c) {
  std::ostringstream s;
  const bool lower = c.lowerBound();
  s << c.name << " " << verdictName(c.verdict) << ": ";
  if (c.verdict == Verdict::kViolated) {
    s << fmt(c.attained) << " " << c.unit << (lower ? " below the bound " : " above the limit ") << fmt(c.limit) << " " << c.unit
      << " at t = " << fmt(c.time_s) << " s (segment " << c.segment << ")";
  } else {
    s << "bounds reach " << fmt(c.peak) << " " << c.unit << " against the limit " << fmt(c.limit) << " " << c.unit
      << " near t = " << fmt(c.time_s) << " s (segment " << c.segment << "); the proof budget ran out";
  }
  return s.str();
}

// After the table: the failed limits by kind, the timescale that fixes it, the warnings.
void printAdvice(std::ostream& out, const FileResult& r) {
  if (r.status == FileStatus::kError) return;
  if (!r.limit_summary.empty()) out << wrapText("  limits     ", r.limit_summary) << "\n";
  const std::string fix = timescaleAdviceText(r.timescale_fix, r.compressed, r.blob_sequence);
  if (!fix.empty()) out << wrapText("  fix        ", fix) << "\n";
  for (const auto& w : r.warnings) out << wrapText("  warning    ", w) << "\n";
}

void printTable(std::ostream& out, const FileResult& r, const Terminal& term) {
  // Colour is added after the padding, so that the escape codes do not shift the columns.
  auto padded = [&](const std::string& word, std::size_t width) {
    return paintStatus(word, term) + std::string(word.size() < width ? width - word.size() : 1, ' ');
  };
  out << r.file << ": " << paintStatus(statusName(r.status), term);
  if (r.status == FileStatus::kError) {
    out << "\n  " << r.message << "\n";
    return;
  }
  out << " (" << r.pieces << " pieces, " << fmt(r.duration_s) << " s, vehicle " << r.vehicle << ", heading " << r.heading << ")\n";
  out << "  " << std::left << std::setw(18) << "check" << std::setw(10) << "kind" << std::setw(15) << "verdict" << std::right
      << std::setw(11) << "peak" << std::setw(11) << "limit" << std::setw(7) << " " << std::setw(10) << "at t (s)" << "\n";
  const LimitCheck* workspace = nullptr;
  for (const auto& raw : r.report.checks) {
    const LimitCheck c = forDisplay(raw, r.vehicle_used);  // thrust_min in newtons, as its name says
    if (c.name == "workspace") workspace = &raw;
    out << "  " << std::left << std::setw(18) << c.name << std::setw(10) << limitKind(c.name) << padded(verdictName(c.verdict), 15)
        << std::right << std::setw(11) << fmt(c.verdict == Verdict::kViolated ? c.attained : c.peak) << std::setw(11) << fmt(c.limit)
        << " " << std::left << std::setw(6) << c.unit << std::right << std::setw(10) << fmt(c.time_s) << "\n";
  }
  if (workspace) out << wrapText("  ", workspaceNote(*workspace)) << "\n";
  if (r.timescale.manifest_timescale || r.timescale.timescale != 1.0) out << wrapText("  ", timescaleLine(r.timescale)) << "\n";
  if (r.firmware.failed) out << wrapText("  ", r.firmware.problem) << "\n";
  else if (r.firmware.required) out << wrapText("  ", r.firmware.note) << "\n";
}

std::string junitXml(const std::vector<FileResult>& results, const std::optional<JunitSuite>& fleet_suite) {
  int failures = 0, errors = 0;
  double total = 0;
  for (const auto& r : results) {
    failures += (r.status == FileStatus::kInfeasible || r.status == FileStatus::kIndeterminate) ? 1 : 0;
    errors += r.status == FileStatus::kError ? 1 : 0;
    total += r.seconds;
  }
  std::ostringstream x;
  const int fleet_tests = fleet_suite ? fleet_suite->tests : 0, fleet_failures = fleet_suite ? fleet_suite->failures : 0;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"cfplan check\" tests=\"" << results.size() + static_cast<std::size_t>(fleet_tests) << "\" failures=\""
    << failures + fleet_failures << "\" errors=\"" << errors << "\" time=\"" << fmt(total, 6) << "\">\n";
  x << "  <testsuite name=\"cfplan.check\" tests=\"" << results.size() << "\" failures=\"" << failures << "\" errors=\""
    << errors << "\" skipped=\"0\" time=\"" << fmt(total, 6) << "\">\n";
  for (const auto& r : results) {
    x << "    <testcase classname=\"cfplan.check\" name=\"" << xmlEscape(r.file) << "\" time=\"" << fmt(r.seconds, 6) << "\"";
    if (r.status == FileStatus::kFeasible) {
      x << "/>\n";
      continue;
    }
    x << ">\n";
    if (r.status == FileStatus::kError) {
      x << "      <error message=\"" << xmlEscape(r.message) << "\" type=\"error\"/>\n";
    } else {
      std::string body;
      std::string first;
      for (const auto& c : r.report.checks) {
        if (c.ok()) continue;
        const std::string line = describeFailure(c);
        if (first.empty()) first = line;
        body += line + "\n";
      }
      x << "      <failure message=\"" << xmlEscape(first) << "\" type=\"" << statusName(r.status) << "\">" << xmlEscape(body)
        << "</failure>\n";
    }
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n";
  if (fleet_suite) {
    x << "  <testsuite name=\"cfplan.fleet\" tests=\"" << fleet_suite->tests << "\" failures=\"" << fleet_suite->failures
      << "\" errors=\"0\" skipped=\"0\">\n"
      << fleet_suite->xml << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

// The batch as pictures, failing files first (errors, violations, undecided, then feasible).
void stageBatchReport(StagedFiles& staged, const std::string& path, const std::vector<FileResult>& results, const std::optional<Mission>& mission,
                      const Setting& setting, const std::vector<report::Marker>& extra_markers = {},
                      const std::vector<std::string>& labels = {}, const std::string& fleet_verdict = "") {
  report::ReportInput in;
  in.title = "cfplan check: " + std::to_string(results.size()) + " file" + (results.size() == 1 ? "" : "s");
  if (!fleet_verdict.empty()) in.title += "; the fleet: " + fleet_verdict;  // each file may pass while the fleet does not
  if (mission) in.scene = sceneOf(*mission);
  in.vehicle = setting.vehicle.value_or(*Vehicle::fromPreset("cf21"));
  in.limits = setting.limits.value_or(Limits{});
  std::vector<const FileResult*> ordered;
  for (const auto& r : results) ordered.push_back(&r);
  auto rank = [](FileStatus s) {
    switch (s) {
      case FileStatus::kError: return 0;
      case FileStatus::kInfeasible: return 1;
      case FileStatus::kIndeterminate: return 2;
      case FileStatus::kFeasible: return 3;
    }
    return 4;
  };
  std::stable_sort(ordered.begin(), ordered.end(), [&](const FileResult* a, const FileResult* b) { return rank(a->status) < rank(b->status); });
  bool first_checked = true;
  for (const FileResult* r : ordered) {
    const std::size_t index = static_cast<std::size_t>(r - results.data());
    const std::string label = index < labels.size() ? labels[index] : r->file;
    report::Item item = reportItem(label + (r->status == FileStatus::kError ? ": " + r->message : ""), statusName(r->status), r->flown,
                                   r->report, r->metadata, r->vehicle_used, setting.world.get(), mission ? mission->clearance_m : 0.0,
                                   r->blob_starts_s);
    item.limits = r->limits_used;
    if (index < extra_markers.size() && !extra_markers[index].kind.empty()) item.markers.push_back(extra_markers[index]);
    if (r->status != FileStatus::kError && first_checked) {
      in.vehicle = r->vehicle_used;  // profiles are drawn against the first checked file's
      in.limits = r->limits_used;
      first_checked = false;
    }
    in.items.push_back(std::move(item));
  }
  stageReport(staged, path, in);
}

int runCheck(const CheckOptions& options, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  CheckOptions o = options;
  if (!o.offset.empty()) o.offset_W = parseVector3("--offset", o.offset);
  // Without a mission nothing is tied to a place: the limits hold the same anywhere.
  const std::string offset_note = !o.offset_W.isZero() && o.mission.empty()
                                      ? "--offset without --mission changes no verdict: the limits are translation-invariant (it moves "
                                        "the flight only against a mission's workspace and obstacles, and the relative-start warning)"
                                      : "";
  std::optional<Shard> shard;
  const std::size_t files_given = o.files.size();
  if (!o.shard.empty()) {
    shard = parseShard(o.shard);
    o.files = shardOf(o.files, *shard);
  }
  Setting setting;
  std::optional<Mission> mission;
  if (!o.mission.empty()) {
    mission = loadMissionOrThrow(o.mission);
    const Mission& m = *mission;
    setting.vehicle = m.vehicle;
    setting.limits = m.limits;
    setting.workspace = m.flightVolume();
    if (m.workspace) setting.floor_z_m = m.workspace->min_W.z();
    setting.mission_start_W = m.start.position_W;
    if (!m.obstacles.empty()) {
      setting.world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(m));
      setting.required_clearance_m = m.vehicle.radius_m + m.clearance_m;
    }
  }
  if (!o.vehicle.empty()) {
    auto v = Vehicle::fromPreset(o.vehicle);
    if (!v) throw InputError("--vehicle " + o.vehicle + ": unknown preset, expected cf20, cf21 or cf21bl");
    setting.vehicle = *v;
  }
  if (!o.heading.empty()) {
    setting.heading = parseHeading(o.heading);
    if (!setting.heading) throw InputError("--heading " + o.heading + ": expected firmware (x_C, the default) or seed (y_C)");
  }
  for (const auto& l : o.limits) setting.limit_overrides.push_back(parseLimit(l));
  if (!std::isfinite(o.timescale) || o.timescale <= 0) throw InputError("--timescale must be a positive number");
  if (!o.firmware.empty()) {
    setting.firmware = parseFirmwareVersion(o.firmware);
    if (!setting.firmware) throw InputError("--firmware " + o.firmware + ": expected " + kFirmwareVersionExpected);
  }
  if (!o.from.empty() && !parseOutputFormat(o.from)) {
    throw InputError("--from " + o.from + ": unknown format, expected poly4d, compressed, csv or json");
  }

  // A fleet: the files given (--fleet), or the drones of one fleet manifest, each with its
  // own start; every file is checked alone first, then every pair for separation.
  std::optional<FleetInput> fleet_in;
  const bool fleet_manifest = o.files.size() == 1 && isFleetManifestFile(o.files[0]);
  // What checkOne needs of each file's options: without the list of files, which copied
  // into every file's made the setup quadratic in the number of files.
  CheckOptions each = o;
  each.files.clear();
  std::vector<CheckOptions> per_file(o.files.size(), each);
  if (o.fleet || fleet_manifest) {
    if (shard) throw InputError("--shard splits files among CI jobs, but a fleet is checked whole: drop --shard or --fleet");
    for (const std::string& f : o.files) {
      if (o.files.size() > 1 && isFleetManifestFile(f)) throw InputError(f + ": a fleet manifest names every drone of its fleet: give it alone");
    }
    fleet_in = fleet_manifest ? fleetFromManifest(o.files[0]) : fleetFromFiles(o.files);
    fleet_in->model = separationFromFlags(o.separation, o.separation_margin, fleet_in->model);
    if (fleet_manifest) {
      o.files.clear();
      per_file.clear();
      for (const FleetDroneInput& d : fleet_in->drones) {
        CheckOptions od = each;
        if (!o.timescale_given) {
          od.timescale = d.timescale;  // --timescale overrides the manifest's
          od.timescale_given = true;   // (over a blob manifest's recorded one too, with its warning)
        }
        if (d.offset_W) od.offset_W += *d.offset_W;
        od.start_position_W = d.start_position_W;
        o.files.push_back(d.path);
        per_file.push_back(od);
      }
    }
  } else if (!o.separation.empty() || o.separation_margin) {
    throw InputError("--separation and --separation-margin apply to fleets: add --fleet, or check a fleet manifest");
  }

  std::vector<FileResult> results(o.files.size());
  // Files on the shared pool (-j 0 or none: one per available core).
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const bool progress = progressAllowed(g) && o.files.size() > 1;
  forEachIndex(o.files.size(), o.jobs > 0 ? static_cast<unsigned>(o.jobs) : 0u, [&](std::size_t i) {
    results[i] = checkOne(o.files[i], setting, per_file[i]);
    const std::size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      err << "\rchecked " << d << "/" << o.files.size() << " files" << std::flush;
    }
  });
  if (progress) err << "\r\033[K" << std::flush;

  int feasible = 0, infeasible = 0, indeterminate = 0, errors = 0;
  for (const auto& r : results) {
    switch (r.status) {
      case FileStatus::kFeasible: ++feasible; break;
      case FileStatus::kInfeasible: ++infeasible; break;
      case FileStatus::kIndeterminate: ++indeterminate; break;
      case FileStatus::kError: ++errors; break;
    }
  }
  if (!g.quiet) {
    for (const auto& r : results) {
      if (!r.timescale.warning.empty()) err << warningText(r.timescale.warning);
    }
  }
  // The fleet's separation, over what each drone flies as checked above.
  std::optional<fleet::SeparationCertificate> separation;
  std::vector<std::string> names;
  std::vector<report::Marker> closest_markers;
  if (fleet_in) {
    std::vector<fleet::FleetMember> members;
    for (std::size_t i = 0; i < results.size(); ++i) {
      names.push_back(fleet_in->drones[i].id);
      if (results[i].status != FileStatus::kError) members.push_back({names[i], results[i].flown, fleet_in->drones[i].start_delay_s});
    }
    if (members.size() == results.size()) separation = fleet::certifySeparation(members, fleet_in->model);
    if (separation && separation->has_pair) {
      const fleet::PairSeparation& c = separation->closest;
      closest_markers.resize(results.size());
      for (std::size_t i : {c.first, c.second}) {
        closest_markers[i] = {"closest_approach",
                              "closest approach: " + names[c.first] + " / " + names[c.second] + ", scaled " + fmt(c.attained, 5) + ", " +
                                  fmt(c.euclidean_m) + " m at t = " + fmt(c.time_s) + " s",
                              c.time_s, fleet::positionAt(members[i], c.time_s)};
      }
    }
  }
  std::optional<JunitSuite> fleet_suite;
  if (separation) fleet_suite = separationJunit(*separation, names);
  // The JUnit file and the report appear together or not at all: a JUnit file saying all
  // passed beside a report that failed to write would mislead CI.
  StagedFiles outputs;
  if (!o.junit.empty()) outputs.stage(o.junit, junitXml(results, fleet_suite));
  std::string fleet_verdict;
  if (fleet_in) {
    fleet_verdict = !separation ? "not certified (a drone's file has an error)"
                    : separation->verdict == Verdict::kSatisfied ? "separated"
                    : separation->verdict == Verdict::kViolated ? "too close"
                                                                : "separation undecided";
    if (separation && separation->has_pair) {
      const fleet::PairSeparation& c = separation->closest;
      fleet_verdict += " (closest " + names[c.first] + " / " + names[c.second] + ", scaled " + fmt(c.attained, 4) + " against 2, at t = " +
                       fmt(c.time_s) + " s)";
    }
  }
  if (!o.report.empty()) stageBatchReport(outputs, o.report, results, mission, setting, closest_markers, names, fleet_verdict);
  outputs.commit();

  if (g.json) {
    Json files = Json::array();
    for (const auto& r : results) {
      Json checks = Json::array();
      for (const auto& c : r.report.checks) checks.push_back(toJson(c));
      Json f = {{"file", r.file}, {"status", statusName(r.status)}, {"checks", checks}, {"message", r.message}};
      if (fleet_manifest) f["id"] = names[files.size()];
      if (r.status != FileStatus::kError) {
        f["pieces"] = r.pieces;
        f["duration_s"] = r.duration_s;
        f["vehicle"] = r.vehicle;
        f["heading"] = r.heading;
        addTimescaleJson(f, r.timescale);
        f["requires_firmware"] = r.firmware.required ? Json(r.firmware.required->text()) : Json(nullptr);
      }
      if (r.status != FileStatus::kError) {
        f["min_timescale"] = r.timescale_fix.min_timescale ? Json(*r.timescale_fix.min_timescale) : Json(nullptr);
        const std::string fix = timescaleAdviceText(r.timescale_fix, r.compressed, r.blob_sequence);
        f["fix"] = fix.empty() ? Json(nullptr) : Json(fix);
        f["limit_summary"] = r.limit_summary.empty() ? Json(nullptr) : Json(r.limit_summary);
      }
      // One list: the timescale's warning (addTimescaleJson) and the file's own.
      Json warnings = f.contains("warnings") ? f["warnings"] : Json::array();
      for (const std::string& w : r.warnings) warnings.push_back(w);
      f["warnings"] = warnings;
      files.push_back(f);
    }
    Json doc = {{"files", files},
                {"summary",
                 {{"files", results.size()},
                  {"feasible", feasible},
                  {"infeasible", infeasible},
                  {"indeterminate", indeterminate},
                  {"error", errors},
                  {"timescale", o.timescale}}}};
    if (fleet_in) {
      Json fl = {{"status", separation ? fleetStatusName(separation->verdict) : "error"}, {"drones", results.size()}};
      if (fleet_manifest) fl["manifest"] = fleet_in->manifest;
      if (separation) {
        const Json sep = separationJson(*separation, names);
        fl["separation"] = sep["separation"];
        fl["pairs"] = sep["pairs"];
      } else {
        fl["message"] = "not certified: a drone's file could not be checked";
      }
      doc["fleet"] = fl;
    }
    if (shard) {
      doc["summary"]["shard"] = {{"index", shard->index}, {"count", shard->count}, {"files_given", files_given},
                                 {"skipped", files_given - results.size()}};
    }
    if (!offset_note.empty()) doc["summary"]["notes"] = Json::array({offset_note});
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    for (const auto& r : results) {
      if (r.status == FileStatus::kError) {
        err << errorText(r.message);
      }
      if (!g.quiet) printTable(out, r, g.terminal);
      if (!g.quiet) printAdvice(out, r);
    }
    if (!g.quiet && results.size() > 1) {
      out << results.size() << " files: " << feasible << " feasible, " << infeasible << " infeasible, " << indeterminate
          << " indeterminate, " << errors << " error" << (errors == 1 ? "" : "s") << "\n";
    }
    if (fleet_in && !g.quiet) {
      if (separation) printSeparation(out, *separation, names);
      else out << "fleet: not certified: a drone's file could not be checked\n";
    }
    if (!g.quiet && shard) {
      out << "shard " << shard->index << "/" << shard->count << ": checked " << results.size() << " of " << files_given
          << " files given (" << files_given - results.size() << " left to the other shards)\n";
    }
    if (!g.quiet && !offset_note.empty()) out << "note: " << offset_note << "\n";
  }
  if (errors > 0) return static_cast<int>(ExitCode::kInvalidInput);
  if (infeasible + indeterminate > 0) return static_cast<int>(ExitCode::kInfeasible);
  if (separation && separation->verdict != Verdict::kSatisfied) return static_cast<int>(ExitCode::kInfeasible);
  return 0;
}

}  // namespace

void setupCheck(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "certified feasibility check of trajectory files (CSV, poly4d, compressed, JSON)");
  cmd->add_option("TRAJ", o->files, "trajectory files: .csv (Crazyswarm), .bin/.poly4d, .cbin/.compressed, .json, blob manifests (.manifest.json)")->required();
  cmd->add_option("--mission", o->mission, "take vehicle, limits and workspace from this mission file");
  cmd->add_option("--vehicle", o->vehicle, "vehicle preset: cf20, cf21 (default) or cf21bl");
  cmd->add_option("--heading", o->heading,
                  "attitude convention: firmware (x_C, as pptraj.c and its controllers fly; default) or seed (y_C)");
  // One KEY=VALUE per --limit: CLI11 let a vector option swallow the trajectory files after it.
  cmd->add_option("--limit", o->limits,
                  "override a limit, KEY=VALUE, one per flag (repeatable); keys: velocity (m/s), acceleration (m/s^2), "
                  "roll_pitch_rate (rad/s), yaw_rate (rad/s), tilt (rad), motor_thrust_fraction")
      ->allow_extra_args(false)
      ->take_all();
  cmd->add_option("--junit", o->junit, "also write a JUnit XML report (one testcase per file) to this file")
      ->check(CLI::Validator(checkFileName, "FILE"));
  cmd->add_option("--report", o->report, "also write an HTML report of the batch (failing files first), or an SVG picture (.svg)")
      ->check(CLI::Validator(checkFileName, "FILE"));
  cmd->add_option("--from", o->from, "read every file in this format: poly4d, compressed, csv or json");
  cmd->add_option("-j,--jobs", o->jobs, "files checked in parallel (default: one per core it may use, as nproc counts them)")->check(CLI::Validator(checkNonNegativeInteger, "N"));
  CLI::Option* timescale = cmd->add_option(
      "--timescale", o->timescale,
      "check as flown with the firmware's timescale (> 1 slower, < 1 faster; default 1, or a manifest's recorded timescale)");
  cmd->add_option("--firmware", o->firmware,
                  "the firmware release it will be flown on, YEAR.MONTH (e.g. 2025.02): what that release cannot fly is a "
                  "violation (before 2026.08: compressed yaw other than 0)");
  cmd->add_option("--offset", o->offset, "check the trajectory moved by X,Y,Z metres (the firmware's relative start)");
  cmd->add_flag("--fast", o->fast,
                "verdicts only: each limit stops once decided, so peaks are certified but looser upper bounds "
                "(default: peaks refined to 1e-4 of the limit)");
  cmd->add_option("--shard", o->shard,
                  "K/N: check only shard K (1..N) of N, so that N CI jobs given the same files check each exactly once "
                  "(the files sorted byte-wise, every N-th from the K-th)");
  cmd->add_flag("--fleet", o->fleet,
                "the files are one fleet flying together (one drone each, all started at t = 0): also certify the separation of "
                "every pair; a fleet manifest (.fleet.json) is a fleet without this flag");
  cmd->add_option("--separation", o->separation,
                  "RXY,RZ or RX,RY,RZ: each drone's ellipsoid radii in metres (default 0.12,0.30: 0.24 m side by side, 0.60 m "
                  "above each other, for the downwash)");
  cmd->add_option("--separation-margin", o->separation_margin, "metres added to every separation radius (default 0)");
  cmd->callback([o, timescale, &state, &out, &err] {
    o->timescale_given = timescale->count() > 0;
    state.exit_code = runCheck(*o, state.global, out, err);
  });
}

}  // namespace cfplan::cli
