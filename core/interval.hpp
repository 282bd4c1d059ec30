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
  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
  }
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

}  // namespace cfplan
