// End-to-end: the built binary on the bundled and the broken missions.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

TEST(CfplanCli, PrintsVersionAndHelpWithExitCodeZero) {
  auto v = runCfplan("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("cfplan "), std::string::npos);
  auto h = runCfplan("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("validate"), std::string::npos);
  auto sub = runCfplan("validate --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("MISSION"), std::string::npos);
}

TEST(CfplanCli, UsageErrorsExitWithCodeTwo) {
  EXPECT_EQ(runCfplan("").exit_code, 2);
  EXPECT_EQ(runCfplan("frobnicate").exit_code, 2);
  EXPECT_EQ(runCfplan("validate").exit_code, 2);
  EXPECT_EQ(runCfplan("validate --no-such-flag missions/demo.yaml").exit_code, 2);
}

TEST(CfplanCli, ValidatesEveryBundledMission) {
  for (const auto& e : fs::directory_iterator(fs::path(CFPLAN_SOURCE_DIR) / "missions")) {
    if (e.path().extension() != ".yaml") continue;
    auto r = runCfplan("validate '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 0) << e.path() << "\n" << r.err;
    EXPECT_NE(r.out.find(": valid"), std::string::npos) << r.out;
  }
}

TEST(CfplanCli, RejectsEveryBrokenMissionWithCodeTwoAndTheKeyPath) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(CFPLAN_TESTS_DIR) / "missions" / "broken")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const std::string key = first.substr(first.find("key=") + 4, first.find(" line=") - first.find("key=") - 4);
    auto r = runCfplan("validate '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 2) << e.path();
    EXPECT_NE(r.err.find(e.path().string() + ":"), std::string::npos) << r.err;
    if (!key.empty()) {
      EXPECT_NE(r.err.find(key + ": "), std::string::npos) << e.path() << "\n" << r.err;
    }
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
  EXPECT_GE(count, 25);
}

// Missions whose every key is fine but whose points sit in or too near an obstacle:
// validate (like solve) refuses them, naming the point, with its key path and line.
TEST(CfplanCli, RejectsMissionPointsInsideOrTooNearObstacles) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(CFPLAN_TESTS_DIR) / "missions" / "broken_geometry")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const auto key_at = first.find("key="), line_at = first.find(" line=");
    ASSERT_NE(line_at, std::string::npos) << e.path();
    const std::string key = first.substr(key_at + 4, line_at - key_at - 4);
    const std::string line = first.substr(line_at + 6);
    auto r = runCfplan("validate '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 2) << e.path();
    EXPECT_NE(r.err.find(e.path().string() + ":" + line + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(key + ": "), std::string::npos) << r.err;
  }
  EXPECT_GE(count, 2);
}

TEST(CfplanCli, ValidateJsonIsTheOnlyThingOnStdout) {
  auto r = runCfplan("validate --json missions/demo.yaml tests/missions/broken/duplicate_id.yaml");
  EXPECT_EQ(r.exit_code, 2);
  nlohmann::json doc = nlohmann::json::parse(r.out);  // throws (fails the test) on anything but JSON
  ASSERT_EQ(doc["files"].size(), 2u);
  EXPECT_TRUE(doc["files"][0]["valid"].get<bool>());
  EXPECT_EQ(doc["files"][0]["summary"]["waypoints"]["total"], 20);
  EXPECT_EQ(doc["files"][0]["summary"]["waypoints"]["by_priority"]["2"], 10);
  EXPECT_FALSE(doc["files"][1]["valid"].get<bool>());
  EXPECT_EQ(doc["files"][1]["diagnostics"][0]["key"], "waypoints[1].id");
  EXPECT_EQ(doc["files"][1]["diagnostics"][0]["line"], 6);
  EXPECT_EQ(doc["summary"]["invalid"], 1);
}

TEST(CfplanCli, QuietValidatePrintsNothingForAValidMission) {
  auto r = runCfplan("validate --quiet missions/figure8.yaml");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace cfplan
