#include "core/trajectory.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace cfplan {
namespace {

Segment line(double x0, double vx, double duration) {
  Segment s;
  s.duration_s = duration;
  s[Axis::kX] = Polynomial::fromCoefficients({x0, vx});
  s[Axis::kZ] = Polynomial::constant(1.0);
  return s;
}

TEST(Trajectory, LooksUpSegmentsWithTheEarlierOneWinningAtAJoin) {
  Trajectory t({line(0, 1, 1.0), line(1, 1, 2.0), line(3, -1, 0.5)});
  EXPECT_DOUBLE_EQ(t.duration_s(), 3.5);
  EXPECT_EQ(t.segmentIndexAt(0.0), 0u);
  EXPECT_EQ(t.segmentIndexAt(1.0), 0u);
  EXPECT_EQ(t.segmentIndexAt(1.0000001), 1u);
  EXPECT_EQ(t.segmentIndexAt(3.0), 1u);
  EXPECT_EQ(t.segmentIndexAt(3.2), 2u);
  EXPECT_EQ(t.segmentIndexAt(99.0), 2u);
}

TEST(Trajectory, StraightLineStateHasConstantVelocity) {
  Trajectory t({line(0, 1, 1.0), line(1, 1, 2.0)});
  FlatState s = t.state(2.5);
  EXPECT_DOUBLE_EQ(s.position_W.x(), 2.5);
  EXPECT_DOUBLE_EQ(s.velocity_W.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.acceleration_W.norm(), 0.0);
  EXPECT_DOUBLE_EQ(s.position_W.z(), 1.0);
}

TEST(Trajectory, HoldsTheEndPointWithZeroDerivativesPastTheEnd) {
  Trajectory t({line(0, 1, 1.0)});
  FlatState s = t.state(5.0);
  EXPECT_DOUBLE_EQ(s.position_W.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.velocity_W.x(), 0.0);
}

TEST(Trajectory, ReportsJumpsAtJoinsPerDerivative) {
  Trajectory t({line(0, 1, 1.0), line(1.5, 2, 1.0)});
  auto joins = t.continuity();
  ASSERT_EQ(joins.size(), 1u);
  EXPECT_DOUBLE_EQ(joins[0].jump[0], 0.5);
  EXPECT_DOUBLE_EQ(joins[0].jump[1], 1.0);
  EXPECT_DOUBLE_EQ(joins[0].jump[2], 0.0);
  EXPECT_DOUBLE_EQ(t.maxContinuityError(0), 0.5);
}

TEST(Trajectory, RejectsNonPositiveDurationsAndNonFiniteCoefficients) {
  EXPECT_THROW(Trajectory({line(0, 1, 0.0)}), InputError);
  EXPECT_THROW(Trajectory({line(0, 1, -1.0)}), InputError);
  Segment bad = line(0, 1, 1.0);
  bad[Axis::kY].c[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Trajectory({bad}), InputError);
}

TEST(Trajectory, StretchingDoublesDurationAndHalvesVelocity) {
  Trajectory t({line(0, 1, 1.0)});
  Trajectory s = t.stretched(2.0);
  EXPECT_DOUBLE_EQ(s.duration_s(), 2.0);
  EXPECT_DOUBLE_EQ(s.state(1.0).velocity_W.x(), 0.5);
  EXPECT_DOUBLE_EQ(s.state(1.0).position_W.x(), 0.5);
}

}  // namespace
}  // namespace cfplan
