// End-to-end `cfplan check`: verdicts, exit codes, JSON and JUnit XML.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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

// A rest-to-rest straight line of length L over T seconds along x at z = 1 (peak speed
// 2.1875 L / T), as a Crazyswarm CSV.
std::string lineCsv(double L, double T) { return testing::restToRestCsv({{T, 0.0, L, 1.0}}); }

class CheckCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write("slow.csv", lineCsv(2.0, 6.0));   // peak 0.73 m/s
    write("fast.csv", lineCsv(2.0, 1.0));   // peak 4.4 m/s, 15 m/s^2
    write("broken.csv", "duration,x^0\n1.0,2,3\n");
  }
};

TEST_F(CheckCli, FeasibleFileExitsZeroAndReportsEveryCheck) {
  auto r = runCfplan("check --json '" + path("slow.csv") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["files"].size(), 1u);
  EXPECT_EQ(doc["files"][0]["status"], "feasible");
  bool saw_velocity = false;
  for (const auto& c : doc["files"][0]["checks"]) {
    EXPECT_TRUE(c.contains("name") && c.contains("peak") && c.contains("limit") && c.contains("time_s") && c.contains("ok"));
    EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
    if (c["name"] == "velocity") {
      saw_velocity = true;
      EXPECT_NEAR(c["peak"].get<double>(), 2.1875 * 2.0 / 6.0, 1e-3);
    }
  }
  EXPECT_TRUE(saw_velocity);
}

TEST_F(CheckCli, InfeasibleFileExitsOneWithAWitness) {
  auto r = runCfplan("check --json '" + path("fast.csv") + "'");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["files"][0]["status"], "infeasible");
  for (const auto& c : doc["files"][0]["checks"]) {
    if (c["name"] == "velocity") {
      EXPECT_FALSE(c["ok"].get<bool>());
      EXPECT_EQ(c["verdict"], "violated");
      EXPECT_NEAR(c["time_s"].get<double>(), 0.5, 0.01);
      EXPECT_GT(c["attained"].get<double>(), c["limit"].get<double>());
    }
  }
}

TEST_F(CheckCli, UnreadableInputExitsTwoButTheOthersAreStillChecked) {
  auto r = runCfplan("check --json -j 2 '" + path("slow.csv") + "' '" + path("broken.csv") + "' '" + path("fast.csv") + "' '" +
                     path("missing.csv") + "'");
  EXPECT_EQ(r.exit_code, 2);
  auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["files"].size(), 4u);
  EXPECT_EQ(doc["files"][0]["status"], "feasible");
  EXPECT_EQ(doc["files"][1]["status"], "error");
  EXPECT_NE(doc["files"][1]["message"].get<std::string>().find("broken.csv"), std::string::npos);
  EXPECT_EQ(doc["files"][2]["status"], "infeasible");
  EXPECT_EQ(doc["files"][3]["status"], "error");
  EXPECT_EQ(doc["summary"]["error"], 2);
}

TEST_F(CheckCli, TimescaleSlowsAFastFileDownUntilItIsFeasible) {
  // At timescale 6 the 1 s line takes 6 s, like slow.csv.
  EXPECT_EQ(runCfplan("check --quiet --timescale 6 '" + path("fast.csv") + "'").exit_code, 0);
  EXPECT_EQ(runCfplan("check --quiet --timescale 0.5 '" + path("slow.csv") + "'").exit_code, 1);
}

TEST_F(CheckCli, CompressedFilesOnlyPlayAtTimescaleOne) {
  ASSERT_EQ(runCfplan("export --quiet '" + path("slow.csv") + "' --to compressed -o '" + path("slow.compressed") + "'").exit_code, 0);
  EXPECT_EQ(runCfplan("check --quiet '" + path("slow.compressed") + "'").exit_code, 0);
  auto r = runCfplan("check --timescale 2 '" + path("slow.compressed") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("timescale 1"), std::string::npos) << r.err;
}

TEST_F(CheckCli, LimitOverridesAndTheirErrors) {
  EXPECT_EQ(runCfplan("check --quiet --limit velocity=0.5 '" + path("slow.csv") + "'").exit_code, 1);
  EXPECT_EQ(runCfplan("check --quiet --limit velocity=5 --limit acceleration=20 --limit tilt=1.5 --limit roll_pitch_rate=20 "
                      "--vehicle cf21bl '" + path("fast.csv") + "'")
                .exit_code,
            0);
  auto bad = runCfplan("check --limit speed=1 '" + path("slow.csv") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("speed"), std::string::npos);
  EXPECT_EQ(runCfplan("check --limit velocity=-1 '" + path("slow.csv") + "'").exit_code, 2);
  EXPECT_EQ(runCfplan("check --vehicle cf9 '" + path("slow.csv") + "'").exit_code, 2);
}

