#pragma once
// Splitting a trajectory into blobs that each fit the Crazyflie's trajectory memory, and
// the manifest a host script needs to upload and start them one after another.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/compressed.hpp"

namespace cfplan::firmware {

inline constexpr std::size_t kTrajectoryMemoryBytes = 4096;
inline constexpr int kTrajectorySlots = 31;  ///< ids 0..30

struct MemoryPlanOptions {
  std::size_t memory_bytes = kTrajectoryMemoryBytes;             ///< budget of one blob
  std::size_t trajectory_memory_bytes = kTrajectoryMemoryBytes;  ///< the firmware's whole buffer
};

/// One upload: consecutive pieces, encoded on their own.
struct Blob {
  std::size_t first_piece = 0;
  std::size_t piece_count = 0;
  std::vector<std::uint8_t> bytes;
  double start_time_s = 0.0;   ///< within the mission: start it when the previous blob ends
  double duration_s = 0.0;
  int trajectory_id = 0;       ///< suggested slot for the define command
  std::size_t upload_offset = 0;  ///< suggested byte offset in the trajectory memory
  std::optional<CompressedEncoding> compressed;  ///< certificate, compressed blobs only
};

struct MemoryPlan {
  OutputFormat format = OutputFormat::kPoly4d;  ///< poly4d or compressed
  MemoryPlanOptions options;
  /// Regions of the budget (rounded up to 4 bytes) that fit the trajectory memory side by
  /// side. With two or more, consecutive blobs alternate, so the next one can be uploaded
  /// while the current one flies; with one, the host uploads each after the previous ends.
  std::size_t regions = 1;
  std::vector<Blob> blobs;

  std::size_t totalBytes() const;
  double positionDeviationBound_m() const;  ///< compressed only (0 for poly4d)
  double yawDeviationBound_rad() const;
};

/// Pieces of 132 bytes that fit `memory_bytes` (31 for 4096).
std::size_t poly4dPiecesPerBlob(std::size_t memory_bytes);

/// Piece ranges [first, last) of the fewest consecutive compressed blobs within
/// `memory_bytes`, from an encoding of the whole trajectory (piece sizes do not change
/// when a range is encoded on its own). Throws InputError when one piece alone is too big.
std::vector<std::pair<std::size_t, std::size_t>> compressedBlobRanges(const CompressedEncoding& whole,
                                                                      std::size_t memory_bytes);

/// Greedy split into the fewest consecutive blobs within the budget. Compressed blobs use
/// the mission's millisecond grid and get their own start point, so each is checked against
/// the tolerance on its own. Throws InputError when one piece alone does not fit the budget,
/// when the format is not poly4d or compressed, or (compressed) when a blob is not within
/// the tolerance.
MemoryPlan planMemory(const Trajectory& trajectory, OutputFormat format, const MemoryPlanOptions& options = {},
                      const CompressedOptions& compressed = {});

/// JSON manifest: one entry per blob with file, format, bytes, pieces, duration, suggested
/// trajectory id and upload offset, and start time within the mission. `files[i]` names
/// blob i's file as the host should see it.
std::string manifestJson(const MemoryPlan& plan, const std::vector<std::string>& files);

}  // namespace cfplan::firmware
