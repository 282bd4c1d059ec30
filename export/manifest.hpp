#pragma once
// Reading a blob manifest (NAME.<format>.manifest.json, written by export/memory_plan) back
// as one flight: every blob file decoded, the memory layout checked the way the firmware
// will use it, and the blobs joined into one trajectory for `info` and `check`.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/feasibility.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/memory_plan.hpp"

namespace cfplan::firmware {

/// One blob as the manifest describes it, with its decoded pieces.
struct ManifestBlob {
  std::string file;      ///< as written in the manifest
  std::string path;      ///< resolved against the manifest's folder
  std::size_t bytes = 0;
  std::size_t pieces = 0;
  std::size_t region = 0;
  int trajectory_id = 0;
  std::size_t upload_offset = 0;
  double start_time_s = 0.0;  ///< flight time at the manifest's timescale
  double duration_s = 0.0;    ///< at the manifest's timescale (the file's pieces times it)
  Trajectory trajectory;  ///< the blob as the firmware decodes it (timescale 1)
};

/// A hand-over: blob `blob` ends, blob `blob + 1` starts.
struct Handover {
  std::size_t blob = 0;
  std::size_t join = 0;  ///< join index in the joined flight
  double time_s = 0.0;
  double speed_mps = 0.0;          ///< largest speed on either side of the join
  double acceleration_mps2 = 0.0;  ///< largest |acceleration| on either side
  bool at_rest = false;            ///< isRestJoin with the default tolerance
};

struct ManifestFlight {
  std::string path;
  OutputFormat format = OutputFormat::kPoly4d;
  std::size_t memory_bytes = 0;
  std::vector<MemoryRegion> regions;
  std::vector<ManifestBlob> blobs;
  int version = kManifestVersion;
  /// The timescale its times were written for (version 2 manifests: 1).
  double timescale = 1.0;
  /// The host's wait after a start before the next upload (version 2 manifests: 0, none).
  double upload_margin_s = 0.0;
  std::optional<std::string> firmware_target;    ///< as recorded (version 3)
  std::optional<std::string> requires_firmware;  ///< as recorded (version 3; null: any release)
  Trajectory flight;  ///< every blob's pieces in order (timescale 1, as the files hold them)
  std::vector<Handover> handovers;
};

/// True for a file name ending in `.manifest.json` (any case).
bool isManifestName(const std::string& path);

/// True when `content` is JSON whose "format" is "cfplan-blob-manifest".
bool looksLikeManifest(const std::string& content);

/// The blob file names a manifest lists, as written (none when `content` is not one).
std::vector<std::string> manifestFileNames(const std::string& content);

/// A manifest's trajectory_format ("poly4d", "compressed"); empty when not a manifest.
std::string manifestTrajectoryFormat(const std::string& content);

/// Reads `content` (the text of the manifest at `path`) and every blob it names. Throws
/// InputError naming the manifest file and the field (`blobs[2].upload_offset: ...`) when
/// the manifest is malformed, a blob file is missing or unreadable or disagrees with it,
/// offsets leave their region, regions overlap or leave the memory, consecutive blobs share
/// a region or a trajectory id, or start times and durations do not add up.
ManifestFlight readManifest(const std::string& path, const std::string& content);

/// Hand-overs of a flight made of consecutive blobs with these piece counts.
std::vector<Handover> handoversOf(const Trajectory& flight, const std::vector<std::size_t>& blob_pieces);

/// A hand-over must be at rest: the firmware holds a finished blob's end point at zero
/// velocity until the next start arrives, so motion there becomes a step. The checks
/// `handover_speed` (1 cm/s, what the evaluator tests hold it to) and
/// `handover_acceleration` (0.5 m/s^2, the continuity check's) over every hand-over of
/// `flown`, the manifest's blobs one after another.
std::vector<LimitCheck> handoverChecks(const ManifestFlight& manifest, const Trajectory& flown);

}  // namespace cfplan::firmware
