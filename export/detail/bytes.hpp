#pragma once
// Little-endian field access for the firmware blobs (every multi-byte value on the
// Crazyflie link and in its memory is little-endian, whatever the host's order).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace cfplan::firmware::detail {

static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "the firmware formats need IEEE-754 binary32");

inline void putU8(std::vector<std::uint8_t>& out, std::uint8_t v) { out.push_back(v); }

inline void putU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xffu));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}

inline void putI16(std::vector<std::uint8_t>& out, std::int16_t v) { putU16(out, static_cast<std::uint16_t>(v)); }

inline void putF32(std::vector<std::uint8_t>& out, float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
}

/// Callers check bounds first; these only assemble bytes.
inline std::uint16_t getU16(const std::vector<std::uint8_t>& in, std::size_t offset) {
  return static_cast<std::uint16_t>(in[offset] | (in[offset + 1] << 8));
}

inline std::int16_t getI16(const std::vector<std::uint8_t>& in, std::size_t offset) {
  return static_cast<std::int16_t>(getU16(in, offset));
}

inline float getF32(const std::vector<std::uint8_t>& in, std::size_t offset) {
  std::uint32_t bits = 0;
  for (std::size_t k = 0; k < 4; ++k) bits |= static_cast<std::uint32_t>(in[offset + k]) << (8 * k);
  return std::bit_cast<float>(bits);
}

}  // namespace cfplan::firmware::detail
