// `cfplan export TRAJ --to FORMAT -o OUT`: convert any readable trajectory file into any
// writable format; firmware formats are split into blobs (with a manifest) when they do
// not fit the trajectory memory, and compressed output is refused beyond its tolerance.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>

#include "cli/app.hpp"
#include "cli/json_util.hpp"
#include "cli/terminal.hpp"
#include "core/error.hpp"
#include "core/firmware_version.hpp"
#include "export/c_header.hpp"
#include "export/trajectory_io.hpp"

namespace cfplan::cli {
namespace {

struct ExportOptions {
  std::string input;
  std::string to;
  std::string from;
  std::string output;
  std::size_t memory_bytes = firmware::kTrajectoryMemoryBytes;
  double tolerance_mm = 2.0;
  double yaw_tolerance_deg = 0.5;
  std::string symbol;
  bool manifest = false;
  std::string firmware = "current";  // --firmware: the release the tables are for
  double timescale = 1.0;            // --timescale: the start timescale the manifest's times are for
};

OutputFormat parseFormatFlag(const std::string& name, const char* flag) {
  const auto f = parseOutputFormat(name);
  if (!f) throw InputError(std::string(flag) + " " + name + ": expected poly4d, compressed, csv, json or header");
  return *f;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

int runExport(const ExportOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const OutputFormat to = parseFormatFlag(o.to, "--to");
  std::optional<OutputFormat> from;
  if (!o.from.empty()) from = parseFormatFlag(o.from, "--from");
  const firmware::LoadedTrajectory in = firmware::readTrajectoryFile(o.input, from);

  firmware::WriteOptions w;
  w.metadata = in.metadata;
  w.memory.memory_bytes = o.memory_bytes;
  w.memory.source = o.input;
  w.compressed.position_tolerance_m = o.tolerance_mm / 1000.0;
  w.compressed.yaw_tolerance_rad = o.yaw_tolerance_deg * std::numbers::pi / 180.0;
  w.header_symbol = o.symbol.empty() ? std::filesystem::path(o.output).stem().string() : o.symbol;
  w.always_write_manifest = o.manifest;
  const auto target = parseFirmwareVersion(o.firmware);
  if (!target) throw InputError("--firmware " + o.firmware + ": expected " + kFirmwareVersionExpected);
  w.memory.firmware = *target;
  if (!std::isfinite(o.timescale) || o.timescale <= 0) throw InputError("--timescale: expected a positive number");
  if (o.timescale != 1.0 && to != OutputFormat::kPoly4d) {
    throw InputError("--timescale applies to poly4d blob manifests (the firmware plays compressed only at timescale 1; the other "
                     "formats carry no timing for the host)");
  }
  w.memory.timescale = o.timescale;
  const firmware::WriteResult r =
      withFileContext(o.input, o.output, [&] { return firmware::writeTrajectoryFile(o.output, in.trajectory, to, w); });

  // On stderr in either mode, as every warning (and in the JSON's "warnings").
  if (!r.upload_note.empty()) err << warningText(r.upload_note);
  if (g.json) {
    Json outputs = Json::array();
    for (const auto& f : r.files) outputs.push_back({{"format", formatName(f.format)}, {"path", f.path}, {"bytes", f.bytes}});
    Json doc = {{"input", o.input},
                {"input_format", formatName(in.format)},
                {"format", formatName(to)},
                {"pieces", in.trajectory.size()},
                {"duration_s", in.trajectory.duration_s()},
                {"blobs", r.blobs},
                {"outputs", outputs},
                {"manifest", r.manifest_path ? Json(*r.manifest_path) : Json(nullptr)},
                {"timescale", o.timescale},
                {"firmware_target", target->text()},
                {"requires_firmware", r.requires_firmware ? Json(r.requires_firmware->text()) : Json(nullptr)},
                {"warnings", r.upload_note.empty() ? Json::array() : Json::array({r.upload_note})}};
    if (r.position_deviation_bound_m) {
      doc["compressed"] = {{"position_deviation_bound_m", *r.position_deviation_bound_m},
                           {"yaw_deviation_bound_rad", *r.yaw_deviation_bound_rad},
                           {"position_tolerance_m", w.compressed.position_tolerance_m},
                           {"yaw_tolerance_rad", w.compressed.yaw_tolerance_rad}};
    }
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (!g.quiet) {
    out << o.input << " (" << formatName(in.format) << ", " << in.trajectory.size() << " pieces, "
        << number(in.trajectory.duration_s()) << " s) -> " << formatName(to) << "\n";
    for (const auto& f : r.files) out << "  wrote " << f.path << " (" << f.bytes << " bytes)\n";
    if (r.manifest_path) {
      out << "  wrote " << *r.manifest_path << " (manifest of " << r.blobs << " blobs, times at timescale " << number(o.timescale)
          << ")\n";
    }
    if (r.requires_firmware) out << "  " << r.firmware_note << "\n";
    if (r.position_deviation_bound_m) {
      out << "  certified quantisation deviation: " << number(*r.position_deviation_bound_m * 1000.0) << " mm, yaw "
          << number(*r.yaw_deviation_bound_rad * 180.0 / std::numbers::pi) << " deg (tolerance " << number(o.tolerance_mm)
          << " mm, " << number(o.yaw_tolerance_deg) << " deg)\n";
    }
  }
  return static_cast<int>(ExitCode::kSuccess);
}

}  // namespace

void setupExport(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "convert a trajectory file (csv, poly4d, compressed, json) to another format");
  cmd->add_option("TRAJ", o->input, "trajectory file: .csv, .bin/.poly4d, .cbin (compressed), .json, or a blob manifest (.manifest.json)")->required();
  cmd->add_option("--to", o->to, "output format: poly4d, compressed, csv, json, header")->required();
  cmd->add_option("-o,--output", o->output, "output file; a flight longer than the memory becomes OUT-<k>.ext plus OUT.<format>.manifest.json")
      ->required();
  cmd->add_option("--from", o->from, "input format when the extension does not tell");
  cmd->add_option("--memory-bytes", o->memory_bytes, "trajectory memory, bytes (default 4096, at least 264): longer flights are split into blobs of half of it")
      ->check(CLI::Range(OutputSettings::kMinMemoryBytes, OutputSettings::kMaxMemoryBytes));
  cmd->add_option("--tolerance-mm", o->tolerance_mm, "compressed: refuse when the certified position deviation exceeds this (default 2)")
      ->check(CLI::Validator(checkPositiveNumber, ""));
  cmd->add_option("--yaw-tolerance-deg", o->yaw_tolerance_deg, "compressed: the same for yaw, degrees (default 0.5)")
      ->check(CLI::Validator(checkPositiveNumber, ""));
  cmd->add_option("--symbol", o->symbol, "header: C identifier prefix (default: the output file's stem)");
  cmd->add_flag("--manifest", o->manifest, "poly4d/compressed: write the manifest even when one blob suffices");
  cmd->add_option("--firmware", o->firmware,
                  "the Crazyflie firmware release to fly it, YEAR.MONTH (default current, 2026.08): refuses what that release "
                  "cannot fly (before 2026.08: compressed with any non-zero yaw)");
  cmd->add_option("--timescale", o->timescale,
                  "poly4d: the startTrajectory timescale the host will use (> 1 slower); the manifest's times are flight times "
                  "at it (default 1)");
  cmd->callback([o, &state, &out, &err] { state.exit_code = runExport(*o, state.global, out, err); });
}

}  // namespace cfplan::cli
