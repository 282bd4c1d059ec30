#include "core/vehicle.hpp"

#include <gtest/gtest.h>

namespace cfplan {
namespace {

TEST(Vehicle, EveryPresetIsValidAndCanHover) {
  for (const auto& name : Vehicle::presetNames()) {
    auto v = Vehicle::fromPreset(name);
    ASSERT_TRUE(v) << name;
    EXPECT_EQ(v->preset, name);
    EXPECT_TRUE(v->problems().empty()) << name;
    EXPECT_LT(v->hoverMotorThrust_N(), v->motor_thrust_max_N) << name;
    EXPECT_GT(v->hoverMotorThrust_N(), v->motor_thrust_min_N) << name;
  }
}

TEST(Vehicle, Cf21HoversAtAboutFiftyNinePercentOfItsMotorCap) {
  // vehicle-and-seed notes 2.3: hover thrust per motor 0.071 N, 59 % of the 0.12 N cap.
  auto v = *Vehicle::fromPreset("cf21");
  EXPECT_NEAR(v.hoverMotorThrust_N(), 0.0711, 1e-3);
  EXPECT_NEAR(v.hoverMotorThrust_N() / v.motor_thrust_max_N, 0.59, 0.01);
}

TEST(Vehicle, UnknownPresetIsNothing) { EXPECT_FALSE(Vehicle::fromPreset("cf3")); }

TEST(Vehicle, ReportsBrokenParameters) {
  auto v = *Vehicle::fromPreset("cf20");
  v.mass_kg = -1;
  v.motor_thrust_min_N = 0.5;
  EXPECT_EQ(v.problems().size(), 2u);
}

}  // namespace
}  // namespace cfplan
