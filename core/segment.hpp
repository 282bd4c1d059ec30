#pragma once
// One piece of a trajectory: four polynomials (x, y, z, yaw) over a duration.
#include <array>

#include <Eigen/Core>

#include "core/flat_state.hpp"
#include "core/polynomial.hpp"

namespace cfplan {

enum class Axis : int { kX = 0, kY = 1, kZ = 2, kYaw = 3 };
inline constexpr int kAxisCount = 4;
const char* axisName(Axis axis);

/// A piece in local time t in [0, duration_s]: x, y, z in metres, yaw in radians.
struct Segment {
  double duration_s = 0.0;
  std::array<Polynomial, kAxisCount> axes{};

  Polynomial& operator[](Axis a) { return axes[static_cast<std::size_t>(a)]; }
  const Polynomial& operator[](Axis a) const { return axes[static_cast<std::size_t>(a)]; }

  /// Position (order 0) or its order-th derivative at local time t.
  Eigen::Vector3d position(double t, int order = 0) const;
  /// Every derivative up to snap, and yaw with its derivatives, at local time t.
  FlatState state(double t) const;
  /// The same curve played slower by `scale` (> 1 is slower), as the firmware's timescale.
  Segment stretched(double scale) const;
  /// The part from local time `from_s`, lasting `duration_s`: the same curve, by a Taylor
  /// shift of each axis (exact up to rounding).
  Segment part(double from_s, double duration_s) const;
  bool isFinite() const;

  friend bool operator==(const Segment&, const Segment&) = default;
};

}  // namespace cfplan
