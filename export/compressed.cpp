#include "export/compressed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "export/detail/bytes.hpp"

namespace cfplan::firmware {
namespace {

constexpr int kYaw = 3;
// Power-basis terms (in the piece's normalised time u in [0, 1]) at or below this many
// metres or radians are dropped when choosing the Bezier degree; their sum is added to the
// bound, so this trades bytes for nothing a 1 mm grid could show.
constexpr double kNegligibleTerm = 1e-9;
// A derivative jump at or below this (relative to 1 + |value|) counts as a smooth join, so
// that float-rounded inputs (a poly4d blob) still get their C1/C2 joins kept.
constexpr double kSmoothJoinRelative = 1e-5;

constexpr std::array<int, 4> kStoredPoints = {0, 1, 3, 7};  // by 2-bit code

const float kPositionUnitsPerMF = static_cast<float>(kCompressedPositionUnitsPerM);
const float kYawUnitsPerRadF = static_cast<float>(kCompressedYawUnitsPerRad);

double unitsPerValue(int axis) { return axis == kYaw ? kCompressedYawUnitsPerRad : kCompressedPositionUnitsPerM; }

float decodeStored(std::int16_t v, int axis) {
  return static_cast<float>(v) / (axis == kYaw ? kYawUnitsPerRadF : kPositionUnitsPerMF);
}

int codeForDegree(int degree) {
  switch (degree) {
    case 0: return 0;
    case 1: return 1;
    case 3: return 2;
    default: return 3;
  }
}

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * static_cast<double>(n - k + i) / static_cast<double>(i);
  return r;
}

double factorial(int k) {
  double r = 1.0;
  for (int i = 2; i <= k; ++i) r *= static_cast<double>(i);
  return r;
}

std::string formatNumber(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string pieceName(std::size_t i) { return "piece " + std::to_string(i); }

std::int16_t quantise(double value, int axis, std::size_t piece, const std::string& what) {
  const double units = std::round(value * unitsPerValue(axis));
  if (!(units >= -32768.0 && units <= 32767.0)) {
    const std::string range = axis == kYaw ? "+-3276.7 degrees" : "+-32.767 m";
    throw InputError(pieceName(piece) + ": " + axisName(static_cast<Axis>(axis)) + " " + what + " " +
                     formatNumber(value) + (axis == kYaw ? " rad" : " m") +
                     " is outside the int16 range of the compressed format (" + range + ")");
  }
  return static_cast<std::int16_t>(units);
}

struct GridChoice {
  std::int16_t value = 0;
  bool on_target = false;  ///< the target's nearest grid value was inside the window
};

/// The grid value nearest to `target` among those within one unit of `exact`.
GridChoice nearestWithinOneUnit(double target, double exact, int axis, std::size_t piece, const std::string& what) {
  const double scale = unitsPerValue(axis);
  const double lo = std::ceil(exact * scale - 1.0);
  const double hi = std::floor(exact * scale + 1.0);
  const double aim = std::round(target * scale);
  const double chosen = std::clamp(aim, lo, hi);
  return {quantise(chosen / scale, axis, piece, what), aim == chosen};
}

/// Bernstein control points of degree n (>= degree of a) of sum_k a[k] u^k on [0, 1].
std::array<double, 8> bezierFromPower(const std::array<double, 8>& a, int n) {
  std::array<double, 8> e{};
  for (int j = 0; j <= n; ++j) {
    double sum = 0.0;
    for (int k = 0; k <= j; ++k) sum += binomial(j, k) / binomial(n, k) * a[static_cast<std::size_t>(k)];
    e[static_cast<std::size_t>(j)] = sum;
  }
  return e;
}

/// d^order/dt^order of a float piece's axis at its end, in double from the float data.
double derivativeAtEnd(const std::array<float, 8>& p, float duration_s, int order) {
  Polynomial poly;
  for (std::size_t k = 0; k < 8; ++k) poly.c[k] = p[k];
  return poly.evaluate(duration_s, order);
}

/// The rounded piece boundaries in ms of mission time; rounding the running time rather
/// than each duration keeps every join within 0.5 ms of the original.
std::vector<long long> millisecondGrid(const Trajectory& trajectory) {
  std::vector<long long> grid(trajectory.size() + 1);
  for (std::size_t i = 0; i <= trajectory.size(); ++i) grid[i] = std::llround(trajectory.startTime(i) * 1000.0);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const long long ms = grid[i + 1] - grid[i];
    if (ms < 1 || ms > kCompressedMaxDurationMs) {
      throw InputError(pieceName(i) + ": duration " + formatNumber(trajectory.segment(i).duration_s, 9) + " s becomes " +
                       std::to_string(ms) + " ms on the millisecond grid; compressed pieces last 1 to 65535 ms");
    }
  }
  return grid;
}

/// |a(s) - b(s)| for |s| <= w, where a and b are polynomials whose derivative k differs
/// by jump[k] at s = 0: the Taylor expansion is exact, so sum_k jump[k] w^k / k! bounds it.
double taylorSliverBound(const std::array<double, 8>& jump, double w) {
  if (w == 0.0) return 0.0;  // no sliver: both sides switch pieces at the same instant
  double bound = 0.0;
  for (int k = 0; k < 8; ++k) bound += jump[static_cast<std::size_t>(k)] * std::pow(w, k) / factorial(k);
  return bound;
}

std::array<double, 8> joinJumps(const Trajectory& t, std::size_t join, int axis) {
  const Polynomial& left = t.segment(join - 1).axes[static_cast<std::size_t>(axis)];
  const Polynomial& right = t.segment(join).axes[static_cast<std::size_t>(axis)];
  const double end = t.segment(join - 1).duration_s;
  std::array<double, 8> jump{};
  for (int k = 0; k < 8; ++k) jump[static_cast<std::size_t>(k)] = std::abs(left.evaluate(end, k) - right.evaluate(0.0, k));
  return jump;
}

bool smoothUpTo(const Trajectory& t, std::size_t join, int axis, int order) {
  const Polynomial& left = t.segment(join - 1).axes[static_cast<std::size_t>(axis)];
  const Polynomial& right = t.segment(join).axes[static_cast<std::size_t>(axis)];
  const double end = t.segment(join - 1).duration_s;
  for (int k = 1; k <= order; ++k) {
    const double l = left.evaluate(end, k);
    if (std::abs(l - right.evaluate(0.0, k)) > kSmoothJoinRelative * (1.0 + std::abs(l))) return false;
  }
  return true;
}

}  // namespace

