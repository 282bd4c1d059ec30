// End-to-end: missions with legs. "Orbit this pillar twice, then scan that shelf" solves,
// its tables pass `cfplan check`, the JSON names each leg with its certified bound, and the
// flight file holds the exact orbit within that bound; broken legs exit 2 naming the leg.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "export/trajectory_io.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

class LegsCli : public testing::TempDirTest {
 protected:
  // Quoted for the shell (appended, not concatenated: GCC 12 warns on "'" + s + "'").
  static std::string quoted(std::string s) {
    s.insert(s.begin(), '\'');
    s.push_back('\'');
    return s;
  }
  std::string q(const std::string& name) const { return quoted(path(name)); }
  static std::string mission(const std::string& name) { return quoted(std::string(CFPLAN_SOURCE_DIR) + "/missions/" + name); }
};

TEST_F(LegsCli, OrbitThenScanSolvesAndItsTablesPassTheCheck) {
  const auto r = runCfplan("solve " + mission("shelf_scan.yaml") + " -o " + q("out") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  std::vector<std::string> order = j["order"];
  const auto orbit = std::find(order.begin(), order.end(), "orbit-pillar"), scan = std::find(order.begin(), order.end(), "scan-shelf");
  ASSERT_NE(orbit, order.end());
  ASSERT_NE(scan, order.end());
  EXPECT_LT(orbit, scan);  // priority 1 before priority 2
  EXPECT_EQ(order.back(), "exit");  // priority 3
  const nlohmann::json legs = j["legs"];
  ASSERT_EQ(legs.size(), 2u);
  double orbit_start = 0.0, orbit_duration = 0.0, orbit_bound = 0.0;
  for (const auto& l : legs) {
    EXPECT_LE(l["deviation_bound_m"].get<double>(), 1e-3) << l;
    EXPECT_GT(l["pieces"].get<int>(), 0) << l;
    if (l["id"] == "orbit-pillar") {
      orbit_start = l["start_time_s"];
      orbit_duration = l["duration_s"];
      orbit_bound = l["deviation_bound_m"];
      EXPECT_EQ(l["kind"], "orbit");
      // Two turns of 2 pi 0.8 m at 0.5 m/s, plus the ramps' extra time.
      EXPECT_GT(orbit_duration, 4 * std::numbers::pi * 0.8 / 0.5);
      EXPECT_LT(orbit_duration, 4 * std::numbers::pi * 0.8 / 0.5 + 5.0);
    }
  }
  // The written flight holds the orbit: on the circle at its height, facing the centre,
  // within the certified bound plus the format's float32 rounding (JSON: doubles).
  const Trajectory flight = firmware::readTrajectoryFile(path("out/shelf_scan.json")).trajectory;
  const Eigen::Vector3d centre(0.0, 0.5, 1.2);
  for (int i = 0; i <= 400; ++i) {
    const FlatState s = flight.state(orbit_start + orbit_duration * i / 400);
    const Eigen::Vector3d d = s.position_W - centre;
    EXPECT_NEAR(d.head<2>().norm(), 0.8, orbit_bound + 1e-6) << i;
    EXPECT_NEAR(d.z(), 0.0, orbit_bound + 1e-6) << i;
    EXPECT_NEAR(std::remainder(s.yaw_rad - std::atan2(-d.y(), -d.x()), 2 * std::numbers::pi), 0.0, 3e-3) << i;
  }
  for (const char* f : {"shelf_scan.poly4d", "shelf_scan.compressed"}) {
    const auto c = runCfplan("check " + q(std::string("out/") + f) + " --mission " + mission("shelf_scan.yaml"));
    EXPECT_EQ(c.exit_code, 0) << f << "\n" << c.out << c.err;
  }
  // Same input, same bytes.
  const auto again = runCfplan("solve " + mission("shelf_scan.yaml") + " -o " + q("again") + " -q");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* f : {"shelf_scan.poly4d", "shelf_scan.compressed", "shelf_scan.csv"}) {
    EXPECT_EQ(read(std::string("out/") + f), read(std::string("again/") + f)) << f;
  }
}

TEST_F(LegsCli, ALegThroughAnObstacleIsExitTwoNamingTheLeg) {
  write("through.yaml", R"(cfplan: 1
workspace: {min: [-3, -3, 0], max: [3, 3, 3]}
start: {position: [0, -2, 0.3]}
legs:
  - {id: scan, line: {from: [-2, 0, 1], to: [2, 0, 1], speed: 0.5}}
obstacles:
  - {id: pillar, cylinder: {center: [0, 0.1, 1.5], radius: 0.2, height: 3}}
)");
  const auto r = runCfplan("solve " + q("through.yaml") + " -o " + q("out"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("legs[0] 'scan' (line)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("obstacle"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out")));
}

