#include "export/compressed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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

/// P4..P6 of a degree-7 piece, each the floor or ceiling of its exact value, for end
/// differences (P7 - P6, P7 - 2P6 + P5, P7 - 3P6 + 3P5 - P4) nearest the exact ones in the
/// velocity, acceleration and jerk they make over `duration_s`. P7 is already stored.
void chooseEndPoints(const std::array<double, 8>& exact, std::array<std::int16_t, 8>& stored, int axis, std::size_t piece,
                     double duration_s) {
  const double scale = unitsPerValue(axis);
  const double t = std::max(duration_s, 1e-3);
  // Derivative per unit of each difference, over the tolerance it is compared with.
  const std::array<double, 3> weight{7.0 / t / 1e-2, 42.0 / (t * t) / 0.2, 210.0 / (t * t * t) / 2.0};
  std::array<double, 8> e{};
  for (int j = 4; j < 8; ++j) e[static_cast<std::size_t>(j)] = exact[static_cast<std::size_t>(j)] * scale;
  const double p7 = stored[7];
  auto differences = [&](double p4, double p5, double p6) {
    return std::array<double, 3>{p7 - p6, p7 - 2.0 * p6 + p5, p7 - 3.0 * p6 + 3.0 * p5 - p4};
  };
  const std::array<double, 3> want = differences(e[4], e[5], e[6]);
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 3> chosen{std::round(e[4]), std::round(e[5]), std::round(e[6])};
  for (int mask = 0; mask < 8; ++mask) {
    std::array<double, 3> p{};
    for (int b = 0; b < 3; ++b) p[static_cast<std::size_t>(b)] = (mask >> b & 1) ? std::ceil(e[static_cast<std::size_t>(4 + b)]) : std::floor(e[static_cast<std::size_t>(4 + b)]);
    const std::array<double, 3> got = differences(p[0], p[1], p[2]);
    double cost = 0.0;
    for (int k = 0; k < 3; ++k) cost += std::pow(weight[static_cast<std::size_t>(k)] * (got[static_cast<std::size_t>(k)] - want[static_cast<std::size_t>(k)]), 2);
    if (cost < best) {
      best = cost;
      chosen = p;
    }
  }
  for (int b = 0; b < 3; ++b) {
    stored[static_cast<std::size_t>(4 + b)] = quantise(chosen[static_cast<std::size_t>(b)] / scale, axis, piece, "control point P" + std::to_string(4 + b));
  }
}

struct StartChoice {
  std::array<std::int16_t, 3> points{};
  std::array<bool, 3> matched{};
};

