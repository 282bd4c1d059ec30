#include "planner/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace cfplan::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFactorial8 = 40320.0;
constexpr double kRemainderShare = 0.01;  // of the tolerance, left to the Hermite remainder
constexpr std::size_t kMaxShapeSamples = 200000;
// Knots sit at sample times: samples this close give the knot search room to place them.
constexpr double kMaxSampleSpacing_s = 0.05;

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v)) throw InputError(std::string(what) + " must be a positive number");
}

// The sinusoid's unit direction along the line and its unit normal (see SinusoidShape).
std::pair<Eigen::Vector3d, Eigen::Vector3d> sinusoidFrame(const SinusoidShape& w) {
  const Eigen::Vector3d u = (w.to_W - w.from_W).normalized();
  Eigen::Vector3d n = w.normal_W - w.normal_W.dot(u) * u;
  if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitZ().cross(u);
  if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitX();
  return {u, n.normalized()};
}

Eigen::Vector3d deCasteljau(std::vector<Eigen::Vector3d> p, double u) {
  for (std::size_t m = p.size(); m > 1; --m) {
    for (std::size_t i = 0; i + 1 < m; ++i) p[i] = (1 - u) * p[i] + u * p[i + 1];
  }
  return p.front();
}

// The largest norm of the k-th scaled differences of the control points: by the convex hull
// property, a bound on the k-th derivative of the curve.
double bezierDerivativeBound(const BezierShape& b, int k) {
  std::vector<Eigen::Vector3d> d = b.control_points_W;
  for (int j = 0; j < k && !d.empty(); ++j) {
    const double m = static_cast<double>(d.size() - 1);
    for (std::size_t i = 0; i + 1 < d.size(); ++i) d[i] = (d[i + 1] - d[i]) * (m / b.duration_s);
    d.pop_back();
  }
  double worst = 0.0;
  for (const auto& p : d) worst = std::max(worst, p.norm());
  return worst;
}

// d^k/dt^k of A sin(w t + phase) at t.
double sinDerivative(double a, double w, double phase, double t, int k) { return a * std::pow(w, k) * std::sin(w * t + phase + k * kPi / 2); }

struct Visitor {
  double t;
  // Derivatives 0..4 of x, y, z and 0..2 of yaw.
  FlatState operator()(const LineShape& l) const {
    FlatState s;
    const Eigen::Vector3d d = l.to_W - l.from_W;
    const double duration = d.norm() / l.speed_mps;
    s.position_W = l.from_W + d * (t / duration);
    s.velocity_W = d / duration;
    s.yaw_rad = l.yaw_rad;
    return s;
  }
  FlatState operator()(const OrbitShape& o) const {
    const double w = std::copysign(o.speed_mps / o.radius_m, o.turns);
    const double theta0 = o.start_angle_rad;
    FlatState s;
    Eigen::Vector3d* out[5] = {&s.position_W, &s.velocity_W, &s.acceleration_W, &s.jerk_W, &s.snap_W};
    for (int k = 0; k < 5; ++k) {
      // x = r cos(theta) = r sin(theta + pi/2), y = r sin(theta)
      *out[k] = Eigen::Vector3d(sinDerivative(o.radius_m, w, theta0 + kPi / 2, t, k), sinDerivative(o.radius_m, w, theta0, t, k), 0.0);
    }
    s.position_W += o.center_W;
    const double theta = theta0 + w * t;
    switch (o.yaw) {
      case OrbitYaw::kFacingCenter:
        s.yaw_rad = theta + kPi;
        s.yaw_rate_radps = w;
        break;
      case OrbitYaw::kTangent:
        s.yaw_rad = theta + std::copysign(kPi / 2, w);
        s.yaw_rate_radps = w;
        break;
      case OrbitYaw::kFixed: s.yaw_rad = o.fixed_yaw_rad; break;
    }
    return s;
  }
  FlatState operator()(const Figure8Shape& f) const {
    const double w = 2 * kPi / f.period_s;
    FlatState s;
    Eigen::Vector3d* out[5] = {&s.position_W, &s.velocity_W, &s.acceleration_W, &s.jerk_W, &s.snap_W};
    for (int k = 0; k < 5; ++k) *out[k] = Eigen::Vector3d(sinDerivative(f.size_m / 2, w, 0, t, k), sinDerivative(f.size_m / 4, 2 * w, 0, t, k), 0.0);
    s.position_W += f.center_W;
    s.yaw_rad = f.yaw_rad;
    return s;
  }
  FlatState operator()(const SinusoidShape& w) const {
    const auto [u, n] = sinusoidFrame(w);
    const double k = 2 * kPi / w.wavelength_m * w.speed_mps;  // rad/s of the swing
    FlatState s;
    Eigen::Vector3d* out[5] = {&s.position_W, &s.velocity_W, &s.acceleration_W, &s.jerk_W, &s.snap_W};
    for (int j = 0; j < 5; ++j) *out[j] = n * sinDerivative(w.amplitude_m, k, 0.0, t, j);
    s.position_W += w.from_W + u * (w.speed_mps * t);
    s.velocity_W += u * w.speed_mps;
    s.yaw_rad = w.yaw_rad;
    return s;
  }
  FlatState operator()(const BezierShape& b) const {
    FlatState s;
    Eigen::Vector3d* out[5] = {&s.position_W, &s.velocity_W, &s.acceleration_W, &s.jerk_W, &s.snap_W};
    std::vector<Eigen::Vector3d> d = b.control_points_W;  // the k-th differences, scaled
    const double u = std::clamp(t / b.duration_s, 0.0, 1.0);
    for (int k = 0; k < 5 && !d.empty(); ++k) {
      *out[k] = deCasteljau(d, u);
      const double m = static_cast<double>(d.size() - 1);
      for (std::size_t i = 0; i + 1 < d.size(); ++i) d[i] = (d[i + 1] - d[i]) * (m / b.duration_s);
      d.pop_back();
    }
    s.yaw_rad = b.yaw_rad;
    return s;
  }
};

