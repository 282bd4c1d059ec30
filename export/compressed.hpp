#pragma once
// The firmware's compressed trajectory format (type 1, pptraj_compressed.c): an int16
// start point, then per piece a type byte, a uint16 duration in ms and absolute int16
// Bezier control points (P0 is the previous piece's decoded end), ended by a piece of
// duration 0. Positions in mm, yaw in tenths of a degree (firmware 2026.08 and later).
#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "core/trajectory.hpp"
#include "export/firmware_piece.hpp"

namespace cfplan::firmware {

inline constexpr std::size_t kCompressedStartBytes = 8;
inline constexpr std::size_t kCompressedTerminatorBytes = 3;
inline constexpr std::size_t kCompressedPieceHeaderBytes = 3;
inline constexpr int kCompressedMaxDurationMs = 65535;
inline constexpr double kCompressedPositionUnitsPerM = 1000.0;
/// Tenths of a degree per radian: the scale of firmware 2026.08 and later (PR #1661).
/// Older firmware read yaw with a scale of 0.1 and only a constant yaw of 0 works there.
inline constexpr double kCompressedYawUnitsPerRad = 1800.0 / std::numbers::pi;

struct CompressedOptions {
  double position_tolerance_m = 0.002;   ///< refuse when the certified position deviation exceeds this
  double yaw_tolerance_rad = 0.5 * std::numbers::pi / 180.0;  ///< the same for yaw (0.5 degree)
  /// Place P1 and P2 of a piece so that its decoded velocity and acceleration at the start
  /// equal the previous decoded piece's at its end, where the original is smooth there and
  /// the integer grid allows it within one unit of the exact control point.
  bool keep_join_continuity = true;
};

/// What the encoder did with one piece.
struct CompressedPieceReport {
  int duration_ms = 0;
  std::array<int, 4> bezier_degree{};       ///< 0, 1, 3 or 7 for x, y, z, yaw
  std::size_t bytes = 0;                    ///< header and body
  std::array<double, 4> deviation_bound{};  ///< certified |compressed - original| per axis (m, m, m, rad)
  std::array<bool, 4> velocity_matched{};   ///< P1 placed for C1 at the start join
  std::array<bool, 4> acceleration_matched{};  ///< P2 placed for C2 at the start join
};

/// A compressed blob and the certificate of how far it may be from the original.
///
/// The bound covers, in exact arithmetic: rounding of every control point (P0 included,
/// which is the carried float end of the previous piece), dropping power-basis terms below
/// 1e-9 when choosing the degree, and the time grid: pieces cover [round(S_i), round(S_i+1)]
/// in whole ms of *mission* time and replay the original piece in real time there, so the
/// only time error is in slivers of at most 0.5 ms at joins and at the end, bounded by a
/// Taylor sum over the original's derivative jumps. Per piece and axis the bound is
/// max_j |P_j - E_j| over the Bernstein control points of the stored and exact curves
/// (convex hull property), plus those terms. Not covered: the firmware's float32
/// arithmetic when it decodes and evaluates a piece (measured at about 1e-5 m).
struct CompressedEncoding {
  std::vector<std::uint8_t> bytes;          ///< start point, pieces, 3-byte terminator
  std::vector<CompressedPieceReport> pieces;
  double position_deviation_bound_m = 0.0;  ///< max over pieces of the Euclidean x/y/z bound
  double yaw_deviation_bound_rad = 0.0;
  double start_time_s = 0.0;                ///< first piece's start on the ms grid of the mission
  double duration_s = 0.0;                  ///< sum of the stored durations

  bool withinTolerance(const CompressedOptions& options) const {
    return position_deviation_bound_m <= options.position_tolerance_m && yaw_deviation_bound_rad <= options.yaw_tolerance_rad;
  }
};

/// The longest piece the encoders write: the duration field holds 65535 ms, and pieces
/// are placed on the mission's millisecond grid, so a little below it.
inline constexpr double kCompressedMaxPiece_s = 65.0;

/// `trajectory` with its longer pieces cut into equal parts that the format can hold (the
/// same curve); encodeCompressed, the memory plan and `info` encode this.
inline Trajectory compressedPieces(const Trajectory& trajectory) { return trajectory.withPiecesAtMost(kCompressedMaxPiece_s); }

/// Encodes pieces [first, last) of `trajectory` as one self-contained blob (its own start
/// point) on the millisecond grid of the whole trajectory, so that blobs played back to
/// back stay aligned with mission time. Never refuses on tolerance; throws InputError
/// (naming the piece) when a duration or a control point does not fit the format.
CompressedEncoding planCompressed(const Trajectory& trajectory, std::size_t first, std::size_t last,
                                  const CompressedOptions& options = {});

/// The whole trajectory (long pieces cut, see compressedPieces) as one blob; throws
/// InputError with the figures when the certified deviation exceeds the tolerance.
CompressedEncoding encodeCompressed(const Trajectory& trajectory, const CompressedOptions& options = {});

/// Throws InputError ("... exceeds the tolerance ...") with both figures when `encoding`
/// is not within `options`' tolerances; `what` names the output in the message.
void requireWithinTolerance(const CompressedEncoding& encoding, const CompressedOptions& options, const std::string& what);

/// Bytes of a piece with this type byte: header plus 2 bytes per stored control point.
std::size_t compressedPieceBytes(std::uint8_t type);

/// Decodes one piece as the firmware does: per axis, control points [previous_end,
/// stored / scale] in float, Bezier to power basis, stretched to the duration in seconds.
/// `points` holds the stored values in x, y, z, yaw order (as many as the type asks for).
FirmwarePiece decodeCompressedPiece(const std::array<float, 4>& previous_end, std::uint8_t type,
                                    std::uint16_t duration_ms, const std::vector<std::int16_t>& points);

/// A compressed blob as the firmware walks it.
struct CompressedBlob {
  std::array<float, 4> start{};       ///< decoded start point (m, m, m, rad)
  std::vector<FirmwarePiece> pieces;  ///< decoded float pieces
  std::size_t bytes_used = 0;         ///< through the terminator
};

/// Reads a compressed blob. Errors name `source`, the piece and the byte offset: shorter
/// than the start point, truncated header or body, no terminator, no pieces, non-zero
/// bytes after the terminator (zero padding is accepted).
CompressedBlob decodeCompressedBlob(const std::vector<std::uint8_t>& bytes, const std::string& source);

/// decodeCompressedBlob's pieces widened to double.
Trajectory decodeCompressed(const std::vector<std::uint8_t>& bytes, const std::string& source);

}  // namespace cfplan::firmware
