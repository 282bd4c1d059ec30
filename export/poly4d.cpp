#include "export/poly4d.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "export/detail/bytes.hpp"

namespace cfplan::firmware {
namespace {

// Six significant digits: std::to_string printed 1e-300 s as 0.000000.
std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

float toFloat32(double value, std::size_t piece, const std::string& what) {
  const auto f = static_cast<float>(value);
  if (!std::isfinite(f)) {
    throw InputError("piece " + std::to_string(piece) + ": " + what + " " + number(value) +
                     " does not fit a float32");
  }
  return f;
}

}  // namespace

std::vector<std::uint8_t> encodePoly4d(const Trajectory& trajectory) {
  std::vector<std::uint8_t> out;
  out.reserve(trajectory.size() * kPoly4dPieceBytes);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Segment& s = trajectory.segment(i);
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t k = 0; k < 8; ++k) {
        detail::putF32(out, toFloat32(s.axes[a].c[k], i,
                                      std::string(axisName(static_cast<Axis>(a))) + " coefficient " + std::to_string(k)));
      }
    }
    const float duration = toFloat32(s.duration_s, i, "duration");
    if (duration <= 0.0f) throw InputError("piece " + std::to_string(i) + ": duration " + number(s.duration_s) + " s is 0 in float32");
    detail::putF32(out, duration);
  }
  return out;
}

std::vector<FirmwarePiece> decodePoly4dPieces(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  if (bytes.empty()) throw InputError(source + ": empty poly4d file, expected pieces of 132 bytes");
  if (bytes.size() % kPoly4dPieceBytes != 0) {
    const std::size_t whole = bytes.size() / kPoly4dPieceBytes;
    throw InputError(source + ": " + std::to_string(bytes.size()) + " bytes is not a multiple of 132: piece " +
                     std::to_string(whole) + " at byte offset " + std::to_string(whole * kPoly4dPieceBytes) +
                     " is truncated");
  }
  std::vector<FirmwarePiece> pieces;
  const std::size_t count = bytes.size() / kPoly4dPieceBytes;
  pieces.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t base = i * kPoly4dPieceBytes;
    FirmwarePiece p;
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t k = 0; k < 8; ++k) {
        const std::size_t offset = base + 4 * (8 * a + k);
        const float f = detail::getF32(bytes, offset);
        if (!std::isfinite(f)) {
          throw InputError(source + ": piece " + std::to_string(i) + " at byte offset " + std::to_string(offset) +
                           ": " + axisName(static_cast<Axis>(a)) + " coefficient " + std::to_string(k) +
                           " is not a finite number");
        }
        p.axes[a][k] = f;
      }
    }
    const std::size_t offset = base + 128;
    const float duration = detail::getF32(bytes, offset);
    if (!std::isfinite(duration) || duration <= 0.0f) {
      throw InputError(source + ": piece " + std::to_string(i) + " at byte offset " + std::to_string(offset) +
                       ": duration " + number(duration) + " must be a positive finite number");
    }
    p.duration_s = duration;
    pieces.push_back(p);
  }
  return pieces;
}

Trajectory decodePoly4d(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  return toTrajectory(decodePoly4dPieces(bytes, source));
}

}  // namespace cfplan::firmware
