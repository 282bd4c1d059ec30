#pragma once
// Read any trajectory file and write any format: the entry points `cfplan export`,
// `cfplan info` and `cfplan check` call.
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/compressed.hpp"
#include "export/json_trajectory.hpp"
#include "export/manifest.hpp"
#include "export/memory_plan.hpp"

namespace cfplan::firmware {

/// The format a file name implies: .csv, .bin/.poly4d (poly4d), .cbin/.compressed,
/// .json, .h/.hpp (header). Nothing for other extensions.
std::optional<OutputFormat> formatFromExtension(const std::string& path);

struct LoadedTrajectory {
  Trajectory trajectory;
  TrajectoryMetadata metadata;  ///< only the JSON format carries any
  OutputFormat format = OutputFormat::kJson;  ///< a manifest's: the blobs' format
  /// Set when the file was a blob manifest: the trajectory is then the whole sequence.
  std::optional<ManifestFlight> manifest;
};

/// InputError naming `source` when `trajectory` lasts longer than kMaxFlightDuration_s.
void requireFlyableDuration(const Trajectory& trajectory, const std::string& source);

/// Reads `bytes` (the contents of `source`) in `format`; a header cannot be read back.
/// Flights longer than kMaxFlightDuration_s are refused (InputError).
LoadedTrajectory parseTrajectory(const std::string& bytes, OutputFormat format, const std::string& source);

/// Reads a trajectory file in the format its extension implies, or `forced`. A blob
/// manifest (a name ending in .manifest.json, or JSON whose format is
/// "cfplan-blob-manifest") is read as the whole flight, see readManifest. Throws
/// InputError naming the file for an unknown extension or unreadable content.
LoadedTrajectory readTrajectoryFile(const std::string& path, std::optional<OutputFormat> forced = std::nullopt);

struct WriteOptions {
  TrajectoryMetadata metadata;
  MemoryPlanOptions memory;
  CompressedOptions compressed;
  std::string header_symbol = "cfplan_trajectory";
  bool always_write_manifest = false;  ///< a manifest even when one blob suffices
};

struct WrittenFile {
  std::string path;
  OutputFormat format = OutputFormat::kJson;
  std::size_t bytes = 0;
};

struct WriteResult {
  std::vector<WrittenFile> files;           ///< every data file, blobs in order
  std::optional<std::string> manifest_path;
  std::size_t blobs = 1;
  std::vector<double> blob_starts_s;        ///< poly4d / compressed: each blob's start in the flight
  std::optional<double> position_deviation_bound_m;  ///< compressed only
  std::optional<double> yaw_deviation_bound_rad;
  /// The oldest firmware that flies the table (compressed with non-zero yaw: 2026.08), and
  /// a one-line note saying why; nothing when every release does.
  std::optional<FirmwareVersion> requires_firmware;
  std::string firmware_note;
  /// Blobs whose upload window is empty (see LateStart), in one sentence; empty when none.
  std::string upload_note;
};

/// The content of `format` for the whole trajectory in one file (poly4d and compressed:
/// one blob, however large; compressed refuses beyond the tolerance; header: one array per
/// blob of the poly4d memory plan, see writeCHeader).
std::string serialiseTrajectory(const Trajectory& trajectory, OutputFormat format, const WriteOptions& options);

/// `<stem>.<format>.manifest.json` beside `path`: one manifest per firmware format.
std::string manifestPathFor(const std::string& path, OutputFormat format);

/// Writes `trajectory` to `path` in `format`, atomically (temp files, then renames). poly4d
/// and compressed trajectories that do not fit options.memory are split into blobs named
/// `<stem>-<k><ext>` beside `path`, with manifestPathFor(path, format). Files of an earlier
/// output with the same stem and format that the new one does not have (blobs beyond the
/// new count, the single file, the manifest) are removed, so the manifest and the files
/// agree. Throws InputError for input that the format cannot hold or that
/// options.memory.firmware cannot fly (nothing is written then) and OutputError when a
/// file cannot be written or removed.
WriteResult writeTrajectoryFile(const std::string& path, const Trajectory& trajectory, OutputFormat format,
                                const WriteOptions& options);

/// writeTrajectoryFile's files staged into `staged` (and the earlier outputs they make
/// stale marked for removal) without committing: several outputs appear together, or none.
WriteResult stageTrajectoryFile(StagedFiles& staged, const std::string& path, const Trajectory& trajectory, OutputFormat format,
                                const WriteOptions& options);

}  // namespace cfplan::firmware
