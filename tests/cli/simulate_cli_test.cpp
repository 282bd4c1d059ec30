// End-to-end `cfplan simulate`: statuses, exit codes, JSON fields, offsets, logs, errors,
// determinism; `check --offset` and `solve --simulate`.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"
#include "support/crazyswarm_csv.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

// Rest-to-rest straight line of length L over T seconds along x at height z, hovering
// 0.5 s before and after (Crazyswarm CSV).
std::string lineCsv(double L, double T, double z) {
  return testing::restToRestCsv({{0.5, 0.0, 0.0, z}, {T, 0.0, L, z}, {0.5, L, 0.0, z}});
}

class SimulateCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write("slow.csv", lineCsv(1.5, 3.0, 1.0));   // peak 1.1 m/s
    write("ground.csv", lineCsv(1.5, 3.0, 0.0)); // the same at z = 0: fly it with --offset
    write("broken.csv", "duration,x^0\n1.0,2,3\n");
  }
  std::string path(const std::string& name) const {
    std::string quoted(1, '\'');
    quoted.append((dir_ / name).string()).push_back('\'');
    return quoted;
  }
};

TEST_F(SimulateCli, SlowLineIsTrackedWithEveryFigure) {
  for (const char* controller : {"mellinger", "lee"}) {
    auto r = runCfplan("simulate --json --controller " + std::string(controller) + " " + path("slow.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    const auto f = nlohmann::json::parse(r.out)["files"][0];
    EXPECT_EQ(f["status"], "tracked");
    for (const char* key : {"file", "status", "max_position_error_m", "rms_position_error_m", "max_attitude_error_rad", "max_yaw_error_rad",
                            "max_motor_thrust_N", "motor_capped_s", "min_clearance_m", "min_height_m"}) {
      EXPECT_TRUE(f.contains(key)) << key;
    }
    EXPECT_LT(f["max_position_error_m"].get<double>(), 0.05) << controller;
    EXPECT_TRUE(f["min_clearance_m"].is_null());
    EXPECT_NEAR(f["min_height_m"].get<double>(), 1.0, 0.05);
  }
}

TEST_F(SimulateCli, TooFastIsLostAndExitsOne) {
  auto r = runCfplan("simulate --json --timescale 0.25 " + path("slow.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto f = nlohmann::json::parse(r.out)["files"][0];
  EXPECT_NE(f["status"], "tracked");
  EXPECT_GT(f["motor_capped_s"].get<double>(), 0.0);
}

TEST_F(SimulateCli, GroundLevelTrajectoryFliesWithAnOffsetAndCheckAcceptsIt) {
  auto r = runCfplan("simulate --json --offset 0,0,1 " + path("ground.csv") + " " + path("slow.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  // The same flight, one metre up by offset or by its table: the same figures within rounding.
  EXPECT_NEAR(doc["files"][0]["max_position_error_m"].get<double>(), doc["files"][1]["max_position_error_m"].get<double>() - 0.0, 1e-3);
  EXPECT_NEAR(doc["files"][0]["min_height_m"].get<double>(), 1.0, 0.05);
  EXPECT_NEAR(doc["files"][1]["min_height_m"].get<double>(), 2.0, 0.05);  // slow.csv flies at 1 m + 1 m
  // Its peak speed is 1.09 m/s, above the default 1 m/s limit.
  auto c = runCfplan("check --json --limit velocity=1.2 --offset 0,0,1 " + path("ground.csv"));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  // Without the offset the workspace of a mission refuses it: the flight would be on the floor.
  write("room.yaml", "cfplan: 1\nlimits: {velocity: 1.2}\nworkspace: {min: [-1, -1, 0], max: [3, 1, 2.5]}\n"
                     "start: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1.5, 0, 1]}]\n");
  EXPECT_EQ(runCfplan("check --mission " + path("room.yaml") + " " + path("ground.csv")).exit_code, 1);
  EXPECT_EQ(runCfplan("check --mission " + path("room.yaml") + " --offset 0,0,1 " + path("ground.csv")).exit_code, 0);
}

TEST_F(SimulateCli, UnreadableFileIsAnErrorAndTheOthersAreStillFlown) {
  auto r = runCfplan("simulate --json " + path("broken.csv") + " " + path("slow.csv"));
  EXPECT_EQ(r.exit_code, 2);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["files"][0]["status"], "error");
  EXPECT_NE(doc["files"][0]["message"].get<std::string>().find("broken.csv"), std::string::npos);
  EXPECT_EQ(doc["files"][1]["status"], "tracked");
  EXPECT_EQ(doc["summary"]["error"], 1);
}

TEST_F(SimulateCli, BadFlagsExitTwoNamingTheFlag) {
  auto a = runCfplan("simulate --offset 1,2 " + path("slow.csv"));
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("--offset"), std::string::npos) << a.err;
  auto b = runCfplan("simulate --controller pid " + path("slow.csv"));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--controller"), std::string::npos) << b.err;
  auto c = runCfplan("check --offset x,0,0 " + path("slow.csv"));
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--offset"), std::string::npos) << c.err;
}

TEST_F(SimulateCli, AbsurdValuesAreUsageErrorsNeverTracked) {
  // Each of these once simulated zero ticks or diverged at once, and still said tracked.
  for (const std::string flags : {"--timescale 1e-9", "--timescale 1e300", "--mass-scale 1e-300", "--thrust-scale 1e300",
                                  "--motor-tau 1e-300", "--offset 1e300,0,0", "--controller lee --mass-scale 1e-300",
                                  "--wind 1e6,0,0", "--latency 100"}) {
    const auto r = runCfplan("simulate --json " + flags + " " + path("slow.csv"));
    EXPECT_EQ(r.exit_code, 2) << flags << ": " << r.out << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    const bool tracked = doc.contains("files") && doc["files"].size() == 1 && doc["files"][0]["status"] == "tracked";
    EXPECT_FALSE(tracked) << flags << ": " << r.out;
  }
  // The same bound holds for check: no flight beyond a day.
  const auto c = runCfplan("check --timescale 1e6 " + path("slow.csv"));
  EXPECT_EQ(c.exit_code, 2) << c.out << c.err;
  EXPECT_NE((c.out + c.err).find("24 h"), std::string::npos) << c.out << c.err;
}

TEST_F(SimulateCli, SameInputAndSeedGiveByteIdenticalOutput) {
  const std::string args = "simulate --json --seed 3 --initial-error 0.02 --position-noise 0.002 --wind 0.5,0,0 --latency 0.01 " + path("slow.csv");
  auto a = runCfplan(args), b = runCfplan(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  auto other = runCfplan("simulate --json --seed 4 --initial-error 0.02 --position-noise 0.002 --wind 0.5,0,0 --latency 0.01 " + path("slow.csv"));
  EXPECT_NE(a.out, other.out);
}

TEST_F(SimulateCli, LogHoldsOneRowPer10Milliseconds) {
  auto r = runCfplan("simulate --quiet --log " + path("flight.csv") + " " + path("slow.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir_ / "flight.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,x_m,y_m,z_m", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 501);  // 4 s of flight and 1 s of hold at 100 Hz, both ends included
}

TEST_F(SimulateCli, SeveralFilesLogIntoAFolderOrAPatternNeverBesideAFile) {
  std::filesystem::copy_file(dir_ / "slow.csv", dir_ / "other.csv");
  // A plain file name for two files is refused up front: no derived name beside it.
  auto plain = runCfplan("simulate --quiet --log " + path("logs.csv") + " " + path("slow.csv") + " " + path("other.csv"));
  EXPECT_EQ(plain.exit_code, 2) << plain.err;
  EXPECT_NE(plain.err.find("a folder"), std::string::npos) << plain.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "logs-0.csv"));
  auto devnull = runCfplan("simulate --quiet --log /dev/null " + path("slow.csv") + " " + path("other.csv"));
  EXPECT_EQ(devnull.exit_code, 2) << devnull.err;
  EXPECT_FALSE(std::filesystem::exists("/dev/null-0"));
  auto folder = runCfplan("simulate --quiet --log " + path("logs") + "/ " + path("slow.csv") + " " + path("other.csv"));
  ASSERT_EQ(folder.exit_code, 0) << folder.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "logs" / "slow.csv.log.csv"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "logs" / "other.csv.log.csv"));
  auto pattern = runCfplan("simulate --quiet --log " + path("run-{}.txt") + " " + path("slow.csv") + " " + path("other.csv"));
  ASSERT_EQ(pattern.exit_code, 0) << pattern.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "run-slow.csv.txt"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "run-other.csv.txt"));
  auto across = runCfplan("simulate --quiet --log " + path("{}/x.csv") + " " + path("slow.csv") + " " + path("other.csv"));
  EXPECT_EQ(across.exit_code, 2) << across.err;
}

TEST_F(SimulateCli, DanglingSymlinkAsTheLogIsRefused) {
  const auto target = dir_ / "nowhere" / "deeper" / "log.csv";
  std::filesystem::create_symlink(target, dir_ / "link.csv");
  auto r = runCfplan("simulate --quiet --log " + path("link.csv") + " " + path("slow.csv"));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "nowhere"));
}

