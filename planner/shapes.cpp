#include "planner/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
    return s;
  }
};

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
  return Eigen::Vector4d::Zero();  // a line is linear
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
  std::vector<CurveSample> samples;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double t = i == intervals ? duration : h * static_cast<double>(i);
    const FlatState s = shapeState(shape, t);
    CurveSample c;
    c.t_s = t;
    c.derivatives[0] << s.position_W, s.yaw_rad;
    c.derivatives[1] << s.velocity_W, s.yaw_rate_radps;
    c.derivatives[2] << s.acceleration_W, s.yaw_acceleration_radps2;
    c.derivatives[3] << s.jerk_W, s.yaw_jerk_radps3;
    samples.push_back(c);
  }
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

}  // namespace cfplan::planner
