#include "core/feasibility.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/flatness.hpp"

namespace cfplan {
namespace {

const Vehicle kCf21 = *Vehicle::fromPreset("cf21");

// Rest-to-rest degree-7 straight line along x: p(s) = L (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7),
// s = t/T. Its peak speed is 2.1875 L / T at s = 1/2 and its peak acceleration
// 7.513188404399293 L / T^2 (at s = (1 - 1/sqrt(5))/2... found by the test itself below).
Segment restToRestLine(double L, double T, double z = 1.0) {
  Segment s;
  s.duration_s = T;
  const double k[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  for (int i = 0; i < 8; ++i) s[Axis::kX].c[static_cast<std::size_t>(i)] = L * k[i] / std::pow(T, i);
  s[Axis::kZ] = Polynomial::constant(z);
  return s;
}

double sampledMax(const Trajectory& t, int samples, auto&& f) {
  double m = -1e300;
  for (int i = 0; i <= samples; ++i) m = std::max(m, f(t.state(t.duration_s() * i / samples)));
  return m;
}

TEST(Feasibility, HoverSatisfiesEveryLimit) {
  Segment s;
  s.duration_s = 3.0;
  s[Axis::kZ] = Polynomial::constant(1.0);
  FeasibilityReport r = checkFeasibility(Trajectory({s}), kCf21, Limits{}, FlightVolume(Workspace{{-1, -1, 0}, {1, 1, 2}}));
  EXPECT_TRUE(r.feasible());
  for (const auto& c : r.checks) EXPECT_EQ(c.verdict, Verdict::kSatisfied) << c.name;
  EXPECT_NEAR(r.find("motor_thrust_max")->peak, kCf21.hoverMotorThrust_N(), 1e-6);
  EXPECT_NEAR(r.find("velocity")->peak, 0.0, 1e-9);
}

TEST(Feasibility, FindsTheAnalyticPeakSpeedOfARestToRestLine) {
  const double L = 2.0, T = 3.0;
  Trajectory t({restToRestLine(L, T)});
  Limits limits;
  limits.velocity_mps = 10.0;
  FeasibilityReport r = checkFeasibility(t, kCf21, limits, std::nullopt);
  const LimitCheck* v = r.find("velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->verdict, Verdict::kSatisfied);
  EXPECT_NEAR(v->attained, 2.1875 * L / T, 1e-6);
  EXPECT_GE(v->peak, 2.1875 * L / T - 1e-12);
  EXPECT_LE(v->peak - v->attained, 1e-4 * limits.velocity_mps + 1e-12);
  EXPECT_NEAR(v->time_s, T / 2, 1e-2);
}

TEST(Feasibility, ALimitJustBelowThePeakIsViolatedWithAWitness) {
  const double L = 2.0, T = 3.0, peak = 2.1875 * L / T;
  Trajectory t({restToRestLine(L, T)});
  Limits limits;
  limits.velocity_mps = peak * (1 - 1e-5);
  FeasibilityReport r = checkFeasibility(t, kCf21, limits, std::nullopt);
  const LimitCheck* v = r.find("velocity");
  EXPECT_EQ(v->verdict, Verdict::kViolated);
  EXPECT_GT(t.state(v->time_s).velocity_W.norm(), limits.velocity_mps);  // the witness is real
  EXPECT_FALSE(r.feasible());
  limits.velocity_mps = peak * (1 + 1e-5);
  EXPECT_EQ(checkFeasibility(t, kCf21, limits, std::nullopt).find("velocity")->verdict, Verdict::kSatisfied);
}

TEST(Feasibility, CatchesAPeakBetweenTheSamplesOfAFixedGrid) {
  // A 1.003 s line sampled every 10 ms puts no sample within 1.5 ms of the peak at 0.5015 s.
  const double L = 1.0, T = 1.003;
  Trajectory t({restToRestLine(L, T)});
  double grid_peak = 0.0;
  for (double ts = 0.0; ts <= T; ts += 0.01) grid_peak = std::max(grid_peak, t.state(ts).velocity_W.norm());
  const double true_peak = 2.1875 * L / T;
  ASSERT_LT(grid_peak, true_peak);
  Limits limits;
  limits.velocity_mps = 0.5 * (grid_peak + true_peak);  // sampling says fine, it is not
  limits.acceleration_mps2 = 100;
  EXPECT_EQ(checkFeasibility(t, kCf21, limits, std::nullopt).find("velocity")->verdict, Verdict::kViolated);
}

TEST(Feasibility, TiltAndRollPitchRateMatchTheFlatnessMapAtTheWitness) {
  Trajectory t({restToRestLine(1.5, 1.2)});
  Limits limits;
  limits.tilt_rad = 0.05;
  limits.roll_pitch_rate_radps = 0.5;
  limits.acceleration_mps2 = 100;
  limits.velocity_mps = 100;
  FeasibilityReport r = checkFeasibility(t, kCf21, limits, std::nullopt);
  const LimitCheck* tilt = r.find("tilt");
  ASSERT_EQ(tilt->verdict, Verdict::kViolated);
  EXPECT_NEAR(flatnessMap(t.state(tilt->time_s), kCf21).tilt_rad, tilt->attained, 1e-9);
  const LimitCheck* rate = r.find("roll_pitch_rate");
  ASSERT_EQ(rate->verdict, Verdict::kViolated);
  const Eigen::Vector3d w = flatnessMap(t.state(rate->time_s), kCf21).omega_B;
  EXPECT_NEAR(std::hypot(w.x(), w.y()), rate->attained, 1e-9);
}

TEST(Feasibility, MotorLimitBelowHoverThrustIsViolated) {
  Segment s;
  s.duration_s = 1.0;
  s[Axis::kZ] = Polynomial::constant(1.0);
  Limits limits;
  limits.motor_thrust_fraction = 0.5;  // 0.06 N per motor, hover needs 0.071 N
  FeasibilityReport r = checkFeasibility(Trajectory({s}), kCf21, limits, std::nullopt);
  EXPECT_EQ(r.find("motor_thrust_max")->verdict, Verdict::kViolated);
}

TEST(Feasibility, FreeFallIsAViolationNotADivisionByZero) {
  Segment s;
  s.duration_s = 0.5;
  s[Axis::kZ] = Polynomial::fromCoefficients({2.0, 0.0, -kGravity_mps2 / 2});  // ballistic drop
  FeasibilityReport r = checkFeasibility(Trajectory({s}), kCf21, Limits{}, std::nullopt);
  EXPECT_EQ(r.find("thrust_min")->verdict, Verdict::kViolated);
  EXPECT_FALSE(r.feasible());
}

TEST(Feasibility, WorkspaceExcursionIsFoundBetweenWaypoints) {
  Trajectory t({restToRestLine(2.0, 3.0)});  // x from 0 to 2
  FeasibilityReport r = checkFeasibility(t, kCf21, Limits{}, FlightVolume(Workspace{{-1, -1, 0}, {1.5, 1, 2}}));
  const LimitCheck* w = r.find("workspace");
  EXPECT_EQ(w->verdict, Verdict::kViolated);
  EXPECT_NEAR(w->attained, 0.5, 1e-6);
}

TEST(Feasibility, WorkspaceAllowsTheFirmwareRoundingOfAMillimetre) {
  Segment s;
  s.duration_s = 1.0;
  s[Axis::kZ] = Polynomial::constant(-0.0005);  // half a millimetre below the floor
  const FlightVolume box(Workspace{{-1, -1, 0}, {1, 1, 2}});
  EXPECT_EQ(checkFeasibility(Trajectory({s}), kCf21, Limits{}, box).find("workspace")->verdict, Verdict::kSatisfied);
  s[Axis::kZ] = Polynomial::constant(-0.002);
  EXPECT_EQ(checkFeasibility(Trajectory({s}), kCf21, Limits{}, box).find("workspace")->verdict, Verdict::kViolated);
}

TEST(Feasibility, JumpsAtJoinsAreContinuityViolations) {
  Segment a = restToRestLine(1.0, 2.0), b = restToRestLine(1.0, 2.0);
  b[Axis::kX].c[0] += 1.0;  // starts where a ends
  b[Axis::kX].c[1] += 0.1;  // but with a velocity jump
  FeasibilityReport r = checkFeasibility(Trajectory({a, b}), kCf21, Limits{}, std::nullopt);
  const LimitCheck* c = r.find("continuity");
  EXPECT_EQ(c->verdict, Verdict::kViolated);
  EXPECT_NEAR(c->peak, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(c->time_s, 2.0);
}

TEST(Feasibility, TimescaleStretchingTurnsAViolationIntoASatisfiedCheck) {
  Trajectory t({restToRestLine(2.0, 1.0)});  // peak 4.375 m/s
  Limits limits;
  limits.velocity_mps = 2.5;
  limits.acceleration_mps2 = 100;
  EXPECT_EQ(checkFeasibility(t, kCf21, limits, std::nullopt).find("velocity")->verdict, Verdict::kViolated);
  EXPECT_EQ(checkFeasibility(t.stretched(2.0), kCf21, limits, std::nullopt).find("velocity")->verdict, Verdict::kSatisfied);
}

// Random min-snap-like segments: the certified peak is never below a dense sample, every
// witness really violates, and a satisfied verdict survives 1e5-point sampling.
Segment randomSegment(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Segment s;
  s.duration_s = 0.5 + 2.0 * (u(rng) + 1);
  for (int a = 0; a < 4; ++a) {
    for (int k = 0; k < 8; ++k) {
      s.axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)] = u(rng) * std::pow(0.8 / s.duration_s, k) * (a == 3 ? 0.5 : 1.0);
    }
  }
  s[Axis::kZ].c[0] += 1.0;
  return s;
}

struct Quantity {
  const char* name;
  double (*value)(const FlatState&, const Vehicle&);
};

const Quantity kQuantities[] = {
    {"velocity", [](const FlatState& s, const Vehicle&) { return s.velocity_W.norm(); }},
    {"acceleration", [](const FlatState& s, const Vehicle&) { return s.acceleration_W.norm(); }},
    {"tilt", [](const FlatState& s, const Vehicle& v) { return flatnessMap(s, v).tilt_rad; }},
    {"roll_pitch_rate", [](const FlatState& s, const Vehicle& v) { auto w = flatnessMap(s, v).omega_B; return std::hypot(w.x(), w.y()); }},
    {"yaw_rate", [](const FlatState& s, const Vehicle& v) { return std::abs(flatnessMap(s, v).omega_B.z()); }},
    {"motor_thrust_max", [](const FlatState& s, const Vehicle& v) { return flatnessMap(s, v).motor_thrust_N.maxCoeff(); }},
};

TEST(FeasibilityProperty, CertifiedPeaksBoundDenseSamplesAndWitnessesAreReal) {
  std::mt19937 rng(12345);
  Limits limits;
  limits.velocity_mps = 0.8;
  limits.acceleration_mps2 = 1.5;
  limits.tilt_rad = 0.15;
  limits.roll_pitch_rate_radps = 0.8;
  limits.yaw_rate_radps = 0.5;
  int violated = 0, satisfied = 0, indeterminate = 0;
  for (int trial = 0; trial < 25; ++trial) {
    Trajectory t({randomSegment(rng)});
    FeasibilityReport r = checkFeasibility(t, kCf21, limits, std::nullopt);
    for (const Quantity& q : kQuantities) {
      const LimitCheck* c = r.find(q.name);
      ASSERT_NE(c, nullptr) << q.name;
      const int n = (c->verdict == Verdict::kSatisfied) ? 100000 : 2000;
      const double sampled = sampledMax(t, n, [&](const FlatState& s) { return q.value(s, kCf21); });
      EXPECT_GE(c->peak, sampled - 1e-9 * (1 + sampled)) << q.name << " trial " << trial;
      if (c->verdict == Verdict::kViolated) {
        ++violated;
        EXPECT_GT(q.value(t.state(c->time_s), kCf21), c->limit) << q.name << " trial " << trial;
      } else if (c->verdict == Verdict::kSatisfied) {
        ++satisfied;
        EXPECT_LE(sampled, c->limit * (1 + 1e-9)) << q.name << " trial " << trial;
      } else {
        ++indeterminate;
      }
    }
  }
  // The limits were chosen so that both verdicts occur often.
  EXPECT_GT(violated, 10);
  EXPECT_GT(satisfied, 10);
  EXPECT_LT(indeterminate, 5);
}

}  // namespace
}  // namespace cfplan

namespace cfplan {
namespace {

// A banking turn with a slow yaw: both conventions give the same tilt and roll/pitch rate,
// but different body yaw rates (and, through the angular accelerations, motor thrusts).
Trajectory bankingTurnWithYaw() {
  Segment s;
  s.duration_s = 2.0;
  s[Axis::kX].c = {0, 1.2, 0, -0.45, 0.1, 0, 0, 0};
  s[Axis::kY].c = {0, 0, 1.4, -0.3, -0.12, 0.02, 0, 0};
  s[Axis::kZ].c = {1, 0, 0.2, -0.05, 0, 0, 0, 0};
  s[Axis::kYaw].c = {0.4, 0.6, -0.2, 0, 0, 0, 0, 0};
  return Trajectory({s});
}

TEST(Feasibility, YawRateLimitBetweenTheConventionsPeaksGetsOppositeVerdicts) {
  const Trajectory t = bankingTurnWithYaw();
  Limits loose;
  loose.yaw_rate_radps = 100.0;
  loose.tilt_rad = 1.5;
  loose.acceleration_mps2 = 100.0;
  loose.velocity_mps = 100.0;
  loose.roll_pitch_rate_radps = 100.0;
  Vehicle firmware = kCf21, seed = kCf21;
  seed.heading = HeadingConvention::kSeed;
  const double peak_firmware = checkFeasibility(t, firmware, loose, std::nullopt).find("yaw_rate")->peak;
  const double peak_seed = checkFeasibility(t, seed, loose, std::nullopt).find("yaw_rate")->peak;
  // The certified peaks are the sampled maxima of each convention's exact body yaw rate.
  auto sampled = [&](const Vehicle& v) {
    return sampledMax(t, 20000, [&](const FlatState& st) { return std::abs(flatnessMap(st, v).omega_B.z()); });
  };
  EXPECT_NEAR(peak_firmware, sampled(firmware), 1e-4 * 100.0);
  EXPECT_NEAR(peak_seed, sampled(seed), 1e-4 * 100.0);
  ASSERT_GT(std::abs(peak_firmware - peak_seed), 0.05 * std::max(peak_firmware, peak_seed));

  Limits between = loose;
  between.yaw_rate_radps = 0.5 * (peak_firmware + peak_seed);
  const Verdict v_firmware = checkFeasibility(t, firmware, between, std::nullopt).find("yaw_rate")->verdict;
  const Verdict v_seed = checkFeasibility(t, seed, between, std::nullopt).find("yaw_rate")->verdict;
  EXPECT_EQ(v_firmware, peak_firmware > peak_seed ? Verdict::kViolated : Verdict::kSatisfied);
  EXPECT_EQ(v_seed, peak_seed > peak_firmware ? Verdict::kViolated : Verdict::kSatisfied);
}

}  // namespace
}  // namespace cfplan

namespace cfplan {
namespace {

// Every quantity the checker bounds, as it maximises it (lower limits negated).
struct Maximised {
  const char* name;
  double (*value)(const FlatState&, const Vehicle&);
};

const Maximised kMaximised[] = {
    {"velocity", [](const FlatState& s, const Vehicle&) { return s.velocity_W.norm(); }},
    {"acceleration", [](const FlatState& s, const Vehicle&) { return s.acceleration_W.norm(); }},
    {"thrust_min", [](const FlatState& s, const Vehicle&) { return -(s.acceleration_W + Eigen::Vector3d(0, 0, kGravity_mps2)).norm(); }},
    {"tilt", [](const FlatState& s, const Vehicle& v) { return flatnessMap(s, v).tilt_rad; }},
    {"roll_pitch_rate", [](const FlatState& s, const Vehicle& v) { auto w = flatnessMap(s, v).omega_B; return std::hypot(w.x(), w.y()); }},
    {"yaw_rate", [](const FlatState& s, const Vehicle& v) { return std::abs(flatnessMap(s, v).omega_B.z()); }},
    {"motor_thrust_max", [](const FlatState& s, const Vehicle& v) { return flatnessMap(s, v).motor_thrust_N.maxCoeff(); }},
    {"motor_thrust_min", [](const FlatState& s, const Vehicle& v) { return -flatnessMap(s, v).motor_thrust_N.minCoeff(); }},
};

// The largest value of f on each segment: the best of a dense grid, then a ternary search
// between its neighbours (the grid alone would miss the peak by its curvature x step^2).
double denseMaximum(const Trajectory& t, auto&& f) {
  constexpr int kSamples = 4000;
  double best = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Segment& seg = t.segment(i);
    const double dt = seg.duration_s / kSamples;
    int at = 0;
    double top = -1e300;
    for (int k = 0; k <= kSamples; ++k) {
      const double v = f(seg.state(dt * k));
      if (v > top) {
        top = v;
        at = k;
      }
    }
    double lo = std::max(0.0, dt * (at - 1)), hi = std::min(seg.duration_s, dt * (at + 1));
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (f(seg.state(m1)) < f(seg.state(m2))) lo = m1;
      else hi = m2;
    }
    best = std::max({best, top, f(seg.state(0.5 * (lo + hi)))});
  }
  return best;
}

// Refined peaks (the default) of multi-segment random trajectories: never below the true
// maximum (certified), above it by at most the peak tolerance (1e-4 of the limit), and the
// value attained is one the curve reaches, within that tolerance of the peak.
TEST(FeasibilityProperty, RefinedPeaksAreWithinTheToleranceOfTheDenseMaximum) {
  std::mt19937 rng(2024);
  const FeasibilityOptions options;
  for (bool tight : {false, true}) {
    Limits limits;  // check's defaults, or ones that most segments break
    if (tight) {
      limits.velocity_mps = 0.8;
      limits.acceleration_mps2 = 1.5;
      limits.tilt_rad = 0.15;
      limits.roll_pitch_rate_radps = 0.8;
      limits.yaw_rate_radps = 0.5;
      limits.motor_thrust_fraction = 0.8;
    }
    for (int trial = 0; trial < 8; ++trial) {
      std::vector<Segment> pieces;
      for (int k = 0; k < 4; ++k) pieces.push_back(randomSegment(rng));
      const Trajectory t(pieces);
      const FeasibilityReport r = checkFeasibility(t, kCf21, limits, std::nullopt, options);
      for (const Maximised& q : kMaximised) {
        const LimitCheck* c = r.find(q.name);
        ASSERT_NE(c, nullptr) << q.name;
        if (c->verdict == Verdict::kIndeterminate) continue;
        const double sign = c->lowerBound() ? -1.0 : 1.0;
        const double peak = sign * c->peak, attained = sign * c->attained;
        const double scale = std::max(std::abs(c->limit), 1e-6);
        const double tolerance = options.peak_tolerance * scale;
        const double truth = denseMaximum(t, [&](const FlatState& s) { return q.value(s, kCf21); });
        const std::string where = std::string(q.name) + (tight ? " tight" : " default") + " trial " + std::to_string(trial);
        EXPECT_GE(peak, truth - 1e-9 * scale) << where;                 // certified
        EXPECT_LE(peak - truth, tolerance * (1 + 1e-3)) << where;       // refined
        EXPECT_LE(attained, truth + 1e-9 * scale) << where;             // reached on the curve
        EXPECT_GE(attained, peak - tolerance * (1 + 1e-3)) << where;
        // (On its own segment: these random pieces do not join continuously.)
        const FlatState at = t.segment(c->segment).state(c->time_s - t.startTime(c->segment));
        EXPECT_NEAR(q.value(at, kCf21), attained, 1e-9 * scale) << where;
      }
    }
  }
}

}  // namespace
}  // namespace cfplan
