#pragma once
// Trajectories and helpers shared by the export tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/trajectory.hpp"

namespace cfplan::test {

inline std::string goldenPath(const std::string& name) { return std::string(CFPLAN_TESTS_DIR) + "/export/golden/" + name; }

inline std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Power coefficients of the Bezier curve with control points `p` over [0, duration].
inline Polynomial bezierPolynomial(const std::vector<double>& p, double duration) {
  const int n = static_cast<int>(p.size()) - 1;
  auto binom = [](int a, int b) {
    double r = 1.0;
    for (int i = 1; i <= b; ++i) r = r * (a - b + i) / i;
    return r;
  };
  Polynomial out;
  for (int k = 0; k <= n; ++k) {
    double sum = 0.0;
    for (int j = 0; j <= k; ++j) sum += (((k - j) % 2) ? -1.0 : 1.0) * binom(k, j) * p[static_cast<std::size_t>(j)];
    out.c[static_cast<std::size_t>(k)] = binom(n, k) * sum / std::pow(duration, k);
  }
  return out;
}

/// firmware-formats.md 3.1: one 2 s piece.
inline Trajectory poly4dExample() {
  Segment s;
  s.duration_s = 2.0;
  s[Axis::kX] = Polynomial::fromCoefficients({1.0, 0.5});
  s[Axis::kY] = Polynomial::fromCoefficients({0.0, 0.0, 1.0, -0.1});
  s[Axis::kZ] = Polynomial::constant(1.0);
  s[Axis::kYaw] = Polynomial::fromCoefficients({0.0, 0.1});
  return Trajectory({s});
}

/// firmware-formats.md 4.5: the trajectory whose compressed encoding is the 55 worked bytes.
inline Trajectory compressedExample() {
  Segment a;
  a.duration_s = 2.0;
  a[Axis::kX] = bezierPolynomial({1.0, 2.0}, 2.0);
  a[Axis::kY] = bezierPolynomial({0.0, 0.5, 1.5, 2.0}, 2.0);
  a[Axis::kZ] = Polynomial::constant(1.0);
  a[Axis::kYaw] = bezierPolynomial({0.0, std::numbers::pi / 2.0}, 2.0);
  Segment b;
  b.duration_s = 1.5;
  b[Axis::kX] = bezierPolynomial({2.0, 2.1, 2.2, 2.3, 2.3, 2.3, 2.2, 2.0}, 1.5);
  b[Axis::kY] = Polynomial::constant(2.0);
  b[Axis::kZ] = bezierPolynomial({1.0, 1.0, 1.0, 1.1, 1.3, 1.3, 1.2, 1.2}, 1.5);
  b[Axis::kYaw] = Polynomial::constant(std::numbers::pi / 2.0);
  return Trajectory({a, b});
}

/// The degree-7 polynomial on [0, T] with the given value, velocity, acceleration and jerk
/// at both ends (a C3 join when neighbours share their end derivatives).
inline Polynomial hermite7(const std::array<double, 4>& start, const std::array<double, 4>& end, double T) {
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> b;
  for (int d = 0; d < 4; ++d) {
    for (int k = d; k < 8; ++k) {
      double f = 1.0;
      for (int m = 0; m < d; ++m) f *= (k - m);
      if (k == d) A(d, k) = f;
      A(4 + d, k) = f * std::pow(T, k - d);
    }
    b(d) = start[static_cast<std::size_t>(d)];
    b(4 + d) = end[static_cast<std::size_t>(d)];
  }
  const Eigen::Matrix<double, 8, 1> c = A.fullPivLu().solve(b);
  Polynomial p;
  for (int k = 0; k < 8; ++k) p.c[static_cast<std::size_t>(k)] = c(k);
  return p;
}

/// A random C3 trajectory of `pieces` degree-7 pieces at Crazyflie-like speeds (knots a
/// random walk of about 0.6 m/s within a few metres, durations 0.4..2.5 s). Yaw is C3 too,
/// constant, or linear per trajectory, to exercise the compressed degree choice.
inline Trajectory randomSmoothTrajectory(std::mt19937_64& rng, std::size_t pieces) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), duration(0.4, 2.5);
  const int yaw_kind = static_cast<int>(rng() % 3);  // 0 smooth, 1 constant, 2 linear
  const double yaw0 = 3.0 * unit(rng);
  const double yaw_rate = 0.04 * unit(rng);  // yaw is not wrapped: keep a long linear one in int16 range
  std::array<std::array<double, 4>, 4> left{};
  for (int a = 0; a < 4; ++a) left[static_cast<std::size_t>(a)] = {a == 2 ? 1.0 : 0.0, 0.0, 0.0, 0.0};
  std::vector<Segment> segments;
  double t = 0.0;
  for (std::size_t i = 0; i < pieces; ++i) {
    Segment s;
    s.duration_s = duration(rng);
    for (int a = 0; a < 4; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const double centre = a == 2 ? 1.2 : 0.0;
      const double limit = a == 3 ? 3.0 : (a == 2 ? 0.8 : 2.0);
      double next = left[ua][0] + 0.6 * s.duration_s * unit(rng);
      next = std::clamp(next, centre - limit, centre + limit);
      const std::array<double, 4> right = {next, 0.6 * unit(rng), 1.0 * unit(rng), 2.0 * unit(rng)};
      s.axes[ua] = hermite7(left[ua], right, s.duration_s);
      left[ua] = right;
    }
    if (yaw_kind == 1) s[Axis::kYaw] = Polynomial::constant(yaw0);
    if (yaw_kind == 2) s[Axis::kYaw] = Polynomial::fromCoefficients({yaw0 + yaw_rate * t, yaw_rate});
    t += s.duration_s;
    segments.push_back(s);
  }
  return Trajectory(std::move(segments));
}

/// Like randomSmoothTrajectory (C3, all four axes Hermite), but at rest (v = a = j = 0 on
/// every axis, yaw too) after every piece i with (i + 1) % rest_every == 0: the stop knots
/// a planner places so that the flight can be cut into blobs there.
inline Trajectory randomTrajectoryWithRests(std::mt19937_64& rng, std::size_t pieces, std::size_t rest_every) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), duration(0.4, 2.5);
  std::array<std::array<double, 4>, 4> left{};
  for (int a = 0; a < 4; ++a) left[static_cast<std::size_t>(a)] = {a == 2 ? 1.0 : 0.0, 0.0, 0.0, 0.0};
  std::vector<Segment> segments;
  for (std::size_t i = 0; i < pieces; ++i) {
    Segment s;
    s.duration_s = duration(rng);
    const bool rest = (i + 1) % rest_every == 0 || i + 1 == pieces;
    for (int a = 0; a < 4; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const double centre = a == 2 ? 1.2 : 0.0;
      const double limit = a == 3 ? 3.0 : (a == 2 ? 0.8 : 2.0);
      const double next = std::clamp(left[ua][0] + 0.6 * s.duration_s * unit(rng), centre - limit, centre + limit);
      const std::array<double, 4> right =
          rest ? std::array<double, 4>{next, 0.0, 0.0, 0.0} : std::array<double, 4>{next, 0.6 * unit(rng), 1.0 * unit(rng), 2.0 * unit(rng)};
      s.axes[ua] = hermite7(left[ua], right, s.duration_s);
      left[ua] = right;
    }
    segments.push_back(s);
  }
  return Trajectory(std::move(segments));
}

}  // namespace cfplan::test
