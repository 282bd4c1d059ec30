#include "core/segment.hpp"

#include <cmath>

namespace cfplan {

const char* axisName(Axis axis) {
  switch (axis) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
    case Axis::kYaw: return "yaw";
  }
  return "?";
}

Eigen::Vector3d Segment::position(double t, int order) const {
  return {axes[0].evaluate(t, order), axes[1].evaluate(t, order), axes[2].evaluate(t, order)};
}

namespace {

// Derivatives 0..4 of p at t from one Taylor shift: p(t + u) = sum_k q_k u^k, so
// p^(k)(t) = k! q_k (O(n^2) once instead of one Horner pass per derivative).
std::array<double, 5> derivativesAt(const Polynomial& p, double t) {
  std::array<double, kPolynomialCoefficients> q = p.c;
  for (int i = 0; i < kPolynomialDegree; ++i) {
    for (int k = kPolynomialDegree - 1; k >= i; --k) q[static_cast<std::size_t>(k)] += t * q[static_cast<std::size_t>(k + 1)];
  }
  return {q[0], q[1], 2.0 * q[2], 6.0 * q[3], 24.0 * q[4]};
}

}  // namespace

FlatState Segment::state(double t) const {
  FlatState s;
  const auto x = derivativesAt(axes[0], t), y = derivativesAt(axes[1], t), z = derivativesAt(axes[2], t);
  s.position_W = {x[0], y[0], z[0]};
  s.velocity_W = {x[1], y[1], z[1]};
  s.acceleration_W = {x[2], y[2], z[2]};
  s.jerk_W = {x[3], y[3], z[3]};
  s.snap_W = {x[4], y[4], z[4]};
  const auto yaw = derivativesAt(axes[3], t);
  s.yaw_rad = yaw[0];
  s.yaw_rate_radps = yaw[1];
  s.yaw_acceleration_radps2 = yaw[2];
  s.yaw_jerk_radps3 = yaw[3];
  s.yaw_snap_radps4 = yaw[4];
  return s;
}

Segment Segment::stretched(double scale) const {
  Segment out;
  out.duration_s = duration_s * scale;
  for (int a = 0; a < kAxisCount; ++a) out.axes[static_cast<std::size_t>(a)] = axes[static_cast<std::size_t>(a)].stretched(scale);
  return out;
}

Segment Segment::part(double from_s, double part_duration_s) const {
  Segment out;
  out.duration_s = part_duration_s;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    // q(u) = p(from + u) = sum_k p^(k)(from) / k! u^k
    double factorial = 1.0;
    for (int k = 0; k < kPolynomialCoefficients; ++k) {
      if (k > 0) factorial *= k;
      out.axes[a].c[static_cast<std::size_t>(k)] = axes[a].evaluate(from_s, k) / factorial;
    }
  }
  return out;
}

bool Segment::isFinite() const {
  if (!std::isfinite(duration_s)) return false;
  for (const auto& p : axes) {
    if (!p.isFinite()) return false;
  }
  return true;
}

}  // namespace cfplan
