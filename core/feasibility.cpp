// Certified checks by branch and bound over time. Each limit is a quantity q(t) whose
// maximum over a segment must stay below a bound. An enclosure gives bounds of q over a
// subinterval; the subinterval with the highest upper bound is split until the bounds meet
// (peak found to peak_tolerance), a point value exceeds the limit (witness), or the budget
// ends (indeterminate).
//
// Why these enclosures: speed^2, |a|^2 and |a + g e3|^2 are polynomials, and so are the
// numerator |j x (a + g e3)|^2 and denominator |a + g e3|^4 of the squared roll/pitch
// rate, and the tilt cosine's parts. For polynomials we use Bernstein coefficients (the
// convex-hull property): exact at the ends and quadratically tight under subdivision, with
// no root finding that can lose roots to rounding (the failure mode of companion-matrix or
// Sturm approaches at degree 18-20). Yaw rate and motor thrusts involve the normalised
// heading, so they are enclosed by interval arithmetic on the flatness map, fed with
// Bernstein ranges of each flat-output derivative; that is linearly tight, so it needs more
// splits, but it is conservative, which sampling never is.
#include "core/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include "core/detail/flatness_impl.hpp"
#include "core/flatness.hpp"
#include "core/power_polynomial.hpp"

namespace cfplan {
namespace {

struct Box {
  double upper;
  double t0, t1;
  bool operator<(const Box& o) const { return upper < o.upper; }
};

struct PeakResult {
  Verdict verdict = Verdict::kSatisfied;
  double upper = 0.0;
  double attained = -std::numeric_limits<double>::infinity();
  double t_attained = 0.0;
};

// Maximises q over [0, T]: enclose(t0, t1) -> Interval, value(t) -> double. `floor` is a
// value q is known to reach elsewhere (other segments): with `refine`, subintervals that
// cannot beat it by more than the tolerance are not split, so only the segment holding the
// overall peak is refined to full accuracy (branch and bound over the whole trajectory).
// `known`: what an earlier pass found on [0, T] (its bound and value reached), which then
// stand for the whole interval's enclosure and the values at its ends.
// Levels of the bisection whose split points are sampled for the floor (2: 3 points;
// deeper costs more than it saves).
constexpr int kFloorSampleDepth = 2;

template <class Enclose, class Value>
PeakResult certifyMaximum(Enclose&& enclose, Value&& value, double T, double limit, double abs_floor,
                          const FeasibilityOptions& o, bool refine, double floor, const std::optional<PeakResult>& known,
                          int sample_depth = 0) {
  PeakResult r;
  const double scale = std::max(std::abs(limit), abs_floor);
  const double accept = limit + o.relative_tolerance * scale;
  auto consider = [&](double t) {
    const double v = value(t);
    if (std::isnan(v)) return;
    if (v > r.attained) {
      r.attained = v;
      r.t_attained = t;
    }
  };
  // A max-heap of boxes by upper bound, in storage kept between calls (each check runs a
  // few hundred of these; allocating a queue for each cost more than some of them).
  thread_local std::vector<Box> storage;
  std::vector<Box>& heap = storage;
  heap.clear();
  auto push = [&](const Box& b) {
    heap.push_back(b);
    std::push_heap(heap.begin(), heap.end());
  };
  if (known) {
    if (!std::isnan(known->attained)) {
      r.attained = known->attained;
      r.t_attained = known->t_attained;
    }
    push({std::isnan(known->upper) ? std::numeric_limits<double>::infinity() : known->upper, 0.0, T});
    if (sample_depth > 0) {
      // Only values at the points the bisection would split at, `sample_depth` levels deep
      // (computed as it computes them, so the point caches serve it later): the refinement
      // of every segment then starts from a floor near the peak.
      auto sample = [&](auto&& self, double a, double b, int depth) -> void {
        const double mid = 0.5 * (a + b);
        consider(mid);
        if (depth > 1) {
          self(self, a, mid, depth - 1);
          self(self, mid, b, depth - 1);
        }
      };
      sample(sample, 0.0, T, sample_depth);
      r.upper = heap.front().upper;
      r.verdict = r.attained > accept ? Verdict::kViolated : r.upper <= accept ? Verdict::kSatisfied : Verdict::kIndeterminate;
      return r;
    }
  } else {
    consider(0.0);
    consider(T);
    const Interval whole = enclose(0.0, T);
    push({std::isnan(whole.hi) ? std::numeric_limits<double>::infinity() : whole.hi, 0.0, T});
  }
  int examined = 1;
  // Upper bounds of subintervals dropped because they cannot beat the peak by more than the
  // tolerance: they still bound the quantity, so the certified peak includes them.
  double dropped_upper = -std::numeric_limits<double>::infinity();
  auto bound = [&] { return std::max({heap.empty() ? r.attained : heap.front().upper, r.attained, dropped_upper}); };
  auto best = [&] { return std::max(r.attained, floor); };
  while (!heap.empty()) {
    const Box top = heap.front();
    if (bound() - best() <= o.peak_tolerance * scale) break;  // peak pinned down
    if (!refine && (bound() <= accept || r.attained > accept)) break;  // verdict decided
    if (examined >= o.max_subintervals) break;
    std::pop_heap(heap.begin(), heap.end());
    heap.pop_back();
    const double mid = 0.5 * (top.t0 + top.t1);
    if (!(mid > top.t0 && mid < top.t1)) {  // cannot split further in floating point
      dropped_upper = std::max(dropped_upper, top.upper);
      continue;
    }
    consider(mid);
    for (const auto& [a, b] : {std::pair{top.t0, mid}, std::pair{mid, top.t1}}) {
      const Interval e = enclose(a, b);
      const double hi = std::isnan(e.hi) ? std::numeric_limits<double>::infinity() : e.hi;
      if (hi > best() + o.peak_tolerance * scale * 0.5) push({hi, a, b});
      else dropped_upper = std::max(dropped_upper, hi);
      ++examined;
    }
  }
  r.upper = bound();
  if (r.attained > accept) r.verdict = Verdict::kViolated;
  else if (r.upper <= accept) r.verdict = Verdict::kSatisfied;
  else r.verdict = Verdict::kIndeterminate;
  return r;
}

// The products the checker builds for every segment, on coefficient arrays whose sizes are
// known at compile time (the derivatives of a degree-7 piece): unrolled, with no list to
// grow, then stored once. Temporaries of the generic operators cost more than the arithmetic.
template <std::size_t N>
using Coefficients = std::array<double, N>;

// x^2 from the products on and above the diagonal (those below are the same): half the
// multiplications of x * x.
template <std::size_t N>
Coefficients<2 * N - 1> square(const Coefficients<N>& x) {
  Coefficients<2 * N - 1> r{};
  for (std::size_t i = 0; i < N; ++i) {
    r[2 * i] += x[i] * x[i];
    const double twice = 2.0 * x[i];
    for (std::size_t k = i + 1; k < N; ++k) r[i + k] += twice * x[k];
  }
  return r;
}

// x y - u w (the components of a cross product).
template <std::size_t A, std::size_t B>
Coefficients<A + B - 1> productDifference(const Coefficients<A>& x, const Coefficients<B>& y, const Coefficients<A>& u,
                                          const Coefficients<B>& w) {
  Coefficients<A + B - 1> r{};
  for (std::size_t i = 0; i < A; ++i) {
    for (std::size_t k = 0; k < B; ++k) r[i + k] += x[i] * y[k];
  }
  for (std::size_t i = 0; i < A; ++i) {
    for (std::size_t k = 0; k < B; ++k) r[i + k] -= u[i] * w[k];
  }
  return r;
}

template <std::size_t N>
Coefficients<N> operator+(const Coefficients<N>& a, const Coefficients<N>& b) {
  Coefficients<N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] + b[i];
  return r;
}

template <std::size_t N>
PowerPolynomial stored(const Coefficients<N>& c) {
  PowerPolynomial p;
  p.c.assign(c.data(), c.data() + N);
  return p;
}

// The slot for a new entry of a small ring cache, grown on demand up to `capacity`: most
// segments are decided by a few enclosures, so few rings fill. (Growing from a quarter of
// it: doubling from one entry copied the ring five times over.)
template <class T>
T& ringSlot(std::vector<T>& ring, std::size_t& next, std::size_t capacity) {
  if (ring.size() < capacity) {
    if (ring.empty()) ring.reserve(capacity / 4);
    return ring.emplace_back();
  }
  return ring[next++ % capacity];
}

// p's derivative of order Order at t, Horner on the differentiated coefficients with the
// factors known at compile time: Polynomial::evaluate(t, order) (the same sums, so the same
// bits), inlined where the checker evaluates the flatness map at a point.
template <int Order>
double derivativeAt(const Polynomial& p, double t) {
  constexpr auto factors = [] {
    std::array<double, kPolynomialCoefficients> f{};
    for (int k = Order; k < kPolynomialCoefficients; ++k) {
      double factor = 1.0;
      for (int m = 0; m < Order; ++m) factor *= static_cast<double>(k - m);
      f[static_cast<std::size_t>(k)] = factor;
    }
    return f;
  }();
  double result = 0.0;
  for (int k = kPolynomialDegree; k >= Order; --k) result = result * t + factors[static_cast<std::size_t>(k)] * p.c[static_cast<std::size_t>(k)];
  return result;
}

// Polynomials of one segment, built once.
struct SegmentPolys {
  std::array<PowerPolynomial, 3> p;         // position (the workspace check's)
  PowerPolynomial speed2, accel2, thrust2;  // |v|^2, |a|^2, |a + g e3|^2
  PowerPolynomial tz;                      // a_z + g
  PowerPolynomial rate_num;                // |j x (a + g e3)|^2
  PowerPolynomial horizontal2, tz2;        // a_x^2 + a_y^2, (a_z + g)^2: tan^2 of the tilt is their ratio
  PowerPolynomial thrust4;                 // |a + g e3|^4
  const Segment& segment;

