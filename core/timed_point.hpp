#pragma once
// A sample of a recorded or keyframed flight: where the vehicle is at a time.
#include <Eigen/Core>

namespace cfplan {

/// One timed point: x, y, z in metres (world frame) and yaw in radians at time t_s.
struct TimedPoint {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

}  // namespace cfplan