// Samples of a curve at `intervals` equal steps over [0, duration], with derivatives 0..3.
template <typename StateAt>
std::vector<CurveSample> curveSamples(double duration, std::size_t intervals, StateAt state_at) {
  const double step = duration / static_cast<double>(intervals);
  std::vector<CurveSample> samples;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double t = i == intervals ? duration : step * static_cast<double>(i);
    const FlatState s = state_at(t);
    CurveSample c;
    c.t_s = t;
    c.derivatives[0] << s.position_W, s.yaw_rad;
    c.derivatives[1] << s.velocity_W, s.yaw_rate_radps;
    c.derivatives[2] << s.acceleration_W, s.yaw_acceleration_radps2;
    c.derivatives[3] << s.jerk_W, s.yaw_jerk_radps3;
    samples.push_back(c);
  }
  return samples;
}

// Bounds on |x^(8)|, |y^(8)|, |z^(8)| and |yaw^(8)| over the whole shape.
Eigen::Vector4d eighthDerivativeBounds(const Shape& shape) {
  if (const auto* o = std::get_if<OrbitShape>(&shape)) {
    const double a = o->radius_m * std::pow(o->speed_mps / o->radius_m, 8);
    return {a, a, 0.0, 0.0};  // yaw is linear in t
  }
  if (const auto* f = std::get_if<Figure8Shape>(&shape)) {
    const double w = 2 * kPi / f->period_s;
    return {f->size_m / 2 * std::pow(w, 8), f->size_m / 4 * std::pow(2 * w, 8), 0.0, 0.0};
  }
  if (const auto* w = std::get_if<SinusoidShape>(&shape)) {
    const double a = w->amplitude_m * std::pow(2 * kPi / w->wavelength_m * w->speed_mps, 8);
    return {a, a, a, 0.0};  // along the normal, any direction
  }
  return Eigen::Vector4d::Zero();  // a line is linear, a Bézier curve of degree 7 at most
}

}  // namespace

double shapeDuration_s(const Shape& shape) {
  if (const auto* l = std::get_if<LineShape>(&shape)) {
    requirePositive(l->speed_mps, "line: speed");
    const double length = (l->to_W - l->from_W).norm();
    requirePositive(length, "line: the distance from `from` to `to`");
    return length / l->speed_mps;
  }
  if (const auto* o = std::get_if<OrbitShape>(&shape)) {
    requirePositive(o->radius_m, "orbit: radius");
    requirePositive(o->speed_mps, "orbit: speed");
    requirePositive(std::abs(o->turns), "orbit: turns");
    return 2 * kPi * o->radius_m * std::abs(o->turns) / o->speed_mps;
  }
  if (const auto* w = std::get_if<SinusoidShape>(&shape)) {
    requirePositive(w->speed_mps, "sinusoid: speed");
    requirePositive(w->wavelength_m, "sinusoid: wavelength");
    if (!(w->amplitude_m >= 0) || !std::isfinite(w->amplitude_m)) throw InputError("sinusoid: amplitude must be a number >= 0");
    const double length = (w->to_W - w->from_W).norm();
    requirePositive(length, "sinusoid: the distance from `from` to `to`");
    return length / w->speed_mps;
  }
  if (const auto* b = std::get_if<BezierShape>(&shape)) {
    if (b->control_points_W.size() < 2 || b->control_points_W.size() > 8) {
      throw InputError("bezier: expected 2 to 8 control points (degree 1 to 7), got " + std::to_string(b->control_points_W.size()));
    }
    requirePositive(b->duration_s, "bezier: duration");
    return b->duration_s;
  }
  const auto& f = std::get<Figure8Shape>(shape);
  requirePositive(f.size_m, "figure8: size");
  requirePositive(f.period_s, "figure8: period");
  requirePositive(f.turns, "figure8: turns");
  return f.period_s * f.turns;
}

