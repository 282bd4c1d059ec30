// Hostile and careless input through the built binary: each is a clear error with the
// documented exit code (2 invalid input, 3 planning failed, 4 output), never exit 70.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;
using testing::slurp;

class RobustnessCli : public testing::TempDirTest {
 protected:
};

const std::string kMissionTail = "cfplan: 1\nstart: {position: [0, 0, 0.5]}\nwaypoints:\n  - {id: a, position: [1, 0, 1]}\n";

TEST_F(RobustnessCli, InvalidUtf8InAMissionIsInvalidInputForEveryCommand) {
  for (const std::string& bad : std::vector<std::string>{std::string("name: caf\xff\n") + kMissionTail,
                                 "cfplan: 1\nstart: {position: [0, 0, 0.5]}\nwaypoints:\n  - {id: \"\xc3\x28\", position: [1, 0, 1]}\n",
                                 "cfplan: 1\n\xfe\xff: 3\nstart: {position: [0, 0, 0.5]}\nwaypoints:\n  - {id: a, position: [1, 0, 1]}\n"}) {
    const std::string m = write("bad.yaml", bad);
    auto v = runCfplan("validate --json '" + m + "'");
    EXPECT_EQ(v.exit_code, 2) << v.err;
    const auto doc = nlohmann::json::parse(v.out);  // throws (fails) on anything but JSON
    EXPECT_NE(doc["files"][0]["diagnostics"][0]["message"].get<std::string>().find("invalid UTF-8"), std::string::npos);
    auto s = runCfplan("solve '" + m + "' -o '" + path("out") + "'");
    EXPECT_EQ(s.exit_code, 2) << s.err;
    EXPECT_NE(s.err.find(m + ":"), std::string::npos) << s.err;
    EXPECT_FALSE(fs::exists(path("out"))) << "solve wrote files for an invalid mission";
    auto c = runCfplan("check --json --mission '" + m + "' tests/data/figure8_cfplan.csv");
    EXPECT_EQ(c.exit_code, 2) << c.err;
    EXPECT_NE(c.err.find("invalid UTF-8"), std::string::npos) << c.err;
  }
}

TEST_F(RobustnessCli, InvalidUtf8InAJsonTrajectoryIsAnErrorEntryInCheckJson) {
  const std::string json = path("t.json");
  auto e = runCfplan("export tests/data/figure8_cfplan.csv --to json -o '" + json + "'");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  std::string text = slurp(json);
  text.insert(text.find('{') + 1, "\"mission\": \"x\xff\xfey\",");
  write("t.json", text);
  auto c = runCfplan("check --json '" + json + "'");
  EXPECT_EQ(c.exit_code, 2) << c.err;
  const auto doc = nlohmann::json::parse(c.out);
  EXPECT_EQ(doc["files"][0]["status"], "error");
  EXPECT_NE(doc["files"][0]["message"].get<std::string>().find("invalid UTF-8"), std::string::npos);
  auto i = runCfplan("info '" + json + "'");
  EXPECT_EQ(i.exit_code, 2) << i.err;
}

