// End-to-end: what check, simulate and solve say beyond the verdict (issue 21): the smallest
// timescale that makes an infeasible file feasible, each check's kind, relative-looking
// files, and the controller mass to set on board.
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/crazyswarm_csv.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

using testing::runCfplan;
using Json = nlohmann::json;

class FlightAdviceCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // 2 m in 2 s at 1 m: peak 2.1875 m/s and 3.76 m/s^2, so velocity needs timescale 2.1875
    // and acceleration only 1.37; motors and tilt are far inside the vehicle's limits.
    write("fast.csv", testing::restToRestCsv({{2.0, 0.0, 2.0, 1.0}}));
    write("slow.csv", testing::restToRestCsv({{6.0, 0.0, 2.0, 1.0}}));
    // Written for a relative start: on the floor, and below it (Crazyswarm's traj1 starts at
    // z = -0.325 m).
    write("ground.csv", testing::restToRestCsv({{0.5, 0.0, 0.0, 0.0}, {3.0, 0.0, 1.5, 0.0}, {0.5, 1.5, 0.0, 0.0}}));
    write("below.csv", testing::restToRestCsv({{0.5, 0.0, 0.0, -0.325}, {3.0, 0.0, 1.5, -0.325}, {0.5, 1.5, 0.0, -0.325}}));
  }
  std::string q(const std::string& name) const {
    std::string quoted(1, '\'');  // (not "'" + path: GCC 12 warns falsely about that copy)
    quoted.append(path(name)).push_back('\'');
    return quoted;
  }
  Json checkJson(const std::string& args) const {
    const auto r = runCfplan("check --json " + args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
    return Json::parse(r.out);
  }
  // A mission around one waypoint, with the vehicle given.
  std::string mission(const std::string& name, const std::string& vehicle) const {
    return write(name, "cfplan: 1\nvehicle: " + vehicle +
                           "\nworkspace: {min: [-1, -1, 0], max: [3, 1, 2.5]}\nstart: {position: [0, 0, 1]}\n"
                           "waypoints: [{id: a, position: [1.5, 0, 1]}]\n");
  }
};

TEST_F(FlightAdviceCli, InfeasibleFileGetsTheSmallestCertifiedTimescale) {
  const Json f = checkJson(q("fast.csv"))["files"][0];
  ASSERT_EQ(f["status"], "infeasible");
  ASSERT_TRUE(f["min_timescale"].is_number()) << f.dump(2);
  const double s = f["min_timescale"].get<double>();
  EXPECT_GE(s, 2.1875);  // the velocity bound: 2.1875 m/s at timescale 1
  EXPECT_LE(s, 2.19);    // rounded up to 3 digits, no further
  EXPECT_NE(f["fix"].get<std::string>().find("startTrajectory(..., timescale=2.19)"), std::string::npos) << f["fix"];
  EXPECT_NE(f["fix"].get<std::string>().find("check --timescale 2.19"), std::string::npos);
  // Certified at the value printed, and not one unit of its last digit below.
  EXPECT_EQ(runCfplan("check --timescale 2.19 " + q("fast.csv")).exit_code, 0);
  EXPECT_EQ(runCfplan("check --timescale 2.18 " + q("fast.csv")).exit_code, 1);
  // The same with --fast, whose verdicts stop before the peaks are pinned down.
  EXPECT_EQ(checkJson("--fast " + q("fast.csv"))["files"][0]["min_timescale"].get<double>(), s);
  // The text says the same.
  const auto text = runCfplan("check " + q("fast.csv"));
  EXPECT_NE(testing::unwrapped(text.out).find("fly it with startTrajectory(..., timescale=2.19) or check --timescale 2.19"), std::string::npos)
      << text.out;
}

TEST_F(FlightAdviceCli, ChecksSayWhoseLimitTheyAre) {
  const Json f = checkJson(q("fast.csv"))["files"][0];
  std::map<std::string, std::string> kinds;
  for (const auto& c : f["checks"]) kinds[c["name"].get<std::string>()] = c["kind"].get<std::string>();
  EXPECT_EQ(kinds["velocity"], "planning");
  EXPECT_EQ(kinds["acceleration"], "planning");
  EXPECT_EQ(kinds["motor_thrust_max"], "physical");
  EXPECT_EQ(kinds["motor_thrust_min"], "physical");
  EXPECT_EQ(kinds["thrust_min"], "physical");
  EXPECT_EQ(kinds["tilt"], "physical");
  EXPECT_EQ(kinds["roll_pitch_rate"], "physical");
  EXPECT_EQ(kinds["continuity"], "mission");
  // Only the chosen limits fail: the summary says the vehicle could fly it.
  const std::string summary = f["limit_summary"].get<std::string>();
  EXPECT_NE(summary.find("planning limits only"), std::string::npos) << summary;
  EXPECT_NE(summary.find("the vehicle's physical limits hold: motors"), std::string::npos) << summary;
  EXPECT_NE(runCfplan("check " + q("fast.csv")).out.find("planning  violated"), std::string::npos);
}