  explicit SegmentPolys(const Segment& seg) : segment(seg) {
    // Derivative k of a degree-7 piece has degree 7 - k: its zero tail is dropped, which
    // keeps the products (speed^2 has degree 12, not 14) and every Bernstein range small.
    constexpr std::size_t n = kPolynomialCoefficients;
    std::array<Coefficients<n - 1>, 3> v;
    std::array<Coefficients<n - 2>, 3> a;
    std::array<Coefficients<n - 3>, 3> j;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const Polynomial& poly = seg.axes[axis];
      // (k + order)! / k!, exact in doubles
      for (std::size_t k = 0; k + 1 < n; ++k) v[axis][k] = static_cast<double>(k + 1) * poly.c[k + 1];
      for (std::size_t k = 0; k + 2 < n; ++k) a[axis][k] = static_cast<double>((k + 1) * (k + 2)) * poly.c[k + 2];
      for (std::size_t k = 0; k + 3 < n; ++k) j[axis][k] = static_cast<double>((k + 1) * (k + 2) * (k + 3)) * poly.c[k + 3];
      p[axis] = stored(poly.c);
    }
    speed2 = stored(square(v[0]) + square(v[1]) + square(v[2]));
    Coefficients<n - 2> t = a[2];  // a_z + g
    t[0] += kGravity_mps2;
    tz = stored(t);
    const Coefficients<2 * (n - 2) - 1> horizontal = square(a[0]) + square(a[1]), vertical = square(t);
    horizontal2 = stored(horizontal);
    tz2 = stored(vertical);
    accel2 = stored(horizontal + square(a[2]));
    const Coefficients<2 * (n - 2) - 1> thrust = horizontal + vertical;
    thrust2 = stored(thrust);
    // j x t with t = (a_x, a_y, a_z + g)
    const auto cx = productDifference(j[1], t, j[2], a[1]);
    const auto cy = productDifference(j[2], a[0], j[0], t);
    const auto cz = productDifference(j[0], a[1], j[1], a[0]);
    rate_num = stored(square(cx) + square(cy) + square(cz));
    thrust4 = stored(square(thrust));
  }

