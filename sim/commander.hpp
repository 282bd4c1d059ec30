#pragma once
// The firmware's high-level commander as the controllers see it (simulation notes 1): it
// evaluates the trajectory table in float32 at 100 Hz and the setpoint holds in between.
// It sets position, velocity, acceleration, jerk, yaw and the body rates pptraj.c derives
// from the jerk (Mellinger's approximation for the yaw rate: psi' z_B.z_W), in the firmware's
// heading convention (x_C). Past the end it holds the end point at zero derivatives.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/trajectory.hpp"

namespace cfplan::sim {

struct Setpoint {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  ///< pptraj.c's body rates from the jerk
};

class HighLevelCommander {
 public:
  /// `trajectory` is the table as the firmware holds it (readTrajectoryFile decodes poly4d
  /// and compressed files to exactly that); its coefficients are rounded to float32 here.
  explicit HighLevelCommander(const Trajectory& trajectory);

  /// The setpoint at trajectory time `t_s` (float32 arithmetic, as on board). Before 0 the
  /// start is held.
  Setpoint evaluate(float t_s) const;
  double duration_s() const { return duration_s_; }

 private:
  struct Piece {
    float duration_s = 0.0f;
    float c[4][8] = {};  // x, y, z, yaw, ascending powers
  };
  std::vector<Piece> pieces_;
  double duration_s_ = 0.0;
};

}  // namespace cfplan::sim