std::size_t compressedPieceBytes(std::uint8_t type) {
  std::size_t points = 0;
  for (int a = 0; a < 4; ++a) points += static_cast<std::size_t>(kStoredPoints[static_cast<std::size_t>((type >> (2 * a)) & 3)]);
  return kCompressedPieceHeaderBytes + 2 * points;
}

FirmwarePiece decodeCompressedPiece(const std::array<float, 4>& previous_end, std::uint8_t type,
                                    std::uint16_t duration_ms, const std::vector<std::int16_t>& points) {
  FirmwarePiece piece;
  piece.duration_s = static_cast<float>(duration_ms) / 1000.0f;
  std::size_t next = 0;
  for (int a = 0; a < 4; ++a) {
    const int n = kStoredPoints[static_cast<std::size_t>((type >> (2 * a)) & 3)];
    std::array<float, 8> cp{};
    cp[0] = previous_end[static_cast<std::size_t>(a)];
    for (int j = 1; j <= n; ++j) cp[static_cast<std::size_t>(j)] = decodeStored(points.at(next++), a);
    // Bezier to power basis in u: a_k = C(n,k) sum_j (-1)^(k-j) C(k,j) P_j, in float.
    std::array<float, 8>& p = piece.axes[static_cast<std::size_t>(a)];
    for (int k = 0; k <= n; ++k) {
      float sum = 0.0f;
      for (int j = 0; j <= k; ++j) {
        const float term = static_cast<float>(binomial(k, j)) * cp[static_cast<std::size_t>(j)];
        sum = ((k - j) % 2 == 0) ? sum + term : sum - term;
      }
      p[static_cast<std::size_t>(k)] = static_cast<float>(binomial(n, k)) * sum;
    }
    // Stretch u = t / duration, as the firmware's time stretch: multiply by 1/d, 1/d^2, ...
    const float recip = 1.0f / piece.duration_s;
    float scale = recip;
    for (std::size_t k = 1; k < 8; ++k) {
      p[k] *= scale;
      scale *= recip;
    }
  }
  return piece;
}