  /// The flatness map's inputs over [t0, t1], each with its time derivative's range (the
  /// snap's is the fifth derivative): one Taylor shift per axis serves all its derivatives.
  detail::FlatInputs<IntervalDual> enclose(double t0, double t1) const {
    std::array<std::array<Interval, 6>, 4> d{};
    for (std::size_t axis = 0; axis < 3; ++axis) bernsteinDerivativeRanges(segment.axes[axis], t0, t1, 5, d[axis].data(), 2);
    bernsteinDerivativeRanges(segment.axes[3], t0, t1, 3, d[3].data());
    auto with = [&](std::size_t axis, std::size_t order) { return IntervalDual(d[axis][order], d[axis][order + 1]); };
    return {{with(0, 2), with(1, 2), with(2, 2)}, {with(0, 3), with(1, 3), with(2, 3)}, {with(0, 4), with(1, 4), with(2, 4)},
            with(3, 0),  with(3, 1),  with(3, 2)};
  }

  detail::FlatInputs<Interval> plainInputs(double t0, double t1) const {
    std::array<std::array<Interval, 5>, 4> d{};
    for (std::size_t axis = 0; axis < 3; ++axis) bernsteinDerivativeRanges(segment.axes[axis], t0, t1, 4, d[axis].data(), 2);
    bernsteinDerivativeRanges(segment.axes[3], t0, t1, 2, d[3].data());
    return {{d[0][2], d[1][2], d[2][2]}, {d[0][3], d[1][3], d[2][3]}, {d[0][4], d[1][4], d[2][4]}, d[3][0], d[3][1], d[3][2]};
  }

  // The midpoint of the mean-value form, in plain doubles (the same map at a point).
  detail::FlatInputs<double> at(double t) const {
    const auto& [x, y, z, yaw] = segment.axes;
    return {{derivativeAt<2>(x, t), derivativeAt<2>(y, t), derivativeAt<2>(z, t)},
            {derivativeAt<3>(x, t), derivativeAt<3>(y, t), derivativeAt<3>(z, t)},
            {derivativeAt<4>(x, t), derivativeAt<4>(y, t), derivativeAt<4>(z, t)},
            derivativeAt<0>(yaw, t),
            derivativeAt<1>(yaw, t),
            derivativeAt<2>(yaw, t)};
  }

  /// The yaw rate alone in the mean-value form, as flatness(t0, t1, v, true).omega_z gives
  /// it (the same body-rate map on the same ranges, so the same bits) without the angular
  /// accelerations and motor thrusts, nor the snap's range: the yaw-rate check refines
  /// its own subintervals, which the motor checks seldom share.
  [[gnu::flatten]] Interval centredYawRate(double t0, double t1, const Vehicle& v) const {
    for (const auto& e : cache_) {
      if (e.t0 == t0 && e.t1 == t1 && e.centred) return e.result.omega_z;
    }
    std::array<std::array<Interval, 5>, 4> d{};
    for (std::size_t axis = 0; axis < 3; ++axis) bernsteinDerivativeRanges(segment.axes[axis], t0, t1, 4, d[axis].data(), 2);
    bernsteinDerivativeRanges(segment.axes[3], t0, t1, 2, d[3].data());
    auto with = [&](std::size_t axis, std::size_t order) { return IntervalDual(d[axis][order], d[axis][order + 1]); };
    const detail::Vec3<IntervalDual> a{with(0, 2), with(1, 2), with(2, 2)}, j{with(0, 3), with(1, 3), with(2, 3)};
    const detail::Rates<IntervalDual> over = detail::bodyRatesInHeadingFrame(a, j, with(3, 0), with(3, 1), v.heading);
    const double mid = pointAt(0.5 * (t0 + t1), v, false).omega_z;
    return twoSidedRange(over.omega_z, pointAt(t0, v, false).omega_z, pointAt(t1, v, false).omega_z, t0, t1,
                         meanValueRange(mid, over.omega_z, t0, t1));
  }