FlatState shapeState(const Shape& shape, double t_s) { return std::visit(Visitor{t_s}, shape); }

ShapeFit fitShape(const Shape& shape, const FitOptions& options) {
  const double duration = shapeDuration_s(shape);
  if (duration > kMaxFlightDuration_s) throw InputError("the shape lasts more than 24 h");
  // The spacing h that keeps the remainder M8 (h/2)^8 / 8! at the share of the tolerance.
  const Eigen::Vector4d m8 = eighthDerivativeBounds(shape);
  const double m8_position = m8.head<3>().norm();
  double h = std::min(duration, kMaxSampleSpacing_s);
  if (m8_position > 0) h = std::min(h, 2.0 * std::pow(kRemainderShare * options.tolerance_m * kFactorial8 / m8_position, 1.0 / 8.0));
  if (m8(3) > 0) h = std::min(h, 2.0 * std::pow(kRemainderShare * options.yaw_tolerance_rad * kFactorial8 / m8(3), 1.0 / 8.0));
  const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(duration / h)));
  if (intervals + 1 > kMaxShapeSamples) throw InputError("the shape needs more than 200000 samples at this tolerance");
  h = duration / static_cast<double>(intervals);
  const std::vector<CurveSample> samples = curveSamples(duration, intervals, [&](double t) { return shapeState(shape, t); });
  ShapeFit out;
  const double remainder = m8_position * std::pow(h / 2, 8) / kFactorial8;
  const double yaw_remainder = m8(3) * std::pow(h / 2, 8) / kFactorial8;
  FitOptions inner = options;
  inner.tolerance_m = options.tolerance_m - remainder;
  inner.yaw_tolerance_rad = options.yaw_tolerance_rad - yaw_remainder;
  out.fit = fitCurveSamples(samples, inner);
  out.remainder_bound_m = remainder;
  out.deviation_bound_m = out.fit.deviation_bound_m + remainder;
  out.yaw_deviation_bound_rad = out.fit.yaw_deviation_bound_rad + yaw_remainder;
  return out;
}

ShapeBounds shapeBounds(const Shape& shape) {
  ShapeBounds b;
  if (const auto* l = std::get_if<LineShape>(&shape)) {
    b.speed_mps = l->speed_mps;
  } else if (const auto* o = std::get_if<OrbitShape>(&shape)) {
    b.speed_mps = o->speed_mps;
    b.acceleration_mps2 = o->speed_mps * o->speed_mps / o->radius_m;
    if (o->yaw != OrbitYaw::kFixed) b.yaw_rate_radps = o->speed_mps / o->radius_m;
  } else if (const auto* f = std::get_if<Figure8Shape>(&shape)) {
    const double w = 2 * kPi / f->period_s, a = f->size_m / 2, c = f->size_m / 4;
    b.speed_mps = std::hypot(a * w, 2 * c * w);
    b.acceleration_mps2 = std::hypot(a * w * w, 4 * c * w * w);
  } else if (const auto* s = std::get_if<SinusoidShape>(&shape)) {
    const double k = 2 * kPi / s->wavelength_m * s->speed_mps;
    b.speed_mps = std::hypot(s->speed_mps, s->amplitude_m * k);
    b.acceleration_mps2 = s->amplitude_m * k * k;
  } else {
    const auto& z = std::get<BezierShape>(shape);
    b.speed_mps = bezierDerivativeBound(z, 1);
    b.acceleration_mps2 = bezierDerivativeBound(z, 2);
  }
  return b;
}

