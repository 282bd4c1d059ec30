// End-to-end fleets: `check --fleet`, fleet manifests, `simulate --fleet`, `info` and `plot`.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/crazyswarm_csv.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

using testing::runCfplan;
using Json = nlohmann::json;

using testing::Move;
using testing::movesCsv;

class FleetCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // a flies along x; b along y half a metre aside (closest 0.354 m: scaled 2.946); c along
    // y through a's path 0.3 m above it (scaled 1.0 at the same moment).
    write("a.csv", movesCsv({{5.0, {-1, 0, 1}, {1, 0, 1}}}));
    write("b.csv", movesCsv({{5.0, {0.5, -1, 1}, {0.5, 1, 1}}}));
    write("c.csv", movesCsv({{5.0, {0, -1, 1.3}, {0, 1, 1.3}}}));
    write("low.csv", movesCsv({{3.0, {0, 0, 1}, {0, 0, 1}}}));
    write("high.csv", movesCsv({{3.0, {0, 0, 1.6}, {0, 0, 1.6}}}));
    write("higher.csv", movesCsv({{3.0, {0, 0, 1.5}, {0, 0, 1.5}}}));
  }
  // Quoted for the shell (append: GCC 12 warns falsely of -Wrestrict on "'" + s).
  std::string q(const std::string& name) const { return std::string(1, '\'').append(path(name)).append(1, '\''); }
};