TEST_F(CheckCli, MissionLimitsApply) {
  write("strict.yaml", "cfplan: 1\nlimits: {velocity: 0.3}\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1, 0, 1]}]\n");
  EXPECT_EQ(runCfplan("check --quiet --mission '" + path("strict.yaml") + "' '" + path("slow.csv") + "'").exit_code, 1);
  EXPECT_EQ(runCfplan("check --quiet --mission '" + path("nope.yaml") + "' '" + path("slow.csv") + "'").exit_code, 2);
}

TEST_F(CheckCli, JunitReportHasOneTestcasePerFileAndFailureDetails) {
  const std::string xml_path = path("report.xml");
  auto r = runCfplan("check --quiet --junit '" + xml_path + "' '" + path("slow.csv") + "' '" + path("fast.csv") + "' '" +
                     path("broken.csv") + "'");
  EXPECT_EQ(r.exit_code, 2);
  std::ifstream in(xml_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  ASSERT_FALSE(xml.empty());
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = xml.find(needle); at != std::string::npos; at = xml.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<testsuites"), 1u);
  EXPECT_EQ(count("</testsuites>"), 1u);
  EXPECT_EQ(count("<testsuite "), 1u);
  EXPECT_EQ(count("<testcase "), 3u);
  EXPECT_EQ(count("<failure "), 1u);
  EXPECT_EQ(count("<error "), 1u);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("velocity violated"), std::string::npos);
  // The feasible file's testcase closes itself; the other two have bodies.
  EXPECT_EQ(count("</testcase>"), 2u);
  EXPECT_EQ(count("</failure>"), 1u);
}

TEST_F(CheckCli, HumanTableGoesToStdout) {
  auto r = runCfplan("check '" + path("fast.csv") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("infeasible"), std::string::npos);
  EXPECT_NE(r.out.find("velocity"), std::string::npos);
  EXPECT_NE(r.out.find("violated"), std::string::npos);
}

// A banking turn with a slow yaw, one piece: its body yaw rate differs between the
// firmware's x_C attitude and the seed's y_C attitude.
std::string bankingTurnCsv() {
  const double x[8] = {0, 1.2, 0, -0.45, 0.1, 0, 0, 0}, y[8] = {0, 0, 1.4, -0.3, -0.12, 0.02, 0, 0},
               z[8] = {1, 0, 0.2, -0.05, 0, 0, 0, 0}, yaw[8] = {0.4, 0.6, -0.2, 0, 0, 0, 0, 0};
  std::ostringstream s;
  s.precision(17);
  s << "duration";
  for (const char* a : {"x", "y", "z", "yaw"})
    for (int i = 0; i < 8; ++i) s << "," << a << "^" << i;
  s << "\n2";
  for (const double* axis : {x, y, z, yaw})
    for (int i = 0; i < 8; ++i) s << "," << axis[i];
  s << "\n";
  return s.str();
}

double yawRatePeak(const std::string& json) {
  const auto doc = nlohmann::json::parse(json);
  for (const auto& c : doc["files"][0]["checks"]) {
    if (c["name"] == "yaw_rate") return c["peak"].get<double>();
  }
  return -1;
}

TEST_F(CheckCli, CertifiesTheFirmwaresHeadingByDefaultAndTheSeedsOnRequest) {
  write("turn.csv", bankingTurnCsv());
  const std::string loose = " --limit tilt=1.5 --limit acceleration=100 --limit velocity=100 --limit roll_pitch_rate=100 ";
  auto fw = runCfplan("check --json" + loose + "--limit yaw_rate=100 '" + path("turn.csv") + "'");
  auto seed = runCfplan("check --json --heading seed" + loose + "--limit yaw_rate=100 '" + path("turn.csv") + "'");
  ASSERT_EQ(fw.exit_code, 0) << fw.out << fw.err;
  ASSERT_EQ(seed.exit_code, 0) << seed.err;
  EXPECT_EQ(nlohmann::json::parse(fw.out)["files"][0]["heading"], "firmware");
  EXPECT_EQ(nlohmann::json::parse(seed.out)["files"][0]["heading"], "seed");
  const double p_fw = yawRatePeak(fw.out), p_seed = yawRatePeak(seed.out);
  ASSERT_GT(std::abs(p_fw - p_seed), 0.05 * std::max(p_fw, p_seed)) << p_fw << " " << p_seed;
  std::ostringstream mid;
  mid << " --limit yaw_rate=" << 0.5 * (p_fw + p_seed) << " ";
  const auto at_mid_fw = runCfplan("check --quiet" + loose + mid.str() + "'" + path("turn.csv") + "'");
  const auto at_mid_seed = runCfplan("check --quiet --heading seed" + loose + mid.str() + "'" + path("turn.csv") + "'");
  EXPECT_EQ(at_mid_fw.exit_code, p_fw > p_seed ? 1 : 0) << at_mid_fw.err;
  EXPECT_EQ(at_mid_seed.exit_code, p_seed > p_fw ? 1 : 0) << at_mid_seed.err;
  EXPECT_EQ(runCfplan("check --heading zyx '" + path("turn.csv") + "'").exit_code, 2);
}

