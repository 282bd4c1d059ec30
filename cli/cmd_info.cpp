// `cfplan info TRAJ [--json]`: pieces, duration, degree per axis, continuity at the joins,
// bytes in each format, whether it fits the trajectory memory and how many blobs it needs;
// for a blob manifest, the whole sequence as one flight with its blobs and hand-overs.
#include <CLI/CLI.hpp>

#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <iomanip>
#include <ostream>

#include "cli/app.hpp"
#include "cli/fleet.hpp"
#include "cli/json_util.hpp"
#include "core/error.hpp"
#include "export/info.hpp"
#include "export/trajectory_io.hpp"

namespace cfplan::cli {
namespace {

struct InfoOptions {
  std::string input;
  std::string from;
  std::size_t memory_bytes = firmware::kTrajectoryMemoryBytes;
  double tolerance_mm = 2.0;
  double yaw_tolerance_deg = 0.5;
};

// A fleet manifest: every drone's file, start and flight, and the fleet's duration.
int runFleetInfo(const InfoOptions& o, const GlobalOptions& g, std::ostream& out) {
  const FleetInput fleet = fleetFromManifest(o.input);
  Json drones = Json::array();
  double end_s = 0.0;
  std::ostringstream text;
  text << std::setprecision(4);
  for (const FleetDroneInput& d : fleet.drones) {
    const firmware::LoadedTrajectory in = firmware::readTrajectoryFile(d.path);
    const double duration_s = in.trajectory.duration_s() * d.timescale;
    end_s = std::max(end_s, d.start_delay_s + duration_s);
    Json e = {{"id", d.id},          {"file", d.path},         {"format", formatName(in.format)}, {"pieces", in.trajectory.size()},
              {"duration_s", duration_s}, {"start_delay_s", d.start_delay_s}, {"timescale", d.timescale}, {"group_mask", d.group_mask}};
    e["blobs"] = in.manifest ? in.manifest->blobs.size() : 1;
    if (d.offset_W) e["offset_m"] = toJson(*d.offset_W);
    if (d.start_position_W) e["start_position_m"] = toJson(*d.start_position_W);
    drones.push_back(e);
    text << "  " << d.id << ": " << d.path << " (" << formatName(in.format) << ", " << in.trajectory.size() << " pieces, " << duration_s
         << " s";
    if (in.manifest) text << ", " << in.manifest->blobs.size() << " blobs";
    text << "), starts at +" << d.start_delay_s << " s, group mask " << static_cast<int>(d.group_mask)
         << (d.timescale != 1.0 ? ", timescale " + std::to_string(d.timescale) : "") << "\n";
  }
  const Eigen::Vector3d r = fleet.model.effectiveRadii_m();
  if (g.json) {
    out << Json{{"fleet",
                 {{"manifest", o.input},
                  {"drones", drones},
                  {"duration_s", end_s},
                  {"separation", {{"radii_m", toJson(Eigen::Vector3d(fleet.model.radii_m))}, {"margin_m", fleet.model.margin_m}}}}}}
               .dump(2)
        << "\n";
  } else if (!g.quiet) {
    out << std::setprecision(4) << o.input << ": fleet of " << fleet.drones.size() << " drones, " << end_s << " s until the last one ends; "
        << "separation ellipsoid " << r.x() << ", " << r.y() << ", " << r.z() << " m\n"
        << text.str();
  }
  return static_cast<int>(ExitCode::kSuccess);
}

int runInfo(const InfoOptions& o, const GlobalOptions& g, std::ostream& out) {
  if (o.from.empty() && isFleetManifestFile(o.input)) return runFleetInfo(o, g, out);
  std::optional<OutputFormat> from;
  if (!o.from.empty()) {
    from = parseOutputFormat(o.from);
    if (!from) throw InputError("--from " + o.from + ": expected poly4d, compressed, csv or json");
  }
  const firmware::LoadedTrajectory in = firmware::readTrajectoryFile(o.input, from);
  firmware::MemoryPlanOptions memory;
  memory.memory_bytes = o.memory_bytes;
  firmware::CompressedOptions compressed;
  compressed.position_tolerance_m = o.tolerance_mm / 1000.0;
  compressed.yaw_tolerance_rad = o.yaw_tolerance_deg * std::numbers::pi / 180.0;
  firmware::TrajectoryInfo info = firmware::computeInfo(in.trajectory, memory, compressed);
  info.manifest = in.manifest;  // a manifest: its blobs, regions and hand-overs as well
  if (g.json) {
    out << firmware::infoJson(info, o.input);
  } else if (!g.quiet) {
    out << firmware::infoText(info, o.input);
  }
  return static_cast<int>(ExitCode::kSuccess);
}

}  // namespace

void setupInfo(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  (void)err;  // errors travel as exceptions to runMain, which prints them
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "pieces, duration, continuity, bytes per format, memory fit of a trajectory file");
  cmd->add_option("TRAJ", o->input, "trajectory file: .csv, .bin/.poly4d, .cbin (compressed), .json, or a blob manifest (.manifest.json)")->required();
  cmd->add_option("--from", o->from, "input format when the extension does not tell");
  cmd->add_option("--memory-bytes", o->memory_bytes, "trajectory memory, bytes (default 4096, at least 264): longer flights are split into blobs of half of it")
      ->check(CLI::Range(OutputSettings::kMinMemoryBytes, OutputSettings::kMaxMemoryBytes));
  cmd->add_option("--tolerance-mm", o->tolerance_mm, "compressed tolerance used for the verdict (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--yaw-tolerance-deg", o->yaw_tolerance_deg, "compressed yaw tolerance, degrees (default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->callback([o, &state, &out] { state.exit_code = runInfo(*o, state.global, out); });
}

}  // namespace cfplan::cli
