// `cfplan info TRAJ [--json]`: pieces, duration, degree per axis, continuity at the joins,
// bytes in each format, whether it fits the trajectory memory and how many blobs it needs;
// for a blob manifest, the whole sequence as one flight with its blobs and hand-overs.
#include <CLI/CLI.hpp>

#include <memory>
#include <numbers>
#include <optional>
#include <ostream>

#include "cli/app.hpp"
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

int runInfo(const InfoOptions& o, const GlobalOptions& g, std::ostream& out) {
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
  cmd->add_option("--memory-bytes", o->memory_bytes, "trajectory memory, bytes (default 4096): longer flights are split into blobs of half of it")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance-mm", o->tolerance_mm, "compressed tolerance used for the verdict (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--yaw-tolerance-deg", o->yaw_tolerance_deg, "compressed yaw tolerance, degrees (default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->callback([o, &state, &out] { state.exit_code = runInfo(*o, state.global, out); });
}

}  // namespace cfplan::cli
