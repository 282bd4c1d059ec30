#pragma once
// Dynamic limits a trajectory must respect (interface.md section 1, `limits:`).

namespace cfplan {

/// Defaults follow Crazyswarm practice (vehicle-and-seed notes, section 2.4 and 8).
struct Limits {
  double velocity_mps = 1.0;            ///< norm of velocity
  double acceleration_mps2 = 2.0;       ///< norm of acceleration
  double roll_pitch_rate_radps = 6.0;   ///< norm of the body x/y rates
  double yaw_rate_radps = 3.0;          ///< |body z rate|
  double tilt_rad = 0.7;                ///< angle between body z and world z
  double motor_thrust_fraction = 1.0;   ///< each motor within [min, fraction * max]
};

}  // namespace cfplan