// A fleet shares waypoints and legs: each leg is flown by exactly one drone (a pinned one by
// its drone), before the priority-2 point, and the fleet's files pass check --fleet.
TEST_F(LegsCli, AFleetSharesItsLegsAndEachIsFlownOnce) {
  write("fleet.yaml", R"(cfplan: 1
name: fleetlegs
limits: {velocity: 1.0, acceleration: 2.0}
workspace: {min: [-3, -3, 0], max: [3, 3, 2.5]}
fleet:
  drones:
    - {id: cf1, start: {position: [-1.0, -2.5, 0.3]}}
    - {id: cf2, start: {position: [ 1.0, -2.5, 0.3]}}
waypoints:
  - {id: a, position: [-2.0, 0.0, 1.0]}
  - {id: b, position: [ 2.0, 0.0, 1.0]}
  - {id: c, position: [ 0.0, 2.0, 1.5], priority: 2}
legs:
  - {id: orbit-west, orbit: {center: [-1.5, 1.5, 1.2], radius: 0.6, turns: 1, speed: 0.5}}
  - {id: scan-east, line: {from: [1.0, -1.0, 1.0], to: [2.5, 1.5, 1.0], speed: 0.4}}
  - {id: pinned, drone: cf2, line: {from: [-2.0, -1.5, 1.0], to: [-1.0, -1.5, 1.0], speed: 0.4}}
output: {formats: [poly4d, json]}
)");
  const auto r = runCfplan("solve " + q("fleet.yaml") + " -o " + q("out") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::map<std::string, int> flown;
  for (const auto& d : j["drones"]) {
    std::vector<std::string> order = d["order"];
    for (const auto& id : order) ++flown[id];
    // Priority 2 ("c") last in its drone's order.
    const auto c = std::find(order.begin(), order.end(), "c");
    if (c != order.end()) {
      EXPECT_EQ(c + 1, order.end()) << d["order"];
    }
  }
  for (const char* id : {"a", "b", "c", "orbit-west", "scan-east", "pinned"}) EXPECT_EQ(flown[id], 1) << id;
  // The pinned leg (at the west end, nearer cf1's pad) is cf2's.
  for (const auto& d : j["drones"]) {
    std::vector<std::string> order = d["order"];
    EXPECT_EQ(std::find(order.begin(), order.end(), "pinned") != order.end(), d["id"] == "cf2") << d;
  }
  const auto c = runCfplan("check --fleet " + q("out/fleetlegs.fleet.json"));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
}

// Issue 27.4: the planned orbit keeps the clearance from the pillar, but the flown drone
// (Mellinger, rotor drag) cuts inside it; solve --simulate slows the flight until the
// simulated path keeps the clearance too, and says so.
TEST_F(LegsCli, SolveSimulateSlowsAFlightWhoseFlownPathComesTooClose) {
  write("tight.yaml", R"(cfplan: 1
limits: {velocity: 1.0, acceleration: 3.0}
workspace: {min: [-3, -3, 0], max: [3, 3, 3]}
start: {position: [0, -2, 0.3]}
legs:
  - {id: orbit, orbit: {center: [0, 0, 1.2], radius: 0.33, turns: 2, speed: 0.95, yaw: facing_center}}
obstacles:
  - {id: pillar, cylinder: {center: [0, 0, 1.5], radius: 0.2, height: 3}}
output: {formats: [poly4d, json]}
)");
  const auto plain = runCfplan("solve " + q("tight.yaml") + " -o " + q("plain") + " --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto p = nlohmann::json::parse(plain.out);
  EXPECT_GE(p["min_clearance_m"].get<double>(), 0.05);
  // Flown as planned, the drone comes nearer than the clearance (what makes this test fail
  // without the slowdown).
  const auto flown = runCfplan("simulate " + q("plain/tight.poly4d") + " --mission " + q("tight.yaml") + " --json");
  const auto f = nlohmann::json::parse(flown.out);
  const nlohmann::json& figures = f["files"][0];
  ASSERT_TRUE(figures.contains("min_clearance_m")) << flown.out;
  EXPECT_LT(figures["min_clearance_m"].get<double>(), 0.05) << flown.out;

  const auto r = runCfplan("solve " + q("tight.yaml") + " -o " + q("out") + " --simulate --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["simulation"]["min_clearance_m"].get<double>(), 0.05) << j["simulation"];
  EXPECT_GT(j["duration_s"].get<double>(), p["duration_s"].get<double>());
  bool said = false;
  for (const auto& w : j["warnings"]) said = said || w.get<std::string>().find("slower and certified again") != std::string::npos;
  EXPECT_TRUE(said) << j["warnings"];
  EXPECT_TRUE(j["feasible"].get<bool>());
}

}  // namespace
}  // namespace cfplan