  /// The body yaw rate and (with `motors`) the motor thrusts at one instant. The ends and
  /// the midpoint of a subinterval are the ends of its halves, so the last few are kept.
  struct PointValues {
    double t = 0.0;
    bool motors = false;
    bool defined = false;  ///< as flatnessMap's: not in free fall, nor at the heading singularity
    double omega_z = 0.0;
    std::array<double, 4> motor{};
  };
  PointValues pointAt(double t, const Vehicle& v, bool motors) const {
    for (const PointValues& e : points_) {
      if (e.t == t && (e.motors || !motors)) return e;
    }
    PointValues p;
    p.t = t;
    p.motors = motors;
    const detail::FlatInputs<double> m = at(t);
    auto defined = [](double c, double den) { return !(c < kMinNormalisedThrust_mps2) && !(den < kMinHeadingDenominator); };
    if (motors) {
      const detail::FlatResult<double> f = detail::flatness(m, v);
      p.omega_z = f.omega_z;  // the same body-rate map as below: the same bits
      p.motor = f.motor;
      p.defined = defined(f.c, f.den);
    } else {
      const detail::Rates<double> r = detail::bodyRates(m.a, m.j, m.yaw, m.yaw_rate, v.heading);
      p.omega_z = r.omega_z;
      p.defined = defined(r.c, r.den);
    }
    ringSlot(points_, next_point_, kPointCacheSize) = p;
    return p;
  }

  /// What the checker bounds through the interval flatness map: the body yaw rate and the
  /// motor thrusts.
  struct MapRanges {
    Interval omega_z;
    std::array<Interval, 4> motor;
  };

  /// The interval flatness map over [t0, t1]; `centred`: in the mean-value form, about
  /// twice the work per subinterval but far fewer subintervals to pin a peak down. Yaw
  /// rate and both motor checks split the segment at the same points, so the last few
  /// enclosures are kept and reused.
  [[gnu::flatten]] const MapRanges& flatness(double t0, double t1, const Vehicle& v, bool centred) const {
    for (const auto& e : cache_) {
      if (e.t0 == t0 && e.t1 == t1 && e.centred == centred) return e.result;
    }
    CacheEntry* slot = &ringSlot(cache_, next_, kCacheSize);
    slot->t0 = t0;
    slot->t1 = t1;
    slot->centred = centred;
    MapRanges& r = slot->result;
    if (!centred) {
      const detail::FlatResult<Interval> plain = detail::flatnessInHeadingFrame(plainInputs(t0, t1), v);
      r.omega_z = plain.omega_z;
      r.motor = plain.motor;
      return r;
    }
    const detail::FlatResult<IntervalDual> over = detail::flatnessInHeadingFrame(enclose(t0, t1), v);
    const PointValues mid = pointAt(0.5 * (t0 + t1), v, true), start = pointAt(t0, v, true), end = pointAt(t1, v, true);
    r.omega_z = twoSidedRange(over.omega_z, start.omega_z, end.omega_z, t0, t1, meanValueRange(mid.omega_z, over.omega_z, t0, t1));
    for (std::size_t k = 0; k < 4; ++k) {
      r.motor[k] = twoSidedRange(over.motor[k], start.motor[k], end.motor[k], t0, t1, meanValueRange(mid.motor[k], over.motor[k], t0, t1));
    }
    return r;
  }

