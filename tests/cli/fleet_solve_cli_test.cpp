// End-to-end `cfplan solve` of fleet missions: per-drone tables that certify alone, a fleet
// manifest that `check` certifies separated, start delays that resolve a crossing, refusals.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

using Json = nlohmann::json;
using testing::runCfplan;
namespace fs = std::filesystem;

class FleetSolve : public testing::TempDirTest {
 protected:
  std::string q(const std::string& name) const { return std::string(1, '\'').append(path(name)).append(1, '\''); }
  std::string mission(const std::string& drones, const std::string& waypoints) const {
    return "cfplan: 1\nname: fleet\nworkspace: {min: [-3, -3, 0], max: [3, 3, 2.5]}\n"
           "output: {formats: [poly4d, csv]}\n"
           "fleet:\n  drones:\n" + drones + "waypoints:\n" + waypoints;
  }
};

TEST_F(FleetSolve, EveryDronesTablesCertifyAndCheckAgreesOnTheManifest) {
  write("m.yaml", mission("    - {id: cf1, start: {position: [-1, -1, 0.5]}}\n"
                          "    - {id: cf2, start: {position: [1, -1, 0.5]}}\n",
                          "  - {id: a, position: [-1.5, 1, 1]}\n  - {id: b, position: [-1, 1.5, 1]}\n"
                          "  - {id: c, position: [1.5, 1, 1]}\n  - {id: d, position: [1, 1.5, 1.2], priority: 2}\n"));
  const auto r = runCfplan("solve --json " + q("m.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  ASSERT_EQ(doc["drones"].size(), 2u);
  std::size_t visited = 0;
  for (const Json& d : doc["drones"]) visited += d["order"].size();
  EXPECT_EQ(visited, 4u);  // every waypoint flown once
  for (const Json& d : doc["drones"]) {  // each drone's certified peaks, as a single solve gives
    bool velocity = false;
    for (const Json& c : d["checks"]) {
      if (c["name"] != "velocity") continue;
      velocity = true;
      EXPECT_LE(c["peak"].get<double>(), c["limit"].get<double>());
      EXPECT_GT(c["peak"].get<double>(), 0.1);
    }
    EXPECT_TRUE(velocity) << d.dump();
  }
  EXPECT_EQ(doc["separation"]["verdict"], "satisfied");
  EXPECT_GT(doc["makespan_s"].get<double>(), 0.0);
  // The written files: each drone's table certifies alone, and the manifest certifies the fleet.
  for (const char* f : {"out/fleet.cf1.poly4d", "out/fleet.cf2.poly4d", "out/fleet.cf1.csv", "out/fleet.fleet.json"}) {
    EXPECT_TRUE(fs::exists(path(f))) << f;
  }
  EXPECT_EQ(runCfplan("check --mission " + q("m.yaml") + " " + q("out/fleet.cf1.poly4d") + " " + q("out/fleet.cf2.poly4d")).exit_code, 0);
  const auto c = runCfplan("check --json " + q("out/fleet.fleet.json"));
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  const Json check = Json::parse(c.out);
  EXPECT_EQ(check["fleet"]["status"], "feasible");
  EXPECT_NEAR(check["fleet"]["separation"]["attained"].get<double>(), doc["separation"]["attained"].get<double>(), 1e-3);
  // Same mission and seed: the same bytes.
  ASSERT_EQ(runCfplan("solve --quiet " + q("m.yaml") + " -o " + q("again")).exit_code, 0);
  EXPECT_EQ(read("out/fleet.fleet.json"), read("again/fleet.fleet.json"));
  EXPECT_EQ(read("out/fleet.cf2.csv"), read("again/fleet.cf2.csv"));
}

TEST_F(FleetSolve, CrossingRoutesAreSeparatedByAStartDelay) {
  // Pinned so that the two drones swap sides through the middle at the same height.
  write("x.yaml", mission("    - {id: cf1, start: {position: [-2, 0, 1]}, finish: last}\n"
                          "    - {id: cf2, start: {position: [2, 0, 1]}, finish: last}\n",
                          "  - {id: east, position: [1.5, 0.6, 1], drone: cf1}\n  - {id: west, position: [-1.5, 0.6, 1], drone: cf2}\n"));
  const auto r = runCfplan("solve --json " + q("x.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["separation"]["verdict"], "satisfied");
  const double delay = std::max(doc["drones"][0]["start_delay_s"].get<double>(), doc["drones"][1]["start_delay_s"].get<double>());
  EXPECT_GT(delay, 0.0);  // one of them waits
  EXPECT_EQ(runCfplan("check " + q("out/fleet.fleet.json")).exit_code, 0);
  // Without the delay, the same files collide.
  EXPECT_EQ(runCfplan("check --fleet " + q("out/fleet.cf1.poly4d") + " " + q("out/fleet.cf2.poly4d")).exit_code, 1);
}

TEST_F(FleetSolve, PadsTooCloseAreInvalidInput) {
  write("p.yaml", mission("    - {id: cf1, start: {position: [0, 0, 0.5]}}\n    - {id: cf2, start: {position: [0.1, 0, 0.5]}}\n",
                          "  - {id: a, position: [1, 1, 1]}\n"));
  const auto r = runCfplan("solve " + q("p.yaml") + " -o " + q("out"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("cf1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cf2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(FleetSolve, OneDroneFleetFliesTheSingleDronePlan) {
  const std::string points = "  - {id: a, position: [1, 1, 1]}\n  - {id: b, position: [-1, 1, 1.5]}\n  - {id: c, position: [0, -1, 1]}\n";
  write("one.yaml", mission("    - {id: cf1, start: {position: [0, 0, 0.5]}}\n", points));
  write("plain.yaml", "cfplan: 1\nname: fleet\nworkspace: {min: [-3, -3, 0], max: [3, 3, 2.5]}\noutput: {formats: [poly4d, csv]}\n"
                      "start: {position: [0, 0, 0.5]}\nwaypoints:\n" + points);
  const auto f = runCfplan("solve --json " + q("one.yaml") + " -o " + q("f"));
  const auto p = runCfplan("solve --json " + q("plain.yaml") + " -o " + q("p"));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NEAR(Json::parse(f.out)["makespan_s"].get<double>(), Json::parse(p.out)["duration_s"].get<double>(), 1e-9);
}

// The separation is certified on one flight per drone, so every file of a drone holds that
// flight: in the forest the compressed table's rounding would give a single drone a
// compressed flight of its own (missions/forest.yaml, BlobCli), which no pair was certified on.
TEST_F(FleetSolve, EveryFileOfADroneHoldsTheFlightItsSeparationIsCertifiedOn) {
  std::ifstream in(std::string(CFPLAN_SOURCE_DIR) + "/missions/forest.yaml");
  std::string m((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string pad = "start: {position: [0.5, 0.5, 0]}\n";
  ASSERT_NE(m.find(pad), std::string::npos);
  m.replace(m.find(pad), pad.size(),
            "fleet:\n  drones:\n    - {id: cf1, start: {position: [0.5, 0.5, 0]}}\n    - {id: cf2, start: {position: [9.5, 0.5, 0]}}\n"
            "output: {formats: [poly4d, compressed]}\n");
  write("m.yaml", m);
  const auto r = runCfplan("solve --json --no-report " + q("m.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* id : {"cf1", "cf2"}) {
    auto duration = [&](const std::string& ext) {
      const auto info = runCfplan("info --json " + q(std::string("out/forest.") + id + "." + ext));
      EXPECT_EQ(info.exit_code, 0) << info.err;
      return Json::parse(info.out)["duration_s"].get<double>();
    };
    EXPECT_NEAR(duration("poly4d"), duration("compressed"), 1e-3) << id;  // (compressed: whole milliseconds)
  }
  EXPECT_EQ(Json::parse(r.out)["separation"]["verdict"], "satisfied") << r.out;
  // `check --mission` of the fleet's manifest flies each drone from its own pad on the floor
  // (it knew only the mission's start: cf2's take-off left "the workspace").
  const auto c = runCfplan("check --json --mission " + q("m.yaml") + " " + q("out/forest.fleet.json"));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
}

TEST_F(FleetSolve, TheBundledFleetMissionSolvesAndCheckAgrees) {
  const auto r = runCfplan("solve --json missions/fleet.yaml -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["drones"].size(), 3u);
  for (const Json& d : doc["drones"]) {
    if (d["id"] != "cf2") continue;
    EXPECT_NE(std::find(d["order"].begin(), d["order"].end(), "door"), d["order"].end()) << "pinned waypoint moved";
  }
  const auto c = runCfplan("check --json " + q("out/fleet.fleet.json"));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_EQ(Json::parse(c.out)["fleet"]["status"], "feasible");
}

TEST_F(FleetSolve, SimulateFliesEveryDroneAndJudgesTheFlownSeparation) {
  const auto r = runCfplan("solve --json --simulate missions/fleet.yaml -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  for (const Json& d : doc["drones"]) {
    ASSERT_TRUE(d.contains("simulation")) << d.dump();
    EXPECT_EQ(d["simulation"]["status"], "tracked");
    EXPECT_LT(d["simulation"]["max_position_error_m"].get<double>(), 0.15);
  }
  const Json& flown = doc["flown_separation"];
  EXPECT_EQ(flown["status"], "separated");
  // Tracking errors are centimetres: the flown minimum stays near the certified one.
  EXPECT_NEAR(flown["minimum"].get<double>(), doc["separation"]["attained"].get<double>(), 0.5);
  EXPECT_GE(flown["minimum"].get<double>(), 2.0);
  // Without --simulate there is none.
  const auto plain = runCfplan("solve --json missions/fleet.yaml -o " + q("out2"));
  EXPECT_TRUE(Json::parse(plain.out)["flown_separation"].is_null());
}

}  // namespace
}  // namespace cfplan
