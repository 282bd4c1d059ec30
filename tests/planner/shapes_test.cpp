// planner/shapes: each shape against its exact curve, with dense samples, within the
// certified bound; the orbit's yaw faces the centre; the line's speed is constant.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "planner/shapes.hpp"

namespace cfplan::planner {
namespace {

// The largest distance and yaw difference to the exact curve, 20 000 samples a second.
std::pair<double, double> distanceToExact(const Shape& shape, const Trajectory& t) {
  double worst = 0.0, worst_yaw = 0.0;
  const double d = shapeDuration_s(shape);
  EXPECT_NEAR(t.duration_s(), d, 1e-9 * d);
  const int n = static_cast<int>(d * 20000);
  for (int i = 0; i <= n; ++i) {
    const double ts = d * i / n;
    const FlatState exact = shapeState(shape, ts), fitted = t.state(ts);
    worst = std::max(worst, (exact.position_W - fitted.position_W).norm());
    worst_yaw = std::max(worst_yaw, std::abs(exact.yaw_rad - fitted.yaw_rad));
  }
  return {worst, worst_yaw};
}

TEST(Shapes, OrbitIsWithinItsCertifiedBoundAndFacesTheCentre) {
  OrbitShape o;
  o.center_W = {1, 2, 1};
  o.radius_m = 0.8;
  o.turns = 2;
  o.speed_mps = 0.5;
  o.start_angle_rad = 0.3;
  const ShapeFit f = fitShape(o);
  EXPECT_LE(f.deviation_bound_m, 1e-3);
  EXPECT_LE(f.yaw_deviation_bound_rad, 1e-3);
  EXPECT_GT(f.remainder_bound_m, 0.0);
  const auto [d, yaw] = distanceToExact(o, f.fit.trajectory);
  EXPECT_LE(d, f.deviation_bound_m);
  EXPECT_LE(yaw, f.yaw_deviation_bound_rad);
  for (int i = 0; i <= 100; ++i) {
    const FlatState s = f.fit.trajectory.state(f.fit.trajectory.duration_s() * i / 100);
    const Eigen::Vector3d to_centre = o.center_W - s.position_W;
    const double bearing = std::atan2(to_centre.y(), to_centre.x());
    EXPECT_NEAR(std::remainder(s.yaw_rad - bearing, 2 * std::numbers::pi), 0.0, 2e-3) << i;  // yaw bound + 1 mm at 0.8 m
    EXPECT_NEAR(s.position_W.z(), 1.0, 1e-3);
  }
  // Two turns of 5 m at 0.5 m/s: about 20 s, in far fewer pieces than samples.
  EXPECT_LT(f.fit.trajectory.size(), 40u);
}

TEST(Shapes, ClockwiseTangentOrbit) {
  OrbitShape o;
  o.radius_m = 1.5;
  o.turns = -1;
  o.speed_mps = 1.0;
  o.yaw = OrbitYaw::kTangent;
  const ShapeFit f = fitShape(o, {.tolerance_m = 1e-4, .yaw_tolerance_rad = 1e-4});
  EXPECT_LE(f.deviation_bound_m, 1e-4);
  const auto [d, yaw] = distanceToExact(o, f.fit.trajectory);
  EXPECT_LE(d, f.deviation_bound_m);
  EXPECT_LE(yaw, f.yaw_deviation_bound_rad);
  const FlatState s = f.fit.trajectory.state(1.0);
  EXPECT_NEAR(std::remainder(s.yaw_rad - std::atan2(s.velocity_W.y(), s.velocity_W.x()), 2 * std::numbers::pi), 0.0, 1e-3);
  EXPECT_LT(s.position_W.y(), 0.0);  // clockwise from +x: y goes negative first
}

TEST(Shapes, LineSpeedIsConstant) {
  LineShape l;
  l.from_W = {0, 0, 1};
  l.to_W = {3, 4, 1};
  l.speed_mps = 0.5;
  const ShapeFit f = fitShape(l);
  ASSERT_EQ(f.fit.trajectory.size(), 1u);
  EXPECT_NEAR(f.fit.trajectory.duration_s(), 10.0, 1e-12);
  for (int i = 0; i <= 50; ++i) EXPECT_NEAR(f.fit.trajectory.state(0.2 * i).velocity_W.norm(), 0.5, 1e-9) << i;
  EXPECT_LE(distanceToExact(l, f.fit.trajectory).first, 1e-9);
}

TEST(Shapes, Figure8IsWithinItsCertifiedBound) {
  Figure8Shape e;
  e.center_W = {0, 0, 1};
  e.size_m = 2.0;
  e.period_s = 8.0;
  e.turns = 2;
  const ShapeFit f = fitShape(e);
  EXPECT_LE(f.deviation_bound_m, 1e-3);
  const auto [d, yaw] = distanceToExact(e, f.fit.trajectory);
  EXPECT_LE(d, f.deviation_bound_m);
  EXPECT_EQ(yaw, 0.0);
  EXPECT_NEAR(f.fit.trajectory.state(2.0).position_W.x(), 1.0, 1e-3);  // a quarter period: the +x tip
}

TEST(Shapes, InvalidShapesAreRefused) {
  OrbitShape o;
  o.radius_m = 0.0;
  EXPECT_THROW(fitShape(o), InputError);
  o.radius_m = 1.0;
  o.speed_mps = -1.0;
  EXPECT_THROW(fitShape(o), InputError);
  LineShape l;  // from == to
  EXPECT_THROW(fitShape(l), InputError);
  Figure8Shape e;
  e.period_s = 0.0;
  EXPECT_THROW(fitShape(e), InputError);
}

}  // namespace
}  // namespace cfplan::planner
