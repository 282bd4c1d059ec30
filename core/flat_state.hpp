#pragma once
// The flat outputs of the quadrotor (position and yaw) and their time derivatives.
#include <Eigen/Core>

namespace cfplan {

/// Flat outputs at one instant, world frame W (z up), SI units.
struct FlatState {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();      ///< m
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d acceleration_W = Eigen::Vector3d::Zero();  ///< m/s^2
  Eigen::Vector3d jerk_W = Eigen::Vector3d::Zero();          ///< m/s^3
  Eigen::Vector3d snap_W = Eigen::Vector3d::Zero();          ///< m/s^4
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
  double yaw_acceleration_radps2 = 0.0;
  double yaw_jerk_radps3 = 0.0;
  double yaw_snap_radps4 = 0.0;
};

}  // namespace cfplan
