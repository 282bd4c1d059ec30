#include "sim/model.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace cfplan::sim {

const char* motorModelName(MotorModel m) { return m == MotorModel::kFirstOrder ? "first" : "second"; }

std::optional<MotorModel> parseMotorModel(std::string_view name) {
  if (name == "first") return MotorModel::kFirstOrder;
  if (name == "second") return MotorModel::kSecondOrder;
  return std::nullopt;
}

namespace {

// Motor signs of the X mixer (vehicle notes 3): tau_x = a(-f1 - f2 + f3 + f4),
// tau_y = a(-f1 + f2 + f3 - f4), tau_z = kappa(-f1 + f2 - f3 + f4).
constexpr double kRollSign[4] = {-1, -1, 1, 1};
constexpr double kPitchSign[4] = {-1, 1, 1, -1};
constexpr double kYawSign[4] = {-1, 1, -1, 1};

double lagRate(double target, double value, double tau_up_s, double tau_down_s) {
  return (target - value) / (target >= value ? tau_up_s : tau_down_s);
}

}  // namespace

QuadrotorModel::QuadrotorModel(const Vehicle& vehicle, const ModelParameters& parameters)
    : vehicle_(vehicle), p_(parameters), mass_kg_(vehicle.mass_kg * parameters.mass_scale), inertia_kgm2_(vehicle.inertia_kgm2) {
  if (!(mass_kg_ > 0) || !(inertia_kgm2_.array() > 0).all()) throw InputError("simulation: the vehicle needs a positive mass and inertia");
  if (!(p_.motor_tau_up_s > 0) || !(p_.motor_tau_down_s > 0)) throw InputError("simulation: motor time constants must be positive");
}

Eigen::Vector4d QuadrotorModel::wrench(const Eigen::Vector4d& f) const {
  const double a = vehicle_.arm_length_m / std::sqrt(2.0), kappa = vehicle_.yaw_torque_coefficient_m;
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  for (int i = 0; i < 4; ++i) {
    w[0] += f[i];
    w[1] += a * kRollSign[i] * f[i];
    w[2] += a * kPitchSign[i] * f[i];
    w[3] += kappa * kYawSign[i] * f[i];
  }
  return w;
}

QuadrotorModel::StateVector QuadrotorModel::pack(const BodyState& s) {
  StateVector x;
  x << s.p_W, s.v_W, s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), s.omega_B, s.motor_thrust_N, s.motor_lag_N;
  return x;
}

BodyState QuadrotorModel::unpack(const StateVector& x) {
  BodyState s;
  s.p_W = x.segment<3>(0);
  s.v_W = x.segment<3>(3);
  s.q_WB = Eigen::Quaterniond(x[6], x[7], x[8], x[9]);
  s.omega_B = x.segment<3>(10);
  s.motor_thrust_N = x.segment<4>(13);
  s.motor_lag_N = x.segment<4>(17);
  return s;
}

QuadrotorModel::StateVector QuadrotorModel::derivative(const StateVector& x, const Eigen::Vector4d& command_N) const {
  const Eigen::Vector3d v_W = x.segment<3>(3);
  // The derivative is evaluated on the unnormalised quaternion of an RK4 stage; its
  // rotation is the normalised one.
  const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
  const Eigen::Matrix3d R_WB = q.normalized().toRotationMatrix();
  const Eigen::Vector3d omega_B = x.segment<3>(10);
  const Eigen::Vector4d motor = x.segment<4>(13);
  const Eigen::Vector4d lag = x.segment<4>(17);

  Eigen::Vector4d produced = (motor.cwiseMax(0.0)) * p_.thrust_scale;
  if (p_.ground_effect) {
    // Height of the rotor plane above the floor, kept above a prop radius (the model's range).
    const double h = std::max(x[2] - p_.floor_z_m, p_.prop_radius_m);
    const double r = p_.prop_radius_m / (4.0 * h);
    produced *= 1.0 + p_.ground_effect_coefficient * r * r;
  }
  const Eigen::Vector4d w = wrench(produced);

  Eigen::Vector3d force_B(0.0, 0.0, w[0]);
  if (!p_.drag_coefficient_kg_per_rad.isZero()) {
    double rotor_speed_sum_radps = 0.0;
    for (int i = 0; i < 4; ++i) rotor_speed_sum_radps += std::sqrt(std::max(produced[i], 0.0) / p_.thrust_coefficient_N_per_radps2);
    const Eigen::Vector3d air_B = R_WB.transpose() * (v_W - p_.wind_W_mps);
    force_B -= rotor_speed_sum_radps * p_.drag_coefficient_kg_per_rad.cwiseProduct(air_B);
  }

  StateVector dx = StateVector::Zero();
  dx.segment<3>(0) = v_W;
  dx.segment<3>(3) = R_WB * force_B / mass_kg_ - Eigen::Vector3d(0.0, 0.0, p_.gravity_mps2);
  // q' = 1/2 q (x) (0, omega)
  const Eigen::Quaterniond qdot = q * Eigen::Quaterniond(0.0, omega_B.x(), omega_B.y(), omega_B.z());
  dx[6] = 0.5 * qdot.w();
  dx[7] = 0.5 * qdot.x();
  dx[8] = 0.5 * qdot.y();
  dx[9] = 0.5 * qdot.z();
  // J omega' = tau - omega x J omega
  const Eigen::Vector3d J_omega = inertia_kgm2_.cwiseProduct(omega_B);
  dx.segment<3>(10) = (w.tail<3>() - omega_B.cross(J_omega)).cwiseQuotient(inertia_kgm2_);
  for (int i = 0; i < 4; ++i) {
    if (p_.motor_model == MotorModel::kFirstOrder) {
      dx[13 + i] = lagRate(command_N[i], motor[i], p_.motor_tau_up_s, p_.motor_tau_down_s);
    } else {
      dx[17 + i] = lagRate(command_N[i], lag[i], 0.5 * p_.motor_tau_up_s, 0.5 * p_.motor_tau_down_s);
      dx[13 + i] = lagRate(lag[i], motor[i], 0.5 * p_.motor_tau_up_s, 0.5 * p_.motor_tau_down_s);
    }
  }
  return dx;
}

BodyState QuadrotorModel::step(const BodyState& s, const Eigen::Vector4d& command_N, double dt_s) const {
  const StateVector x = pack(s);
  const StateVector k1 = derivative(x, command_N);
  const StateVector k2 = derivative(x + 0.5 * dt_s * k1, command_N);
  const StateVector k3 = derivative(x + 0.5 * dt_s * k2, command_N);
  const StateVector k4 = derivative(x + dt_s * k3, command_N);
  BodyState out = unpack(x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  out.q_WB.normalize();  // RK4 drifts off the unit sphere at O(dt^5) per step
  if (out.q_WB.w() < 0) out.q_WB.coeffs() *= -1.0;
  return out;
}

double QuadrotorModel::kineticEnergy(const BodyState& s) const {
  return 0.5 * mass_kg_ * s.v_W.squaredNorm() + 0.5 * s.omega_B.dot(inertia_kgm2_.cwiseProduct(s.omega_B));
}

Eigen::Vector3d QuadrotorModel::angularMomentum_W(const BodyState& s) const {
  return s.q_WB.toRotationMatrix() * inertia_kgm2_.cwiseProduct(s.omega_B);
}

}  // namespace cfplan::sim