TEST_F(FlightAdviceCli, NoTimescaleWhenFeasibleOrWhenSlowingCannotHelp) {
  const Json feasible = checkJson(q("slow.csv"))["files"][0];
  EXPECT_EQ(feasible["status"], "feasible");
  EXPECT_TRUE(feasible["min_timescale"].is_null());
  // Leaving the workspace: slowing moves no point of the path.
  const Json out = checkJson("--mission " + q(mission("room.yaml", "cf21")) + " " + q("below.csv"))["files"][0];
  EXPECT_EQ(out["status"], "infeasible");
  EXPECT_TRUE(out["min_timescale"].is_null());
  EXPECT_NE(out["fix"].get<std::string>().find("no timescale"), std::string::npos) << out["fix"];
  // Motors capped below hover thrust (0.071 N per motor): slowing brings them to hover, not below.
  const Json motors = checkJson("--limit motor_thrust_fraction=0.5 " + q("slow.csv"))["files"][0];
  EXPECT_EQ(motors["status"], "infeasible");
  EXPECT_TRUE(motors["min_timescale"].is_null());
  EXPECT_NE(motors["fix"].get<std::string>().find("hovering needs"), std::string::npos) << motors["fix"];
  EXPECT_NE(motors["limit_summary"].get<std::string>().find("physical limits exceeded"), std::string::npos);
}

TEST_F(FlightAdviceCli, AFileOnOrBelowTheFloorLooksRelative) {
  for (const char* file : {"ground.csv", "below.csv"}) {
    const Json doc = checkJson("--limit velocity=1.2 " + q(file));
    ASSERT_EQ(doc["files"][0]["warnings"].size(), 1u) << file;
    const std::string w = doc["files"][0]["warnings"][0].get<std::string>();
    EXPECT_NE(w.find("this looks relative: fly it with --offset X,Y,Z"), std::string::npos) << w;
    // Flown with an offset it is where it belongs: no warning. Without a mission the offset
    // changes no verdict, and the summary says so.
    const Json lifted = checkJson("--limit velocity=1.2 --offset 0,0,1 " + q(file));
    EXPECT_TRUE(lifted["files"][0]["warnings"].empty());
    ASSERT_TRUE(lifted["summary"].contains("notes"));
    EXPECT_NE(lifted["summary"]["notes"][0].get<std::string>().find("translation-invariant"), std::string::npos);
    EXPECT_EQ(lifted["files"][0]["status"], doc["files"][0]["status"]);
    // simulate says it before flying (stderr) and in its JSON.
    const auto sim = runCfplan("simulate " + q(file));
    EXPECT_NE(sim.err.find("this looks relative: fly it with --offset"), std::string::npos) << sim.err;
    const Json sim_json = Json::parse(runCfplan("simulate --json " + q(file)).out);
    EXPECT_EQ(sim_json["files"][0]["warnings"].size(), 1u);
    const Json sim_lifted = Json::parse(runCfplan("simulate --json --offset 0,0,1 " + q(file)).out);
    EXPECT_TRUE(sim_lifted["files"][0]["warnings"].empty());
  }
  // Above the floor: nothing; a mission's floor counts, and a plan from the mission's own
  // start on a floor pad is absolute.
  EXPECT_TRUE(checkJson(q("slow.csv"))["files"][0]["warnings"].empty());
  EXPECT_FALSE(checkJson("--mission " + q(mission("room.yaml", "cf21")) + " " + q("ground.csv"))["files"][0]["warnings"].empty());
  EXPECT_FALSE(checkJson("--offset 0,0,1 " + q("slow.csv"))["summary"]["notes"].empty());
  EXPECT_FALSE(checkJson("--mission " + q(mission("room.yaml", "cf21")) + " --offset 0,0,1 " + q("slow.csv"))["summary"].contains("notes"));
}

