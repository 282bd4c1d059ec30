// planner/legs and fitLeg: every leg kind against its exact curve within the certified bound,
// at rest at both ends; the orbit's yaw faces the centre; a line's speed is constant between
// its ramps; legs ordered with waypoints by priority, reversed where that is shorter; the
// flight holds each leg's pieces where the plan says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "planner/legs.hpp"
#include "planner/pipeline.hpp"
#include "planner/shapes.hpp"

namespace cfplan::planner {
namespace {

constexpr double kPi = std::numbers::pi;

// The largest distance and yaw difference to the exact leg, 20 000 samples a second.
std::pair<double, double> distanceToExactLeg(const Shape& shape, const LegTiming& timing, const Trajectory& t) {
  double worst = 0.0, worst_yaw = 0.0;
  const double d = legDuration_s(shape, timing);
  EXPECT_NEAR(t.duration_s(), d, 1e-9 * d);
  const int n = static_cast<int>(d * 20000);
  for (int i = 0; i <= n; ++i) {
    const double ts = d * i / n;
    const FlatState exact = legState(shape, timing, ts), fitted = t.state(ts);
    worst = std::max(worst, (exact.position_W - fitted.position_W).norm());
    worst_yaw = std::max(worst_yaw, std::abs(exact.yaw_rad - fitted.yaw_rad));
  }
  return {worst, worst_yaw};
}

void expectAtRest(const Trajectory& t, double at) {
  const FlatState s = t.state(at);
  EXPECT_LT(s.velocity_W.norm(), 1e-9) << "t = " << at;
  EXPECT_LT(s.acceleration_W.norm(), 1e-8) << "t = " << at;
  EXPECT_LT(s.jerk_W.norm(), 1e-7) << "t = " << at;
  EXPECT_LT(std::abs(s.yaw_rate_radps), 1e-9) << "t = " << at;
}

std::vector<Shape> everyKind() {
  LineShape line{{0, 0, 1}, {3, 1, 1.5}, 0.6, 0.4};
  OrbitShape orbit{{1, 2, 1}, 0.8, 2, 0.5, 0.3, OrbitYaw::kFacingCenter, 0};
  Figure8Shape eight{{0, 0, 1}, 1.5, 6, 1, 0};
  SinusoidShape wave{{0, 0, 1}, {4, 0, 1}, 0.3, 1.0, 0.5, {0, 0, 1}, 0};
  BezierShape bezier{{{0, 0, 1}, {1, 2, 1}, {2, -1, 1.5}, {3, 0, 1}, {3.5, 1, 1.2}}, 6.0, 1.0};
  return {line, orbit, eight, wave, bezier};
}

TEST(Legs, EveryKindStaysWithinItsCertifiedBoundAndStartsAndEndsAtRest) {
  for (const Shape& shape : everyKind()) {
    for (bool reversed : {false, true}) {
      SCOPED_TRACE(std::string(legKindName(shape)) + (reversed ? " reversed" : ""));
      const LegTiming timing{0.8, reversed};
      const ShapeFit f = fitLeg(shape, timing);
      EXPECT_LE(f.deviation_bound_m, 1e-3);
      EXPECT_LE(f.yaw_deviation_bound_rad, 1e-3);
      const auto [d, yaw] = distanceToExactLeg(shape, timing, f.fit.trajectory);
      EXPECT_LE(d, f.deviation_bound_m);
      EXPECT_LE(yaw, f.yaw_deviation_bound_rad);
      expectAtRest(f.fit.trajectory, 0.0);
      expectAtRest(f.fit.trajectory, f.fit.trajectory.duration_s());
      // The exact leg is C3 too and at rest at its ends (what the fit keeps).
      const FlatState end = legState(shape, timing, legDuration_s(shape, timing));
      EXPECT_LT(end.velocity_W.norm() + end.acceleration_W.norm() + end.jerk_W.norm(), 1e-9);
      EXPECT_LT(f.fit.trajectory.maxContinuityError(3), 1e-6);
    }
  }
}

TEST(Legs, TheWarpIsTheChainRuleOfTheShape) {
  // Derivatives 1..3 of legState against central differences of the order below.
  for (const Shape& shape : everyKind()) {
    SCOPED_TRACE(legKindName(shape));
    const LegTiming timing{0.7, false};
    const double d = legDuration_s(shape, timing), h = 1e-5;
    for (double t : {0.1 * timing.ramp_s, 0.5 * timing.ramp_s, 0.5 * d, d - 0.3 * timing.ramp_s}) {
      const FlatState a = legState(shape, timing, t - h), b = legState(shape, timing, t + h), c = legState(shape, timing, t);
      EXPECT_LT(((b.position_W - a.position_W) / (2 * h) - c.velocity_W).norm(), 1e-5) << t;
      EXPECT_LT(((b.velocity_W - a.velocity_W) / (2 * h) - c.acceleration_W).norm(), 1e-4) << t;
      EXPECT_LT(((b.acceleration_W - a.acceleration_W) / (2 * h) - c.jerk_W).norm(), 1e-3) << t;
      EXPECT_NEAR((b.yaw_rad - a.yaw_rad) / (2 * h), c.yaw_rate_radps, 1e-5) << t;
    }
  }
}

TEST(Legs, AnOrbitFacesItsCentreThroughoutRampsIncluded) {
  const OrbitShape o{{1, 2, 1}, 0.8, 2, 0.5, 0.3, OrbitYaw::kFacingCenter, 0};
  const ShapeFit f = fitLeg(o, {1.0, false});
  const Trajectory& t = f.fit.trajectory;
  for (int i = 0; i <= 200; ++i) {
    const FlatState s = t.state(t.duration_s() * i / 200);
    const Eigen::Vector3d to_centre = o.center_W - s.position_W;
    EXPECT_NEAR(std::remainder(s.yaw_rad - std::atan2(to_centre.y(), to_centre.x()), 2 * kPi), 0.0, 2.5e-3) << i;
    EXPECT_NEAR(to_centre.head<2>().norm(), 0.8, 1e-3) << i;
    EXPECT_NEAR(s.position_W.z(), 1.0, 1e-3) << i;
  }
}

TEST(Legs, ALineIsFlownAtItsSpeedBetweenTheRampsAndReversedEndsAtItsStart) {
  const LineShape l{{0, 0, 1}, {4, 0, 1}, 0.5, 0.0};
  const LegTiming timing{1.0, false};
  const ShapeFit f = fitLeg(l, timing);
  const Trajectory& t = f.fit.trajectory;
  EXPECT_NEAR(t.duration_s(), 4 / 0.5 + 1.0, 1e-9);
  for (double s = timing.ramp_s; s <= t.duration_s() - timing.ramp_s; s += 0.05) {
    EXPECT_NEAR(t.state(s).velocity_W.norm(), 0.5, 5e-3) << s;  // 1 %: the slope error of a 1 mm fit
    EXPECT_NEAR(legState(l, timing, s).velocity_W.norm(), 0.5, 1e-12) << s;
  }
  const ShapeFit r = fitLeg(l, {1.0, true});
  EXPECT_LT((r.fit.trajectory.state(0).position_W - l.to_W).norm(), 1e-9);
  EXPECT_LT((r.fit.trajectory.state(r.fit.trajectory.duration_s()).position_W - l.from_W).norm(), 1e-9);
  for (double s = 0; s <= t.duration_s(); s += 0.37) {
    EXPECT_LT((legState(l, {1.0, true}, s).position_W - legState(l, timing, t.duration_s() - s).position_W).norm(), 1e-12);
  }
}

TEST(Legs, AShapeShorterThanTheRampIsOneSmoothstepAtMostAtItsSpeed) {
  const LineShape l{{0, 0, 1}, {0.2, 0, 1}, 0.5, 0.0};  // 0.4 s at speed, ramp 1 s
  const LegTiming timing{1.0, false};
  EXPECT_NEAR(legDuration_s(l, timing), 35.0 / 16.0 * 0.4, 1e-12);
  double peak = 0.0;
  for (double s = 0; s <= legDuration_s(l, timing); s += 1e-3) peak = std::max(peak, legState(l, timing, s).velocity_W.norm());
  EXPECT_NEAR(peak, 0.5, 1e-4);
  EXPECT_LT((legState(l, timing, legDuration_s(l, timing)).position_W - l.to_W).norm(), 1e-12);
}

// A 6 x 6 x 3 m room, no obstacles: two waypoints and three legs in three priority classes.
Mission legRoom() {
  Mission m;
  m.vehicle = *Vehicle::fromPreset("cf21");
  m.file = "legs.yaml";
  m.name = "legs";
  m.workspace = Workspace{{-3, -3, 0}, {3, 3, 3}};
  m.start.position_W = {0, -2, 0.3};
  Waypoint a;
  a.id = "a";
  a.position_W = {-2, -2, 1};
  a.priority = 1;
  Waypoint b = a;
  b.id = "b";
  b.position_W = {2, 2, 1.5};
  b.priority = 3;
  m.waypoints = {a, b};
  Leg orbit;
  orbit.id = "orbit";
  orbit.priority = 1;
  orbit.shape = OrbitShape{{-1, 0, 1.2}, 0.6, 1, 0.5, 0, OrbitYaw::kFacingCenter, 0};
  Leg scan;
  scan.id = "scan";
  scan.priority = 2;
  // Given from the far end: the flight comes from the orbit at x = -1, so reversed is shorter.
  scan.shape = LineShape{{2, 1, 1}, {-2, 1, 1}, 0.4, 0.0};
  Leg fixed = scan;
  fixed.id = "fixed-scan";
  fixed.priority = 2;
  fixed.direction = LegDirection::kFixed;
  fixed.shape = LineShape{{2, -1, 1}, {-2, -1, 1}, 0.4, 0.0};
  m.legs = {orbit, scan, fixed};
  m.solver.tsp.time_limit_s = 0.5;
  return m;
}

TEST(Legs, AreOrderedByPriorityWithTheWaypointsAndFlownWhereThePlanSays) {
  const Mission m = legRoom();
  const Plan plan = planMission(m, {});
  ASSERT_TRUE(plan.certificate.report.feasible());
  ASSERT_EQ(plan.ordering.order.size(), 5u);
  std::vector<int> priorities;
  for (std::size_t node : plan.ordering.order) {
    priorities.push_back(node < m.waypoints.size() ? m.waypoints[node].priority : m.legs[node - m.waypoints.size()].priority);
  }
  EXPECT_TRUE(std::is_sorted(priorities.begin(), priorities.end()));
  ASSERT_EQ(plan.legs.size(), 3u);
  EXPECT_FALSE(plan.legs[2].reversed);  // direction: fixed
  const Trajectory& flight = plan.trajectory();
  for (const PlannedLeg& leg : plan.legs) {
    SCOPED_TRACE(m.legs[leg.leg].id);
    EXPECT_LE(leg.deviation_bound_m, 1e-3);
    // The flight holds the leg's pieces from its start time, yaw up to whole turns.
    for (int i = 0; i <= 50; ++i) {
      const double t = leg.trajectory.duration_s() * i / 50;
      const FlatState in_flight = flight.state(leg.start_time_s + t), alone = leg.trajectory.state(t);
      EXPECT_LT((in_flight.position_W - alone.position_W).norm(), 1e-9) << t;
      EXPECT_NEAR(std::remainder(in_flight.yaw_rad - alone.yaw_rad, 2 * kPi), 0.0, 1e-9) << t;
    }
  }
  // The reversible leg "scan" is flown the way whose joins to its neighbours are shorter.
  const std::size_t n = m.waypoints.size();
  auto endOf = [&](std::size_t node, bool exit) -> Eigen::Vector3d {
    if (node < n) return m.waypoints[node].position_W;
    const Trajectory& t = plan.legs[node - n].trajectory;
    return t.state(exit ? t.duration_s() : 0.0).position_W;
  };
  const auto at = std::find(plan.ordering.order.begin(), plan.ordering.order.end(), n + 1);
  ASSERT_NE(at, plan.ordering.order.end());
  const Eigen::Vector3d before = at == plan.ordering.order.begin() ? m.start.position_W : endOf(*(at - 1), true);
  const Eigen::Vector3d after = at + 1 == plan.ordering.order.end() ? m.start.position_W : endOf(*(at + 1), false);
  const Eigen::Vector3d entry = endOf(n + 1, false), exit = endOf(n + 1, true);
  EXPECT_LE((before - entry).norm() + (exit - after).norm(), (before - exit).norm() + (entry - after).norm() + 1e-9);
  const LineShape& scan = std::get<LineShape>(m.legs[1].shape);
  EXPECT_LT((entry - (plan.legs[1].reversed ? scan.to_W : scan.from_W)).norm(), 1e-9);
  // Continuous to the jerk across every join, legs included.
  EXPECT_LT(flight.maxContinuityError(1), 1e-6);
  EXPECT_LT(flight.maxContinuityError(2), 1e-5);
}

TEST(Legs, ALegThatBreaksTheLimitsIsSlowedWithAWarning) {
  Mission m = legRoom();
  m.legs.resize(1);
  m.legs[0].shape = OrbitShape{{0, 0, 1.2}, 0.5, 1, 3.0, 0, OrbitYaw::kFixed, 0};  // 18 m/s^2 at 3 m/s
  std::vector<std::string> warnings;
  const std::vector<PlannedLeg> legs = fitMissionLegs(m, warnings);
  ASSERT_EQ(legs.size(), 1u);
  EXPECT_GT(legs[0].time_scale, 1.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("slower"), std::string::npos) << warnings[0];
  const FeasibilityReport r = checkFeasibility(legs[0].trajectory, m.vehicle, m.limits, m.flightVolume());
  EXPECT_TRUE(r.feasible());
}

TEST(Legs, ALegOutsideTheWorkspaceIsRefusedByName) {
  Mission m = legRoom();
  m.legs.resize(1);
  m.legs[0].shape = OrbitShape{{2.5, 0, 1.2}, 1.0, 1, 0.5, 0, OrbitYaw::kFixed, 0};
  std::vector<std::string> warnings;
  try {
    fitMissionLegs(m, warnings);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("legs[0] 'orbit'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("workspace"), std::string::npos) << e.what();
  }
}

TEST(Legs, AMissionOfLegsAloneEndingWithALegIsFlown) {
  Mission m = legRoom();
  m.waypoints.clear();
  m.legs.resize(2);
  m.finish.mode = FinishMode::kLast;
  const Plan plan = planMission(m, {});
  ASSERT_TRUE(plan.certificate.report.feasible());
  const FlatState end = plan.trajectory().state(plan.trajectory().duration_s());
  const PlannedLeg& last = plan.legs[plan.ordering.order.back()];
  EXPECT_LT((end.position_W - last.trajectory.state(last.trajectory.duration_s()).position_W).norm(), 1e-9);
}

// A leg longer than a blob region is flown in parts, at rest between them, so that the blob
// sequence can change there: every run between rests fits a region, and the parts together
// keep the exact curve within the bound.
TEST(Legs, ALegLongerThanABlobIsFlownInPartsWithRestsBetween) {
  Mission m = legRoom();
  m.waypoints.resize(1);
  m.legs = {m.legs[0]};
  m.legs[0].shape = OrbitShape{{-1, 0, 1.2}, 0.6, 3, 0.5, 0, OrbitYaw::kFacingCenter, 0};
  m.output.formats = {OutputFormat::kPoly4d};
  m.output.memory_bytes = 1024;  // 7 poly4d pieces, 3 per region
  const Plan plan = planMission(m, {});
  ASSERT_TRUE(plan.certificate.report.feasible());
  ASSERT_EQ(plan.legs.size(), 1u);
  const PlannedLeg& leg = plan.legs[0];
  EXPECT_GT(leg.parts, 1u);
  EXPECT_LE(leg.deviation_bound_m, 1e-3);
  // Runs between rests inside the leg hold at most 3 pieces.
  std::size_t run = 0, longest = 0;
  for (std::size_t i = 0; i < leg.trajectory.size(); ++i) {
    ++run;
    const FlatState end = leg.trajectory.state(leg.trajectory.startTime(i + 1));
    if (end.velocity_W.norm() + end.acceleration_W.norm() + end.jerk_W.norm() < 1e-6) {
      longest = std::max(longest, run);
      run = 0;
    }
  }
  EXPECT_LE(longest, 3u);
  // On the circle throughout.
  for (int i = 0; i <= 400; ++i) {
    const FlatState s = leg.trajectory.state(leg.trajectory.duration_s() * i / 400);
    EXPECT_NEAR((s.position_W - Eigen::Vector3d(-1, 0, 1.2)).head<2>().norm(), 0.6, 1e-3) << i;
  }
}

}  // namespace
}  // namespace cfplan::planner
