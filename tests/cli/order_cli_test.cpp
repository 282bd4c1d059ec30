// End-to-end: `cfplan order` on the bundled missions and on small missions written here.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::runCfplan;

// Writes a mission into a fresh folder and returns its path.
std::string writeMission(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("cfplan-order-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  return file.string();
}

// Four waypoints on a line at x = 1..4 (given out of order), start at the origin.
std::string lineMission(const std::string& finish, const std::string& extra = "") {
  return "cfplan: 1\n"
         "start: {position: [0, 0, 1]}\n"
         "finish: " + finish + "\n"
         "waypoints:\n"
         "  - {id: c, position: [3, 0, 1]" + extra + "}\n"
         "  - {id: a, position: [1, 0, 1]}\n"
         "  - {id: d, position: [4, 0, 1]}\n"
         "  - {id: b, position: [2, 0, 1]}\n";
}

TEST(CfplanOrder, JsonListsEveryWaypointOnceWithClassesInPriorityOrder) {
  auto r = runCfplan("order --json missions/inventory.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("order") && j.contains("length_m") && j.contains("classes"));
  std::vector<std::string> from_classes;
  double sum = j.at("final_leg_m").get<double>();
  int last_priority = 0;
  for (const auto& c : j.at("classes")) {
    EXPECT_GT(c.at("priority").get<int>(), last_priority);
    last_priority = c.at("priority").get<int>();
    for (const auto& id : c.at("order")) from_classes.push_back(id.get<std::string>());
    sum += c.at("length_m").get<double>();
  }
  EXPECT_EQ(last_priority, 3);
  const auto order = j.at("order").get<std::vector<std::string>>();
  EXPECT_EQ(order, from_classes);
  EXPECT_EQ(std::set<std::string>(order.begin(), order.end()).size(), order.size());
  EXPECT_EQ(order.size(), 63u);
  ASSERT_TRUE(j.at("lower_bound_m").is_number());
  EXPECT_LE(j.at("lower_bound_m").get<double>(), j.at("length_m").get<double>());
  EXPECT_NEAR(sum, j.at("length_m").get<double>(), 1e-9);
}

TEST(CfplanOrder, SameSeedGivesByteIdenticalJson) {
  auto a = runCfplan("order --json --seed 5 missions/demo.yaml");
  auto b = runCfplan("order --json --seed 5 missions/demo.yaml");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(json::parse(a.out).at("seed").get<int>(), 5);
}

TEST(CfplanOrder, AsGivenKeepsTheListOrder) {
  auto r = runCfplan("order --json missions/figure8.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("order").get<std::vector<std::string>>(),
            (std::vector<std::string>{"p1", "p2", "p3", "p4", "p5", "p6", "p7"}));
  EXPECT_EQ(j.at("mode"), "as_given");
}

TEST(CfplanOrder, EachFinishModeGivesTheShortestRoute) {
  auto open = runCfplan("order --json '" + writeMission("open", lineMission("last")) + "'");
  ASSERT_EQ(open.exit_code, 0) << open.err;
  auto j = json::parse(open.out);
  EXPECT_EQ(j.at("order").get<std::vector<std::string>>(), (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_NEAR(j.at("length_m").get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(j.at("final_leg_m").get<double>(), 0.0, 1e-12);

  auto home = runCfplan("order --json '" + writeMission("home", lineMission("start")) + "'");
  ASSERT_EQ(home.exit_code, 0) << home.err;
  EXPECT_NEAR(json::parse(home.out).at("length_m").get<double>(), 8.0, 1e-9);

  auto fixed = runCfplan("order --json '" + writeMission("fixed", lineMission("{position: [6, 0, 1]}")) + "'");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  j = json::parse(fixed.out);
  EXPECT_EQ(j.at("order").get<std::vector<std::string>>(), (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_NEAR(j.at("length_m").get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j.at("final_leg_m").get<double>(), 2.0, 1e-9);
}

TEST(CfplanOrder, PriorityOverridesDistance) {
  // c (x = 3) has priority 1, the rest priority 2: c first, then the others from near to far.
  std::string text = lineMission("last", ", priority: 1");
  for (const std::string id : {"a", "d", "b"}) {
    const auto at = text.find("{id: " + id + ",");
    const auto close = text.find('}', at);
    text.insert(close, ", priority: 2");
  }
  auto r = runCfplan("order --json '" + writeMission("prio", text) + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("order").get<std::vector<std::string>>(), (std::vector<std::string>{"c", "d", "b", "a"}));
  EXPECT_NEAR(j.at("length_m").get<double>(), 3.0 + 1.0 + 2.0 + 1.0, 1e-9);
  ASSERT_EQ(j.at("classes").size(), 2u);
  EXPECT_NEAR(j.at("classes")[0].at("length_m").get<double>(), 3.0, 1e-9);
}

TEST(CfplanOrder, TextOutputShowsOrderLengthAndClasses) {
  auto r = runCfplan("order missions/demo.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("order"), std::string::npos);
  EXPECT_NE(r.out.find("length"), std::string::npos);
  EXPECT_NE(r.out.find("priority 1"), std::string::npos);
  EXPECT_NE(r.out.find("priority 2"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << "no progress when stderr is not a terminal: " << r.err;
  auto q = runCfplan("order --quiet missions/demo.yaml");
  EXPECT_EQ(q.exit_code, 0);
  EXPECT_TRUE(q.out.empty());
}

TEST(CfplanOrder, BadInputExitsWithCodeTwo) {
  EXPECT_EQ(runCfplan("order").exit_code, 2);
  EXPECT_EQ(runCfplan("order missions/no-such-file.yaml").exit_code, 2);
  EXPECT_EQ(runCfplan("order --time-limit -1 missions/demo.yaml").exit_code, 2);
  EXPECT_EQ(runCfplan("order --seed banana missions/demo.yaml").exit_code, 2);
}

}  // namespace
}  // namespace cfplan
