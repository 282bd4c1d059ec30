#pragma once
// Hand-built trajectories for the simulator tests.
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/trajectory.hpp"

namespace cfplan::simtest {

/// Rest-to-rest from a to b in T seconds (the degree-7 smoothstep: v = a = j = 0 at both ends).
inline Segment restToRest(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double T, double yaw0 = 0.0, double yaw1 = 0.0) {
  const double k[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  Segment s;
  s.duration_s = T;
  for (int axis = 0; axis < 4; ++axis) {
    const double from = axis < 3 ? a[axis] : yaw0, to = axis < 3 ? b[axis] : yaw1;
    auto& c = s.axes[static_cast<std::size_t>(axis)].c;
    c[0] = from;
    for (int i = 1; i < 8; ++i) c[static_cast<std::size_t>(i)] = (to - from) * k[i] / std::pow(T, i);
  }
  return s;
}

inline Segment hover(const Eigen::Vector3d& p, double T, double yaw = 0.0) { return restToRest(p, p, T, yaw, yaw); }

/// A square-ish tour at 1 m height: four rest-to-rest legs of 1 m in 2 s each (peak speed
/// 1.09 m/s, acceleration 2.9 m/s^2), with a quarter turn of yaw on the last leg.
inline Trajectory tour() {
  const Eigen::Vector3d p0(0, 0, 1), p1(1, 0, 1), p2(1, 1, 1.2), p3(0, 1, 1);
  return Trajectory({hover(p0, 0.5), restToRest(p0, p1, 2), restToRest(p1, p2, 2), restToRest(p2, p3, 2),
                     restToRest(p3, p0, 2, 0.0, 1.5707963), hover(p0, 0.5, 1.5707963)});
}

}  // namespace cfplan::simtest
