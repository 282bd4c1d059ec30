#include "core/flatness.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/detail/flatness_impl.hpp"
#include "core/segment.hpp"

namespace cfplan {
namespace {

const Vehicle kCf21 = *Vehicle::fromPreset("cf21");
constexpr double kG = kGravity_mps2;

Vehicle withHeading(HeadingConvention h) {
  Vehicle v = kCf21;
  v.heading = h;
  return v;
}
const Vehicle kSeedHeading = withHeading(HeadingConvention::kSeed);
constexpr HeadingConvention kBoth[] = {HeadingConvention::kFirmware, HeadingConvention::kSeed};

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

// R(t) built independently of the checker's code, the firmware's way (pptraj.c, Lee,
// Mellinger): x_C = (cos psi, sin psi, 0), y_B = normalise(z_B x x_C), x_B = y_B x z_B.
Eigen::Matrix3d firmwareAttitude(const FlatState& s) {
  const Eigen::Vector3d z_B = (s.acceleration_W + Eigen::Vector3d(0, 0, kG)).normalized();
  const Eigen::Vector3d x_C(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0);
  const Eigen::Vector3d y_B = z_B.cross(x_C).normalized();
  Eigen::Matrix3d R;
  R << y_B.cross(z_B), y_B, z_B;
  return R;
}

TEST(Flatness, FirmwareAttitudeIsBuiltFromXc) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const FlatState st = wigglySegment(seed).state(0.9);
    const FlatnessOutputs f = flatnessMap(st, kCf21);
    ASSERT_TRUE(f.defined);
    EXPECT_TRUE(f.R_WB.isApprox(firmwareAttitude(st), 1e-12)) << "seed " << seed;
    // y_B is normal to x_C; in the seed's convention x_B is normal to y_C instead
    EXPECT_NEAR(f.R_WB.col(1).dot(Eigen::Vector3d(std::cos(st.yaw_rad), std::sin(st.yaw_rad), 0)), 0.0, 1e-12);
  }
}

TEST(Flatness, BodyRatesMatchFiniteDifferencesOfTheFirmwareAttitude) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    Segment s = wigglySegment(seed);
    for (double t : {0.3, 1.0, 1.7}) {
      const double h = 1e-5;
      const Eigen::Matrix3d Rp = firmwareAttitude(s.state(t + h)), Rm = firmwareAttitude(s.state(t - h));
      const FlatnessOutputs f = flatnessMap(s.state(t), kCf21);
      // Far from the heading singularity (z_B along x_C), where finite differences are
      // well conditioned; every flyable tilt is well below this.
      if (f.tilt_rad > 1.0) continue;
      ++compared;
      const Eigen::Vector3d fd = vee(firmwareAttitude(s.state(t)).transpose() * (Rp - Rm) / (2 * h));
      EXPECT_LT((fd - f.omega_B).norm(), 1e-7 * (1 + f.omega_B.norm())) << "seed " << seed << " t " << t;
      // the omega-dot from finite differences of the FD body rates
      auto fdRate = [&](double tc) {
        const Eigen::Matrix3d A = firmwareAttitude(s.state(tc + h)), B = firmwareAttitude(s.state(tc - h));
        return Eigen::Vector3d(vee(firmwareAttitude(s.state(tc)).transpose() * (A - B) / (2 * h)));
      };
      const double H = 1e-3;
      const Eigen::Vector3d alpha_fd = (fdRate(t + H) - fdRate(t - H)) / (2 * H);
      EXPECT_LT((alpha_fd - f.alpha_B).norm(), 1e-3 * (1 + f.alpha_B.norm())) << "seed " << seed << " t " << t;
    }
  }
  EXPECT_GE(compared, 12);
}

TEST(Flatness, BodyRatesMatchFiniteDifferencesOfTheAttitude) {
  for (HeadingConvention heading : kBoth) {
    const Vehicle v = withHeading(heading);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      Segment s = wigglySegment(seed);
      for (double t : {0.3, 1.0, 1.7}) {
        const double h = 1e-5;
        const Eigen::Matrix3d Rp = flatnessMap(s.state(t + h), v).R_WB;
        const Eigen::Matrix3d Rm = flatnessMap(s.state(t - h), v).R_WB;
        const FlatnessOutputs f = flatnessMap(s.state(t), v);
        if (f.tilt_rad > 1.0) continue;  // well conditioned only away from the singularities
        // R' = R [omega]x  =>  [omega]x = R^T R'
        const Eigen::Vector3d fd = vee(f.R_WB.transpose() * (Rp - Rm) / (2 * h));
        EXPECT_LT((fd - f.omega_B).norm(), 1e-7 * (1 + f.omega_B.norm()))
            << headingName(heading) << " seed " << seed << " t " << t;
      }
    }
  }
}

TEST(Flatness, ConventionsShareThrustAndRollPitchPlaneButNotTheYawRate) {
  double largest_difference = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const FlatState st = wigglySegment(seed).state(1.1);
    const FlatnessOutputs a = flatnessMap(st, kCf21), b = flatnessMap(st, kSeedHeading);
    ASSERT_TRUE(a.defined && b.defined);
    EXPECT_NEAR(a.thrust_N, b.thrust_N, 1e-15);
    EXPECT_TRUE(a.R_WB.col(2).isApprox(b.R_WB.col(2), 1e-14));
    EXPECT_NEAR(std::hypot(a.omega_B.x(), a.omega_B.y()), std::hypot(b.omega_B.x(), b.omega_B.y()), 1e-12);
    largest_difference = std::max(largest_difference, std::abs(a.omega_B.z() - b.omega_B.z()));
  }
  EXPECT_GT(largest_difference, 1e-3);  // the two attitudes differ when tilted
}

