#include "export/json_trajectory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

std::string messageOf(const std::string& text) {
  try {
    readJsonTrajectory(text, "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

std::string onePiece(const std::string& piece) {
  return R"({"format":"cfplan-trajectory","version":1,"pieces":[)" + piece + "]}";
}

TEST(JsonTrajectory, WritesTheInterfaceLayout) {
  TrajectoryMetadata m;
  m.mission_name = "figure-eight";
  const auto doc = nlohmann::json::parse(writeJsonTrajectory(test::poly4dExample(), m));
  EXPECT_EQ(doc["format"], "cfplan-trajectory");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["cfplan_version"], CFPLAN_VERSION);
  EXPECT_EQ(doc["mission"], "figure-eight");
  ASSERT_EQ(doc["pieces"].size(), 1u);
  EXPECT_EQ(doc["pieces"][0]["duration"], 2.0);
  EXPECT_EQ(doc["pieces"][0]["y"], nlohmann::json({0.0, 0.0, 1.0, -0.1, 0.0, 0.0, 0.0, 0.0}));
}

TEST(JsonTrajectory, RoundTripKeepsEveryDoubleAndTheMetadata) {
  std::mt19937_64 rng(4);
  const Trajectory t = test::randomSmoothTrajectory(rng, 9);
  TrajectoryMetadata m;
  m.mission_name = "two-tables";
  m.vehicle_preset = "cf21";
  Limits limits;
  limits.velocity_mps = 0.75;
  m.limits = limits;
  m.seed = 18446744073709551615ull;
  const JsonTrajectory back = readJsonTrajectory(writeJsonTrajectory(t, m), "mem");
  ASSERT_EQ(back.trajectory.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(back.trajectory.segment(i), t.segment(i));
  EXPECT_EQ(back.metadata.mission_name, "two-tables");
  EXPECT_EQ(back.metadata.vehicle_preset, "cf21");
  ASSERT_TRUE(back.metadata.limits.has_value());
  EXPECT_EQ(back.metadata.limits->velocity_mps, 0.75);
  EXPECT_EQ(back.metadata.limits->tilt_rad, Limits{}.tilt_rad);
  EXPECT_EQ(back.metadata.seed, 18446744073709551615ull);
  EXPECT_EQ(back.metadata.cfplan_version, CFPLAN_VERSION);
}

TEST(JsonTrajectory, VehicleParametersKeepTheOverridesAndTheHeading) {
  std::mt19937_64 rng(5);
  const Trajectory t = test::randomSmoothTrajectory(rng, 2);
  TrajectoryMetadata m;
  m.vehicle_preset = "cf21";
  Vehicle v = *Vehicle::fromPreset("cf21");
  v.mass_kg = 0.0345;  // a mocap deck
  v.inertia_kgm2 = {1.7e-5, 1.8e-5, 3e-5};
  v.heading = HeadingConvention::kSeed;
  m.vehicle = v;
  const JsonTrajectory back = readJsonTrajectory(writeJsonTrajectory(t, m), "mem");
  ASSERT_TRUE(back.metadata.vehicle);
  EXPECT_EQ(back.metadata.vehicle->mass_kg, 0.0345);
  EXPECT_EQ(back.metadata.vehicle->inertia_kgm2, v.inertia_kgm2);
  EXPECT_EQ(back.metadata.vehicle->heading, HeadingConvention::kSeed);
  EXPECT_EQ(back.metadata.vehicle->motor_thrust_max_N, v.motor_thrust_max_N);
  const std::string bad = messageOf(R"({"format":"cfplan-trajectory","version":1,"vehicle_parameters":{"heading":"zyx"},)"
                                    R"("pieces":[{"duration":1,"x":[0],"y":[0],"z":[1],"yaw":[0]}]})");
  EXPECT_NE(bad.find("vehicle_parameters.heading"), std::string::npos) << bad;
}

TEST(JsonTrajectory, MetadataIsOptionalAndShortAxesArePaddedWithZeros) {
  const JsonTrajectory j = readJsonTrajectory(onePiece(R"({"duration":1,"x":[1,2],"y":[0],"z":[1],"yaw":[0]})"), "t.json");
  EXPECT_FALSE(j.metadata.mission_name.has_value());
  EXPECT_FALSE(j.metadata.cfplan_version.has_value());
  EXPECT_EQ(j.trajectory.segment(0)[Axis::kX], Polynomial::fromCoefficients({1.0, 2.0}));
}

TEST(JsonTrajectory, RefusesDegreeAboveSeven) {
  const std::string m = messageOf(onePiece(R"({"duration":1,"x":[0,0,0,0,0,0,0,0,1],"y":[0],"z":[0],"yaw":[0]})"));
  EXPECT_NE(m.find("t.json: pieces[0].x: 9 coefficients is degree 8"), std::string::npos) << m;
}

TEST(JsonTrajectory, RefusesSyntaxErrorsWithTheByteOffset) {
  const std::string m = messageOf(R"({"format": "cfplan-trajectory", "version": 1, "pieces": [NaN]})");
  EXPECT_NE(m.find("t.json: byte offset"), std::string::npos) << m;
}

TEST(JsonTrajectory, RefusesAnOverflowingNumberAsNotFinite) {
  const std::string m = messageOf(onePiece(R"({"duration":1,"x":[1e999],"y":[0],"z":[0],"yaw":[0]})"));
  EXPECT_NE(m.find("t.json"), std::string::npos) << m;
  EXPECT_EQ(m.find("no InputError"), std::string::npos) << m;
}

TEST(JsonTrajectory, RefusesNonPositiveDurationsNamingThePiece) {
  const std::string m = messageOf(R"({"format":"cfplan-trajectory","version":1,"pieces":[
      {"duration":1,"x":[0],"y":[0],"z":[0],"yaw":[0]},{"duration":0,"x":[0],"y":[0],"z":[0],"yaw":[0]}]})");
  EXPECT_NE(m.find("pieces[1].duration"), std::string::npos) << m;
}

TEST(JsonTrajectory, RefusesWrongFormatVersionAndMissingFields) {
  EXPECT_NE(messageOf(R"({"format":"other","version":1,"pieces":[]})").find("format"), std::string::npos);
  EXPECT_NE(messageOf(R"({"format":"cfplan-trajectory","version":2,"pieces":[]})").find("version"), std::string::npos);
  EXPECT_NE(messageOf(R"({"format":"cfplan-trajectory","version":1,"pieces":[]})").find("empty"), std::string::npos);
  EXPECT_NE(messageOf(onePiece(R"({"duration":1,"x":[0],"y":[0],"z":[0]})")).find("missing \"yaw\""), std::string::npos);
  EXPECT_NE(messageOf(onePiece(R"({"duration":1,"x":["a"],"y":[0],"z":[0],"yaw":[0]})")).find("pieces[0].x[0]"),
            std::string::npos);
  EXPECT_NE(messageOf("[1,2]").find("expected a JSON object"), std::string::npos);
}

}  // namespace
}  // namespace cfplan::firmware
