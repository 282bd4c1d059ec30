// End-to-end `cfplan solve` on bundled and hand-made missions.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;
using testing::slurp;

class SolveCli : public testing::TempDirTest {
 protected:
};

// The roadmap's samples miss the window; the passage search finds it (exit 3 before).
TEST_F(SolveCli, FliesThroughAWindowInAWall) {
  auto r = runCfplan("solve --json missions/window.yaml -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["feasible"].get<bool>());
  auto c = runCfplan("check --quiet --mission missions/window.yaml '" + path("out") + "/window.csv'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  // A vehicle that does not fit through it: unreachable (exit 3), not a route through the wall.
  std::ifstream in(std::string(CFPLAN_SOURCE_DIR) + "/missions/window.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string preset = "vehicle: cf21";
  text.replace(text.find(preset), preset.size(), "vehicle: {preset: cf21, radius: 0.2}");
  write("wide.yaml", text);
  auto wide = runCfplan("solve '" + path("wide.yaml") + "' -o '" + path("wide") + "'");
  EXPECT_EQ(wide.exit_code, 3) << wide.err;
  EXPECT_NE(wide.err.find("no collision-free route reaches waypoint 'behind'"), std::string::npos) << wide.err;
  // One that fits with 2 cm to spare on each side, less than the routes' 5 cm margin: flown
  // with the bare clearance, with a warning, and certified.
  text.replace(text.find("radius: 0.2}"), std::string("radius: 0.2}").size(), "radius: 0.18}");
  write("snug.yaml", text);
  auto snug = runCfplan("solve --json '" + path("snug.yaml") + "' -o '" + path("snug") + "'");
  ASSERT_EQ(snug.exit_code, 0) << snug.err << snug.out;
  const auto snug_doc = nlohmann::json::parse(snug.out);
  EXPECT_TRUE(snug_doc["feasible"].get<bool>());
  EXPECT_GE(snug_doc["min_clearance_m"].get<double>(), 0.05 - 1e-9);
  EXPECT_NE(snug_doc["warnings"].dump().find("margin"), std::string::npos) << snug_doc["warnings"].dump();
  auto snug_check = runCfplan("check --quiet --mission '" + path("snug.yaml") + "' '" + path("snug") + "/window.csv'");
  EXPECT_EQ(snug_check.exit_code, 0) << snug_check.err;
}

// A random mission of scripts/sweep.py that landed on the floor: the polished flight's
// compressed table rounded below it, and solve used to exit 3 instead of flying the
// certified one.
TEST_F(SolveCli, KeepsTheCertifiedFlightWhenThePolishedOnesTablesDoNotCertify) {
  const std::string mission = std::string(CFPLAN_TESTS_DIR) + "/missions/regressions/polish_compressed_floor.yaml";
  auto r = runCfplan("solve --json '" + mission + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["feasible"].get<bool>());
  auto c = runCfplan("check --quiet --mission '" + mission + "' '" + path("out") + "/polish_compressed_floor.compressed' '" +
                     path("out") + "/polish_compressed_floor.poly4d.manifest.json'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

TEST_F(SolveCli, SolvesTheFigureEightIntoCertifiedOutputsOfEveryFormat) {
  auto r = runCfplan("solve --json missions/figure8.yaml -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  for (const char* key : {"order", "length_m", "duration_s", "pieces", "feasible", "checks", "min_clearance_m", "timings_s", "outputs"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_TRUE(doc["feasible"].get<bool>());
  EXPECT_EQ(doc["order"].size(), 7u);
  EXPECT_TRUE(doc["min_clearance_m"].is_null());
  for (const char* stage : {"order", "trajectory", "verify", "export", "total"}) EXPECT_TRUE(doc["timings_s"].contains(stage));
  for (const auto& c : doc["checks"]) EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
  std::set<std::string> formats;
  for (const auto& o : doc["outputs"]) {
    formats.insert(o["format"].get<std::string>());
    EXPECT_TRUE(fs::exists(o["path"].get<std::string>()));
    EXPECT_EQ(fs::file_size(o["path"].get<std::string>()), o["bytes"].get<std::size_t>());
  }
  EXPECT_EQ(formats, (std::set<std::string>{"poly4d", "compressed", "csv", "json", "header", "report"}));
  // Every readable output passes the independent `cfplan check` against the same mission.
  for (const char* ext : {".csv", ".json", ".poly4d", ".compressed"}) {
    auto c = runCfplan("check --quiet --mission missions/figure8.yaml '" + path("out") + "/figure8" + ext + "'");
    EXPECT_EQ(c.exit_code, 0) << ext << "\n" << c.err;
  }
}

TEST_F(SolveCli, SameSeedGivesByteIdenticalOutputs) {
  write("m.yaml", R"(cfplan: 1
name: repeat
start: {position: [0, 0, 1]}
waypoints:
  - {id: a, position: [1, 1, 1], priority: 1}
  - {id: b, position: [-1, 1, 1.5], priority: 1}
  - {id: c, position: [1, -1, 0.8], priority: 2}
  - {id: d, position: [-1, -1, 1.2], priority: 2}
  - {id: e, position: [0, 1.5, 1], priority: 2}
solver: {seed: 5}
)");
  ASSERT_EQ(runCfplan("solve --quiet '" + path("m.yaml") + "' -o '" + path("a") + "'").exit_code, 0);
  ASSERT_EQ(runCfplan("solve --quiet '" + path("m.yaml") + "' -o '" + path("b") + "'").exit_code, 0);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "a")) {
    const fs::path other = dir_ / "b" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(slurp(e.path().string()), slurp(other.string())) << e.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 6);  // the five formats and repeat.report.html
}

TEST_F(SolveCli, ReportFollowsOutputFormatsAndNoReport) {
  write("m.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1, 0, 1]}]\noutput: {formats: [csv]}\n");
  ASSERT_EQ(runCfplan("solve --quiet '" + path("m.yaml") + "' -o '" + path("a") + "'").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "a" / "m.report.html"));
  ASSERT_EQ(runCfplan("solve --quiet --formats csv,report '" + path("m.yaml") + "' -o '" + path("b") + "'").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "b" / "m.report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "b" / "report.html"));  // the name before issue 24
  ASSERT_EQ(runCfplan("solve --quiet --no-report --formats csv,report '" + path("m.yaml") + "' -o '" + path("c") + "'").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "c" / "m.report.html"));
}

// Two missions solved into one folder keep a report each (report.html was overwritten).
TEST_F(SolveCli, TwoMissionsInOneFolderKeepTheirReports) {
  write("one.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1, 0, 1]}]\noutput: {formats: [csv, report]}\n");
  write("two.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: b, position: [0, 1, 1]}]\noutput: {formats: [csv, report]}\n");
  ASSERT_EQ(runCfplan("solve --quiet '" + path("one.yaml") + "' -o '" + path("out") + "'").exit_code, 0);
  ASSERT_EQ(runCfplan("solve --quiet '" + path("two.yaml") + "' -o '" + path("out") + "'").exit_code, 0);
  const std::string one = slurp(path("out/one.report.html")), two = slurp(path("out/two.report.html"));
  EXPECT_NE(one.find("cfplan: one"), std::string::npos);
  EXPECT_NE(two.find("cfplan: two"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report.html"));
}

TEST_F(SolveCli, HoldsYawTargetsAndPrioritiesAreRespected) {
  write("m.yaml", R"(cfplan: 1
name: holds
start: {position: [0, 0, 1], yaw: 3.0}
finish: last
waypoints:
  - {id: late, position: [2, 0, 1], priority: 2}
  - {id: early, position: [0, 2, 1], yaw: -3.0, hold: 1.0}
solver: {order: optimize}
output: {formats: [json]}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["order"], (nlohmann::json{"early", "late"}));
  auto traj = nlohmann::json::parse(slurp(path("out") + "/holds.json"));
  // One piece is the 1 s hover: constant polynomials.
  int hover = 0;
  for (const auto& p : traj["pieces"]) {
    bool constant = true;
    for (const char* axis : {"x", "y", "z", "yaw"}) {
      for (std::size_t k = 1; k < p[axis].size(); ++k) constant &= p[axis][k].get<double>() == 0.0;
    }
    if (constant && std::abs(p["duration"].get<double>() - 1.0) < 1e-12) {
      ++hover;
      EXPECT_NEAR(p["x"][0].get<double>(), 0.0, 1e-12);
      EXPECT_NEAR(p["y"][0].get<double>(), 2.0, 1e-12);
      // 3.0 -> -3.0 rad is unwrapped to 3.0 + (2 pi - 6) rad, a 0.28 rad turn.
      EXPECT_NEAR(p["yaw"][0].get<double>(), 6.283185307179586 - 3.0, 1e-9);
    }
  }
  EXPECT_EQ(hover, 1);
}

TEST_F(SolveCli, LimitsThatCannotHoverFailWithExitThree) {
  write("m.yaml", "cfplan: 1\nlimits: {motor_thrust_fraction: 0.5}\nstart: {position: [0, 0, 1]}\n"
                  "waypoints: [{id: a, position: [1, 0, 1]}]\n");
  auto r = runCfplan("solve '" + path("m.yaml") + "' -o '" + path("out") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("motor_thrust_max"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out") + "/m.poly4d"));
}

TEST_F(SolveCli, UnwritableOutputExitsFour) {
  write("blocker", "a file where a folder should go");
  auto r = runCfplan("solve --formats csv missions/figure8.yaml -o '" + path("blocker") + "/sub'");
  EXPECT_EQ(r.exit_code, 4) << r.err;
}

// Every file below `root` with its bytes (folders as "/"), to compare a tree before and after.
std::map<std::string, std::string> treeOf(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    out[fs::relative(e.path(), root).string()] = e.is_directory() ? "/" : slurp(e.path().string());
  }
  return out;
}

// The fourth output (json) cannot be written: a folder is in its place. The three before it
// must not replace the earlier run's files, and no new file may appear.
TEST_F(SolveCli, AFailingOutputLeavesThePreviousOutputsUntouched) {
  for (const char* failing : {"figure8.json", "figure8.report.html"}) {
    fs::remove_all(path("out"));
    fs::create_directories(path("out"));
    for (const char* ext : {".poly4d", ".compressed", ".csv", ".h"}) write(std::string("out/figure8") + ext, std::string("earlier ") + ext);
    write("out/figure8.report.html", "earlier report");
    fs::remove(path(std::string("out/") + failing));
    fs::create_directories(path(std::string("out/") + failing + "/inside"));
    const auto before = treeOf(path("out"));
    const auto r = runCfplan("solve --json missions/figure8.yaml -o '" + path("out") + "'");
    EXPECT_EQ(r.exit_code, 4) << failing << "\n" << r.out << r.err;
    const std::string message = nlohmann::json::parse(r.out)["error"]["message"];
    EXPECT_NE(message.find(failing), std::string::npos) << message;
    EXPECT_EQ(treeOf(path("out")), before) << failing << ": an output was replaced or a temporary left";
  }
}

TEST_F(SolveCli, TemporariesOfAKilledRunAreRemovedByTheNextRun) {
  fs::create_directories(path("out"));
  // pid_max is at most 2^22 on Linux: no process has pid 999999999. This test's own pid is alive.
  const std::string dead = ".figure8.json.cfplan-tmp.999999999.0123456789abcdef";
  const std::string live = ".figure8.csv.cfplan-tmp." + std::to_string(::getpid()) + ".0123456789abcdef";
  write("out/" + dead, "half a file");
  write("out/" + live, "a run in progress");
  const auto r = runCfplan("solve --quiet missions/figure8.yaml -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(path("out/" + dead)));
  EXPECT_TRUE(fs::exists(path("out/" + live)));
  for (const auto& e : fs::directory_iterator(path("out"))) {
    const std::string name = e.path().filename().string();
    if (name != live) {
      EXPECT_EQ(name.find("cfplan-tmp"), std::string::npos) << name;
    }
  }
}

TEST_F(SolveCli, SolvesTheDemoAroundItsTablesShelfAndPillar) {
  auto r = runCfplan("solve --json missions/demo.yaml -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["feasible"].get<bool>());
  ASSERT_TRUE(doc["min_clearance_m"].is_number());
  EXPECT_GE(doc["min_clearance_m"].get<double>(), 0.05 - 1e-9);  // mission clearance
  bool clearance_checked = false;
  for (const auto& c : doc["checks"]) clearance_checked |= c["name"] == "clearance" && c["ok"].get<bool>();
  EXPECT_TRUE(clearance_checked);
  // The ten priority-1 waypoints come first.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(doc["order"][static_cast<std::size_t>(i)].get<std::string>()[0], 'l');
  // And the independent checker agrees, clearance included.
  auto c = runCfplan("check --quiet --mission missions/demo.yaml '" + path("out") + "/demo.csv'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

TEST_F(SolveCli, AWaypointInsideAnObstacleIsAnInputErrorNamingBoth) {
  write("m.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: buried, position: [2, 0, 1]}]\n"
                  "obstacles: [{id: crate, box: {center: [2, 0, 1], size: [1, 1, 1]}}]\n");
  auto r = runCfplan("solve '" + path("m.yaml") + "' -o '" + path("out") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("buried"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("crate"), std::string::npos) << r.err;
}

TEST_F(SolveCli, AnEnclosedWaypointIsUnreachableWithExitThree) {
  // A waypoint inside a hollow cage of four walls, floor and ceiling.
  write("m.yaml", R"(cfplan: 1
start: {position: [0, 0, 1]}
workspace: {min: [-1, -3, 0], max: [5, 3, 3]}
waypoints: [{id: caged, position: [3, 0, 1]}]
obstacles:
  - box: {center: [3, 0, 0.3], size: [2, 2, 0.2]}
  - box: {center: [3, 0, 1.7], size: [2, 2, 0.2]}
  - box: {center: [2.1, 0, 1], size: [0.2, 2, 1.6]}
  - box: {center: [3.9, 0, 1], size: [0.2, 2, 1.6]}
  - box: {center: [3, 0.9, 1], size: [2, 0.2, 1.6]}
  - box: {center: [3, -0.9, 1], size: [2, 0.2, 1.6]}
)");
  auto r = runCfplan("solve '" + path("m.yaml") + "' -o '" + path("out") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("caged"), std::string::npos) << r.err;
}

TEST_F(SolveCli, AWallBetweenStartAndWaypointIsFlownAround) {
  write("m.yaml", R"(cfplan: 1
start: {position: [0, 0, 1]}
workspace: {min: [-2, -3, 0], max: [4, 3, 2]}
waypoints: [{id: behind, position: [2.5, 0, 1]}]
obstacles: [{id: wall, box: {center: [1.2, 0, 1], size: [0.2, 2.0, 2.0]}}]
output: {formats: [csv]}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_GT(doc["length_m"].get<double>(), 2 * 2.5 + 0.5);  // the straight line would be 5 m
  EXPECT_GE(doc["min_clearance_m"].get<double>(), 0.05 - 1e-9);
  auto c = runCfplan("check --json --mission '" + path("m.yaml") + "' '" + path("out") + "/m.csv'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  // The straight rest-to-rest line through the wall is refused by check --mission.
  std::ostringstream line;
  line.precision(17);
  line << "duration";
  for (const char* a : {"x", "y", "z", "yaw"})
    for (int i = 0; i < 8; ++i) line << "," << a << "^" << i;
  const double T = 8.0, k[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  line << "\n" << T;
  for (int i = 0; i < 8; ++i) line << "," << 2.5 * k[i] / std::pow(T, i);
  for (int i = 0; i < 8; ++i) line << ",0";
  line << ",1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  write("straight.csv", line.str());
  auto s = runCfplan("check --json --mission '" + path("m.yaml") + "' '" + path("straight.csv") + "'");
  EXPECT_EQ(s.exit_code, 1) << s.err;
  auto report = nlohmann::json::parse(s.out);
  bool clearance_violated = false;
  for (const auto& chk : report["files"][0]["checks"]) {
    if (chk["name"] == "clearance") clearance_violated = chk["verdict"] == "violated";
  }
  EXPECT_TRUE(clearance_violated) << s.out;
}

TEST_F(SolveCli, WaypointsOnTheStartAndTwinsMakeNoZeroLengthPieces) {
  write("m.yaml", R"(cfplan: 1
start: {position: [0, 0, 1]}
finish: last
waypoints:
  - {id: same, position: [0, 0, 1]}
  - {id: twin1, position: [1, 0, 1]}
  - {id: twin2, position: [1, 0, 1]}
  - {id: up, position: [1, 0, 1.5], yaw: 3.1}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto traj = nlohmann::json::parse(slurp(path("out") + "/m.json"));
  for (const auto& p : traj["pieces"]) EXPECT_GT(p["duration"].get<double>(), 0.05);
  // Only the start is visited: the flight is the hold, hovering there.
  write("h.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: only, position: [0, 0, 1], hold: 2}]\n");
  auto h = runCfplan("solve --json '" + path("h.yaml") + "' -o '" + path("out2") + "'");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NEAR(nlohmann::json::parse(h.out)["duration_s"].get<double>(), 2.0, 1e-12);
}

// Waypoints a few centimetres more than radius + clearance from the workspace's walls, close pairs next to long legs,
// slow limits: min-snap bulges metres out of the box between such unequal pieces, and
// stretching cannot move a path. Found by a random sweep (it exited 3 before the NLP kept its
// samples inside the workspace and could start from stopping at every knot).
TEST_F(SolveCli, WaypointsNearTheWallsAndClosePairsStayInsideTheWorkspace) {
  write("m.yaml", R"(cfplan: 1
name: walls
limits: {velocity: 0.3, acceleration: 1.0}
workspace: {min: [-4, -4, 0], max: [4, 4, 3]}
start: {position: [0, 0, 0.3]}
waypoints:
  - {id: w0, position: [3.154, -2.814, 0.891], hold: 0.5}
  - {id: w1, position: [3.205, -3.058, 1.089], yaw: -1.397, priority: 2}
  - {id: w2, position: [-2.038, 3.861, 0.215], priority: 2}
  - {id: w3, position: [-2.004, 3.699, 0.248]}
  - {id: w4, position: [2.000, 2.228, 1.950], priority: 2}
  - {id: w5, position: [2.214, 2.422, 2.126], priority: 3}
  - {id: w8, position: [2.439, 3.642, 1.803], priority: 3}
  - {id: w9, position: [2.436, 3.658, 1.924], priority: 2}
  - {id: w13, position: [-3.294, -2.070, 0.775], priority: 2}
output: {formats: [csv, poly4d]}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  for (const auto& c : doc["checks"]) EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
  auto c = runCfplan("check --quiet --mission '" + path("m.yaml") + "' '" + path("out") + "/walls.poly4d'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

// Crazyflies take off from and land on the floor, the bottom of the workspace: the float32
// and millimetre tables put the landing a hair below z = 0 (found by a random sweep: exit 3
// "poly4d table not certified (workspace)").
TEST_F(SolveCli, TakesOffFromAndLandsOnTheFloorOfTheWorkspace) {
  write("m.yaml", R"(cfplan: 1
name: floor
vehicle: cf20
limits: {velocity: 4.0, acceleration: 10.0, tilt: 0.7, roll_pitch_rate: 0.5, yaw_rate: 0.3, motor_thrust_fraction: 0.85}
workspace: {min: [-5.0, -5.0, 0], max: [5.0, 5.0, 2.5]}
start: {position: [0, 0, 0.0], yaw: -2.65}
finish: start
solver: {order: as_given}
waypoints:
  - {id: w0, position: [-4.858, 1.012, 0.948], yaw: -2.141, hold: 2.0}
  - {id: w1, position: [-3.940, -3.108, 0.376]}
  - {id: w2, position: [-3.867, -3.229, 0.396], yaw: -1.170}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* ext : {".poly4d", ".compressed", ".csv"}) {
    auto c = runCfplan("check --quiet --mission '" + path("m.yaml") + "' '" + path("out") + "/floor" + ext + "'");
    EXPECT_EQ(c.exit_code, 0) << ext << "\n" << c.err;
  }
}

// The workspace's faces are surfaces: the vehicle keeps radius + clearance (0.12 m) from
// them, except where it takes off from and lands on a pad on the floor, which it leaves and
// reaches straight up and down.
TEST_F(SolveCli, KeepsRadiusPlusClearanceFromEveryFaceAndLeavesFloorPadsVertically) {
  write("m.yaml", R"(cfplan: 1
name: room
workspace: {min: [-1.5, -1.5, 0], max: [1.5, 1.5, 1.6]}
start: {position: [0.4, -0.3, 0.0], yaw: 0.5}
finish: {position: [-0.6, 0.2, 0.0]}
limits: {velocity: 2.0, acceleration: 4.0}
waypoints:
  - {id: corner, position: [1.37, 1.37, 1.47]}
  - {id: low, position: [-1.37, 1.3, 0.125]}
  - {id: wall, position: [-1.0, -1.37, 0.8]}
output: {formats: [json, csv]}
)");
  auto r = runCfplan("solve --json '" + path("m.yaml") + "' -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto traj = nlohmann::json::parse(slurp(path("out") + "/room.json"));
  const double room = 0.12, tol = 1e-9;
  std::size_t near_floor = 0;
  for (const auto& piece : traj["pieces"]) {
    const double T = piece["duration"].get<double>();
    for (int k = 0; k <= 400; ++k) {
      const double t = T * k / 400;
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) {
        const auto& c = piece[std::string(1, "xyz"[a])];
        double v = 0;
        for (std::size_t i = c.size(); i-- > 0;) v = v * t + c[i].get<double>();
        p[a] = v;
      }
      for (int a = 0; a < 2; ++a) {
        EXPECT_GE(p[a], -1.5 + room - tol);
        EXPECT_LE(p[a], 1.5 - room + tol);
      }
      EXPECT_LE(p.z(), 1.6 - room + tol);
      EXPECT_GE(p.z(), -tol);
      if (p.z() < room - 1e-3) {
        // On a pad column: straight above the start or the finish. (Elsewhere the centre
        // may dip below radius + clearance by the millimetre the certificate allows for the
        // tables' rounding: passing 'low', 5 mm above it, the flight dips 0.6 mm below.)
        ++near_floor;
        const double to_start = std::hypot(p.x() - 0.4, p.y() + 0.3), to_finish = std::hypot(p.x() + 0.6, p.y() - 0.2);
        EXPECT_LT(std::min(to_start, to_finish), 1e-9) << p.transpose();
      }
    }
  }
  EXPECT_GT(near_floor, 0u);
  auto c = runCfplan("check --json --mission '" + path("m.yaml") + "' '" + path("out") + "/room.csv'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  // Skimming the floor at 5 cm breaks the workspace, as the certified check reads it.
  std::ostringstream line;
  line << "duration,x^0,x^1,x^2,x^3,x^4,x^5,x^6,x^7,y^0,y^1,y^2,y^3,y^4,y^5,y^6,y^7,z^0,z^1,z^2,z^3,z^4,z^5,z^6,z^7,"
          "yaw^0,yaw^1,yaw^2,yaw^3,yaw^4,yaw^5,yaw^6,yaw^7\n";
  line << "4,-1,0.5,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0.05,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  write("skim.csv", line.str());
  auto skim = runCfplan("check --json --mission '" + path("m.yaml") + "' '" + path("skim.csv") + "'");
  EXPECT_EQ(skim.exit_code, 1) << skim.out;
  const auto skim_doc = nlohmann::json::parse(skim.out);
  bool saw_workspace = false;
  for (const auto& chk : skim_doc["files"][0]["checks"]) {
    if (chk["name"] == "workspace") {
      saw_workspace = true;
      EXPECT_EQ(chk["verdict"], "violated");
      EXPECT_NEAR(chk["attained"].get<double>(), 0.07, 1e-6);  // 12 cm needed, 5 cm had
    }
  }
  EXPECT_TRUE(saw_workspace);
}

// Random missions of the kind a sweep found failures in (close pairs, points near the walls
// and the floor, random yaw, holds and priorities, limits from gentle to aggressive): every
// one must solve, and its firmware table must pass the independent check.
TEST_F(SolveCli, RandomMissionsSolveAndTheirTablesPassTheCheck) {
  std::mt19937 rng(2026);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto pick = [&](std::initializer_list<double> values) {
    return *(values.begin() + std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(rng));
  };
  const double kRoom = 0.121;  // over cf21 radius 0.07 m + clearance 0.05 m from every face
  for (int k = 0; k < 8; ++k) {
    const double w = pick({1.5, 2.5, 4.0}), h = pick({1.5, 2.5});
    std::ostringstream m;
    m << "cfplan: 1\nname: random" << k << "\nlimits: {velocity: " << pick({0.3, 1.0, 2.0, 4.0})
      << ", acceleration: " << pick({0.5, 2.0, 5.0, 10.0}) << ", tilt: " << pick({0.3, 0.7, 1.2})
      << ", yaw_rate: " << pick({0.5, 3.0}) << "}\nworkspace: {min: [" << -w << ", " << -w << ", 0], max: [" << w << ", " << w
      << ", " << h << "]}\nstart: {position: [0, 0, 0], yaw: " << uniform(-3, 3) << "}\nfinish: " << (k % 2 ? "start" : "last")
      << "\nwaypoints:\n";
    Eigen::Vector3d p(0, 0, 0);
    const int n = 3 + k;
    for (int i = 0; i < n; ++i) {
      if (i > 0 && uniform(0, 1) < 0.3) {
        p += Eigen::Vector3d(uniform(-0.15, 0.15), uniform(-0.15, 0.15), uniform(-0.1, 0.1));
        p = p.cwiseMax(Eigen::Vector3d(-w + kRoom, -w + kRoom, kRoom)).cwiseMin(Eigen::Vector3d(w - kRoom, w - kRoom, h - kRoom));
      } else {
        p = Eigen::Vector3d(uniform(-w + kRoom, w - kRoom), uniform(-w + kRoom, w - kRoom), uniform(kRoom, h - kRoom));
      }
      m << "  - {id: w" << i << ", position: [" << p.x() << ", " << p.y() << ", " << p.z() << "], priority: " << 1 + i % 2;
      if (uniform(0, 1) < 0.4) m << ", yaw: " << uniform(-3.1, 3.1);
      if (uniform(0, 1) < 0.2) m << ", hold: 0.5";
      m << "}\n";
    }
    const std::string name = "r" + std::to_string(k) + ".yaml";
    write(name, m.str());
    auto r = runCfplan("solve --quiet --formats poly4d,compressed '" + path(name) + "' -o '" + path("out") + "'");
    ASSERT_EQ(r.exit_code, 0) << m.str() << r.err;
    for (const char* ext : {".poly4d", ".compressed"}) {
      auto c = runCfplan("check --quiet --mission '" + path(name) + "' '" + path("out") + "/random" + std::to_string(k) + ext + "'");
      EXPECT_EQ(c.exit_code, 0) << m.str() << ext << "\n" << c.err;
    }
  }
}

TEST_F(SolveCli, BadFormatsFlagIsAUsageError) {
  EXPECT_EQ(runCfplan("solve --formats csv,bezier missions/figure8.yaml -o '" + path("out") + "'").exit_code, 2);
}

}  // namespace
}  // namespace cfplan
