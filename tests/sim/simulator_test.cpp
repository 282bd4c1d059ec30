// The closed-loop simulator: hover, the linearised step response, tracking under both
// controllers, motor saturation, offsets, determinism and the integration error.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/vehicle.hpp"
#include "export/trajectory_io.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/support.hpp"

namespace cfplan::sim {
namespace {

using simtest::hover;
using simtest::restToRest;

Vehicle cf21() { return *Vehicle::fromPreset("cf21"); }

SimulationConfig with(ControllerKind k) {
  SimulationConfig c;
  c.controller = k;
  return c;
}

class BothControllers : public ::testing::TestWithParam<ControllerKind> {};

TEST_P(BothControllers, HoverHoldsItsPointAndLevel) {
  const Trajectory t({hover({0.5, -0.2, 1.0}, 5.0, 0.3)});
  const SimulationResult r = simulate(t, cf21(), with(GetParam()));
  EXPECT_EQ(r.status, FlightStatus::kTracked) << r.message;
  // Mellinger's massThrust is 3 % below the ideal 136531 until ki_z catches up: a sag of
  // about 0.0095 N / kp_z 1.25 = 7.6 mm. Lee has no such bias.
  const double allowed_m = GetParam() == ControllerKind::kMellinger ? 0.01 : 1e-4;
  EXPECT_LT(r.max_position_error_m, allowed_m);
  EXPECT_LT(r.max_attitude_error_rad, 1e-3);
  EXPECT_LT(r.max_yaw_error_rad, 1e-3);
  EXPECT_EQ(r.motor_capped_s, 0.0);
  std::printf("[ figures  ] hover %s: max %.3g m, rms %.3g m\n", controllerName(GetParam()), r.max_position_error_m, r.rms_position_error_m);
}

// A flight from a pad on the floor back down onto it (what a mission with its start on the
// floor plans): the touchdown is a landing, not a crash. A flight whose plan stays in the
// air but sinks onto the floor (a drone too heavy for its motors) still crashes.
TEST_P(BothControllers, LandingOnThePadIsNoCrash) {
  const Eigen::Vector3d pad{0.2, 0.1, 0.0}, up{0.2, 0.1, 0.5}, away{1.0, 0.1, 0.5};
  const Trajectory t({restToRest(pad, up, 1.5), restToRest(up, away, 2.0), restToRest(away, up, 2.0), restToRest(up, pad, 1.5), hover(pad, 0.5)});
  const SimulationResult r = simulate(t, cf21(), with(GetParam()));
  EXPECT_EQ(r.status, FlightStatus::kTracked) << r.message;
  EXPECT_LT(r.max_position_error_m, 0.05);
  Vehicle heavy = cf21();
  heavy.mass_kg *= 3.0;  // more than the motors lift: it sinks from the hover at 0.5 m
  const SimulationResult sunk = simulate(Trajectory({hover(up, 3.0)}), heavy, with(GetParam()));
  EXPECT_EQ(sunk.status, FlightStatus::kCrashed) << sunk.message;
  EXPECT_NE(sunk.message.find("hit the floor"), std::string::npos) << sunk.message;
}

TEST_P(BothControllers, SmoothTourTracksWithinCentimetres) {
  const SimulationResult r = simulate(simtest::tour(), cf21(), with(GetParam()));
  EXPECT_EQ(r.status, FlightStatus::kTracked) << r.message;
  // Crazyswarm reports < 2 cm mean error for such flights (simulation notes 4); goals there:
  // mean <= 2 cm, max <= 5 cm at 1 m/s.
  EXPECT_LT(r.max_position_error_m, 0.05);
  EXPECT_LT(r.rms_position_error_m, 0.02);
  EXPECT_EQ(r.motor_capped_s, 0.0);
  std::printf("[ figures  ] tour %s: max %.4f m, rms %.4f m, attitude %.4f rad, yaw %.4f rad, motor %.4f N\n",
              controllerName(GetParam()), r.max_position_error_m, r.rms_position_error_m, r.max_attitude_error_rad,
              r.max_yaw_error_rad, r.max_motor_thrust_N);
}

// tests/data/figure8_cfplan.csv starts and ends moving (0.63 m/s, a periodic figure): the
// vehicle starts on the trajectory's state, and after the end the firmware holds the end
// point at zero velocity, a stop the vehicle cannot make within 15 cm.
TEST_P(BothControllers, CrazyswarmStyleFigureEightTracksUntilItsAbruptEnd) {
  const auto loaded = firmware::readTrajectoryFile(std::string(CFPLAN_TESTS_DIR) + "/data/figure8_cfplan.csv");
  SimulationConfig c = with(GetParam());
  c.hold_after_s = 0.0;
  const SimulationResult r = simulate(loaded.trajectory, cf21(), c);
  EXPECT_EQ(r.status, FlightStatus::kTracked) << r.message;
  EXPECT_LT(r.max_position_error_m, 0.06);
  EXPECT_LT(r.rms_position_error_m, 0.03);
  std::printf("[ figures  ] figure8 %s: max %.4f m at %.3f s, rms %.4f m, motor %.4f N\n", controllerName(GetParam()),
              r.max_position_error_m, r.max_position_error_time_s, r.rms_position_error_m, r.max_motor_thrust_N);
  const SimulationResult held = simulate(loaded.trajectory, cf21(), with(GetParam()));
  EXPECT_EQ(held.status, FlightStatus::kLost);
  EXPECT_GT(held.max_position_error_time_s, loaded.trajectory.duration_s());
}

TEST_P(BothControllers, SpedUpUntilTheMotorsCapIsLost) {
  const auto loaded = firmware::readTrajectoryFile(std::string(CFPLAN_TESTS_DIR) + "/data/figure8_cfplan.csv");
  // Timescale 0.3: accelerations x 11, far beyond the 16.6 m/s^2 four motors give.
  const SimulationResult r = simulate(loaded.trajectory.stretched(0.3), cf21(), with(GetParam()));
  EXPECT_NE(r.status, FlightStatus::kTracked);
  EXPECT_GT(r.motor_capped_s, 0.0);
  EXPECT_NEAR(r.max_motor_thrust_N, cf21().motor_thrust_max_N, 1e-12);
  EXPECT_GT(r.max_position_error_m, 0.15);
}

TEST_P(BothControllers, OffsetFliesTheSameFlightElsewhere) {
  const Trajectory base = simtest::tour();
  const Eigen::Vector3d offset(1.5, -2.0, 0.5);
  const SimulationResult a = simulate(base, cf21(), with(GetParam()));
  const SimulationResult b = simulate(base.translated(offset), cf21(), with(GetParam()));
  EXPECT_EQ(b.status, FlightStatus::kTracked);
  // Only rounding differs (float32 setpoints of other magnitudes).
  EXPECT_NEAR(a.max_position_error_m, b.max_position_error_m, 2e-4);
  EXPECT_NEAR(a.rms_position_error_m, b.rms_position_error_m, 1e-4);
  EXPECT_NEAR(b.min_height_m, a.min_height_m + 0.5, 2e-3);
}

TEST_P(BothControllers, SameInputAndSeedGiveIdenticalFigures) {
  SimulationConfig c = with(GetParam());
  c.perturbations = {.seed = 7, .initial_position_error_m = 0.03, .position_noise_m = 0.002, .velocity_noise_mps = 0.01, .setpoint_latency_s = 0.01};
  c.model.wind_W_mps = {0.5, 0, 0};
  c.model.mass_scale = 1.05;
  const SimulationResult a = simulate(simtest::tour(), cf21(), c), b = simulate(simtest::tour(), cf21(), c);
  EXPECT_EQ(a.max_position_error_m, b.max_position_error_m);
  EXPECT_EQ(a.rms_position_error_m, b.rms_position_error_m);
  EXPECT_EQ(a.max_attitude_error_rad, b.max_attitude_error_rad);
  EXPECT_EQ(a.max_motor_thrust_N, b.max_motor_thrust_N);
  c.perturbations.seed = 8;
  const SimulationResult other = simulate(simtest::tour(), cf21(), c);
  EXPECT_NE(a.rms_position_error_m, other.rms_position_error_m);  // the seed matters
}

INSTANTIATE_TEST_SUITE_P(Simulator, BothControllers, ::testing::Values(ControllerKind::kMellinger, ControllerKind::kLee),
                         [](const auto& info) { return std::string(controllerName(info.param)); });

// Lee's z loop, linearised about hover, is e'' + (Kd + d) e' + Kp e = 0 with Kp = 7, Kd = 4
// (per unit mass) and d the rotor drag at hover, d_z (sum of hover rotor speeds) / m =
// 0.26 1/s: omega_n = sqrt 7, zeta = 0.80, overshoot 1.4 % (2.7 % without drag), peak at
// pi / (omega_n sqrt(1 - zeta^2)) = 2.0 s. The motors (12.5 ms) and the attitude loop add
// little at 0.4 Hz.
TEST(Simulator, SmallZStepMatchesTheLinearisedClosedLoop) {
  const double step_m = 0.05, step_at_s = 1.0;
  // Hover at 1 m, then the setpoint jumps 5 cm up (a discontinuous table: the commander
  // picks the new piece up at its first evaluation after t = 1 s, t = 1.01 s).
  const Trajectory t({hover({0, 0, 1.0}, step_at_s), hover({0, 0, 1.0 + step_m}, 6.0)});
  SimulationConfig c = with(ControllerKind::kLee);
  c.record_log = true;
  const SimulationResult r = simulate(t, cf21(), c);
  const ModelParameters model;
  const double rotor_speeds_radps = 4.0 * std::sqrt(cf21().hoverMotorThrust_N() / model.thrust_coefficient_N_per_radps2);
  const double drag_per_mass = model.drag_coefficient_kg_per_rad.z() * rotor_speeds_radps / cf21().mass_kg;
  const double wn = std::sqrt(7.0), zeta = (4.0 + drag_per_mass) / (2.0 * wn), wd = wn * std::sqrt(1 - zeta * zeta);
  const double t0 = step_at_s + 0.01;
  double worst = 0.0, peak = 0.0, peak_t = 0.0;
  for (const LogSample& s : r.log) {
    if (s.t_s < t0) continue;
    const double tau = s.t_s - t0;
    const double e = step_m * std::exp(-zeta * wn * tau) * (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau));
    const double z_model = 1.0 + step_m - e;
    worst = std::max(worst, std::abs(s.state.p_W.z() - z_model));
    if (s.state.p_W.z() - 1.0 > peak) {
      peak = s.state.p_W.z() - 1.0;
      peak_t = tau;
    }
  }
  const double overshoot = peak / step_m - 1.0;
  const double analytic_overshoot = std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)), analytic_peak_t = M_PI / wd;
  std::printf("[ figures  ] z step 5 cm (Lee): overshoot %.4f (analytic %.4f), peak at %.3f s (analytic %.3f s), "
              "largest deviation from the linear model %.3g m\n", overshoot, analytic_overshoot, peak_t, analytic_peak_t, worst);
  // The unmodelled lags (motors, attitude loop, the 10 ms setpoint hold) may shift the
  // response a little; 5 % of the step and 10 % of the peak time is what they are allowed.
  EXPECT_LT(worst, 0.05 * step_m);
  EXPECT_NEAR(overshoot, analytic_overshoot, 0.004);
  EXPECT_NEAR(peak_t, analytic_peak_t, 0.05 * analytic_peak_t);
}