TEST_F(FleetCli, CrossingSideBySideIsSeparated) {
  const auto r = runCfplan("check --json --fleet " + q("a.csv") + " " + q("b.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  const Json& s = doc["fleet"]["separation"];
  EXPECT_EQ(doc["fleet"]["status"], "feasible");
  EXPECT_EQ(s["verdict"], "satisfied");
  EXPECT_NEAR(s["attained"].get<double>(), std::sqrt(0.125) / 0.12, 1e-4);
  EXPECT_LE(s["peak"].get<double>(), s["attained"].get<double>());
  EXPECT_NEAR(s["euclidean_m"].get<double>(), std::sqrt(0.125), 1e-4);
  EXPECT_EQ(s["limit"], 2.0);
  EXPECT_EQ(s["radii_m"], Json::array({0.12, 0.12, 0.30}));
  EXPECT_EQ(s["pair"][0], path("a.csv"));
  EXPECT_EQ(doc["fleet"]["pairs"].size(), 1u);
  EXPECT_EQ(doc["files"].size(), 2u);  // each drone is still checked alone
}

TEST_F(FleetCli, CrossingInTheDownwashIsViolatedWithItsPairAndTime) {
  const auto r = runCfplan("check --json --fleet " + q("a.csv") + " " + q("b.csv") + " " + q("c.csv"));
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  const Json& s = doc["fleet"]["separation"];
  EXPECT_EQ(doc["fleet"]["status"], "infeasible");
  EXPECT_NEAR(s["attained"].get<double>(), 1.0, 1e-4);
  EXPECT_NEAR(s["time_s"].get<double>(), 2.5, 1e-3);  // halfway: both at the crossing
  EXPECT_NEAR(s["euclidean_m"].get<double>(), 0.3, 1e-4);
  EXPECT_EQ(s["pair"], Json::array({path("a.csv"), path("c.csv")}));
  // Text: the verdict and the worst pair first.
  const auto t = runCfplan("check --fleet " + q("a.csv") + " " + q("b.csv") + " " + q("c.csv"));
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.out.find("fleet: infeasible"), std::string::npos) << t.out;
  const auto first = t.out.find(path("a.csv") + " / " + path("c.csv"));
  EXPECT_NE(first, std::string::npos) << t.out;
}

TEST_F(FleetCli, OneAboveAnotherAtSixtyCentimetresIsTheLimit) {
  EXPECT_EQ(runCfplan("check --fleet " + q("low.csv") + " " + q("high.csv")).exit_code, 0);
  EXPECT_EQ(runCfplan("check --fleet " + q("low.csv") + " " + q("higher.csv")).exit_code, 1);
  // A smaller ellipsoid lets 0.5 m pass; a margin makes 0.6 m too close.
  EXPECT_EQ(runCfplan("check --fleet --separation 0.12,0.25 " + q("low.csv") + " " + q("higher.csv")).exit_code, 0);
  EXPECT_EQ(runCfplan("check --fleet --separation-margin 0.01 " + q("low.csv") + " " + q("high.csv")).exit_code, 1);
}

TEST_F(FleetCli, SeparationFlagsAreValidated) {
  for (const std::string bad : {"0.12", "0.1,0.2,0.3,0.4", "a,b", "-1,0.3", "0.12,0"}) {
    const auto r = runCfplan("check --fleet --separation " + bad + " " + q("a.csv") + " " + q("b.csv"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--separation"), std::string::npos) << r.err;
  }
  EXPECT_EQ(runCfplan("check --separation 0.1,0.3 " + q("a.csv")).exit_code, 2);  // not a fleet
  EXPECT_EQ(runCfplan("check --fleet --separation-margin -1 " + q("a.csv") + " " + q("b.csv")).exit_code, 2);
}

TEST_F(FleetCli, JunitHasOneTestCasePerPair) {
  const auto r = runCfplan("check --fleet --junit " + q("j.xml") + " " + q("a.csv") + " " + q("b.csv") + " " + q("c.csv"));
  EXPECT_EQ(r.exit_code, 1);
  const std::string xml = read("j.xml");
  std::size_t cases = 0;
  for (auto p = xml.find("classname=\"cfplan.fleet\""); p != std::string::npos; p = xml.find("classname=\"cfplan.fleet\"", p + 1)) ++cases;
  EXPECT_EQ(cases, 3u);
  EXPECT_NE(xml.find("<testsuite name=\"cfplan.fleet\" tests=\"3\" failures=\"1\""), std::string::npos) << xml;
}

TEST_F(FleetCli, ManifestStartDelaysAndRelativeStarts) {
  // c waits 5 s at its first point (0, -1, 1.3) while a flies; a's path passes 1 m away then.
  write("crossing.fleet.json", R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [
      {"id": "cf1", "files": {"csv": "a.csv"}},
      {"id": "cf2", "files": {"csv": "c.csv"}, "start_delay_s": 5.0, "group_mask": 2}]})");
  const auto r = runCfplan("check --json " + q("crossing.fleet.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json doc = Json::parse(r.out);
  EXPECT_EQ(doc["fleet"]["status"], "feasible");
  EXPECT_EQ(doc["files"][1]["id"], "cf2");
  EXPECT_EQ(doc["fleet"]["separation"]["pair"], Json::array({"cf1", "cf2"}));
  // Without the delay they meet: the same files, started together.
  write("together.fleet.json", R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [
      {"id": "cf1", "files": {"csv": "a.csv"}}, {"id": "cf2", "files": {"csv": "c.csv"}}]})");
  EXPECT_EQ(runCfplan("check " + q("together.fleet.json")).exit_code, 1);
  // A relative start 2 m up moves cf2 out of the downwash.
  write("lifted.fleet.json", R"({"format": "cfplan-fleet-manifest", "version": 1, "separation": {"radii_m": [0.12, 0.12, 0.3]},
      "drones": [{"id": "cf1", "files": {"csv": "a.csv"}}, {"id": "cf2", "files": {"csv": "c.csv"}, "offset_m": [0, 0, 2]}]})");
  EXPECT_EQ(runCfplan("check " + q("lifted.fleet.json")).exit_code, 0);
  write("from.fleet.json", R"({"format": "cfplan-fleet-manifest", "version": 1,
      "drones": [{"id": "cf1", "files": {"csv": "a.csv"}}, {"id": "cf2", "files": {"csv": "c.csv"}, "start_position_m": [0, -1, 3.3]}]})");
  EXPECT_EQ(runCfplan("check " + q("from.fleet.json")).exit_code, 0);
}

TEST_F(FleetCli, BrokenManifestsNameTheFieldAndExitTwo) {
  struct Case {
    std::string json, field;
  };
  const std::vector<Case> cases = {
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "a.csv"}, "colour": 1}]})", "drones[0].colour"},
      {R"({"format": "cfplan-fleet-manifest", "version": 2, "drones": []})", "version"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "../a.csv"}}]})", "drones[0].files.csv"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "/etc/passwd"}}]})", "drones[0].files.csv"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "a.csv"}}, {"id": "a", "files": {"csv": "b.csv"}}]})", "drones[1].id"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "a.csv"}, "start_delay_s": -1}]})", "drones[0].start_delay_s"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "a.csv"}, "group_mask": 300}]})", "drones[0].group_mask"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "a.csv"}, "fly": "poly4d"}]})", "drones[0].fly"},
      {R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [{"id": "a", "files": {"csv": "missing.csv"}}]})", "missing.csv"},
  };
  for (const Case& c : cases) {
    write("bad.fleet.json", c.json);
    const auto r = runCfplan("check " + q("bad.fleet.json"));
    EXPECT_EQ(r.exit_code, 2) << c.json << "\n" << r.out << r.err;
    EXPECT_NE((r.out + r.err).find(c.field), std::string::npos) << c.field << ": " << r.out << r.err;
  }
}