TEST_F(SimulateCli, ObstacleInThePathIsACrash) {
  write("wall.yaml",
        "cfplan: 1\nworkspace: {min: [-1, -1, 0], max: [3, 1, 2]}\nstart: {position: [0, 0, 1]}\n"
        "waypoints: [{id: a, position: [0.3, 0.5, 1]}]\nobstacles: [{id: wall, box: {center: [0.75, 0, 1], size: [0.1, 2, 2]}}]\n");
  auto r = runCfplan("simulate --json --mission " + path("wall.yaml") + " " + path("slow.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto f = nlohmann::json::parse(r.out)["files"][0];
  EXPECT_EQ(f["status"], "crashed");
  EXPECT_NE(f["message"].get<std::string>().find("wall"), std::string::npos);
  EXPECT_LT(f["min_clearance_m"].get<double>(), 0.0);
}

TEST_F(SimulateCli, SolveSimulateAddsTheFlightToItsReport) {
  auto r = runCfplan("solve --json --simulate missions/figure8.yaml -o " + path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_TRUE(doc.contains("simulation"));
  EXPECT_EQ(doc["simulation"]["status"], "tracked");
  EXPECT_LT(doc["simulation"]["max_position_error_m"].get<double>(), 0.05);
  EXPECT_EQ(doc["simulation"]["table"], "poly4d");
}

}  // namespace
}  // namespace cfplan