TEST_F(FlightAdviceCli, SimulateFliesTheFirmwareDefaultControllerMassAndSaysWhatToSet) {
  const std::string heavy = q(mission("heavy.yaml", "{preset: cf21, mass: 0.032}"));
  const std::string set = q(mission("set.yaml", "{preset: cf21, mass: 0.032, controller_mass: 0.032}"));
  const Json stock = Json::parse(runCfplan("simulate --json --controller lee --mission " + heavy + " " + q("slow.csv")).out)["files"][0];
  const Json told = Json::parse(runCfplan("simulate --json --controller lee --mission " + set + " " + q("slow.csv")).out)["files"][0];
  const Json flag =
      Json::parse(runCfplan("simulate --json --controller lee --controller-mass 0.032 --mission " + heavy + " " + q("slow.csv")).out)["files"][0];
  // Lee has no position integral: believing 29 g it hangs 14.5 cm low.
  EXPECT_GT(stock["max_position_error_m"].get<double>(), 0.12);
  EXPECT_LT(told["max_position_error_m"].get<double>(), 0.05);
  EXPECT_EQ(told["max_position_error_m"], flag["max_position_error_m"]);
  const Json advice = stock["controller_mass_advice"];
  ASSERT_TRUE(advice.is_object()) << stock.dump(2);
  EXPECT_DOUBLE_EQ(advice["set"]["ctrlMel.mass"].get<double>(), 0.032);
  EXPECT_DOUBLE_EQ(advice["controller_mass_kg"].get<double>(), 0.029);
  EXPECT_NEAR(advice["lee_offset_m"].get<double>(), 0.145, 0.001);
  EXPECT_NE(advice["advice"].get<std::string>().find("set ctrlMel.mass = 0.032 (or ctrlLee.mass) on board"), std::string::npos);
  EXPECT_TRUE(told["controller_mass_advice"].is_null());
  EXPECT_TRUE(flag["controller_mass_advice"].is_null());
  const auto text = runCfplan("simulate --controller lee --mission " + heavy + " " + q("slow.csv"));
  EXPECT_NE(testing::unwrapped(text.out).find("the firmware default 0.029 kg is 10 % light: Lee tracks 14.5 cm low"), std::string::npos)
      << text.out;
}

TEST_F(FlightAdviceCli, SolveSaysWhatToSetOnBoard) {
  const auto r = runCfplan("solve --json --no-report " + q(mission("heavy.yaml", "{preset: cf21, mass: 0.032}")) + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json doc = Json::parse(r.out);
  ASSERT_TRUE(doc["controller_mass_advice"].is_object());
  EXPECT_DOUBLE_EQ(doc["controller_mass_advice"]["set"]["ctrlLee.mass"].get<double>(), 0.032);
  const auto same = runCfplan("solve --json --no-report " + q(mission("set.yaml", "{preset: cf21, mass: 0.032, controller_mass: 0.032}")) +
                              " -o " + q("out2"));
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_TRUE(Json::parse(same.out)["controller_mass_advice"].is_null());
  // The planned JSON trajectory carries the setting, so simulate without the mission flies it too.
  const Json flown = Json::parse(runCfplan("simulate --json --controller lee " + q("out2/set.json")).out);
  ASSERT_EQ(flown["files"][0]["status"], "tracked") << flown.dump(2);
  EXPECT_TRUE(flown["files"][0]["controller_mass_advice"].is_null()) << flown.dump(2);
  const Json stock = Json::parse(runCfplan("simulate --json --controller lee " + q("out/heavy.json")).out);
  EXPECT_TRUE(stock["files"][0]["controller_mass_advice"].is_object()) << stock.dump(2);
}

TEST_F(FlightAdviceCli, BadControllerMassIsInvalidInput) {
  const auto r = runCfplan("validate " + q(mission("bad.yaml", "{preset: cf21, controller_mass: -0.03}")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE((r.out + r.err).find("vehicle.controller_mass"), std::string::npos) << r.out << r.err;
  const auto flag = runCfplan("simulate --controller-mass 0 " + q("slow.csv"));
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_NE(flag.err.find("--controller-mass"), std::string::npos) << flag.err;
}

TEST_F(FlightAdviceCli, PlotTakesAnOffset) {
  const auto r = runCfplan("plot --offset 0,0,1 " + q("ground.csv") + " -o " + q("p.svg"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto bad = runCfplan("plot --offset 0,1 " + q("ground.csv") + " -o " + q("p.svg"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--offset"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace cfplan
