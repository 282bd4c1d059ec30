#include "core/flatness.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/segment.hpp"

namespace cfplan {
namespace {

const Vehicle kCf21 = *Vehicle::fromPreset("cf21");
constexpr double kG = kGravity_mps2;

FlatState circle(double r, double w, double t, double climb = 0.0, bool yaw_follows = false) {
  FlatState s;
  const double c = std::cos(w * t), sn = std::sin(w * t);
  s.position_W = {r * c, r * sn, 1.0 + climb * t};
  s.velocity_W = {-r * w * sn, r * w * c, climb};
  s.acceleration_W = {-r * w * w * c, -r * w * w * sn, 0};
  s.jerk_W = {r * w * w * w * sn, -r * w * w * w * c, 0};
  s.snap_W = {r * std::pow(w, 4) * c, r * std::pow(w, 4) * sn, 0};
  if (yaw_follows) {
    s.yaw_rad = w * t;
    s.yaw_rate_radps = w;
  }
  return s;
}

TEST(Flatness, HoverNeedsWeightAsThrustLevelAttitudeAndEqualMotors) {
  FlatState s;
  s.yaw_rad = 0.4;
  FlatnessOutputs f = flatnessMap(s, kCf21);
  ASSERT_TRUE(f.defined);
  EXPECT_NEAR(f.thrust_N, kCf21.mass_kg * kG, 1e-12);
  EXPECT_NEAR(f.tilt_rad, 0.0, 1e-12);
  EXPECT_TRUE(f.R_WB.isApprox(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_NEAR(f.omega_B.norm(), 0.0, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.motor_thrust_N[i], kCf21.mass_kg * kG / 4, 1e-12);
  EXPECT_GE(f.q_WB.w(), 0.0);
}

TEST(Flatness, HorizontalCircleMatchesHandDerivedThrustTiltAndRates) {
  const double r = 1.0, w = 2.0;
  FlatnessOutputs f = flatnessMap(circle(r, w, 0.7), kCf21);
  ASSERT_TRUE(f.defined);
  const double c = std::sqrt(r * r * std::pow(w, 4) + kG * kG);
  EXPECT_NEAR(f.normalised_thrust_mps2, c, 1e-12);
  EXPECT_NEAR(f.tilt_rad, std::atan(r * w * w / kG), 1e-12);
  // jerk is perpendicular to the thrust, so |omega_xy| = |j| / c
  EXPECT_NEAR(std::hypot(f.omega_B.x(), f.omega_B.y()), r * w * w * w / c, 1e-12);
}

TEST(Flatness, ClimbingHelixWithYawAlongTheTurnSpinsAtTheTurnRate) {
  // With yaw = w t the attitude is R(t) = Rz(w t) R0, so omega_W = w e3: |omega| = w,
  // omega_z = w cos(tilt), constant, so alpha = 0 and tau = omega x J omega.
  const double r = 0.8, w = 1.5, climb = 0.3;
  FlatnessOutputs f = flatnessMap(circle(r, w, 1.1, climb, true), kCf21);
  ASSERT_TRUE(f.defined);
  EXPECT_NEAR(f.omega_B.norm(), w, 1e-12);
  EXPECT_NEAR(f.omega_B.z(), w * std::cos(f.tilt_rad), 1e-12);
  EXPECT_NEAR(f.alpha_B.norm(), 0.0, 1e-10);
  const Eigen::Vector3d J = kCf21.inertia_kgm2;
  EXPECT_TRUE(f.torque_B.isApprox(f.omega_B.cross(J.cwiseProduct(f.omega_B)), 1e-9));
  EXPECT_NEAR((f.R_WB * f.omega_B - Eigen::Vector3d(0, 0, w)).norm(), 0.0, 1e-12);
}

TEST(Flatness, MotorThrustsReproduceThrustAndTorquesThroughTheForwardMixer) {
  const Eigen::Vector3d tau(1e-3, -2e-3, 5e-4);
  Eigen::Vector4d f = motorThrusts(0.3, tau, kCf21);
  const double a = kCf21.arm_length_m / std::sqrt(2.0), k = kCf21.yaw_torque_coefficient_m;
  EXPECT_NEAR(f.sum(), 0.3, 1e-15);
  EXPECT_NEAR(a * (-f[0] - f[1] + f[2] + f[3]), tau.x(), 1e-15);
  EXPECT_NEAR(a * (-f[0] + f[1] + f[2] - f[3]), tau.y(), 1e-15);
  EXPECT_NEAR(k * (-f[0] + f[1] - f[2] + f[3]), tau.z(), 1e-15);
}

TEST(Flatness, FreeFallIsReportedUndefinedNotDividedBy) {
  FlatState s;
  s.acceleration_W = {0, 0, -kG};
  FlatnessOutputs f = flatnessMap(s, kCf21);
  EXPECT_FALSE(f.defined);
  EXPECT_NEAR(f.thrust_N, 0.0, 1e-12);
  EXPECT_TRUE(f.omega_B.allFinite());
}

// A smooth random-ish degree-7 segment with moving yaw, for finite-difference checks.
Segment wigglySegment(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Segment s;
  s.duration_s = 2.0;
  for (int a = 0; a < 4; ++a) {
    for (int k = 0; k < 8; ++k) s.axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)] = u(rng) * std::pow(0.6, k);
  }
  return s;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

TEST(Flatness, BodyRatesMatchFiniteDifferencesOfTheAttitude) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Segment s = wigglySegment(seed);
    for (double t : {0.3, 1.0, 1.7}) {
      const double h = 1e-5;
      const Eigen::Matrix3d Rp = flatnessMap(s.state(t + h), kCf21).R_WB;
      const Eigen::Matrix3d Rm = flatnessMap(s.state(t - h), kCf21).R_WB;
      const FlatnessOutputs f = flatnessMap(s.state(t), kCf21);
      // R' = R [omega]x  =>  [omega]x = R^T R'
      const Eigen::Vector3d fd = vee(f.R_WB.transpose() * (Rp - Rm) / (2 * h));
      EXPECT_LT((fd - f.omega_B).norm(), 1e-7 * (1 + f.omega_B.norm())) << "seed " << seed << " t " << t;
    }
  }
}

TEST(Flatness, AngularAccelerationAndThrustRateMatchFiniteDifferences) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Segment s = wigglySegment(seed);
    for (double t : {0.4, 1.2}) {
      const double h = 1e-5;
      const FlatnessOutputs fp = flatnessMap(s.state(t + h), kCf21), fm = flatnessMap(s.state(t - h), kCf21);
      const FlatnessOutputs f = flatnessMap(s.state(t), kCf21);
      const Eigen::Vector3d fd = (fp.omega_B - fm.omega_B) / (2 * h);
      EXPECT_LT((fd - f.alpha_B).norm(), 1e-6 * (1 + f.alpha_B.norm())) << "seed " << seed << " t " << t;
      // torque from the Newton-Euler equation with the finite-difference alpha
      const Eigen::Vector3d J = kCf21.inertia_kgm2;
      const Eigen::Vector3d tau_fd = J.cwiseProduct(fd) + f.omega_B.cross(J.cwiseProduct(f.omega_B));
      EXPECT_LT((tau_fd - f.torque_B).norm(), 1e-6 * (1e-6 + f.torque_B.norm()) + 1e-10);
    }
  }
}

TEST(Flatness, AttitudeSatisfiesTheTranslationalDynamics) {
  Segment s = wigglySegment(9);
  const FlatState st = s.state(0.8);
  const FlatnessOutputs f = flatnessMap(st, kCf21);
  // m a = -m g e3 + T z_B
  const Eigen::Vector3d lhs = kCf21.mass_kg * st.acceleration_W;
  const Eigen::Vector3d rhs = -kCf21.mass_kg * kG * Eigen::Vector3d::UnitZ() + f.thrust_N * f.R_WB.col(2);
  EXPECT_LT((lhs - rhs).norm(), 1e-14);
  EXPECT_TRUE((f.R_WB.transpose() * f.R_WB).isIdentity(1e-12));
  EXPECT_NEAR(f.R_WB.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(f.q_WB.toRotationMatrix().isApprox(f.R_WB, 1e-12));
  // heading: x_B lies in the plane spanned by x_C and z_W... the ZYX convention keeps x_B . y_C = 0
  EXPECT_NEAR(f.R_WB.col(0).dot(Eigen::Vector3d(-std::sin(st.yaw_rad), std::cos(st.yaw_rad), 0)), 0.0, 1e-12);
}

}  // namespace
}  // namespace cfplan