CompressedEncoding planCompressed(const Trajectory& trajectory, std::size_t first, std::size_t last,
                                  const CompressedOptions& options) {
  if (first >= last || last > trajectory.size()) throw LogicError("planCompressed: empty or out-of-range piece range");
  const std::vector<long long> grid = millisecondGrid(trajectory);
  const std::size_t count = trajectory.size();

  CompressedEncoding enc;
  enc.start_time_s = static_cast<double>(grid[first]) / 1000.0;
  enc.duration_s = static_cast<double>(grid[last] - grid[first]) / 1000.0;

  // Start point: the original at the first piece's grid start, quantised.
  std::array<float, 4> previous_end{};
  {
    const Segment& s = trajectory.segment(first);
    const double shift = enc.start_time_s - trajectory.startTime(first);
    for (int a = 0; a < 4; ++a) {
      const std::int16_t q = quantise(s.axes[static_cast<std::size_t>(a)].evaluate(shift), a, first, "start point");
      detail::putI16(enc.bytes, q);
      previous_end[static_cast<std::size_t>(a)] = decodeStored(q, a);
    }
  }

  bool has_previous = false;
  FirmwarePiece previous;
  for (std::size_t i = first; i < last; ++i) {
    const Segment& seg = trajectory.segment(i);
    const auto duration_ms = static_cast<std::uint16_t>(grid[i + 1] - grid[i]);
    const double duration_f = static_cast<float>(duration_ms) / 1000.0f;  // what the firmware stretches by
    // The piece replays the original in mission time: local time 0 is grid[i], which is
    // `shift` seconds after the original piece's start (|shift| <= 0.5 ms).
    const double shift = static_cast<double>(grid[i]) / 1000.0 - trajectory.startTime(i);

    CompressedPieceReport report;
    report.duration_ms = duration_ms;
    std::uint8_t type = 0;
    std::vector<std::int16_t> points;
    for (int a = 0; a < 4; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const Polynomial& q = seg.axes[ua];
      // r(u) = q(shift + u T) = sum_k q^(k)(shift)/k! T^k u^k.
      std::array<double, 8> power{};
      for (int k = 0; k < 8; ++k) {
        power[static_cast<std::size_t>(k)] = q.evaluate(shift, k) / factorial(k) * std::pow(duration_f, k);
      }
      int raw = 0;
      for (int k = 7; k > 0; --k) {
        if (std::abs(power[static_cast<std::size_t>(k)]) > kNegligibleTerm) {
          raw = k;
          break;
        }
      }
      const int n = raw <= 1 ? raw : (raw <= 3 ? 3 : 7);
      double truncation = 0.0;
      for (int k = n + 1; k < 8; ++k) truncation += std::abs(power[static_cast<std::size_t>(k)]);
      const std::array<double, 8> exact = bezierFromPower(power, n);

      std::array<std::int16_t, 8> stored{};
      std::array<double, 8> decoded{};
      decoded[0] = previous_end[ua];
      for (int j = 1; j <= n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        stored[uj] = quantise(exact[uj], a, i, "control point P" + std::to_string(j));
        decoded[uj] = decodeStored(stored[uj], a);
      }
      // C1/C2 at the start join: aim P1 (then P2) at the previous decoded piece's end
      // velocity (acceleration), but stay within one grid unit of the exact control point,
      // so the bound grows by at most half a unit; "matched" means the aim was reached.
      if (options.keep_join_continuity && has_previous && n >= 3 && smoothUpTo(trajectory, i, a, 1)) {
        const double dn = n;
        const double velocity = derivativeAtEnd(previous.axes[ua], previous.duration_s, 1);
        const auto p1 = nearestWithinOneUnit(decoded[0] + velocity * duration_f / dn, exact[1], a, i, "control point P1");
        stored[1] = p1.value;
        decoded[1] = decodeStored(p1.value, a);
        report.velocity_matched[ua] = p1.on_target;
        if (smoothUpTo(trajectory, i, a, 2)) {
          const double acceleration = derivativeAtEnd(previous.axes[ua], previous.duration_s, 2);
          const double target = acceleration * duration_f * duration_f / (dn * (dn - 1.0)) + 2.0 * decoded[1] - decoded[0];
          const auto p2 = nearestWithinOneUnit(target, exact[2], a, i, "control point P2");
          stored[2] = p2.value;
          decoded[2] = decodeStored(p2.value, a);
          report.acceleration_matched[ua] = p2.on_target;
          // And jerk through P3 where the piece is 7th degree (a cubic's P3 is its end).
          if (n >= 7 && smoothUpTo(trajectory, i, a, 3)) {
            const double jerk = derivativeAtEnd(previous.axes[ua], previous.duration_s, 3);
            const double t3 = duration_f * duration_f * duration_f / (dn * (dn - 1.0) * (dn - 2.0));
            const double target3 = jerk * t3 + 3.0 * decoded[2] - 3.0 * decoded[1] + decoded[0];
            const auto p3 = nearestWithinOneUnit(target3, exact[3], a, i, "control point P3");
            stored[3] = p3.value;
            decoded[3] = decodeStored(p3.value, a);
          }
        }
      }
      for (int j = 1; j <= n; ++j) points.push_back(stored[static_cast<std::size_t>(j)]);
      type = static_cast<std::uint8_t>(type | (codeForDegree(n) << (2 * a)));
      report.bezier_degree[ua] = n;

      // Convex hull: |sum_j (P_j - E_j) B_j(u)| <= max_j |P_j - E_j| since the B_j are a
      // partition of unity; P_0 is the carried end, so C0 drift is in the bound too.
      double bound = truncation;
      double worst = 0.0;
      for (int j = 0; j <= n; ++j) worst = std::max(worst, std::abs(decoded[static_cast<std::size_t>(j)] - exact[static_cast<std::size_t>(j)]));
      bound += worst;
      // Time slivers: between the original join S_i and the grid time the compressed curve
      // follows the neighbouring original piece's extension.
      if (i > 0) bound += taylorSliverBound(joinJumps(trajectory, i, a), std::abs(shift));
      if (i + 1 < count) {
        const double next_shift = static_cast<double>(grid[i + 1]) / 1000.0 - trajectory.startTime(i + 1);
        bound += taylorSliverBound(joinJumps(trajectory, i + 1, a), std::abs(next_shift));
      } else {
        // At the end one side holds the end point while the other still moves.
        const double w = std::abs(static_cast<double>(grid[i + 1]) / 1000.0 - trajectory.duration_s());
        std::array<double, 8> derivative{};
        for (int k = 1; k < 8; ++k) derivative[static_cast<std::size_t>(k)] = std::abs(q.evaluate(seg.duration_s, k));
        bound += taylorSliverBound(derivative, w);
      }
      report.deviation_bound[ua] = bound;
    }

    detail::putU8(enc.bytes, type);
    detail::putU16(enc.bytes, duration_ms);
    for (std::int16_t v : points) detail::putI16(enc.bytes, v);
    report.bytes = compressedPieceBytes(type);

    previous = decodeCompressedPiece(previous_end, type, duration_ms, points);
    previous_end = firmwareEndValues(previous);
    has_previous = true;

    const auto& b = report.deviation_bound;
    enc.position_deviation_bound_m = std::max(enc.position_deviation_bound_m, std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
    enc.yaw_deviation_bound_rad = std::max(enc.yaw_deviation_bound_rad, b[3]);
    enc.pieces.push_back(report);
  }
  for (std::size_t k = 0; k < kCompressedTerminatorBytes; ++k) detail::putU8(enc.bytes, 0);
  return enc;
}

void requireWithinTolerance(const CompressedEncoding& encoding, const CompressedOptions& options, const std::string& what) {
  if (encoding.withinTolerance(options)) return;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < encoding.pieces.size(); ++i) {
    const auto& b = encoding.pieces[i].deviation_bound;
    const auto& w = encoding.pieces[worst].deviation_bound;
    if (b[0] * b[0] + b[1] * b[1] + b[2] * b[2] > w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) worst = i;
  }
  throw InputError(what + ": compressed quantisation deviation up to " +
                   formatNumber(encoding.position_deviation_bound_m * 1000.0, 4) + " mm (largest at piece " +
                   std::to_string(worst) + ") and yaw up to " +
                   formatNumber(encoding.yaw_deviation_bound_rad * 180.0 / std::numbers::pi, 4) +
                   " deg exceeds the tolerance of " + formatNumber(options.position_tolerance_m * 1000.0, 4) + " mm / " +
                   formatNumber(options.yaw_tolerance_rad * 180.0 / std::numbers::pi, 4) +
                   " deg; raise --tolerance-mm or export poly4d");
}

