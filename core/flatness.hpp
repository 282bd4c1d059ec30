#pragma once
// Differential flatness of the quadrotor with flat outputs (x, y, z, yaw): from position
// and its derivatives up to snap, and yaw with two derivatives, to thrust, attitude, body
// rates, angular accelerations, torques and the four motor thrusts.
// Equations: shared notes "vehicle-and-seed", sections 3 (mixer) and 6.1-6.3, in the
// vehicle's heading convention (Vehicle::heading: the firmware's x_C by default, the
// seed's y_C on request), with the exact body yaw rate (not Mellinger's psi' z_B.z_W
// approximation) and the corrected angular accelerations.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/flat_state.hpp"
#include "core/vehicle.hpp"

namespace cfplan {

/// Below this mass-normalised thrust (m/s^2) the attitude is undefined (free fall).
inline constexpr double kMinNormalisedThrust_mps2 = 1e-6;
/// Below this |z_B x heading vector| the heading is undefined (z_B along x_C or y_C).
inline constexpr double kMinHeadingDenominator = 1e-9;

struct FlatnessOutputs {
  bool defined = false;                ///< false in free fall or at the heading singularity
  double thrust_N = 0.0;               ///< collective thrust T = m |a + g e3|
  double normalised_thrust_mps2 = 0.0; ///< c = T / m
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  ///< body to world, columns x_B y_B z_B
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< scalar part >= 0
  double tilt_rad = 0.0;               ///< angle between z_B and world z
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();      ///< body rates, rad/s
  Eigen::Vector3d alpha_B = Eigen::Vector3d::Zero();      ///< angular acceleration, rad/s^2
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();     ///< N m, tau = J alpha + omega x J omega
  Eigen::Vector4d motor_thrust_N = Eigen::Vector4d::Zero();  ///< M1..M4 (front right, back right, back left, front left)
};

/// The flatness map at one instant. When the thrust is (near) zero the outputs other than
/// thrust are left undefined (`defined == false`): callers treat that as a violation.
FlatnessOutputs flatnessMap(const FlatState& s, const Vehicle& v);

/// The exact body yaw rate in a heading convention, with its partial derivatives with
/// respect to the acceleration, the jerk, the yaw and the yaw rate (forward-mode
/// differentiation of the same map): for an optimiser's yaw-rate rows. `defined` is false in
/// free fall and at the convention's singularity. Without `with_gradient` only the value is
/// computed (a ninth of the work).
struct BodyYawRate {
  bool defined = false;
  double omega_z_radps = 0.0;
  Eigen::Vector3d d_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_jerk = Eigen::Vector3d::Zero();
  double d_yaw = 0.0;
  double d_yaw_rate = 0.0;
};
BodyYawRate bodyYawRate(const Eigen::Vector3d& acceleration_W, const Eigen::Vector3d& jerk_W, double yaw_rad,
                        double yaw_rate_radps, HeadingConvention heading, bool with_gradient = true);

/// Per-motor thrusts from collective thrust and body torques (inverse of the X mixer).
Eigen::Vector4d motorThrusts(double thrust_N, const Eigen::Vector3d& torque_B, const Vehicle& v);

}  // namespace cfplan