namespace {

// The degree-7 smoothstep G(u) (0 to 1, derivatives 1..3 zero at both ends), its integral
// and its derivatives 1..3.
double smoothstep(double u) { return u * u * u * u * (35 + u * (-84 + u * (70 - 20 * u))); }
double smoothstepIntegral(double u) { return u * u * u * u * u * (7 + u * (-14 + u * (10 - 2.5 * u))); }
double smoothstep1(double u) { return 140 * std::pow(u * (1 - u), 3); }
double smoothstep2(double u) { return 420 * u * u * (1 - u) * (1 - u) * (1 - 2 * u); }
double smoothstep3(double u) { return u * (840 + u * (-5040 + u * (8400 - 4200 * u))); }
// max |G'| = G'(1/2) = 35/16; max |G''| < 7.52 (at u = 0.5 -+ sqrt(3)/6... about 7.513).
constexpr double kSmoothstepPeak1 = 35.0 / 16.0;
constexpr double kSmoothstepPeak2 = 7.52;

// Shape time s and its derivatives 1..3 at leg time t (see fitLeg in shapes.hpp).
std::array<double, 4> warp(double shape_s, double ramp_s, double t) {
  if (shape_s < ramp_s) {  // one smoothstep over the whole shape
    const double d = kSmoothstepPeak1 * shape_s, u = std::clamp(t / d, 0.0, 1.0);
    return {shape_s * smoothstep(u), shape_s / d * smoothstep1(u), shape_s / (d * d) * smoothstep2(u), shape_s / (d * d * d) * smoothstep3(u)};
  }
  const double d = shape_s + ramp_s;
  t = std::clamp(t, 0.0, d);
  if (t <= ramp_s) {
    const double u = t / ramp_s;
    return {ramp_s * smoothstepIntegral(u), smoothstep(u), smoothstep1(u) / ramp_s, smoothstep2(u) / (ramp_s * ramp_s)};
  }
  if (t >= d - ramp_s) {
    const double u = (d - t) / ramp_s;
    return {shape_s - ramp_s * smoothstepIntegral(u), smoothstep(u), -smoothstep1(u) / ramp_s, smoothstep2(u) / (ramp_s * ramp_s)};
  }
  return {ramp_s / 2 + (t - ramp_s), 1.0, 0.0, 0.0};
}

// The largest |s''| of the warp.
double warpPeak2(double shape_s, double ramp_s) {
  if (shape_s < ramp_s) {
    const double d = kSmoothstepPeak1 * shape_s;
    return shape_s / (d * d) * kSmoothstepPeak2;
  }
  return kSmoothstepPeak1 / ramp_s;
}

void requireTiming(const LegTiming& timing) {
  if (!(timing.ramp_s > 0) || !std::isfinite(timing.ramp_s)) throw InputError("leg: the ramp must be a positive number of seconds");
}

// The part of the shape flown: its start and its length in shape time.
std::pair<double, double> shapeSpan(const Shape& shape, const LegTiming& timing) {
  requireTiming(timing);
  const double whole = shapeDuration_s(shape);
  const double to = timing.to_s < 0 ? whole : timing.to_s;
  if (!(timing.from_s >= 0) || !(to > timing.from_s) || !(to <= whole * (1 + 1e-12))) {
    throw LogicError("leg: the part [" + std::to_string(timing.from_s) + ", " + std::to_string(to) + "] s is not inside the shape's " +
                     std::to_string(whole) + " s");
  }
  return {timing.from_s, std::min(to, whole) - timing.from_s};
}

// sup |p''| on [0, h] of one polynomial in power form, by the triangle inequality.
double secondDerivativeBound(const Polynomial& p, double h) {
  double sum = 0.0;
  for (int k = 2; k <= kPolynomialDegree; ++k) sum += std::abs(p.c[static_cast<std::size_t>(k)]) * k * (k - 1) * std::pow(h, k - 2);
  return sum;
}

}  // namespace

double legDuration_s(const Shape& shape, const LegTiming& timing) {
  const double s = shapeSpan(shape, timing).second;
  return s < timing.ramp_s ? kSmoothstepPeak1 * s : s + timing.ramp_s;
}