TEST_F(CheckCli, FastGivesTheSameVerdictsWithPeaksThatStillBoundTheRefinedOnes) {
  for (const char* name : {"slow.csv", "fast.csv"}) {
    const auto refined = runCfplan("check --json '" + path(name) + "'");
    const auto fast = runCfplan("check --json --fast '" + path(name) + "'");
    ASSERT_EQ(fast.exit_code, refined.exit_code) << name << fast.err;
    const nlohmann::json a = nlohmann::json::parse(refined.out), b = nlohmann::json::parse(fast.out);
    const nlohmann::json& checks_a = a["files"][0]["checks"];
    const nlohmann::json& checks_b = b["files"][0]["checks"];
    ASSERT_EQ(checks_a.size(), checks_b.size());
    for (std::size_t k = 0; k < checks_a.size(); ++k) {
      EXPECT_EQ(checks_a[k]["verdict"], checks_b[k]["verdict"]) << name << " " << checks_a[k]["name"];
      if (checks_a[k]["verdict"] != "satisfied" || checks_a[k]["name"] == "continuity") continue;
      const bool lower = checks_a[k]["name"] == "thrust_min" || checks_a[k]["name"] == "motor_thrust_min";
      const double refined_peak = checks_a[k]["peak"], fast_peak = checks_b[k]["peak"];
      if (lower) EXPECT_LE(fast_peak, refined_peak + 1e-12) << name << " " << checks_a[k]["name"];
      else EXPECT_GE(fast_peak, refined_peak - 1e-12) << name << " " << checks_a[k]["name"];
    }
  }
}

// A CI matrix of N jobs, each given the same files (here in a different order per job, as
// different shells may expand a glob), must check every file exactly once.
TEST_F(CheckCli, ShardsOfOneFleetCoverEveryFileExactlyOnce) {
  std::vector<std::string> names;
  for (const char* n : {"b.csv", "a10.csv", "a2.csv", "C.csv", "a1.csv", "z.csv", "m.csv"}) {
    write(n, lineCsv(2.0, 6.0));
    names.push_back(path(n));
  }
  for (std::size_t count : {1u, 2u, 3u, 4u, 7u, 9u}) {
    std::map<std::string, int> seen;
    for (std::size_t index = 1; index <= count; ++index) {
      std::vector<std::string> given = names;
      std::rotate(given.begin(), given.begin() + static_cast<std::ptrdiff_t>(index % given.size()), given.end());
      std::string args = "check --json --shard " + std::to_string(index) + "/" + std::to_string(count);
      for (const auto& g : given) args += " '" + g + "'";
      const auto r = runCfplan(args);
      ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.out << r.err;
      const nlohmann::json doc = nlohmann::json::parse(r.out);
      const nlohmann::json& files = doc["files"];
      // Round-robin over the sorted paths: every shard has floor or ceil of 7 / N files.
      EXPECT_LE(files.size(), (names.size() + count - 1) / count) << args;
      EXPECT_GE(files.size(), names.size() / count) << args;
      for (const auto& f : files) ++seen[f["file"].get<std::string>()];
      const nlohmann::json& shard = doc["summary"]["shard"];
      EXPECT_EQ(shard["index"], index);
      EXPECT_EQ(shard["count"], count);
      EXPECT_EQ(shard["files_given"], names.size());
      EXPECT_EQ(shard["skipped"].get<std::size_t>() + files.size(), names.size());
      EXPECT_EQ(doc["summary"]["files"], files.size());
    }
    ASSERT_EQ(seen.size(), names.size()) << "N = " << count;
    for (const auto& [file, times] : seen) EXPECT_EQ(times, 1) << file << " with N = " << count;
  }
}

TEST_F(CheckCli, ShardCombinesWithJunitAndTellsInText) {
  const std::string xml_path = path("shard.xml");
  const auto r = runCfplan("check --shard 2/2 -j 1 --junit '" + xml_path + "' '" + path("slow.csv") + "' '" + path("fast.csv") + "'");
  // Sorted, fast.csv is shard 1's and slow.csv shard 2's.
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("slow.csv: feasible"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("fast.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shard 2/2: checked 1 of 2 files given (1 left to the other shards)"), std::string::npos) << r.out;
  const std::string xml = testing::slurp(xml_path);
  EXPECT_NE(xml.find("tests=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("slow.csv"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("fast.csv"), std::string::npos) << xml;
}

TEST_F(CheckCli, MalformedShardIsAUsageErrorBeforeAnyCheck) {
  for (const char* spec : {"0/3", "4/3", "a/b", "3", "1/0", "/3", "1/", "-1/3", "+1/3", " 1/3", "1/3/4", "99999999999/99999999999"}) {
    const auto r = runCfplan(std::string("check --json --shard '") + spec + "' '" + path("slow.csv") + "'");
    EXPECT_EQ(r.exit_code, 2) << spec << "\n" << r.out << r.err;
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    const std::string message = doc["error"]["message"];
    EXPECT_NE(message.find("--shard"), std::string::npos) << message;
    EXPECT_NE(message.find("1 <= K <= N"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace cfplan
