#include "export/poly4d.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace cfplan::firmware {
namespace {

static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "poly4d needs IEEE-754 binary32");

void putFloat(std::vector<std::uint8_t>& out, float value) {
  const auto bits = std::bit_cast<std::uint32_t>(value);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));  // little-endian
}

float getFloat(const std::vector<std::uint8_t>& in, std::size_t offset) {
  std::uint32_t bits = 0;
  for (int k = 0; k < 4; ++k) bits |= static_cast<std::uint32_t>(in[offset + static_cast<std::size_t>(k)]) << (8 * k);
  return std::bit_cast<float>(bits);
}

float toFloat32(double value, std::size_t piece, const char* what) {
  const auto f = static_cast<float>(value);
  if (!std::isfinite(f)) {
    throw InputError("piece " + std::to_string(piece) + ": " + what + " " + std::to_string(value) +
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
    for (int a = 0; a < kAxisCount; ++a) {
      for (double c : s.axes[static_cast<std::size_t>(a)].c) putFloat(out, toFloat32(c, i, "coefficient"));
    }
    putFloat(out, toFloat32(s.duration_s, i, "duration"));
  }
  return out;
}

Trajectory decodePoly4d(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  if (bytes.empty()) throw InputError(source + ": empty poly4d file, expected pieces of 132 bytes");
  if (bytes.size() % kPoly4dPieceBytes != 0) {
    const std::size_t whole = bytes.size() / kPoly4dPieceBytes;
    throw InputError(source + ": " + std::to_string(bytes.size()) + " bytes is not a multiple of 132: piece " +
                     std::to_string(whole) + " at byte offset " + std::to_string(whole * kPoly4dPieceBytes) +
                     " is truncated");
  }
  std::vector<Segment> segments;
  const std::size_t pieces = bytes.size() / kPoly4dPieceBytes;
  for (std::size_t i = 0; i < pieces; ++i) {
    const std::size_t base = i * kPoly4dPieceBytes;
    Segment s;
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t k = 0; k < 8; ++k) {
        const std::size_t offset = base + 4 * (8 * a + k);
        const float f = getFloat(bytes, offset);
        if (!std::isfinite(f)) {
          throw InputError(source + ": piece " + std::to_string(i) + " at byte offset " + std::to_string(offset) +
                           ": " + axisName(static_cast<Axis>(a)) + " coefficient " + std::to_string(k) +
                           " is not a finite number");
        }
        s.axes[a].c[k] = f;
      }
    }
    const std::size_t offset = base + 128;
    const float duration = getFloat(bytes, offset);
    if (!std::isfinite(duration) || duration <= 0.0f) {
      throw InputError(source + ": piece " + std::to_string(i) + " at byte offset " + std::to_string(offset) +
                       ": duration " + std::to_string(duration) + " must be a positive finite number");
    }
    s.duration_s = duration;
    segments.push_back(s);
  }
  return Trajectory(std::move(segments));
}

}  // namespace cfplan::firmware