/// P1..P`order` of a degree-n piece starting at the decoded p0, each within one grid unit
/// of its exact control point, for start derivatives (n/T (P1 - P0), n(n-1)/T^2 (P2 - 2P1 + P0),
/// n(n-1)(n-2)/T^3 (P3 - 3P2 + 3P1 - P0)) nearest `target`, weighted by the continuity
/// tolerances as in chooseEndPoints.
StartChoice chooseStartPoints(const std::array<double, 8>& exact, double p0, const std::array<double, 3>& target, int order, int n,
                              double duration_s, int axis, std::size_t piece) {
  const double scale = unitsPerValue(axis);
  const double t = std::max(duration_s, 1e-3);
  const double dn = n;
  const std::array<double, 3> factor{dn / t, dn * (dn - 1.0) / (t * t), dn * (dn - 1.0) * (dn - 2.0) / (t * t * t)};
  const std::array<double, 3> tolerance{1e-2, 0.2, 2.0};
  const double q0 = p0 * scale;
  auto derivatives = [&](const std::array<double, 3>& q) {  // in units of the grid
    return std::array<double, 3>{q[0] - q0, q[1] - 2.0 * q[0] + q0, q[2] - 3.0 * q[1] + 3.0 * q[0] - q0};
  };
  // Candidate grid values: within one unit of the exact point.
  std::array<std::array<double, 3>, 3> candidates{};
  std::array<int, 3> counts{1, 1, 1};
  for (int j = 0; j < order; ++j) {
    const double e = exact[static_cast<std::size_t>(j + 1)] * scale;
    int c = 0;
    for (double v = std::ceil(e - 1.0); v <= std::floor(e + 1.0) && c < 3; v += 1.0) candidates[static_cast<std::size_t>(j)][static_cast<std::size_t>(c++)] = v;
    counts[static_cast<std::size_t>(j)] = c;
  }
  StartChoice out;
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 3> chosen{};
  for (int c0 = 0; c0 < counts[0]; ++c0) {
    for (int c1 = 0; c1 < (order >= 2 ? counts[1] : 1); ++c1) {
      for (int c2 = 0; c2 < (order >= 3 ? counts[2] : 1); ++c2) {
        const std::array<double, 3> q{candidates[0][static_cast<std::size_t>(c0)], candidates[1][static_cast<std::size_t>(c1)],
                                      candidates[2][static_cast<std::size_t>(c2)]};
        const std::array<double, 3> d = derivatives(q);
        double cost = 0.0;
        for (int k = 0; k < order; ++k) {
          const auto uk = static_cast<std::size_t>(k);
          cost += std::pow((factor[uk] * d[uk] / scale - target[uk]) / tolerance[uk], 2);
        }
        if (cost < best) {
          best = cost;
          chosen = q;
        }
      }
    }
  }
  // The aim of each point given the ones before it, as the sequential rule would place it.
  std::array<double, 3> aim{};
  aim[0] = q0 + target[0] * scale / factor[0];
  aim[1] = target[1] * scale / factor[1] + 2.0 * chosen[0] - q0;
  aim[2] = target[2] * scale / factor[2] + 3.0 * chosen[1] - 3.0 * chosen[0] + q0;
  for (int j = 0; j < order; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    out.points[uj] = quantise(chosen[uj] / scale, axis, piece, "control point P" + std::to_string(j + 1));
    out.matched[uj] = std::round(aim[uj]) == chosen[uj];
  }
  return out;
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
      // At a smooth end join, the end derivatives of this piece are what the next piece
      // matches, and a short piece amplifies rounding (jerk = n(n-1)(n-2)/T^3 times the third
      // difference of P4..P7): round P4..P6 up or down together, for the end differences
      // nearest the exact ones, weighted by the continuity tolerances (1 cm/s, 0.2 m/s^2,
      // 2 m/s^3 here), instead of each to its nearest unit.
      if (options.keep_join_continuity && n == 7 && i + 1 < count && smoothUpTo(trajectory, i + 1, a, 3)) {
        chooseEndPoints(exact, stored, a, i, duration_f);
        for (std::size_t j = 4; j < 7; ++j) decoded[j] = decodeStored(stored[j], a);
      }
      // C1..C3 at the start join: P1..P3 (P1, P2 for a cubic) aim at the previous decoded
      // piece's end velocity, acceleration and jerk, each within one grid unit of its exact
      // control point so the bound grows by at most one unit, chosen together for the least
      // weighted error; "matched" means the aim's nearest grid value was in the window.
      if (options.keep_join_continuity && has_previous && n >= 3 && smoothUpTo(trajectory, i, a, 1)) {
        int order = 1;
        if (smoothUpTo(trajectory, i, a, 2)) order = (n >= 7 && smoothUpTo(trajectory, i, a, 3)) ? 3 : 2;
        std::array<double, 3> target{};
        for (int k = 1; k <= order; ++k) target[static_cast<std::size_t>(k - 1)] = derivativeAtEnd(previous.axes[ua], previous.duration_s, k);
        const StartChoice c = chooseStartPoints(exact, decoded[0], target, order, n, duration_f, a, i);
        for (int j = 1; j <= order; ++j) {
          stored[static_cast<std::size_t>(j)] = c.points[static_cast<std::size_t>(j - 1)];
          decoded[static_cast<std::size_t>(j)] = decodeStored(c.points[static_cast<std::size_t>(j - 1)], a);
        }
        report.velocity_matched[ua] = c.matched[0];
        report.acceleration_matched[ua] = order >= 2 && c.matched[1];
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
  const Trajectory pieces = compressedPieces(trajectory);
  CompressedEncoding enc = planCompressed(pieces, 0, pieces.size(), options);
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
