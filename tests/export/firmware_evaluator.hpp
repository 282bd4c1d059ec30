#pragma once
// A test-side evaluator that follows the Crazyflie firmware's rules (firmware-formats.md
// section 6) and is written apart from export/, so the two can check each other:
// - poly4d: walk the pieces, use piece i while the remaining local time <= its duration
//   (the earlier piece wins at a join), past the end hold the last end point with zero
//   derivatives; all arithmetic in float32.
// - compressed: a play-head that moves on while t >= the current piece's end (the later
//   piece wins), decodes each piece from the previous piece's end evaluated in float32,
//   rewinds when t goes back, and holds the end point after the terminator.
// - FwCommander: the 4096-byte trajectory memory and the high-level commander's define and
//   start commands. Poly4d pieces are read from the memory at every evaluation and
//   compressed ones at every piece change, so writing into a flying region shows.
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace cfplan::test {

struct FwPiece {
  float c[4][8] = {};
  float duration = 0.0f;
};

struct FwSetpoint {
  std::array<float, 3> position{};
  std::array<float, 3> velocity{};
  std::array<float, 3> acceleration{};
  float yaw = 0.0f;
};

inline float fwPolyval(const float p[8], float t) {
  float x = 0.0f;
  for (int i = 7; i >= 0; --i) x = x * t + p[i];
  return x;
}

/// In-place derivative of the coefficient array, as the firmware's polyder.
inline void fwPolyder(float p[8]) {
  for (int i = 1; i < 8; ++i) p[i - 1] = static_cast<float>(i) * p[i];
  p[7] = 0.0f;
}

inline FwSetpoint fwEvalPiece(const FwPiece& piece, float t) {
  FwSetpoint s;
  for (int a = 0; a < 4; ++a) {
    float p[8];
    std::memcpy(p, piece.c[a], sizeof p);
    const float value = fwPolyval(p, t);
    fwPolyder(p);
    const float velocity = fwPolyval(p, t);
    fwPolyder(p);
    const float acceleration = fwPolyval(p, t);
    if (a == 3) {
      s.yaw = value;
    } else {
      s.position[static_cast<std::size_t>(a)] = value;
      s.velocity[static_cast<std::size_t>(a)] = velocity;
      s.acceleration[static_cast<std::size_t>(a)] = acceleration;
    }
  }
  return s;
}

inline FwSetpoint fwHoldEnd(const FwPiece& piece) {
  FwSetpoint end = fwEvalPiece(piece, piece.duration);
  end.velocity = {};
  end.acceleration = {};
  return end;
}

inline std::vector<FwPiece> fwParsePoly4d(const std::vector<std::uint8_t>& bytes) {
  std::vector<FwPiece> pieces(bytes.size() / 132);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    float raw[33];
    std::memcpy(raw, bytes.data() + 132 * i, sizeof raw);  // the test host is little-endian
    for (int a = 0; a < 4; ++a) {
      for (int k = 0; k < 8; ++k) pieces[i].c[a][k] = raw[8 * a + k];
    }
    pieces[i].duration = raw[32];
  }
  return pieces;
}

inline FwSetpoint fwEvalPoly4d(const std::vector<FwPiece>& pieces, float t) {
  float local = t < 0.0f ? 0.0f : t;
  for (const FwPiece& p : pieces) {
    if (local <= p.duration) return fwEvalPiece(p, local);
    local -= p.duration;
  }
  return fwHoldEnd(pieces.back());
}

/// The compressed format's play-back.
class FwCompressedPlayer {
 public:
  explicit FwCompressedPlayer(std::vector<std::uint8_t> bytes) : owned_(std::move(bytes)), bytes_(owned_.data()) { rewind(); }
  /// Plays bytes in live memory: what is there at each piece change is what is decoded.
  explicit FwCompressedPlayer(const std::uint8_t* live) : bytes_(live) { rewind(); }
  FwCompressedPlayer(const FwCompressedPlayer&) = delete;
  FwCompressedPlayer& operator=(const FwCompressedPlayer&) = delete;

  FwSetpoint evaluate(float t) {
    if (t < piece_start_) rewind();
    while (!finished_ && t >= piece_start_ + piece_.duration) advance();
    if (finished_) return fwHoldEnd(piece_);
    return fwEvalPiece(piece_, t - piece_start_);
  }

 private:
  static constexpr float kPi = 3.14159265358979323846f;