CompressedEncoding encodeCompressed(const Trajectory& trajectory, const CompressedOptions& options) {
  if (trajectory.empty()) throw InputError("compressed: the trajectory has no pieces");
  CompressedEncoding enc = planCompressed(trajectory, 0, trajectory.size(), options);
  requireWithinTolerance(enc, options, "compressed");
  return enc;
}

CompressedBlob decodeCompressedBlob(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  if (bytes.size() < kCompressedStartBytes) {
    throw InputError(source + ": " + std::to_string(bytes.size()) +
                     " bytes is shorter than the 8-byte start point of a compressed trajectory");
  }
  CompressedBlob blob;
  for (int a = 0; a < 4; ++a) {
    blob.start[static_cast<std::size_t>(a)] = decodeStored(detail::getI16(bytes, 2 * static_cast<std::size_t>(a)), a);
  }
  std::array<float, 4> previous_end = blob.start;
  std::size_t offset = kCompressedStartBytes;
  for (std::size_t piece = 0;; ++piece) {
    const std::string where = source + ": piece " + std::to_string(piece) + " at byte offset " + std::to_string(offset);
    if (offset == bytes.size()) {
      throw InputError(where + ": missing terminator: the data ends without a piece of duration 0 (the firmware "
                               "would run on into whatever bytes follow)");
    }
    if (offset + kCompressedPieceHeaderBytes > bytes.size()) {
      throw InputError(where + ": truncated piece header, " + std::to_string(bytes.size() - offset) + " of 3 bytes");
    }
    const std::uint8_t type = bytes[offset];
    const std::uint16_t duration_ms = detail::getU16(bytes, offset + 1);
    if (duration_ms == 0) {
      blob.bytes_used = offset + kCompressedPieceHeaderBytes;
      break;
    }
    const std::size_t size = compressedPieceBytes(type);
    if (offset + size > bytes.size()) {
      throw InputError(where + ": truncated piece body, " + std::to_string(bytes.size() - offset) + " of " +
                       std::to_string(size) + " bytes");
    }
    std::vector<std::int16_t> points;
    for (std::size_t k = offset + kCompressedPieceHeaderBytes; k < offset + size; k += 2) points.push_back(detail::getI16(bytes, k));
    FirmwarePiece decoded = decodeCompressedPiece(previous_end, type, duration_ms, points);
    previous_end = firmwareEndValues(decoded);
    blob.pieces.push_back(decoded);
    offset += size;
  }
  if (blob.pieces.empty()) {
    throw InputError(source + ": piece 0 at byte offset 8: the terminator comes first, the trajectory has no pieces");
  }
  for (std::size_t k = blob.bytes_used; k < bytes.size(); ++k) {
    if (bytes[k] != 0) {
      throw InputError(source + ": byte offset " + std::to_string(k) + ": unexpected data after the terminator at byte offset " +
                       std::to_string(blob.bytes_used - kCompressedPieceHeaderBytes));
    }
  }
  return blob;
}

Trajectory decodeCompressed(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  return toTrajectory(decodeCompressedBlob(bytes, source).pieces);
}

}  // namespace cfplan::firmware