FlatState legState(const Shape& shape, const LegTiming& timing, double t_s) {
  const auto [from, shape_s] = shapeSpan(shape, timing);
  const double duration = legDuration_s(shape, timing);
  const double t = timing.reversed ? duration - t_s : t_s;
  const auto [s, s1, s2, s3] = warp(shape_s, timing.ramp_s, t);
  const FlatState c = shapeState(shape, from + s);
  FlatState out;
  out.position_W = c.position_W;
  out.velocity_W = c.velocity_W * s1;
  out.acceleration_W = c.acceleration_W * (s1 * s1) + c.velocity_W * s2;
  out.jerk_W = c.jerk_W * (s1 * s1 * s1) + 3 * c.acceleration_W * (s1 * s2) + c.velocity_W * s3;
  out.yaw_rad = c.yaw_rad;
  out.yaw_rate_radps = c.yaw_rate_radps * s1;
  out.yaw_acceleration_radps2 = c.yaw_acceleration_radps2 * (s1 * s1) + c.yaw_rate_radps * s2;
  out.yaw_jerk_radps3 = c.yaw_jerk_radps3 * (s1 * s1 * s1) + 3 * c.yaw_acceleration_radps2 * (s1 * s2) + c.yaw_rate_radps * s3;
  if (timing.reversed) {
    // Time runs backwards: odd derivatives change sign. A yaw along the flight turns round.
    out.velocity_W = -out.velocity_W;
    out.jerk_W = -out.jerk_W;
    out.yaw_rate_radps = -out.yaw_rate_radps;
    out.yaw_jerk_radps3 = -out.yaw_jerk_radps3;
    if (const auto* o = std::get_if<OrbitShape>(&shape); o && o->yaw == OrbitYaw::kTangent) out.yaw_rad += kPi;
  }
  out.snap_W.setZero();
  return out;
}

ShapeFit fitLeg(const Shape& shape, const LegTiming& timing, const FitOptions& options) {
  const double shape_s = shapeSpan(shape, timing).second;
  const double duration = legDuration_s(shape, timing);
  if (duration > kMaxFlightDuration_s) throw InputError("the leg lasts more than 24 h");
  const ShapeBounds b = shapeBounds(shape);
  const double s2 = warpPeak2(shape_s, timing.ramp_s);
  // sup |curve''| (position; yaw) over the leg: s' <= 1 everywhere.
  const double curve2 = b.acceleration_mps2 + b.speed_mps * s2;
  const double yaw2 = b.yaw_rate_radps * s2;
  // Left to the remainder: 2 % of each tolerance; the spacing assumes |H''| about |curve''|.
  const double share_m = 2 * kRemainderShare * options.tolerance_m, share_rad = 2 * kRemainderShare * options.yaw_tolerance_rad;
  double h = std::min(duration, kMaxSampleSpacing_s);
  if (curve2 > 0) h = std::min(h, std::sqrt(8 * share_m / (2.5 * curve2)));
  if (yaw2 > 0) h = std::min(h, std::sqrt(8 * share_rad / (2.5 * yaw2)));
  for (int attempt = 0;; ++attempt) {
    const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(duration / h)));
    if (intervals + 1 > kMaxShapeSamples) throw InputError("the leg needs more than 200000 samples at this tolerance");
    const double step = duration / static_cast<double>(intervals);
    const std::vector<CurveSample> samples = curveSamples(duration, intervals, [&](double t) { return legState(shape, timing, t); });
    FitOptions inner = options;
    inner.tolerance_m = options.tolerance_m - share_m;
    inner.yaw_tolerance_rad = options.yaw_tolerance_rad - share_rad;
    inner.keep_end_states = true;
    ShapeFit out;
    out.fit = fitCurveSamples(samples, inner);
    // The remainder of H on every interval: h^2/8 sup |curve'' - H''| per axis.
    double remainder = 0.0, yaw_remainder = 0.0;
    for (const Segment& seg : out.fit.reference.segments()) {
      const double q = seg.duration_s * seg.duration_s / 8;
      Eigen::Vector3d axes;
      for (int a = 0; a < 3; ++a) axes[a] = q * (curve2 + secondDerivativeBound(seg.axes[static_cast<std::size_t>(a)], seg.duration_s));
      remainder = std::max(remainder, axes.norm());
      yaw_remainder = std::max(yaw_remainder, q * (yaw2 + secondDerivativeBound(seg.axes[3], seg.duration_s)));
    }
    if ((remainder > share_m || yaw_remainder > share_rad) && attempt < 6) {
      h = step / 2;
      continue;
    }
    if (remainder > share_m || yaw_remainder > share_rad) throw LogicError("fitLeg: the remainder did not shrink with the sample spacing");
    out.remainder_bound_m = remainder;
    out.deviation_bound_m = out.fit.deviation_bound_m + remainder;
    out.yaw_deviation_bound_rad = out.fit.yaw_deviation_bound_rad + yaw_remainder;
    return out;
  }
}

}  // namespace cfplan::planner