TEST(Flatness, FirmwareHeadingSingularityIsUndefinedNotDividedBy) {
  // Thrust along x_C: tilted 90 degrees towards the heading (a = (g, 0, -g)).
  FlatState s;
  s.acceleration_W = {kG, 0, -kG};
  s.jerk_W = {0.1, 0.2, 0.3};
  const FlatnessOutputs f = flatnessMap(s, kCf21);
  EXPECT_FALSE(f.defined);
  EXPECT_TRUE(f.omega_B.allFinite());
  EXPECT_TRUE(flatnessMap(s, kSeedHeading).defined);  // the seed's singular direction is y_C
}

TEST(Flatness, AngularAccelerationAndThrustRateMatchFiniteDifferences) {
  for (HeadingConvention heading : kBoth) {
  const Vehicle v = withHeading(heading);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Segment s = wigglySegment(seed);
    for (double t : {0.4, 1.2}) {
      const double h = 1e-5;
      const FlatnessOutputs fp = flatnessMap(s.state(t + h), v), fm = flatnessMap(s.state(t - h), v);
      const FlatnessOutputs f = flatnessMap(s.state(t), v);
      const Eigen::Vector3d fd = (fp.omega_B - fm.omega_B) / (2 * h);
      EXPECT_LT((fd - f.alpha_B).norm(), 1e-6 * (1 + f.alpha_B.norm())) << "seed " << seed << " t " << t;
      // torque from the Newton-Euler equation with the finite-difference alpha
      const Eigen::Vector3d J = kCf21.inertia_kgm2;
      const Eigen::Vector3d tau_fd = J.cwiseProduct(fd) + f.omega_B.cross(J.cwiseProduct(f.omega_B));
      EXPECT_LT((tau_fd - f.torque_B).norm(), 1e-6 * (1e-6 + f.torque_B.norm()) + 1e-10);
    }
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
  // heading: the seed's ZYX convention keeps x_B . y_C = 0
  const FlatnessOutputs seed = flatnessMap(st, kSeedHeading);
  EXPECT_NEAR(seed.R_WB.col(0).dot(Eigen::Vector3d(-std::sin(st.yaw_rad), std::cos(st.yaw_rad), 0)), 0.0, 1e-12);
}

// The checker evaluates the map in the heading frame (acceleration, jerk and snap turned by
// -yaw). At a point that is the same map; over intervals it is tighter, because the
// world frame spreads y_B . y_C over the cosine and sine of the yaw's range.
TEST(Flatness, TheHeadingFrameGivesTheSameMapAndTighterEnclosures) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  using detail::FlatInputs;
  for (HeadingConvention h : kBoth) {
    const Vehicle v = withHeading(h);
    double world_width = 0.0, frame_width = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
      FlatInputs<double> p{{2 * u(rng), 2 * u(rng), 2 * u(rng)}, {3 * u(rng), 3 * u(rng), 3 * u(rng)}, {5 * u(rng), 5 * u(rng), 5 * u(rng)},
                           3 * u(rng), u(rng), u(rng)};
      const auto world = detail::flatness(p, v), frame = detail::flatnessInHeadingFrame(p, v);
      EXPECT_NEAR(frame.c, world.c, 1e-12);
      EXPECT_NEAR(frame.omega_x, world.omega_x, 1e-11);
      EXPECT_NEAR(frame.omega_y, world.omega_y, 1e-11);
      EXPECT_NEAR(frame.omega_z, world.omega_z, 1e-11);
      EXPECT_NEAR(frame.alpha_z, world.alpha_z, 1e-9 * (1 + std::abs(world.alpha_z)));
      for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(frame.motor[k], world.motor[k], 1e-12);
      // Boxes around the point (the yaw spread over half a radian): both enclose it.
      auto box = [&](double x, double w) { return Interval(x - w, x + w); };
      FlatInputs<Interval> b{{box(p.a.x, 0.05), box(p.a.y, 0.05), box(p.a.z, 0.05)},
                             {box(p.j.x, 0.1), box(p.j.y, 0.1), box(p.j.z, 0.1)},
                             {box(p.s.x, 0.1), box(p.s.y, 0.1), box(p.s.z, 0.1)},
                             box(p.yaw, 0.25), box(p.yaw_rate, 0.05), box(p.yaw_acc, 0.05)};
      const auto wide = detail::flatness(b, v), tight = detail::flatnessInHeadingFrame(b, v);
      if (!std::isfinite(wide.omega_z.width()) || !std::isfinite(tight.omega_z.width())) continue;  // near the singularity
      EXPECT_TRUE(tight.omega_z.contains(world.omega_z));
      for (std::size_t k = 0; k < 4; ++k) EXPECT_TRUE(tight.motor[k].contains(world.motor[k]));
      world_width += wide.omega_z.width() + wide.motor[0].width() / 0.01;
      frame_width += tight.omega_z.width() + tight.motor[0].width() / 0.01;
    }
    EXPECT_LT(frame_width, 0.5 * world_width) << headingName(h);  // about a third
  }
}

}  // namespace
}  // namespace cfplan