TEST_F(RobustnessCli, AFlightThatCannotTakeLessThanADayIsRefusedUpFront) {
  // 100 m there and back at 1 mm/s is 28 h: refused at once (it ran 37 s, then failed in export).
  const std::string m = write("far.yaml", "cfplan: 1\nlimits: {velocity: 0.001}\nstart: {position: [0, 0, 0.5]}\n"
                                          "waypoints:\n  - {id: a, position: [50, 0, 1]}\n");
  auto s = runCfplan("solve '" + m + "' -o '" + path("out") + "'");
  EXPECT_EQ(s.exit_code, 3) << s.err;
  EXPECT_NE(s.err.find(m + ": limits.velocity: the route of 100.005 m at 0.001 m/s"), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("more than the 24 h cfplan plans"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(RobustnessCli, ExportErrorsNameTheInputAndTheOutput) {
  // A waypoint at 40 m does not fit the compressed format's int16 millimetres: the message
  // was "piece 17: x control point ... is outside the int16 range", naming no file.
  const std::string m = write("w40.yaml", "cfplan: 1\nstart: {position: [0, 0, 0.5]}\nwaypoints:\n  - {id: a, position: [40, 0, 1]}\n");
  const std::string out = path("out");
  auto s = runCfplan("solve '" + m + "' -o '" + out + "'");
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_NE(s.err.find(m + ": " + out + "/w40.compressed: piece "), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("outside the int16 range"), std::string::npos) << s.err;
  const std::string target = path("x.compressed");
  auto e = runCfplan("export tests/data/figure8_cfplan.csv --to compressed --tolerance-mm 0.001 -o '" + target + "'");
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_NE(e.err.find("tests/data/figure8_cfplan.csv: " + target + ": compressed: "), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(target));
}

TEST_F(RobustnessCli, FlagsTakeWhatAUserTypes) {
  // One KEY=VALUE per --limit: the second file was read as a limit ("expected KEY=VALUE").
  auto two = runCfplan("check --limit velocity=2 tests/data/figure8_cfplan.csv tests/data/figure8_cfplan.csv");
  EXPECT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("2 files: 2 feasible"), std::string::npos) << two.out;
  // A negative seed is an error, not 2^64 - 1.
  auto seed = runCfplan("order missions/figure8.yaml --seed -1");
  EXPECT_EQ(seed.exit_code, 2);
  EXPECT_NE(seed.err.find("--seed: expected an integer >= 0, got '-1'"), std::string::npos) << seed.err;
  // --time-limit 0: a readable message (it printed DBL_MAX with 300 digits).
  auto t = runCfplan("order missions/figure8.yaml --time-limit 0");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("--time-limit: expected a positive number, got '0'"), std::string::npos) << t.err;
  EXPECT_LT(t.err.size(), 200u) << t.err;
  // Spaces after the commas of --formats.
  auto f = runCfplan("solve missions/figure8.yaml --formats 'poly4d, csv' -o '" + path("out") + "'");
  EXPECT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(fs::exists(path("out") + "/figure8.csv"));
}

TEST_F(RobustnessCli, AnUnknownCommandIsNamed) {
  auto r = runCfplan("bogus missions/demo.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'bogus'; the commands are validate, order"), std::string::npos) << r.err;
}

TEST_F(RobustnessCli, SubcommandHelpListsTheGlobalFlagsAndTheLimitKeys) {
  auto h = runCfplan("check --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--json"), std::string::npos) << h.out;
  for (const char* key : {"velocity", "acceleration", "roll_pitch_rate", "yaw_rate", "tilt", "motor_thrust_fraction"}) {
    EXPECT_NE(h.out.find(key), std::string::npos) << key;
  }
  EXPECT_NE(runCfplan("solve --help").out.find("--json"), std::string::npos);
}

TEST_F(RobustnessCli, JsonErrorsAreAJsonDocumentOnStdout) {
  // solve, info, export and check --junit to an unwritable path printed nothing on stdout.
  const std::string cases[] = {
      "--json info '" + path("missing.csv") + "'",
      "solve --json '" + path("missing.yaml") + "'",
      "export --json tests/data/figure8_cfplan.csv --to compressed --tolerance-mm 0.001 -o '" + path("x.compressed") + "'",
      "check --json --junit /proc/no/such/x.xml tests/data/figure8_cfplan.csv",
      "--json bogus",
      "check --json --no-such-flag tests/data/figure8_cfplan.csv",
  };
  const int codes[] = {2, 2, 2, 4, 2, 2};
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    auto r = runCfplan(cases[i]);
    EXPECT_EQ(r.exit_code, codes[i]) << cases[i] << "\n" << r.err;
    nlohmann::json doc;
    ASSERT_NO_THROW(doc = nlohmann::json::parse(r.out)) << cases[i] << ": stdout is not JSON: " << r.out;
    EXPECT_EQ(doc["error"]["code"], codes[i]) << cases[i];
    EXPECT_FALSE(doc["error"]["message"].get<std::string>().empty());
  }
}