 private:
  /// The range over [t0, t1] of a function with values y0, y1 at the ends and derivative in
  /// over.d, intersected with `otherwise`. By the mean-value theorem from each end,
  /// y0 + d_lo (t - t0) <= f(t) <= y0 + d_hi (t - t0) and y1 - d_hi (t1 - t) <= f(t) <=
  /// y1 - d_lo (t1 - t): the bound is where those lines cross. Where the derivative keeps
  /// its sign that is the larger end, exactly; at a peak it overestimates about half as
  /// much as the mean-value form. So segments are proven below another's peak, and the
  /// peak is pinned down, with fewer splits.
  static Interval twoSidedRange(const IntervalDual& over, double y0, double y1, double t0, double t1, const Interval& otherwise) {
    const double lo = over.d.lo, hi = over.d.hi, h = t1 - t0;
    if (!std::isfinite(y0) || !std::isfinite(y1) || !std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return otherwise;
    // The crossing's time divides by hi - lo: where the slopes are (nearly) one, rounding
    // could move it, so only the ends count then, and only when the sign is known.
    const bool crossing = hi - lo > 1e-6 * std::max(std::abs(lo), std::abs(hi));
    if (!crossing && !(lo > 0.0 || hi < 0.0)) return otherwise;
    auto upperAt = [&](double tau) { return std::min(y0 + hi * tau, y1 - lo * (h - tau)); };
    auto lowerAt = [&](double tau) { return std::max(y0 + lo * tau, y1 - hi * (h - tau)); };
    double upper = std::max(upperAt(0.0), upperAt(h)), lower = std::min(lowerAt(0.0), lowerAt(h));
    if (crossing) {
      upper = std::max(upper, upperAt(std::clamp((y1 - lo * h - y0) / (hi - lo), 0.0, h)));
      lower = std::min(lower, lowerAt(std::clamp((y0 - y1 + hi * h) / (hi - lo), 0.0, h)));
    }
    const Interval both(std::max(lower, otherwise.lo), std::min(upper, otherwise.hi));
    return both.lo <= both.hi ? both : otherwise;
  }

  static constexpr std::size_t kPointCacheSize = 16;
  mutable std::vector<PointValues> points_;
  mutable std::size_t next_point_ = 0;

  struct CacheEntry {
    double t0, t1;
    bool centred;
    MapRanges result;
  };
  static constexpr std::size_t kCacheSize = 32;
  mutable std::vector<CacheEntry> cache_;
  mutable std::size_t next_ = 0;
};

struct Spec {
  const char* name;
  const char* unit;
  double limit;
  bool lower;  // the quantity must stay above `limit`
};

LimitCheck toCheck(const Spec& spec, const PeakResult& r, double segment_start, std::size_t segment) {
  LimitCheck c;
  c.name = spec.name;
  c.unit = spec.unit;
  c.verdict = r.verdict;
  c.segment = segment;
  c.time_s = segment_start + r.t_attained;
  if (spec.lower) {  // maximised the negated quantity
    c.limit = -spec.limit;
    c.peak = -r.upper;
    c.attained = -r.attained;
  } else {
    c.limit = spec.limit;
    c.peak = r.upper;
    c.attained = r.attained;
  }
  return c;
}

// The scale below which the peak tolerance stops shrinking with the limit (quantities whose
// limit may be 0: a motor's minimum thrust, the workspace excursion).
double scaleFloor(std::string_view name) {
  if (name == "motor_thrust_min") return 1e-6;
  if (name == "workspace") return 1e-3;
  return 1e-9;
}

// `lower`: c.lowerBound(), known for every entry of a limit (the checker asks it of every
// entry several times, and it compares names).
double severity(const LimitCheck& c, bool lower) {
  // How far into (positive) or away from (negative) the limit, in units of the limit.
  const double scale = std::max(std::abs(c.limit), 1e-9);
  return lower ? (c.limit - c.peak) / scale : (c.peak - c.limit) / scale;
}

// Checks one segment (starting at absolute time t_start) against every limit, or only
// against `only`. Without `refine` each limit stops as soon as its verdict is decided, so
// its peak is a looser upper bound; the report refines the worst segments afterwards, each
// only as far as it could beat `floor`, the extreme value found so far on other segments
// (as maximised: for lower limits the negated smallest value), starting from what the first
// pass found there (`known`).
void checkSegment(std::vector<LimitCheck>& out, const SegmentPolys& P, double t_start, std::size_t i, const Vehicle& vehicle,
                  const Limits& limits, const std::optional<FlightVolume>& workspace, const FeasibilityOptions& o, bool refine,
                  const char* only, double floor = -std::numeric_limits<double>::infinity(),
                  const std::optional<PeakResult>& known = std::nullopt, int sample_depth = 0) {
  const Segment& seg = P.segment;
  const double T = seg.duration_s;
  const double c_min = o.min_thrust_fraction_of_g * kGravity_mps2;
  const double f_max = limits.motor_thrust_fraction * vehicle.motor_thrust_max_N;
  const double f_min = vehicle.motor_thrust_min_N;
  auto certify = [&](const Spec& spec, auto&& enclose, auto&& value) {
    const PeakResult r = certifyMaximum(enclose, value, T, spec.limit, scaleFloor(spec.name), o, refine, floor, known, sample_depth);
    out.push_back(toCheck(spec, r, t_start, i));
  };
  auto wanted = [&](const char* name) { return only == nullptr || std::string_view(only) == name; };

  // velocity: sqrt of the Bernstein range of |v|^2
  if (wanted("velocity")) {
    Spec spec{"velocity", "m/s", limits.velocity_mps, false};
    certify(spec, [&](double a, double b) { return sqrt(bernsteinRange(P.speed2, a, b)); },
                             [&](double t) { return std::sqrt(std::max(0.0, P.speed2.evaluate(t))); });
  }
  if (wanted("acceleration")) {
    Spec spec{"acceleration", "m/s^2", limits.acceleration_mps2, false};
    certify(spec, [&](double a, double b) { return sqrt(bernsteinRange(P.accel2, a, b)); },
                             [&](double t) { return std::sqrt(std::max(0.0, P.accel2.evaluate(t))); });
  }
  // free fall: the mass-normalised thrust |a + g e3| must stay above c_min
  if (wanted("thrust_min")) {
    Spec spec{"thrust_min", "m/s^2", -c_min, true};
    certify(spec, [&](double a, double b) { return -sqrt(bernsteinRange(P.thrust2, a, b)); },
                             [&](double t) { return -std::sqrt(std::max(0.0, P.thrust2.evaluate(t))); });
  }
  // tilt = atan(sqrt(tan^2)), tan^2 = (a_x^2 + a_y^2) / t_z^2 while t_z > 0: a rational
  // Bernstein range, quadratically tight. Where t_z may reach 0, acos(t_z / |t|) from the
  // ranges of both (acos is decreasing: the upper bound comes from the lowest cosine).
  if (wanted("tilt")) {
    Spec spec{"tilt", "rad", limits.tilt_rad, false};
    auto enclose = [&](double a, double b) {
      if (P.tz.evaluate(a) > 0) {  // and t_z^2 > 0 throughout: t_z stays positive
        if (const auto tan2 = rationalBernsteinRange(P.horizontal2, P.tz2, a, b)) {
          return Interval(std::atan(std::sqrt(std::max(0.0, tan2->lo))), std::atan(std::sqrt(std::max(0.0, tan2->hi))));
        }
      }
      const Interval cosine = bernsteinRange(P.tz, a, b) / sqrt(bernsteinRange(P.thrust2, a, b));
      return Interval(std::acos(std::clamp(cosine.hi, -1.0, 1.0)), std::acos(std::clamp(cosine.lo, -1.0, 1.0)));
    };
    auto value = [&](double t) {
      const double c = std::sqrt(P.thrust2.evaluate(t));
      return c > 0 ? std::acos(std::clamp(P.tz.evaluate(t) / c, -1.0, 1.0)) : std::numbers::pi;
    };
    certify(spec, enclose, value);
  }
  // roll/pitch rate: |omega_xy| = |j x t| / |t|^2 (independent of yaw): the square root
  // of the rational range of |j x t|^2 / |t|^4, else the quotient of both ranges.
  if (wanted("roll_pitch_rate")) {
    Spec spec{"roll_pitch_rate", "rad/s", limits.roll_pitch_rate_radps, false};
    auto enclose = [&](double a, double b) {
      if (const auto rate2 = rationalBernsteinRange(P.rate_num, P.thrust4, a, b)) return sqrt(*rate2);
      return sqrt(bernsteinRange(P.rate_num, a, b)) / bernsteinRange(P.thrust2, a, b);
    };
    auto value = [&](double t) {
      const double d = P.thrust2.evaluate(t);
      return d > 0 ? std::sqrt(std::max(0.0, P.rate_num.evaluate(t))) / d : std::numeric_limits<double>::infinity();
    };
    certify(spec, enclose, value);
  }
  // yaw rate and motor thrusts: interval flatness map
  if (wanted("yaw_rate")) {
    Spec spec{"yaw_rate", "rad/s", limits.yaw_rate_radps, false};
    auto enclose = [&](double a, double b) {
      return abs(refine ? P.centredYawRate(a, b, vehicle) : P.flatness(a, b, vehicle, false).omega_z);
    };
    auto value = [&](double t) {
      const auto p = P.pointAt(t, vehicle, false);
      return p.defined ? std::abs(p.omega_z) : std::numeric_limits<double>::infinity();
    };
    certify(spec, enclose, value);
  }
  if (wanted("motor_thrust_max")) {
    Spec spec{"motor_thrust_max", "N", f_max, false};
    auto enclose = [&](double a, double b) {
      const auto& m = P.flatness(a, b, vehicle, refine).motor;
      Interval r = m[0];
      for (int k = 1; k < 4; ++k) r = Interval(std::max(r.lo, m[static_cast<std::size_t>(k)].lo), std::max(r.hi, m[static_cast<std::size_t>(k)].hi));
      return r;
    };
    auto value = [&](double t) {
      const auto p = P.pointAt(t, vehicle, true);
      return p.defined ? *std::max_element(p.motor.begin(), p.motor.end()) : std::numeric_limits<double>::infinity();
    };
    certify(spec, enclose, value);
  }
  if (wanted("motor_thrust_min")) {
    Spec spec{"motor_thrust_min", "N", -f_min, true};
    auto enclose = [&](double a, double b) {
      const auto& m = P.flatness(a, b, vehicle, refine).motor;
      Interval r = -m[0];
      for (int k = 1; k < 4; ++k) {
        const Interval n = -m[static_cast<std::size_t>(k)];
        r = Interval(std::max(r.lo, n.lo), std::max(r.hi, n.hi));
      }
      return r;
    };
    auto value = [&](double t) {
      const auto p = P.pointAt(t, vehicle, true);
      return p.defined ? -*std::min_element(p.motor.begin(), p.motor.end()) : std::numeric_limits<double>::infinity();
    };
    certify(spec, enclose, value);
  }
  // workspace: the excursion out of the flight volume (negative = inside with margin):
  // the smallest over its boxes (interior and pads) of the largest excursion out of each.
  if (workspace && wanted("workspace")) {
    Spec spec{"workspace", "m", o.workspace_tolerance_m, false};
    std::vector<const Workspace*> boxes{&workspace->interior};
    for (const Workspace& pad : workspace->pads) boxes.push_back(&pad);
    auto enclose = [&](double a, double b) {
      std::array<Interval, 3> p;
      for (std::size_t k = 0; k < 3; ++k) p[k] = bernsteinRange(P.p[k], a, b);
      Interval best(std::numeric_limits<double>::infinity());
      for (const Workspace* box : boxes) {
        Interval r(-std::numeric_limits<double>::infinity());
        for (int k = 0; k < 3; ++k) {
          const Interval& q = p[static_cast<std::size_t>(k)];
          r = Interval(std::max({r.lo, q.lo - box->max_W[k], box->min_W[k] - q.hi}),
                       std::max({r.hi, q.hi - box->max_W[k], box->min_W[k] - q.lo}));
        }
        best = Interval(std::min(best.lo, r.lo), std::min(best.hi, r.hi));
      }
      return best;
    };
    auto value = [&](double t) {
      double best = std::numeric_limits<double>::infinity();
      for (const Workspace* box : boxes) {
        double worst = -std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
          const double p = P.p[static_cast<std::size_t>(k)].evaluate(t);
          worst = std::max({worst, p - box->max_W[k], box->min_W[k] - p});
        }
        best = std::min(best, worst);
      }
      return best;
    };
    certify(spec, enclose, value);
  }
}

}  // namespace

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::kSatisfied: return "satisfied";
    case Verdict::kViolated: return "violated";
    case Verdict::kIndeterminate: return "indeterminate";
  }
  return "?";
}

