#pragma once
// The Crazyflie as a rigid body with rotors, for closed-loop simulation: quaternion attitude,
// per-motor thrust dynamics (first or second order), Förster's rotor drag, optional ground
// effect, integrated by RK4. Equations: shared notes "vehicle-and-seed" section 4 (model) and
// 3 (X mixer: M1 front right, M2 back right, M3 back left, M4 front left); parameter sources
// in "simulation" section 2.
#include <optional>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/vehicle.hpp"

namespace cfplan::sim {

enum class MotorModel {
  kFirstOrder,   ///< f' = (command - f) / tau
  kSecondOrder,  ///< two lags of tau / 2 in series: critically damped, the same mean delay
};
const char* motorModelName(MotorModel m);
std::optional<MotorModel> parseMotorModel(std::string_view name);

/// Physical parameters the planner's Vehicle does not hold, and the plant's deviations from
/// what the controller believes (mass and thrust scale, wind).
struct ModelParameters {
  MotorModel motor_model = MotorModel::kFirstOrder;
  /// Spin-up and spin-down time constants. Sources differ 5-10x (simulation notes 2, 5):
  /// CrazyS 0.0125 / 0.025 s, rotorpy and rl-tools 0.072 s, drone-models 0.10-0.14 s. The
  /// default is CrazyS's asymmetric pair; `--motor-tau` overrides it. Measured on the solved
  /// figure8 mission: 0.072 s changes the largest error by under 3 mm under either controller.
  double motor_tau_up_s = 0.0125;
  double motor_tau_down_s = 0.025;
  /// Thrust per squared rotor speed, only to get the rotor speeds that Förster's drag
  /// multiplies: 2.2e-8 N/(rad/s)^2, the fit of Bitcraze's 2015 thrust table (vehicle notes 1.2).
  double thrust_coefficient_N_per_radps2 = 2.2e-8;
  /// Förster's rotor drag: body force = -diag(d) * (sum of rotor speeds) * body velocity
  /// relative to the air (kg/rad; gym-pybullet-drones' values). Zero disables drag.
  Eigen::Vector3d drag_coefficient_kg_per_rad{9.1785e-7, 9.1785e-7, 10.311e-7};
  /// Ground effect as gym-pybullet-drones models it: each motor's thrust times
  /// 1 + coefficient (prop radius / (4 h))^2 at height h above the floor (+15 % at 5 cm).
  bool ground_effect = false;
  double ground_effect_coefficient = 11.37;
  double prop_radius_m = 0.0231;
  double floor_z_m = 0.0;
  double gravity_mps2 = kGravity_mps2;
  double mass_scale = 1.0;    ///< true mass / the vehicle's (the controller uses the vehicle's)
  double thrust_scale = 1.0;  ///< true motor thrust / commanded
  Eigen::Vector3d wind_W_mps = Eigen::Vector3d::Zero();  ///< constant wind, acts through drag
};

/// The simulated state: world frame W (z up), body frame B (x forward, y left, z up).
struct BodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  Eigen::Vector4d motor_thrust_N = Eigen::Vector4d::Zero();  ///< what each rotor produces (before thrust_scale)
  Eigen::Vector4d motor_lag_N = Eigen::Vector4d::Zero();     ///< second order: the first lag's output
};

/// The vehicle (mass, inertia, arm, yaw coefficient) with the model parameters.
class QuadrotorModel {
 public:
  QuadrotorModel(const Vehicle& vehicle, const ModelParameters& parameters);

  /// One RK4 step of `dt_s` with the motor commands (N, per motor) held constant.
  BodyState step(const BodyState& s, const Eigen::Vector4d& command_N, double dt_s) const;

  /// Collective thrust (N) and body torques (N m) of four motor thrusts (the X mixer).
  Eigen::Vector4d wrench(const Eigen::Vector4d& motor_thrust_N) const;
  /// Kinetic energy, translational plus rotational (J).
  double kineticEnergy(const BodyState& s) const;
  /// Angular momentum about the centre of mass in the world frame (kg m^2/s).
  Eigen::Vector3d angularMomentum_W(const BodyState& s) const;
  double mass_kg() const { return mass_kg_; }
  const ModelParameters& parameters() const { return p_; }

  static constexpr int kStateSize = 21;
  using StateVector = Eigen::Matrix<double, kStateSize, 1>;
  StateVector derivative(const StateVector& x, const Eigen::Vector4d& command_N) const;
  static StateVector pack(const BodyState& s);
  static BodyState unpack(const StateVector& x);

 private:
  Vehicle vehicle_;
  ModelParameters p_;
  double mass_kg_ = 0.0;
  Eigen::Vector3d inertia_kgm2_ = Eigen::Vector3d::Zero();
};

}  // namespace cfplan::sim
