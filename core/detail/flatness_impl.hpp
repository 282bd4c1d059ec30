#pragma once
// The flatness map written once for any scalar type: double for point evaluation and
// Interval for enclosures over a time interval (used by the certified checker).
// Only core/*.cpp include this file.
#include <array>
#include <cmath>
#include <utility>

#include "core/interval.hpp"
#include "core/vehicle.hpp"

namespace cfplan::detail {

template <class S>
struct Vec3 {
  S x, y, z;
  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(const S& s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
};

template <class S>
S dot(const Vec3<S>& a, const Vec3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

template <class S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// With a horizontal vector h (h.z == 0, the heading vectors x_C and y_C): the products with
// its zero left out, a tenth of the interval map's work.
template <class S>
S dotHorizontal(const Vec3<S>& a, const Vec3<S>& h) { return a.x * h.x + a.y * h.y; }

template <class S>
Vec3<S> crossHorizontal(const Vec3<S>& a, const Vec3<S>& h) {  // a x h
  return {-(a.z * h.y), a.z * h.x, a.x * h.y - a.y * h.x};
}

template <class S>
Vec3<S> horizontalCross(const Vec3<S>& h, const Vec3<S>& a) {  // h x a
  return {h.y * a.z, -(h.x * a.z), h.x * a.y - h.y * a.x};
}

// The heading frame's unit x and y (see turnedByMinus) as types: the products with their
// zero and unit components are left out instead of computed in interval arithmetic.
struct UnitX {};
struct UnitY {};
template <class S>
S dotHorizontal(const Vec3<S>& a, UnitX) { return a.x; }
template <class S>
S dotHorizontal(const Vec3<S>& a, UnitY) { return a.y; }
template <class S>
Vec3<S> crossHorizontal(const Vec3<S>& a, UnitX) { return {S(0.0), a.z, -a.y}; }  // a x e_x
template <class S>
Vec3<S> horizontalCross(UnitY, const Vec3<S>& a) { return {a.z, S(0.0), -a.x}; }  // e_y x a

template <class S>
S norm2(const Vec3<S>& a) {
  using cfplan::sqr;  // double and Interval; Dual by argument-dependent lookup
  return sqr(a.x) + sqr(a.y) + sqr(a.z);
}

/// cos x and sin x together: an interval's pair shares its end values (the yaw's four
/// interval functions cost eight cosines otherwise).
template <class S>
std::pair<S, S> cosAndSin(const S& x) {
  using std::cos;
  using std::sin;
  return {cos(x), sin(x)};
}
inline std::pair<IntervalDual, IntervalDual> cosAndSin(const IntervalDual& x) {
  const Interval c = cos(x.v), s = sin(x.v);
  return {IntervalDual(c, -s * x.d), IntervalDual(s, c * x.d)};
}

/// Inputs of the map: acceleration, jerk, snap (world frame) and yaw with two derivatives.
template <class S>
struct FlatInputs {
  Vec3<S> a, j, s;
  S yaw, yaw_rate, yaw_acc;
};

template <class S>
struct FlatResult {
  S c;                 // mass-normalised thrust
  S den;               // the heading denominator (Rates::den)
  Vec3<S> x_B, y_B, z_B;
  S omega_x, omega_y, omega_z;
  S alpha_x, alpha_y, alpha_z;
  std::array<S, 4> motor;  // N
};

/// The attitude and the body rates (sections 6.1-6.2 of the vehicle notes) in a heading
/// convention; `den` is the heading denominator: x_C . x_B = |z_B x x_C| (firmware, ZXY)
/// or y_C . y_B = |y_C x z_B| (seed, ZYX), zero at the convention's singularity.
template <class S>
struct Rates {
  S c, inv_c, den;
  Vec3<S> x_B, y_B, z_B;
  S omega_x, omega_y, omega_z;
};

/// bodyRates with the heading axes x_C and y_C given (horizontal unit vectors, or UnitX
/// and UnitY in the heading frame).
template <class S, class XAxis, class YAxis>
Rates<S> bodyRatesAbout(const Vec3<S>& a, const Vec3<S>& j, const XAxis& x_C, const YAxis& y_C, const S& yaw_rate,
                        HeadingConvention heading) {
  using std::sqrt;
  Rates<S> r;
  const Vec3<S> t{a.x, a.y, a.z + S(kGravity_mps2)};
  r.c = sqrt(norm2(t));
  r.inv_c = S(1.0) / r.c;
  r.z_B = r.inv_c * t;
  const bool firmware = heading == HeadingConvention::kFirmware;
  if (firmware) {
    const Vec3<S> zb_x_xc = crossHorizontal(r.z_B, x_C);
    r.den = sqrt(norm2(zb_x_xc));
    r.y_B = (S(1.0) / r.den) * zb_x_xc;
    r.x_B = cross(r.y_B, r.z_B);
  } else {
    const Vec3<S> yc_x_zb = horizontalCross(y_C, r.z_B);
    r.den = sqrt(norm2(yc_x_zb));
    r.x_B = (S(1.0) / r.den) * yc_x_zb;
    r.y_B = cross(r.z_B, r.x_B);
  }
  r.omega_x = -dot(r.y_B, j) * r.inv_c;
  r.omega_y = dot(r.x_B, j) * r.inv_c;
  if (firmware) {
    // From x_C . y_B = 0 differentiated: psi' y_C . y_B + x_C . (-omega_z x_B + omega_x z_B) = 0.
    r.omega_z = (yaw_rate * dotHorizontal(r.y_B, y_C) + r.omega_x * dotHorizontal(r.z_B, x_C)) / r.den;
  } else {
    r.omega_z = (yaw_rate * dotHorizontal(r.x_B, x_C) + r.omega_y * dotHorizontal(r.z_B, y_C)) / r.den;
  }
  return r;
}

template <class S>
Rates<S> bodyRates(const Vec3<S>& a, const Vec3<S>& j, const S& yaw, const S& yaw_rate, HeadingConvention heading) {
  const auto [cy, sy] = cosAndSin(yaw);
  return bodyRatesAbout(a, j, Vec3<S>{cy, sy, S(0.0)}, Vec3<S>{-sy, cy, S(0.0)}, yaw_rate, heading);
}

/// v in the heading frame: turned by -yaw about the vertical, so that x_C and y_C become
/// the unit x and y. Every body rate, angular acceleration and motor thrust is a dot or
/// cross product of vectors at one instant, so it is the same in that frame. With
/// intervals it is far tighter there: in the world frame x_C's components range over
/// cos and sin of the yaw's range, and y_B . y_C (about 1) spreads with them; in the
/// heading frame only the horizontal components (small next to gravity) do.
template <class S>
Vec3<S> turnedByMinus(const Vec3<S>& v, const S& cos_yaw, const S& sin_yaw) {
  return {cos_yaw * v.x + sin_yaw * v.y, cos_yaw * v.y - sin_yaw * v.x, v.z};
}

/// bodyRates evaluated in the heading frame (the same rates; x_B, y_B, z_B in that frame).
template <class S>
Rates<S> bodyRatesInHeadingFrame(const Vec3<S>& a, const Vec3<S>& j, const S& yaw, const S& yaw_rate, HeadingConvention heading) {
  const auto [cy, sy] = cosAndSin(yaw);
  return bodyRatesAbout(turnedByMinus(a, cy, sy), turnedByMinus(j, cy, sy), UnitX{}, UnitY{}, yaw_rate, heading);
}

/// Sections 6.1-6.3 of the vehicle notes, in the vehicle's heading convention. The caller
/// guarantees c > 0 (checked separately as the free-fall limit); with intervals, a c or a
/// heading denominator that may reach zero makes every quantity unbounded, which the
/// checker reports as indeterminate.
template <class S, class XAxis, class YAxis>
FlatResult<S> flatnessAbout(const FlatInputs<S>& in, const XAxis& x_C, const YAxis& y_C, const Vehicle& v) {
  const Rates<S> b = bodyRatesAbout(in.a, in.j, x_C, y_C, in.yaw_rate, v.heading);
  FlatResult<S> r;
  r.c = b.c;
  r.den = b.den;
  r.x_B = b.x_B;
  r.y_B = b.y_B;
  r.z_B = b.z_B;
  r.omega_x = b.omega_x;
  r.omega_y = b.omega_y;
  r.omega_z = b.omega_z;
  const S inv_c = b.inv_c, den = b.den;
  const S c_dot = dot(r.z_B, in.j);
  const bool firmware = v.heading == HeadingConvention::kFirmware;

  r.alpha_x = (-dot(r.y_B, in.s) - 2.0 * c_dot * r.omega_x) * inv_c + r.omega_y * r.omega_z;
  r.alpha_y = (dot(r.x_B, in.s) - 2.0 * c_dot * r.omega_y) * inv_c - r.omega_x * r.omega_z;
  if (firmware) {
    // The omega_z relation differentiated once more (x_B' = omega_z y_B - omega_y z_B,
    // y_B' = -omega_z x_B + omega_x z_B, z_B' = omega_y x_B - omega_x y_B, x_C' = psi' y_C).
    const S yc_yb = dotHorizontal(r.y_B, y_C);
    const S yc_xb = dotHorizontal(r.x_B, y_C);
    const S yc_zb = dotHorizontal(r.z_B, y_C);
    const S xc_zb = dotHorizontal(r.z_B, x_C);
    r.alpha_z = (in.yaw_acc * yc_yb - 2.0 * in.yaw_rate * r.omega_z * yc_xb + 2.0 * in.yaw_rate * r.omega_x * yc_zb +
                 r.alpha_x * xc_zb + r.omega_x * r.omega_y * den + r.omega_y * r.omega_z * xc_zb) /
                den;
  } else {
    const S xc_xb = dotHorizontal(r.x_B, x_C);
    const S xc_yb = dotHorizontal(r.y_B, x_C);
    const S xc_zb = dotHorizontal(r.z_B, x_C);
    const S yc_zb = dotHorizontal(r.z_B, y_C);
    r.alpha_z = (in.yaw_acc * xc_xb + 2.0 * in.yaw_rate * (r.omega_z * xc_yb - r.omega_y * xc_zb) -
                 r.omega_x * r.omega_y * den - r.omega_x * r.omega_z * yc_zb + r.alpha_y * yc_zb) /
                den;
  }

  // tau = J alpha + omega x J omega (diagonal J), then the inverse X mixer. (Constants as
  // doubles: a scalar times an interval is a third of an interval product.)
  const double jx = v.inertia_kgm2.x(), jy = v.inertia_kgm2.y(), jz = v.inertia_kgm2.z();
  const S tau_x = jx * r.alpha_x + (jz - jy) * r.omega_y * r.omega_z;
  const S tau_y = jy * r.alpha_y + (jx - jz) * r.omega_z * r.omega_x;
  const S tau_z = jz * r.alpha_z + (jy - jx) * r.omega_x * r.omega_y;
  const S thrust = v.mass_kg * r.c;
  const double arm = v.arm_length_m / std::sqrt(2.0);
  const S qt = 0.25 * thrust;
  const S qx = (0.25 / arm) * tau_x;
  const S qy = (0.25 / arm) * tau_y;
  const S qz = (0.25 / v.yaw_torque_coefficient_m) * tau_z;
  r.motor = {qt - qx - qy - qz, qt - qx + qy + qz, qt + qx + qy - qz, qt + qx - qy + qz};
  return r;
}

template <class S>
FlatResult<S> flatness(const FlatInputs<S>& in, const Vehicle& v) {
  const auto [cy, sy] = cosAndSin(in.yaw);
  return flatnessAbout(in, Vec3<S>{cy, sy, S(0.0)}, Vec3<S>{-sy, cy, S(0.0)}, v);
}

/// flatness() evaluated in the heading frame (see turnedByMinus): the same thrust, rates,
/// angular accelerations and motor thrusts; x_B, y_B, z_B in that frame.
template <class S>
FlatResult<S> flatnessInHeadingFrame(const FlatInputs<S>& in, const Vehicle& v) {
  const auto [cy, sy] = cosAndSin(in.yaw);
  FlatInputs<S> turned = in;
  turned.a = turnedByMinus(in.a, cy, sy);
  turned.j = turnedByMinus(in.j, cy, sy);
  turned.s = turnedByMinus(in.s, cy, sy);
  return flatnessAbout(turned, UnitX{}, UnitY{}, v);
}

}  // namespace cfplan::detail
