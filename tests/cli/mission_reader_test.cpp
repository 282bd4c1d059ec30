#include "cli/mission_reader.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace cfplan::cli {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(MissionReader, ReadsEveryBundledMissionWithoutErrors) {
  auto files = filesIn(fs::path(CFPLAN_SOURCE_DIR) / "missions");
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    MissionReadResult r = readMission(f.string());
    EXPECT_TRUE(r.mission.has_value()) << f << "\n" << r.diagnostics.format();
  }
}

TEST(MissionReader, ReadsTheDemoAsTheBriefDescribesIt) {
  MissionReadResult r = readMission(std::string(CFPLAN_SOURCE_DIR) + "/missions/demo.yaml");
  ASSERT_TRUE(r.mission) << r.diagnostics.format();
  const Mission& m = *r.mission;
  EXPECT_EQ(m.waypoints.size(), 20u);
  EXPECT_EQ(std::count_if(m.waypoints.begin(), m.waypoints.end(), [](const Waypoint& w) { return w.priority == 1; }), 10);
  EXPECT_EQ(m.priorityClasses(), (std::vector<int>{1, 2}));
  ASSERT_TRUE(m.workspace);
  EXPECT_DOUBLE_EQ((m.workspace->max_W - m.workspace->min_W).x(), 6.0);
  EXPECT_EQ(m.vehicle.preset, "cf21");
  EXPECT_GE(m.obstacles.size(), 3u);
  EXPECT_GT(r.mesh_triangles, 0u);
}

// Each file in tests/missions/broken starts with "# expect: key=K line=L": the reader must
// reject it with an error at that key path and line.
TEST(MissionReader, RejectsEveryBrokenMissionAtTheRightKeyAndLine) {
  auto files = filesIn(fs::path(CFPLAN_TESTS_DIR) / "missions" / "broken");
  ASSERT_GE(files.size(), 25u);
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    const auto key_at = first.find("key="), line_at = first.find(" line=");
    ASSERT_TRUE(first.rfind("# expect: ", 0) == 0 && key_at != std::string::npos && line_at != std::string::npos)
        << f << " has no expectation line";
    const std::string key = first.substr(key_at + 4, line_at - key_at - 4);
    const int line = std::stoi(first.substr(line_at + 6));
    MissionReadResult r = readMission(f.string());
    EXPECT_FALSE(r.mission.has_value()) << f;
    bool found = false;
    for (const auto& d : r.diagnostics.items()) {
      if (d.severity == Severity::kError && d.key_path == key && d.where.line == line && d.where.file == f.string()) found = true;
    }
    EXPECT_TRUE(found) << f << ": expected an error at key '" << key << "' line " << line << ", got:\n" << r.diagnostics.format();
  }
}

TEST(MissionReader, ReportsEveryProblemInAFileNotJustTheFirst) {
  const std::string text = R"(cfplan: 1
vehicle: {preset: cf21, masss: 2}
limits: {velocity: -1, tilt: .inf}
start: {position: [0, 0, 0.3]}
waypoints:
  - {id: a, position: [1, 2, 1]}
  - {id: a, position: [1, 2], priority: 0}
  - {id: b, position: [1, 3, 1], hold: -1}
)";
  MissionReadResult r = parseMission(text, "inline.yaml");
  EXPECT_FALSE(r.mission);
  EXPECT_EQ(r.diagnostics.errorCount(), 7u) << r.diagnostics.format();
  EXPECT_NE(r.diagnostics.format().find("inline.yaml:2:"), std::string::npos);
}

TEST(MissionReader, AppliesDefaultsForOptionalSections) {
  MissionReadResult r = parseMission("cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: 1, position: [1, 1, 1]}]\n", "d.yaml");
  ASSERT_TRUE(r.mission) << r.diagnostics.format();
  const Mission& m = *r.mission;
  EXPECT_EQ(m.vehicle.preset, "cf21");
  EXPECT_DOUBLE_EQ(m.limits.velocity_mps, 1.0);
  EXPECT_DOUBLE_EQ(m.clearance_m, 0.05);
  EXPECT_EQ(m.finish.mode, FinishMode::kStart);
  EXPECT_EQ(m.solver.seed, 1u);
  EXPECT_EQ(m.solver.order, OrderMode::kOptimize);
  EXPECT_EQ(m.output.formats.size(), 5u);
  EXPECT_EQ(m.waypoints[0].id, "1");  // numbers are read as strings
  EXPECT_EQ(m.name, "d");
}

