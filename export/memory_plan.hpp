#pragma once
// Splitting a trajectory into blobs that the Crazyflie can fly one after another, and the
// manifest a host script needs to upload, define and start them.
//
// The firmware reads the trajectory memory live at every evaluation (firmware-formats.md
// section 2), so a blob must never be written into bytes that the flying blob occupies,
// and it holds the end point of a finished trajectory at zero velocity until the next
// start command arrives. Hence:
// - a flight that fits the memory stays one blob (region 0, offset 0, id 0);
// - a longer one is double-buffered: two regions of at most half the memory, blob k in
//   region k mod 2 under trajectory id k mod 2, so the host uploads blob k + 1 while blob k
//   flies;
// - blobs are cut only at joins where the vehicle is at rest (v = a = j = 0, yaw rates too),
//   so that a start that comes late (radio latency) is a pause, not a velocity step;
// - blob k + 1 is written into region (k + 1) mod 2, blob k - 1's, no earlier than
//   upload_margin_s after blob k's start was sent. Until the firmware has processed that
//   start, blob k - 1 is still the active trajectory: it holds its end point by reading its
//   pieces (all their durations, then the last piece) from live memory at every
//   evaluation. cflib's start is fire-and-forget and memory writes travel on another CRTP
//   port (4, the high-level commander 8), so without the wait a write that overtakes the
//   start is flown at once (a 2.1 to 9.1 m setpoint jump measured on bundled missions).
// - every time in the plan and the manifest is flight time at `timescale` (the firmware
//   stretches each piece by it; the blob files always hold the timescale-1 pieces).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/firmware_version.hpp"
#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/compressed.hpp"

namespace cfplan::firmware {

inline constexpr std::size_t kTrajectoryMemoryBytes = 4096;
inline constexpr int kTrajectorySlots = 31;  ///< ids 0..30
inline constexpr std::size_t kDoubleBufferRegions = 2;
/// Version of the manifest layout (2: double-buffered regions, rest hand-overs, one
/// manifest per format named NAME.<format>.manifest.json; 3: times at the recorded
/// `timescale`, `upload_margin_s` in every upload window, the firmware target and the
/// release the tables need). Version 2 manifests still read: timescale 1, no margin.
inline constexpr int kManifestVersion = 3;
/// How long the host waits after sending blob k's start before it writes blob k + 1 over
/// blob k - 1 (see above). Radio delivery with retries and the firmware's queues take
/// milliseconds to a few hundred; 1 s leaves a wide margin and is still far below a
/// blob's duration (15 poly4d pieces between rests last several seconds).
inline constexpr double kUploadMargin_s = 1.0;

struct MemoryPlanOptions {
  /// The trajectory memory the blobs may use (the firmware's is 4096 bytes). A flight that
  /// fits it is one blob; a longer one is split into blobs of at most half of it.
  std::size_t memory_bytes = kTrajectoryMemoryBytes;
  /// Names the trajectory in error messages (the input file); empty: not named.
  std::string source;
  /// The firmware's start timescale the host will use (> 1 slower): every time in the plan
  /// is flight time at it. Compressed tables play only at 1.
  double timescale = 1.0;
  /// Wall-clock seconds between sending blob k's start and writing blob k + 1 (k >= 1).
  double upload_margin_s = kUploadMargin_s;
  /// The release the tables are for (recorded in the manifest; stageTrajectoryFile refuses
  /// what it cannot fly).
  FirmwareVersion firmware = kCurrentFirmware;
};

/// Pieces [first, last) of a trajectory.
struct PieceRange {
  std::size_t first = 0;
  std::size_t last = 0;
  std::size_t size() const { return last - first; }
};

/// One upload: consecutive pieces, encoded on their own.
struct Blob {
  std::size_t first_piece = 0;
  std::size_t piece_count = 0;
  std::vector<std::uint8_t> bytes;
  double start_time_s = 0.0;   ///< flight time at the plan's timescale: start it when the previous blob ends
  double duration_s = 0.0;     ///< at the plan's timescale
  std::size_t region = 0;      ///< k mod 2 when double-buffered
  int trajectory_id = 0;       ///< the define/start commands' id: k mod 2 when double-buffered
  std::size_t upload_offset = 0;  ///< byte offset in the trajectory memory (the region's start)
  /// The upload window in flight time: the region is free once blob k - 1's start has
  /// surely been processed, upload_margin_s after it was sent (blob k - 2, the region's
  /// previous tenant, is then no longer read); nothing for blobs 0 and 1, whose regions are
  /// free before take-off. When it is later than upload_before_s the host uploads then and
  /// starts blob k after the upload: a longer hover at the rest hand-over.
  std::optional<double> upload_after_s;
  double upload_before_s = 0.0;  ///< blob k must be uploaded and defined before it starts
  std::optional<CompressedEncoding> compressed;  ///< certificate, compressed blobs only
};

/// One part of the trajectory memory.
struct MemoryRegion {
  std::size_t offset_bytes = 0;
  std::size_t size_bytes = 0;
};

struct MemoryPlan {
  OutputFormat format = OutputFormat::kPoly4d;  ///< poly4d or compressed
  MemoryPlanOptions options;
  std::vector<MemoryRegion> regions;  ///< one (the whole memory) or two (double-buffered)
  std::vector<Blob> blobs;
  /// The oldest firmware release that flies the blobs as planned (compressed with a
  /// non-zero yaw: 2026.08); nothing when every release does.
  std::optional<FirmwareVersion> requires_firmware;