const std::vector<std::string>& checkNames() {
  static const std::vector<std::string> names = {"velocity", "acceleration", "thrust_min", "tilt", "roll_pitch_rate", "yaw_rate", "motor_thrust_max",
          "motor_thrust_min", "workspace", "continuity"};
  return names;
}

const char* limitKind(std::string_view name) {
  if (name == "velocity" || name == "acceleration") return "planning";
  if (name == "thrust_min" || name == "tilt" || name == "roll_pitch_rate" || name == "yaw_rate" || name == "motor_thrust_max" ||
      name == "motor_thrust_min") {
    return "physical";
  }
  return "mission";
}

bool FeasibilityReport::feasible() const { return overall() == Verdict::kSatisfied; }

Verdict FeasibilityReport::overall() const {
  bool indeterminate = false;
  for (const auto& c : checks) {
    if (c.verdict == Verdict::kViolated) return Verdict::kViolated;
    if (c.verdict == Verdict::kIndeterminate) indeterminate = true;
  }
  return indeterminate ? Verdict::kIndeterminate : Verdict::kSatisfied;
}

std::string FeasibilityReport::failedNames() const {
  std::string names;
  for (const auto& c : checks) {
    if (c.ok()) continue;
    if (!names.empty()) names.append(", ");
    names.append(c.name);
  }
  return names;
}

