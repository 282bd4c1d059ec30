#pragma once
// Closed real intervals and the arithmetic needed to enclose the flatness map over a time
// interval. Rounding is not directed: enclosures are exact up to a few ulp, which the
// feasibility checker's stated relative tolerance (1e-9) absorbs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cfplan {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;

  constexpr Interval() = default;
  constexpr Interval(double v) : lo(v), hi(v) {}  // NOLINT: a point is an interval
  constexpr Interval(double l, double h) : lo(l), hi(h) {}
  static Interval entire() { return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}; }

  double width() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
  bool contains(double v) const { return lo <= v && v <= hi; }
  double mag() const { return std::max(std::abs(lo), std::abs(hi)); }

  Interval& operator+=(const Interval& o) { return *this = *this + o; }
  Interval& operator-=(const Interval& o) { return *this = *this - o; }
  Interval& operator*=(const Interval& o) { return *this = *this * o; }
  Interval& operator/=(const Interval& o) { return *this = *this / o; }

  friend Interval operator+(const Interval& a, const Interval& b) { return {a.lo + b.lo, a.hi + b.hi}; }
  friend Interval operator-(const Interval& a, const Interval& b) { return {a.lo - b.hi, a.hi - b.lo}; }
  friend Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }
  [[gnu::always_inline]] friend Interval operator*(const Interval& a, const Interval& b) {
    // Straight-line min and max (no loop): the checker multiplies intervals millions of times.
    const double p0 = a.lo * b.lo, p1 = a.lo * b.hi, p2 = a.hi * b.lo, p3 = a.hi * b.hi;
    return {std::min(std::min(p0, p1), std::min(p2, p3)), std::max(std::max(p0, p1), std::max(p2, p3))};
  }
  friend Interval operator*(double s, const Interval& a) { return s >= 0.0 ? Interval(s * a.lo, s * a.hi) : Interval(s * a.hi, s * a.lo); }
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.lo <= 0.0 && b.hi >= 0.0) return entire();  // no bound through a possible zero
    return a * Interval(1.0 / b.hi, 1.0 / b.lo);
  }
};

inline Interval hull(const Interval& a, const Interval& b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

/// x^2, tighter than x * x when x straddles zero.
inline Interval sqr(const Interval& x) {
  if (x.lo >= 0) return {x.lo * x.lo, x.hi * x.hi};
  if (x.hi <= 0) return {x.hi * x.hi, x.lo * x.lo};
  return {0.0, std::max(x.lo * x.lo, x.hi * x.hi)};
}
inline double sqr(double x) { return x * x; }

inline Interval sqrt(const Interval& x) { return {std::sqrt(std::max(0.0, x.lo)), std::sqrt(std::max(0.0, x.hi))}; }

inline Interval abs(const Interval& x) {
  if (x.lo >= 0) return x;
  if (x.hi <= 0) return -x;
  return {0.0, std::max(-x.lo, x.hi)};
}

inline Interval cos(const Interval& x) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (!(x.width() < kTwoPi)) return {-1.0, 1.0};
  double lo = std::min(std::cos(x.lo), std::cos(x.hi));
  double hi = std::max(std::cos(x.lo), std::cos(x.hi));
  // Extremes of cos inside: maxima at 2k pi, minima at (2k+1) pi.
  const double k_max = std::ceil(x.lo / kTwoPi);
  if (k_max * kTwoPi <= x.hi) hi = 1.0;
  const double k_min = std::ceil((x.lo - std::numbers::pi) / kTwoPi);
  if (k_min * kTwoPi + std::numbers::pi <= x.hi) lo = -1.0;
  return {lo, hi};
}

inline Interval sin(const Interval& x) { return cos(x - Interval(std::numbers::pi / 2)); }

/// A function's range and its derivative's range over one box, carried through the flatness
/// map (forward mode with interval parts) for the mean-value form
/// f(X) in f(m) + f'(X) (X - m), which tightens quadratically as X shrinks where plain
/// interval arithmetic tightens linearly.
struct IntervalDual {
  Interval v;  ///< range of the value
  Interval d;  ///< range of the derivative

  IntervalDual() = default;
  IntervalDual(double c) : v(c), d(0.0) {}  // NOLINT: constants mix freely
  IntervalDual(const Interval& value, const Interval& derivative) : v(value), d(derivative) {}

  friend IntervalDual operator+(const IntervalDual& a, const IntervalDual& b) { return {a.v + b.v, a.d + b.d}; }
  friend IntervalDual operator-(const IntervalDual& a, const IntervalDual& b) { return {a.v - b.v, a.d - b.d}; }
  friend IntervalDual operator-(const IntervalDual& a) { return {-a.v, -a.d}; }
  [[gnu::always_inline]] friend IntervalDual operator*(const IntervalDual& a, const IntervalDual& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
  friend IntervalDual operator*(double s, const IntervalDual& a) { return {s * a.v, s * a.d}; }
  friend IntervalDual operator/(const IntervalDual& a, const IntervalDual& b) {
    const Interval q = a.v / b.v;
    return {q, (a.d - q * b.d) / b.v};
  }
};

inline IntervalDual sqr(const IntervalDual& x) { return {sqr(x.v), Interval(2.0) * x.v * x.d}; }
inline IntervalDual sqrt(const IntervalDual& x) {
  const Interval r = sqrt(x.v);
  return {r, x.d / (Interval(2.0) * r)};  // unbounded where the root may reach 0
}
inline IntervalDual cos(const IntervalDual& x) { return {cos(x.v), -sin(x.v) * x.d}; }
inline IntervalDual sin(const IntervalDual& x) { return {sin(x.v), cos(x.v) * x.d}; }

/// The mean-value enclosure over [t0, t1] of a function with value `at_mid` at the midpoint
/// and the ranges `over` of value and derivative, intersected with the plain range.
inline Interval meanValueRange(const Interval& at_mid, const IntervalDual& over, double t0, double t1) {
  const double half = 0.5 * (t1 - t0);
  const Interval centred = at_mid + over.d * Interval(-half, half);
  // Across NaN (an undefined attitude) the plain range stays, and so it does where both
  // miss each other by rounding.
  if (!(centred.lo <= centred.hi) || !(over.v.lo <= over.v.hi)) return over.v;
  const Interval both(std::max(centred.lo, over.v.lo), std::min(centred.hi, over.v.hi));
  return both.lo <= both.hi ? both : over.v;
}

}  // namespace cfplan