TEST(Simulator, FreeFlightConservesEnergyAndMomentum) {
  Vehicle v = cf21();
  ModelParameters p;
  p.gravity_mps2 = 0.0;
  p.drag_coefficient_kg_per_rad.setZero();
  const QuadrotorModel model(v, p);
  BodyState s;
  s.v_W = {0.3, -0.2, 0.1};
  s.omega_B = {4.0, -2.5, 6.0};  // tumbling about all axes: omega x J omega is not zero
  const double e0 = model.kineticEnergy(s);
  const Eigen::Vector3d L0 = model.angularMomentum_W(s), P0 = model.mass_kg() * s.v_W;
  for (int k = 0; k < 20000; ++k) s = model.step(s, Eigen::Vector4d::Zero(), 5e-4);  // 10 s
  EXPECT_NEAR(model.kineticEnergy(s), e0, 1e-9 * e0);
  EXPECT_LT((model.angularMomentum_W(s) - L0).norm(), 1e-9 * L0.norm());
  EXPECT_LT((model.mass_kg() * s.v_W - P0).norm(), 1e-15);
  EXPECT_LT((s.p_W - 10.0 * Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 1e-10);
  std::printf("[ figures  ] free flight 10 s: energy drift %.3g, momentum drift %.3g (relative)\n",
              std::abs(model.kineticEnergy(s) - e0) / e0, (model.angularMomentum_W(s) - L0).norm() / L0.norm());
}

TEST(Simulator, FreeFallWithoutThrustFallsAtG) {
  const QuadrotorModel model(cf21(), ModelParameters{.drag_coefficient_kg_per_rad = Eigen::Vector3d::Zero()});
  BodyState s;
  s.p_W = {0, 0, 10};
  for (int k = 0; k < 2000; ++k) s = model.step(s, Eigen::Vector4d::Zero(), 5e-4);  // 1 s
  EXPECT_NEAR(s.p_W.z(), 10.0 - 0.5 * kGravity_mps2, 1e-12);
  EXPECT_NEAR(s.v_W.z(), -kGravity_mps2, 1e-12);
}

TEST(Simulator, HalvingTheStepChangesTheFlightByLessThanAMicrometre) {
  for (ControllerKind k : {ControllerKind::kMellinger, ControllerKind::kLee}) {
    SimulationConfig c = with(k);
    c.record_log = true;
    SimulationConfig fine = c;
    fine.physics_substeps = 4;  // 0.25 ms against the default 0.5 ms
    const SimulationResult a = simulate(simtest::tour(), cf21(), c), b = simulate(simtest::tour(), cf21(), fine);
    ASSERT_EQ(a.log.size(), b.log.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.log.size(); ++i) worst = std::max(worst, (a.log[i].state.p_W - b.log[i].state.p_W).norm());
    EXPECT_LT(worst, 1e-6) << controllerName(k);
    std::printf("[ figures  ] %s: 0.5 ms vs 0.25 ms RK4, largest position difference %.3g m\n", controllerName(k), worst);
  }
}

}  // namespace
}  // namespace cfplan::sim

namespace cfplan::sim {
namespace {

TEST(SimulatorVerdicts, AStateThatIsNotANumberIsNeverTracked) {
  // These all ended "diverged (-nan m off) at t = 0.002 s", yet tracked with 0.0 m error.
  const Vehicle v = *Vehicle::fromPreset("cf21");
  const Trajectory still({simtest::hover({0, 0, 1}, 2.0)});
  for (const auto& [mass, thrust] : std::vector<std::pair<double, double>>{{1e-300, 1.0}, {1.0, 1e300}}) {
    SimulationConfig c;
    c.model.mass_scale = mass;
    c.model.thrust_scale = thrust;
    for (const ControllerKind ctl : {ControllerKind::kMellinger, ControllerKind::kLee}) {
      c.controller = ctl;
      const SimulationResult r = simulate(still, v, c);
      EXPECT_NE(r.status, FlightStatus::kTracked) << mass << " " << thrust << ": " << r.message;
      EXPECT_FALSE(r.max_position_error_m <= c.tolerance_m) << r.max_position_error_m;
    }
  }
}

}  // namespace
}  // namespace cfplan::sim