TEST_F(FleetCli, Poly4dFlownInFloat32AgreesWithTheCsv) {
  ASSERT_EQ(runCfplan("export " + q("a.csv") + " --to poly4d -o " + q("a.poly4d")).exit_code, 0);
  ASSERT_EQ(runCfplan("export " + q("b.csv") + " --to poly4d -o " + q("b.poly4d")).exit_code, 0);
  const Json csv = Json::parse(runCfplan("check --json --fleet " + q("a.csv") + " " + q("b.csv")).out);
  const Json bin = Json::parse(runCfplan("check --json --fleet " + q("a.poly4d") + " " + q("b.poly4d")).out);
  const double dc = csv["fleet"]["separation"]["attained"], db = bin["fleet"]["separation"]["attained"];
  EXPECT_NEAR(dc, db, 1e-5);  // float32 rounding moves the curve by micrometres
  EXPECT_EQ(bin["fleet"]["status"], "feasible");
}

TEST_F(FleetCli, SimulateReportsTheFlownSeparation) {
  // Parallel lines 0.3 m apart side by side: planned 2.5 apart, flown a little less.
  write("p1.csv", movesCsv({{5.0, {-1, 0, 1}, {1, 0, 1}}}));
  write("p2.csv", movesCsv({{5.0, {-1, 0.3, 1}, {1, 0.3, 1}}}));
  write("p3.csv", movesCsv({{5.0, {-1, 0.2, 1}, {1, 0.2, 1}}}));
  const auto ok = runCfplan("simulate --json --fleet " + q("p1.csv") + " " + q("p2.csv"));
  ASSERT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  const Json doc = Json::parse(ok.out);
  EXPECT_EQ(doc["fleet"]["status"], "separated");
  const double flown = doc["fleet"]["flown_separation"]["minimum"];
  EXPECT_NEAR(flown, 0.3 / 0.12, 0.2);
  const auto close = runCfplan("simulate --json --fleet " + q("p1.csv") + " " + q("p3.csv"));
  EXPECT_EQ(close.exit_code, 1) << close.out << close.err;
  EXPECT_EQ(Json::parse(close.out)["fleet"]["status"], "too_close");
}

TEST_F(FleetCli, InfoAndPlotReadAFleetManifest) {
  write("two.fleet.json", R"({"format": "cfplan-fleet-manifest", "version": 1, "drones": [
      {"id": "cf1", "files": {"csv": "a.csv"}}, {"id": "cf2", "files": {"csv": "b.csv"}, "start_delay_s": 1.5, "timescale": 2}]})");
  const auto info = runCfplan("info --json " + q("two.fleet.json"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const Json doc = Json::parse(info.out);
  ASSERT_EQ(doc["fleet"]["drones"].size(), 2u);
  EXPECT_EQ(doc["fleet"]["drones"][1]["id"], "cf2");
  EXPECT_DOUBLE_EQ(doc["fleet"]["drones"][1]["duration_s"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(doc["fleet"]["duration_s"].get<double>(), 11.5);
  const auto plot = runCfplan("plot " + q("two.fleet.json") + " -o " + q("two.svg"));
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_NE(read("two.svg").find("<svg"), std::string::npos);
}

TEST_F(FleetCli, JunitAndReportAppearTogetherOrNotAtAll) {
  // The report cannot be written (its folder would be inside a file): exit 4, and no JUnit
  // file saying every pair passed.
  const auto r = runCfplan("check --fleet --junit " + q("j.xml") + " --report " + q("a.csv") + "/r.html " + q("a.csv") + " " + q("b.csv"));
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("j.xml")));
  // A flag where a file name belongs is a usage error, not a file called "--json".
  const auto j = runCfplan("check --junit --json " + q("a.csv"));
  EXPECT_EQ(j.exit_code, 2) << j.out << j.err;
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(CFPLAN_SOURCE_DIR) / "--json"));
  const auto n = runCfplan("check -j -1 " + q("a.csv"));
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_LT(n.err.size(), 300u) << n.err;  // no 309-digit number
}

TEST_F(FleetCli, TheReportTitleCarriesTheFleetsVerdict) {
  // Every file is feasible alone; the fleet is not: the page must say so.
  const auto bad = runCfplan("check --fleet --report " + q("bad.html") + " " + q("a.csv") + " " + q("b.csv") + " " + q("c.csv"));
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  const std::string page = testing::slurp(path("bad.html"));
  EXPECT_NE(page.find("the fleet: too close (closest "), std::string::npos);
  const auto good = runCfplan("check --fleet --report " + q("good.html") + " " + q("a.csv") + " " + q("b.csv"));
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(testing::slurp(path("good.html")).find("the fleet: separated (closest "), std::string::npos);
}

}  // namespace
}  // namespace cfplan