TEST(MissionReader, ReadsVehicleOverridesFinishPoseAndHolds) {
  const std::string text = R"(cfplan: 1
vehicle: {preset: cf21bl, mass: 0.041, inertia: [2e-5, 2e-5, 4e-5], motor_thrust_min: 0.01}
start: {position: [0, 0, 1], yaw: 0.5}
finish: {position: [1, 1, 0.5], yaw: 1}
waypoints:
  - {id: w, position: [1, 0, 1], yaw: -3.0, hold: 1.5, priority: 3}
output: {directory: results, formats: [csv, json], memory_bytes: 8192}
)";
  MissionReadResult r = parseMission(text, "v.yaml");
  ASSERT_TRUE(r.mission) << r.diagnostics.format();
  const Mission& m = *r.mission;
  EXPECT_DOUBLE_EQ(m.vehicle.mass_kg, 0.041);
  EXPECT_DOUBLE_EQ(m.vehicle.motor_thrust_max_N, 0.20);  // from the preset
  EXPECT_DOUBLE_EQ(m.vehicle.inertia_kgm2.z(), 4e-5);
  EXPECT_EQ(m.finish.mode, FinishMode::kFixed);
  EXPECT_DOUBLE_EQ(m.finish.pose.yaw_rad, 1.0);
  EXPECT_DOUBLE_EQ(m.start.yaw_rad, 0.5);
  ASSERT_TRUE(m.waypoints[0].yaw_rad);
  EXPECT_DOUBLE_EQ(*m.waypoints[0].yaw_rad, -3.0);
  EXPECT_DOUBLE_EQ(m.waypoints[0].hold_s, 1.5);
  EXPECT_EQ(m.waypoints[0].priority, 3);
  EXPECT_EQ(m.output.formats, (std::vector<OutputFormat>{OutputFormat::kCsv, OutputFormat::kJson}));
  EXPECT_EQ(m.output.memory_bytes, 8192u);
}

TEST(MissionReader, HeadingIsTheFirmwaresUnlessTheSeedsIsAskedFor) {
  const std::string base = "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1, 1, 1]}]\n";
  MissionReadResult plain = parseMission(base, "h.yaml");
  ASSERT_TRUE(plain.mission) << plain.diagnostics.format();
  EXPECT_EQ(plain.mission->vehicle.heading, HeadingConvention::kFirmware);
  MissionReadResult seed = parseMission(base + "vehicle: {preset: cf21, heading: seed}\n", "h.yaml");
  ASSERT_TRUE(seed.mission) << seed.diagnostics.format();
  EXPECT_EQ(seed.mission->vehicle.heading, HeadingConvention::kSeed);
  MissionReadResult bad = parseMission(base + "vehicle: {preset: cf21, heading: zyx}\n", "h.yaml");
  EXPECT_FALSE(bad.mission);
  EXPECT_NE(bad.diagnostics.format().find("vehicle.heading"), std::string::npos) << bad.diagnostics.format();
}

TEST(MissionReader, StartAndFinishMayBeOnAPadInTheWorkspacesMargin) {
  MissionReadResult r = parseMission(
      "cfplan: 1\nworkspace: {min: [-2, -2, 0], max: [2, 2, 2]}\nstart: {position: [0, 0, 0]}\n"
      "finish: {position: [1.95, 0, 0.5]}\nwaypoints: [{id: a, position: [1, 1, 1]}]\n",
      "pad.yaml");
  ASSERT_TRUE(r.mission) << r.diagnostics.format();
  const std::optional<FlightVolume> v = r.mission->flightVolume();
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->interior.min_W.isApprox(Eigen::Vector3d(-1.88, -1.88, 0.12)));
  EXPECT_TRUE(v->interior.max_W.isApprox(Eigen::Vector3d(1.88, 1.88, 1.88)));
  ASSERT_EQ(v->pads.size(), 2u);
  EXPECT_TRUE(v->contains({0, 0, 0.05}));       // above the start's pad
  EXPECT_FALSE(v->contains({0.3, 0, 0.05}));    // beside it
  EXPECT_TRUE(v->contains({1.92, 0, 0.5}));     // on the way out to the finish by the wall
  EXPECT_TRUE(r.mission->padExit({0, 0, 0}).isApprox(Eigen::Vector3d(0, 0, 0.12)));
}

TEST(MissionReader, ResolvesMeshPathsAgainstTheMissionFolder) {
  MissionReadResult r = readMission(std::string(CFPLAN_SOURCE_DIR) + "/missions/demo.yaml");
  ASSERT_TRUE(r.mission);
  const auto& mesh = std::get<MeshShape>(r.mission->obstacles[0].shape);
  EXPECT_TRUE(fs::exists(mesh.path)) << mesh.path;
}

TEST(MissionReader, ReportsAMissingFileAsAnErrorNotAnException) {
  MissionReadResult r = readMission("/no/such/mission.yaml");
  EXPECT_FALSE(r.mission);
  ASSERT_EQ(r.diagnostics.errorCount(), 1u);
  EXPECT_EQ(r.diagnostics.items()[0].where.file, "/no/such/mission.yaml");
}

}  // namespace
}  // namespace cfplan::cli