TEST_F(RobustnessCli, DegreesAndMillimetresGetAUnitsWarning) {
  const std::string m = write("units.yaml", "cfplan: 1\nlimits: {yaw_rate: 180}\nstart: {position: [0, 0, 500]}\n"
                                            "waypoints:\n  - {id: a, position: [1, 0, 1], yaw: 90}\n");
  auto r = runCfplan("validate '" + m + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;  // valid, but probably not meant
  EXPECT_NE(r.err.find(m + ":2:20: warning: limits.yaw_rate: 180 rad/s is more than 30 rad/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(m + ":5:39: warning: waypoints[0].yaw: yaw 90 rad is more than a full turn"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(m + ":3:19: warning: start.position: a coordinate beyond 100 m (500 m) and no workspace"), std::string::npos) << r.err;
  auto quiet = runCfplan("validate '" + write("fine.yaml", kMissionTail) + "'");
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
}

TEST_F(RobustnessCli, OutputsAreCheckedBeforeSolvingAndNeverReplaceLinksOrDevices) {
  // -o naming a regular file: refused before planning, exit 2 (an unusable argument).
  const std::string file = write("a-file", "keep me");
  auto o = runCfplan("solve missions/figure8.yaml -o '" + file + "'");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("-o " + file + ": exists and is not a folder"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(file), "keep me");
  // A symlink is written through: the link stays, its target gets the content. (A dangling
  // one is refused: OutputsThroughADanglingSymlinkAreRefused.)
  write("target.csv", "old");
  fs::create_symlink("target.csv", dir_ / "link.csv");
  auto l = runCfplan("export tests/data/figure8_cfplan.csv --to csv -o '" + path("link.csv") + "'");
  EXPECT_EQ(l.exit_code, 0) << l.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "target.csv"));
  // A device is refused (exit 4) and stays a device (/dev/full was replaced by a file).
  auto d = runCfplan("export tests/data/figure8_cfplan.csv --to csv -o /dev/null");
  EXPECT_EQ(d.exit_code, 4) << d.err;
  EXPECT_NE(d.err.find("/dev/null: exists and is not a regular file (a device)"), std::string::npos) << d.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(RobustnessCli, AMissionNameNeverMakesAHiddenOrTooLongFileName) {
  const std::string m = write("n.yaml", "name: ../../" + std::string(300, 'x') + "\n" + kMissionTail);
  auto r = runCfplan("solve '" + m + "' --formats csv -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(path("out"))) names.push_back(e.path().filename().string());
  ASSERT_EQ(names.size(), 1u);
  EXPECT_NE(names[0].front(), '.') << names[0];
  EXPECT_LE(names[0].size(), 110u) << names[0];
  EXPECT_EQ(names[0].rfind("_._.._", 0), 0u) << names[0];
}

TEST_F(RobustnessCli, AFlightPlannedLongerThanADayIsAPlanningFailure) {
  // The route at v_max is 23.3 h, under the up-front bound; the planned flight is 51 h. It
  // was exit 2 (the compressed table found no rest to cut at); the mission was valid.
  const std::string m = write("slow.yaml", "cfplan: 1\nlimits: {velocity: 0.001}\nstart: {position: [0, 0, 1]}\n"
                                           "waypoints:\n  - {id: a, position: [42, 0, 1]}\n");
  auto v = runCfplan("validate '" + m + "'");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  auto s = runCfplan("solve '" + m + "' -o '" + path("out") + "'");
  EXPECT_EQ(s.exit_code, 3) << s.err;
  EXPECT_NE(s.err.find("the planned flight lasts"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(RobustnessCli, ValidateAndSolveAgreeOnTheSolverAndMemoryBounds) {
  for (const std::string& extra : {std::string("solver: {tsp: {population: 100000000}}\n"), std::string("output: {memory_bytes: 140}\n"),
                                   std::string("output: {memory_bytes: 263}\n")}) {
    const std::string m = write("m.yaml", kMissionTail + extra);
    auto v = runCfplan("validate '" + m + "'");
    EXPECT_EQ(v.exit_code, 2) << extra << v.out << v.err;
    EXPECT_NE((v.out + v.err).find(extra.find("tsp") != std::string::npos ? "solver.tsp.population" : "output.memory_bytes"), std::string::npos);
  }
  const std::string ok = write("ok.yaml", kMissionTail + "output: {memory_bytes: 264}\nsolver: {tsp: {population: 10000, max_generations: 2}}\n");
  EXPECT_EQ(runCfplan("validate '" + ok + "'").exit_code, 0);
  auto s = runCfplan("solve --quiet '" + ok + "' -o '" + path("out") + "'");
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(runCfplan("export tests/data/figure8_cfplan.csv --to poly4d --memory-bytes 200 -o '" + path("x.poly4d") + "'").exit_code, 2);
}

TEST_F(RobustnessCli, CoordinatesBeyondTenKilometresAreNamedByValidate) {
  const std::string m = write("far.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints:\n  - {id: a, position: [1e300, 0, 1]}\n"
                                          "  - {id: b, position: [1, 0, 1]}\n");
  auto v = runCfplan("validate '" + m + "'");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE((v.out + v.err).find("far.yaml:4:"), std::string::npos) << v.out << v.err;
  EXPECT_NE((v.out + v.err).find("waypoints[0].position[0]"), std::string::npos) << v.out << v.err;
  auto s = runCfplan("solve '" + m + "' -o '" + path("out") + "'");
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_EQ(s.err.find("must be finite"), std::string::npos) << s.err;  // the internal message it was
}

TEST_F(RobustnessCli, MoreWaypointsThanSupportedAreRefusedUpFront) {
  std::ostringstream text;
  text << "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints:\n";
  for (int i = 0; i <= 10000; ++i) text << "  - {id: w" << i << ", position: [" << (i % 100) * 0.01 << ", " << (i / 100) * 0.01 << ", 1]}\n";
  const std::string m = write("many.yaml", text.str());
  for (const std::string& cmd : {std::string("validate"), std::string("order")}) {
    auto r = runCfplan(cmd + " '" + m + "'");
    EXPECT_EQ(r.exit_code, 2) << cmd << r.err;
    EXPECT_NE((r.out + r.err).find("at most 10000 waypoints"), std::string::npos) << r.out << r.err;
  }
}

TEST_F(RobustnessCli, ASecondYamlDocumentIsRefused) {
  for (const std::string& tail : {std::string("---\nwaypoints: 3\n"), std::string("...\nsome text\n")}) {
    const std::string m = write("two.yaml", kMissionTail + tail);
    auto v = runCfplan("validate '" + m + "'");
    EXPECT_EQ(v.exit_code, 2) << tail << v.out;
    EXPECT_NE((v.out + v.err).find("two.yaml:6:1: error: a second YAML document"), std::string::npos) << v.out << v.err;
  }
  // A stream on which yaml-cpp's LoadAll never returned (found by fuzz_mission): refused at once.
  const auto hang = runCfplan("validate '" + write("hang.yaml", "# expect: key=w:: [1, 0]}\n\n, position: [1, 0]}\n\n") + "'");
  EXPECT_EQ(hang.exit_code, 2) << hang.out << hang.err;
  // An empty document after a trailing '---' holds nothing to ignore.
  EXPECT_EQ(runCfplan("validate '" + write("trail.yaml", kMissionTail + "---\n") + "'").exit_code, 0);
}

TEST_F(RobustnessCli, ANulInAMeshPathIsNamedWithItsReason) {
  const std::string m = write("nul.yaml", kMissionTail + "obstacles:\n  - {id: m, mesh: \"meshes/a\\0b.stl\"}\n");
  auto v = runCfplan("validate '" + m + "'");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE((v.out + v.err).find("obstacles[0].mesh: expected a file name, got one holding a control character"), std::string::npos)
      << v.out << v.err;
}

TEST_F(RobustnessCli, OutputsThroughADanglingSymlinkAreRefused) {
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::create_symlink(elsewhere / "a" / "b", dir_ / "outlink");
  auto s = runCfplan("solve --quiet missions/figure8.yaml -o '" + path("outlink") + "'");
  EXPECT_EQ(s.exit_code, 4) << s.err;
  EXPECT_NE(s.err.find("symbolic link"), std::string::npos) << s.err;
  fs::create_symlink(elsewhere / "p" / "q.svg", dir_ / "plot.svg");
  auto p = runCfplan("plot tests/data/figure8_cfplan.csv -o '" + path("plot.svg") + "'");
  EXPECT_EQ(p.exit_code, 4) << p.err;
  fs::create_symlink(elsewhere / "r" / "report.html", dir_ / "report.html");
  auto c = runCfplan("check tests/data/figure8_cfplan.csv --report '" + path("report.html") + "'");
  EXPECT_EQ(c.exit_code, 4) << c.err;
  fs::create_symlink(elsewhere / "e" / "x.poly4d", dir_ / "x.poly4d");
  auto e = runCfplan("export tests/data/figure8_cfplan.csv --to poly4d -o '" + path("x.poly4d") + "'");
  EXPECT_EQ(e.exit_code, 4) << e.err;
  EXPECT_FALSE(fs::exists(elsewhere)) << "a folder was created at a dangling link's target";
}

}  // namespace
}  // namespace cfplan
