#pragma once
// The firmware's uncompressed trajectory format (type 0, `struct poly4d` in pptraj.h):
// per piece 8 float32 coefficients each for x, y, z, yaw (ascending), then the duration,
// 132 bytes, little-endian, no padding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/trajectory.hpp"
#include "export/firmware_piece.hpp"

namespace cfplan::firmware {

inline constexpr std::size_t kPoly4dPieceBytes = 132;

/// The bytes of every piece of `trajectory`, back to back. Degree above 7 cannot occur
/// (a Polynomial has 8 coefficients). Throws InputError naming the piece when a value
/// does not fit a finite float32 or a duration rounds to 0 in float32.
std::vector<std::uint8_t> encodePoly4d(const Trajectory& trajectory);

/// The float32 pieces exactly as the firmware reads them from a poly4d blob. `source`
/// names the file in error messages, which give the piece and byte offset of the problem
/// (empty, size not a multiple of 132, NaN/inf, non-positive duration).
std::vector<FirmwarePiece> decodePoly4dPieces(const std::vector<std::uint8_t>& bytes, const std::string& source);

/// decodePoly4dPieces widened to double.
Trajectory decodePoly4d(const std::vector<std::uint8_t>& bytes, const std::string& source);

}  // namespace cfplan::firmware