  std::int16_t i16(std::size_t at) const {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(bytes_[at] | (bytes_[at + 1] << 8)));
  }
  float scaled(std::int16_t v, int axis) const {
    return axis == 3 ? static_cast<float>(v) / (1800.0f / kPi) : static_cast<float>(v) / 1000.0f;
  }

  void rewind() {
    for (int a = 0; a < 4; ++a) end_[a] = scaled(i16(2 * static_cast<std::size_t>(a)), a);
    offset_ = 8;
    piece_start_ = 0.0f;
    finished_ = false;
    piece_ = FwPiece{};
    decodeNext();
  }

  void advance() {
    for (int a = 0; a < 4; ++a) end_[a] = fwPolyval(piece_.c[a], piece_.duration);
    piece_start_ += piece_.duration;
    decodeNext();
  }

  void decodeNext() {
    const std::uint8_t type = bytes_[offset_];
    const int ms = bytes_[offset_ + 1] | (bytes_[offset_ + 2] << 8);
    if (ms == 0) {
      // Past the last piece: a constant at the end point.
      finished_ = true;
      FwPiece hold;
      for (int a = 0; a < 4; ++a) hold.c[a][0] = end_[a];
      hold.duration = 0.0f;
      piece_ = hold;
      return;
    }
    std::size_t at = offset_ + 3;
    FwPiece p;
    p.duration = static_cast<float>(ms) / 1000.0f;
    for (int a = 0; a < 4; ++a) {
      const int code = (type >> (2 * a)) & 3;
      float x[8] = {end_[a]};
      const int n = code == 0 ? 0 : code == 1 ? 1 : code == 2 ? 3 : 7;
      for (int j = 1; j <= n; ++j, at += 2) x[j] = scaled(i16(at), a);
      float* c = p.c[a];
      switch (n) {
        case 0: c[0] = x[0]; break;
        case 1: c[0] = x[0]; c[1] = x[1] - x[0]; break;
        case 3:
          c[0] = x[0];
          c[1] = 3.0f * (x[1] - x[0]);
          c[2] = 3.0f * (x[2] - 2.0f * x[1] + x[0]);
          c[3] = x[3] - 3.0f * x[2] + 3.0f * x[1] - x[0];
          break;
        default: {
          static const float binom[8][8] = {{1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}, {1, 4, 6, 4, 1}, {1, 5, 10, 10, 5, 1},
                                            {1, 6, 15, 20, 15, 6, 1}, {1, 7, 21, 35, 35, 21, 7, 1}};
          for (int k = 0; k <= 7; ++k) {
            float sum = 0.0f;
            for (int j = 0; j <= k; ++j) sum += (((k - j) & 1) ? -1.0f : 1.0f) * binom[k][j] * x[j];
            c[k] = binom[7][k] * sum;
          }
        }
      }
      float scale = 1.0f / p.duration;
      const float recip = scale;
      for (int k = 1; k < 8; ++k) {
        c[k] *= scale;
        scale *= recip;
      }
    }
    piece_ = p;
    offset_ = at;
  }

  std::vector<std::uint8_t> owned_;
  const std::uint8_t* bytes_ = nullptr;
  std::size_t offset_ = 8;
  float end_[4] = {};
  float piece_start_ = 0.0f;
  bool finished_ = false;
  FwPiece piece_;
};

/// The trajectory memory and the high-level commander (crtp_commander_high_level.c,
/// planner.c): define gives an id a type, an offset and a piece count; start plays it from
/// the current time; after the end the last point is held with zero derivatives until the
/// next start. Nothing is copied at define or start: evaluation reads the live memory.
class FwCommander {
 public:
  static constexpr std::size_t kMemoryBytes = 4096;

  /// A memory write; the firmware refuses writes past the end (EIO).
  void write(std::size_t offset, const std::vector<std::uint8_t>& bytes) {
    if (offset + bytes.size() > kMemoryBytes) throw std::out_of_range("FwCommander: write past the trajectory memory");
    std::memcpy(memory_.data() + offset, bytes.data(), bytes.size());
  }

  void define(int id, int type, std::size_t offset, int n_pieces) {
    if (id < 0 || id >= 31) throw std::out_of_range("FwCommander: trajectory id outside 0..30");
    definitions_[static_cast<std::size_t>(id)] = Definition{type, offset, n_pieces};
  }

  void start(int id, float now_s) {
    const auto& d = definitions_.at(static_cast<std::size_t>(id));
    if (!d) return;  // an undefined id does nothing (and still answers OK)
    active_ = *d;
    t_begin_ = now_s;
    if (d->type == 1) player_.emplace(memory_.data() + d->offset);
  }

  /// The setpoint at absolute time `now_s`; nothing before the first start.
  std::optional<FwSetpoint> evaluate(float now_s) {
    if (!active_) return std::nullopt;
    const float t = now_s - t_begin_;
    if (active_->type == 0) {
      std::vector<FwPiece> pieces(static_cast<std::size_t>(active_->n_pieces));
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        float raw[33];
        std::memcpy(raw, memory_.data() + active_->offset + 132 * i, sizeof raw);
        for (int a = 0; a < 4; ++a) {
          for (int k = 0; k < 8; ++k) pieces[i].c[a][k] = raw[8 * a + k];
        }
        pieces[i].duration = raw[32];
      }
      return fwEvalPoly4d(pieces, t);
    }
    return player_->evaluate(t);
  }

 private:
  struct Definition {
    int type = 0;
    std::size_t offset = 0;
    int n_pieces = 0;
  };

  std::array<std::uint8_t, kMemoryBytes> memory_{};
  std::array<std::optional<Definition>, 31> definitions_{};
  std::optional<Definition> active_;
  float t_begin_ = 0.0f;
  std::optional<FwCompressedPlayer> player_;
};

}  // namespace cfplan::test