const LimitCheck* FeasibilityReport::find(const std::string& name) const {
  for (const auto& c : checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

FeasibilityReport checkFeasibility(const Trajectory& trajectory, const Vehicle& vehicle, const Limits& limits,
                                   const std::optional<FlightVolume>& workspace, const FeasibilityOptions& o) {
  FeasibilityReport report;
  report.per_segment.reserve(trajectory.size() * checkNames().size());
  // Built once: the refinement below returns to the same segments for every limit.
  std::vector<SegmentPolys> polys;
  polys.reserve(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) polys.emplace_back(trajectory.segment(i));
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    checkSegment(report.per_segment, polys[i], trajectory.startTime(i), i, vehicle, limits, workspace, o, false, nullptr);
  }

  // continuity of position .. jerk (all four axes) at the joins
  for (const JoinContinuity& j : trajectory.continuity()) {
    static const char* kUnits[4] = {"m", "m/s", "m/s^2", "m/s^3"};
    std::size_t worst = 0;
    for (std::size_t k = 1; k < 4; ++k) {
      if (j.jump[k] / o.continuity_tolerance[k] > j.jump[worst] / o.continuity_tolerance[worst]) worst = k;
    }
    LimitCheck c;
    c.name = "continuity";
    c.unit = kUnits[worst];
    c.limit = o.continuity_tolerance[worst];
    c.segment = j.join + 1;
    c.time_s = trajectory.startTime(j.join + 1);
    c.peak = c.attained = j.jump[worst];
    c.verdict = c.peak > c.limit ? Verdict::kViolated : Verdict::kSatisfied;
    report.per_segment.push_back(c);
  }

  // Refine the peak where it matters, by branch and bound over the whole trajectory: the
  // segment with the worst bound first, and each only until it cannot beat the largest
  // value found so far on any segment by more than the tolerance. So only the segment that
  // holds the peak is refined to full accuracy, and refinement ends once every bound is
  // within the tolerance of a value the curve reaches.
  // The entries of each limit (in checkNames() order), found once: comparing every entry's
  // name for every limit cost more than some of the checks.
  const std::vector<std::string>& names = checkNames();
  std::vector<std::vector<std::size_t>> entries(names.size());
  for (std::size_t k = 0; k < report.per_segment.size(); ++k) {
    const auto at = std::find(names.begin(), names.end(), report.per_segment[k].name);
    if (at != names.end()) entries[static_cast<std::size_t>(at - names.begin())].push_back(k);
  }
  auto lowerOf = [&](std::size_t limit) { return !entries[limit].empty() && report.per_segment[entries[limit].front()].lowerBound(); };
  // The motor thrusts before the yaw rate: the yaw-rate search then finds the enclosures
  // of the boxes both split (the first levels) in the cache.
  std::vector<std::size_t> refine_order(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) refine_order[k] = k;
  const auto yaw = static_cast<std::size_t>(std::find(names.begin(), names.end(), "yaw_rate") - names.begin());
  std::rotate(refine_order.begin() + static_cast<std::ptrdiff_t>(yaw), refine_order.begin() + static_cast<std::ptrdiff_t>(yaw) + 1,
              refine_order.begin() + static_cast<std::ptrdiff_t>(yaw) + 3);
  std::vector<LimitCheck> again;  // one refined entry at a time
  for (const std::size_t limit : refine_order) {
    const std::string& name = names[limit];
    const bool lower = lowerOf(limit);
    auto maximised = [lower](double v) { return lower ? -v : v; };
    if (name == "continuity" || !o.refine_peaks) continue;
    double floor = -std::numeric_limits<double>::infinity();
    for (std::size_t k : entries[limit]) {
      const LimitCheck& c = report.per_segment[k];
      if (c.attained == c.attained) floor = std::max(floor, maximised(c.attained));
    }
    // The segments of this limit, worst bound first: refining one changes only its own
    // entry, so one sort gives the order (a scan per step made the check quadratic).
    std::vector<std::pair<double, std::size_t>> queue;
    for (std::size_t k : entries[limit]) {
      const double sev = severity(report.per_segment[k], lower);
      queue.emplace_back(sev == sev ? sev : std::numeric_limits<double>::infinity(), k);  // NaN first
    }
    std::stable_sort(queue.begin(), queue.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    // Each segment in that order, until every bound left is within the tolerance of the
    // floor: `sample_depth` > 0 takes only values at the first split points, 0 refines.
    auto visit = [&](int sample_depth) {
      for (const auto& [sev, worst] : queue) {
        (void)sev;
        const LimitCheck& w = report.per_segment[worst];
        const double tolerance = o.peak_tolerance * std::max(std::abs(w.limit), scaleFloor(name));
        if (maximised(w.peak) - floor <= tolerance) break;
        PeakResult known;  // the first pass's, as maximised
        known.upper = maximised(w.peak);
        known.attained = maximised(w.attained);
        known.t_attained = w.time_s - trajectory.startTime(w.segment);
        again.clear();
        checkSegment(again, polys[w.segment], trajectory.startTime(w.segment), w.segment, vehicle, limits, workspace, o, true, name.c_str(),
                     floor, known, sample_depth);
        if (again.size() == 1) {
          const LimitCheck& found = report.per_segment[worst] = std::move(again[0]);
          if (found.attained == found.attained) floor = std::max(floor, maximised(found.attained));
        }
      }
    };
    // First a few values of every segment that may hold the peak, so that each is refined
    // against a floor near the peak, not against the values of the segments before it.
    visit(kFloorSampleDepth);
    visit(0);
  }

  // Aggregate: per limit the worst segment; a violation beats indeterminate beats satisfied.
  for (std::size_t limit = 0; limit < names.size(); ++limit) {
    const std::string& name = names[limit];
    const bool lower = lowerOf(limit);
    const LimitCheck* worst = nullptr;
    bool any_violated = false, any_indeterminate = false;
    for (std::size_t k : entries[limit]) {
      const LimitCheck& c = report.per_segment[k];
      any_violated |= c.verdict == Verdict::kViolated;
      any_indeterminate |= c.verdict == Verdict::kIndeterminate;
      if (!worst || severity(c, lower) > severity(*worst, lower)) worst = &c;
    }
    if (!worst) {
      if (name == "continuity") {
        // One segment, no join: nothing can jump.
        LimitCheck c;
        c.name = name;
        c.limit = o.continuity_tolerance[0];
        c.unit = std::string(1, 'm');  // (not = "m": GCC 12 warns falsely about that copy)
        report.checks.push_back(c);
      }
      continue;
    }
    LimitCheck agg = *worst;
    if (any_violated && agg.verdict != Verdict::kViolated) {
      for (std::size_t k : entries[limit]) {
        if (report.per_segment[k].verdict == Verdict::kViolated) agg = report.per_segment[k];
      }
    }
    if (!any_violated) {
      // The worst bound may belong to a segment refined only against another's value: the
      // value attained (and its time) is the largest over every segment.
      for (std::size_t k : entries[limit]) {
        const LimitCheck& c = report.per_segment[k];
        const bool higher = lower ? c.attained < agg.attained : c.attained > agg.attained;
        if (higher) {
          agg.attained = c.attained;
          agg.time_s = c.time_s;
          agg.segment = c.segment;
        }
      }
    }
    agg.verdict = any_violated ? Verdict::kViolated : any_indeterminate ? Verdict::kIndeterminate : Verdict::kSatisfied;
    report.checks.push_back(agg);
  }
  return report;
}

}  // namespace cfplan