  bool doubleBuffered() const { return regions.size() > 1; }
  std::size_t totalBytes() const;
  double positionDeviationBound_m() const;  ///< compressed only (0 for poly4d)
  double yawDeviationBound_rad() const;
};

/// A blob whose upload window is empty: the blob before it flies for less than the upload
/// margin, so its region is free only after it should start. The host then uploads it and
/// starts it late: the vehicle hovers at the hand-over (at rest, so it is safe) `late_s`
/// longer than planned, and the rest of the flight comes that much later than the plan's
/// times (which a fleet's certified separation is about).
struct LateStart {
  std::size_t blob = 0;
  double start_s = 0.0;         ///< when the plan starts it
  double window_opens_s = 0.0;  ///< when its region is free: the previous blob's start plus the margin
  double late_s() const { return window_opens_s - start_s; }
};

/// The blobs (of starts `blob_starts_s`, in flight time) whose upload window is empty.
std::vector<LateStart> lateStarts(const std::vector<double>& blob_starts_s, double upload_margin_s);

/// One sentence on them for a warning (the longest extra hover, and how much later the
/// flight ends: the sum of them); empty when there are none.
std::string lateStartNote(const std::vector<LateStart>& late, double upload_margin_s);

/// Pieces of 132 bytes that fit `memory_bytes` (31 for 4096).
std::size_t poly4dPiecesPerBlob(std::size_t memory_bytes);

/// The regions of a double-buffered plan: poly4d regions hold whole pieces, so that their
/// offsets are multiples of 132 (Crazyswarm2's uploadTrajectory takes a piece offset) and
/// of 4 (the firmware casts the bytes to floats): 2 x 15 pieces = 2 x 1980 bytes for 4096.
/// Compressed regions are half the memory rounded down to 4 bytes (2 x 2048).
std::vector<MemoryRegion> doubleBufferRegions(OutputFormat format, std::size_t memory_bytes);

/// The rule for planners: the most poly4d pieces one double-buffered blob holds,
/// floor(floor(memory / 2) / 132) = 15 for 4096 bytes. A flight of more pieces than
/// poly4dPiecesPerBlob(memory) needs a rest join within every this many pieces.
std::size_t poly4dPiecesPerRegion(std::size_t memory_bytes);

/// Rest at a join: within these, velocity, acceleration and jerk (and the yaw rates) on
/// both sides count as zero. Relative to the sum of the magnitudes of the polynomial's
/// terms at that point (float32 coefficients evaluate to about 1e-7 of it), plus an
/// absolute floor for terms that are all zero.
struct RestTolerance {
  double relative = 1e-6;
  double absolute = 1e-9;  ///< m/s^k (rad/s^k for yaw)
};

/// True when the vehicle is at rest where piece `join` ends and piece `join + 1` starts.
bool isRestJoin(const Trajectory& trajectory, std::size_t join, const RestTolerance& tolerance = {});

/// isRestJoin for every join (size() - 1 entries).
std::vector<bool> restJoins(const Trajectory& trajectory, const RestTolerance& tolerance = {});

/// How a sequence of pieces was cut into blobs.
struct BlobSplit {
  std::vector<PieceRange> blobs;
  /// Set when no split exists: the pieces that one blob starting at the last cut could
  /// hold, none of whose joins may be cut. With `piece_too_big`, piece stuck->first alone
  /// is larger than the capacity.
  std::optional<PieceRange> stuck;
  bool piece_too_big = false;
};

/// Greedy split of pieces with the given sizes into the fewest blobs of at most
/// `capacity_bytes` (each blob also carries `overhead_bytes`), ending a blob only after a
/// piece i with `may_cut_after[i]` (size = pieces - 1). Each blob is packed as full as a
/// permitted cut allows, which gives the fewest blobs. The planner can call it with the
/// joins where it could stop to learn which ones must become rests.
BlobSplit splitAtJoins(const std::vector<std::size_t>& piece_bytes, const std::vector<bool>& may_cut_after,
                       std::size_t overhead_bytes, std::size_t capacity_bytes);

/// For the planner: the joins (join i is between piece i and i + 1) that must be rest joins
/// for a flight of `pieces` poly4d pieces to be flown blob by blob within `memory_bytes`:
/// none when it fits one blob, else after every poly4dPiecesPerRegion pieces (14, 29, 44,
/// ... for 4096 bytes). Rests there also serve the compressed format, whose pieces are
/// smaller (at most 59 bytes, so a 2048-byte region holds at least 34).
std::vector<std::size_t> poly4dRestJoins(std::size_t pieces, std::size_t memory_bytes);

/// Where planMemory cuts `pieces` (compressed: compressedPieces of the trajectory), whose
/// encoded sizes are `piece_bytes` plus `overhead_bytes` per blob.
struct BlobLayout {
  std::vector<MemoryRegion> regions;
  std::vector<PieceRange> blobs;
};

/// One blob in one region when everything fits options.memory_bytes, else the
/// double-buffered regions and splitAtJoins at the rest joins. Throws InputError as
/// planMemory does when no split exists.
BlobLayout layoutBlobs(const Trajectory& pieces, const std::vector<std::size_t>& piece_bytes, std::size_t overhead_bytes,
                       OutputFormat format, const MemoryPlanOptions& options);

/// One blob when the whole trajectory fits options.memory_bytes; otherwise double-buffered
/// blobs cut at rest joins. Compressed blobs use the mission's millisecond grid and get
/// their own start point, so each is checked against the tolerance on its own. Throws
/// InputError (naming options.source) when a piece alone does not fit a region, when the
/// trajectory must be split but has no rest join within reach (the message gives the piece
/// range and times), when the format is not poly4d or compressed, or (compressed) when a
/// blob is not within the tolerance.
MemoryPlan planMemory(const Trajectory& trajectory, OutputFormat format, const MemoryPlanOptions& options = {},
                      const CompressedOptions& compressed = {});

/// JSON manifest (version 3): the memory, its regions, the timescale, the upload margin, the
/// firmware target and requirement, and per blob the file, format, bytes, pieces, region,
/// trajectory id, upload offset, start time and duration in flight time at the timescale
/// and the upload window. `files[i]` names blob i's file as the host should see it (beside
/// the manifest).
std::string manifestJson(const MemoryPlan& plan, const std::vector<std::string>& files);

}  // namespace cfplan::firmware
