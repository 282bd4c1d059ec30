#include "core/flatness.hpp"

#include <cmath>

#include "core/detail/dual.hpp"
#include "core/detail/flatness_impl.hpp"

namespace cfplan {
namespace {

detail::Vec3<double> v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d e3(const detail::Vec3<double>& v) { return {v.x, v.y, v.z}; }

}  // namespace

Eigen::Vector4d motorThrusts(double thrust_N, const Eigen::Vector3d& torque_B, const Vehicle& v) {
  const double arm = v.arm_length_m / std::sqrt(2.0);
  const double qt = thrust_N / 4, qx = torque_B.x() / (4 * arm), qy = torque_B.y() / (4 * arm),
               qz = torque_B.z() / (4 * v.yaw_torque_coefficient_m);
  return {qt - qx - qy - qz, qt - qx + qy + qz, qt + qx + qy - qz, qt + qx - qy + qz};
}

BodyYawRate bodyYawRate(const Eigen::Vector3d& acceleration_W, const Eigen::Vector3d& jerk_W, double yaw_rad,
                        double yaw_rate_radps, HeadingConvention heading, bool with_gradient) {
  BodyYawRate out;
  const Eigen::Vector3d t = acceleration_W + Eigen::Vector3d(0, 0, kGravity_mps2);
  const double c = t.norm();
  if (c < kMinNormalisedThrust_mps2) return out;
  const Eigen::Vector3d z_B = t / c;
  const Eigen::Vector3d h = heading == HeadingConvention::kFirmware ? Eigen::Vector3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0)
                                                                    : Eigen::Vector3d(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  if (h.cross(z_B).norm() < kMinHeadingDenominator) return out;
  out.defined = true;
  if (!with_gradient) {
    out.omega_z_radps = detail::bodyRates(v3(acceleration_W), v3(jerk_W), yaw_rad, yaw_rate_radps, heading).omega_z;
    return out;
  }
  // Directions: a (0..2), j (3..5), yaw (6), yaw rate (7).
  using D = detail::Dual<8>;
  const detail::Vec3<D> a{D::variable(acceleration_W.x(), 0), D::variable(acceleration_W.y(), 1), D::variable(acceleration_W.z(), 2)};
  const detail::Vec3<D> j{D::variable(jerk_W.x(), 3), D::variable(jerk_W.y(), 4), D::variable(jerk_W.z(), 5)};
  const D w = detail::bodyRates(a, j, D::variable(yaw_rad, 6), D::variable(yaw_rate_radps, 7), heading).omega_z;
  out.omega_z_radps = w.v;
  out.d_acceleration = {w.d[0], w.d[1], w.d[2]};
  out.d_jerk = {w.d[3], w.d[4], w.d[5]};
  out.d_yaw = w.d[6];
  out.d_yaw_rate = w.d[7];
  return out;
}

FlatnessOutputs flatnessMap(const FlatState& s, const Vehicle& v) {
  FlatnessOutputs out;
  const Eigen::Vector3d t = s.acceleration_W + Eigen::Vector3d(0, 0, kGravity_mps2);
  out.normalised_thrust_mps2 = t.norm();
  out.thrust_N = v.mass_kg * out.normalised_thrust_mps2;
  if (out.normalised_thrust_mps2 < kMinNormalisedThrust_mps2) return out;  // free fall: attitude undefined
  const Eigen::Vector3d z_B = t / out.normalised_thrust_mps2;
  out.tilt_rad = std::acos(std::clamp(z_B.z(), -1.0, 1.0));
  // The heading singularity: z_B parallel to x_C (firmware) or to y_C (seed).
  const Eigen::Vector3d heading = v.heading == HeadingConvention::kFirmware
                                      ? Eigen::Vector3d(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0.0)
                                      : Eigen::Vector3d(-std::sin(s.yaw_rad), std::cos(s.yaw_rad), 0.0);
  if (heading.cross(z_B).norm() < kMinHeadingDenominator) return out;

  detail::FlatInputs<double> in{v3(s.acceleration_W), v3(s.jerk_W), v3(s.snap_W), s.yaw_rad, s.yaw_rate_radps,
                                s.yaw_acceleration_radps2};
  const detail::FlatResult<double> r = detail::flatness(in, v);
  out.defined = true;
  out.R_WB.col(0) = e3(r.x_B);
  out.R_WB.col(1) = e3(r.y_B);
  out.R_WB.col(2) = e3(r.z_B);
  out.q_WB = Eigen::Quaterniond(out.R_WB);  // Eigen uses Shepperd's largest-diagonal method
  if (out.q_WB.w() < 0) out.q_WB.coeffs() *= -1.0;
  out.omega_B = {r.omega_x, r.omega_y, r.omega_z};
  out.alpha_B = {r.alpha_x, r.alpha_y, r.alpha_z};
  const Eigen::Vector3d J = v.inertia_kgm2;
  out.torque_B = J.cwiseProduct(out.alpha_B) + out.omega_B.cross(J.cwiseProduct(out.omega_B));
  out.motor_thrust_N = {r.motor[0], r.motor[1], r.motor[2], r.motor[3]};
  return out;
}

}  // namespace cfplan
