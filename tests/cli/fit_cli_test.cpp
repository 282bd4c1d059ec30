// End-to-end: `cfplan fit` on timed-point CSVs (Blender/mocap style) writes files that
// `cfplan check` certifies; broken files exit 2 naming file, line and field.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

// A figure-8 of `period_s` at 100 Hz, in the shape of a mocap export: spaces, CRLF, an
// extra column, header names with units.
std::string figure8Csv(double period_s, bool yaw = true) {
  std::ostringstream s;
  s.precision(9);
  s << "time (s), x [m], y [m], z [m]" << (yaw ? ", yaw" : "") << ", frame\r\n";
  const int n = static_cast<int>(std::lround(period_s * 100));
  for (int i = 0; i <= n; ++i) {
    const double t = i / 100.0, w = 2 * std::numbers::pi / period_s;
    s << " " << t << ",  " << std::sin(w * t) << ", " << 0.5 * std::sin(2 * w * t) << ", 1.0";
    if (yaw) s << ", " << 0.2 * std::sin(w * t);
    s << ", " << i << "\r\n";
  }
  return s.str();
}

class FitCli : public testing::TempDirTest {
 protected:
  // The path of `name` quoted for the shell.
  std::string q(const std::string& name) const {
    std::string quoted = path(name);
    quoted.insert(quoted.begin(), '\'');
    quoted.push_back('\'');
    return quoted;
  }
};

TEST_F(FitCli, WritesFilesThatCheckCertifies) {
  write("fig8.csv", figure8Csv(12.0));
  const auto r = runCfplan("fit " + q("fig8.csv") + " -o " + q("out") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 1201);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_LE(j["deviation_bound_m"].get<double>(), 1e-3);
  EXPECT_LE(j["yaw_deviation_bound_rad"].get<double>(), 1e-3);
  EXPECT_NEAR(j["duration_s"].get<double>(), 12.0, 1e-9);
  EXPECT_LT(j["pieces"].get<int>(), 30);
  for (const char* f : {"fig8.poly4d", "fig8.compressed", "fig8.csv", "fig8.json", "fig8.h", "fig8.report.html"}) {
    EXPECT_TRUE(fs::exists(path(std::string("out/") + f))) << f;
  }
  const auto c = runCfplan("check " + q("out/fig8.json") + " " + q("out/fig8.poly4d") + " " + q("out/fig8.csv") + " --json");
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  const nlohmann::json doc = nlohmann::json::parse(c.out);  // (a range over a temporary's member dangles)
  for (const auto& f : doc["files"]) EXPECT_EQ(f["status"], "feasible") << f["file"];
}

TEST_F(FitCli, TooFastTimingExitsOneAndRetimeFixesIt) {
  write("fast.csv", figure8Csv(6.0, false));  // ~1.5 m/s, above the default 1 m/s
  const auto r = runCfplan("fit " + q("fast.csv") + " -o " + q("out"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("velocity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--retime"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out"))) << "nothing written";
  const auto t = runCfplan("fit " + q("fast.csv") + " -o " + q("out") + " --retime --formats poly4d,json --no-report --json");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto j = nlohmann::json::parse(t.out);
  EXPECT_GT(j["time_scale"].get<double>(), 1.0);
  EXPECT_NEAR(j["duration_s"].get<double>(), 6.0 * j["time_scale"].get<double>(), 1e-6);
  EXPECT_FALSE(fs::exists(path("out/fast.report.html")));
  EXPECT_EQ(runCfplan("check " + q("out/fast.json")).exit_code, 0);
  // A looser limit from the command line (as in check) makes the given timing fly.
  EXPECT_EQ(runCfplan("fit " + q("fast.csv") + " -o " + q("out2") + " --limit velocity=2 --limit acceleration=4").exit_code, 0);
}

TEST_F(FitCli, LooserToleranceGivesFewerPieces) {
  write("fig8.csv", figure8Csv(12.0));
  const auto fine = runCfplan("fit " + q("fig8.csv") + " -o " + q("a") + " --tolerance 0.0001 --yaw-tolerance 0.0001 --json --no-report");
  const auto coarse = runCfplan("fit " + q("fig8.csv") + " -o " + q("b") + " --tolerance 0.01 --yaw-tolerance 0.01 --json --no-report");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  const auto jf = nlohmann::json::parse(fine.out), jc = nlohmann::json::parse(coarse.out);
  EXPECT_LE(jf["deviation_bound_m"].get<double>(), 1e-4);
  EXPECT_LT(jc["pieces"].get<int>(), jf["pieces"].get<int>());
}

TEST_F(FitCli, SameInputGivesIdenticalFiles) {
  write("fig8.csv", figure8Csv(12.0));
  ASSERT_EQ(runCfplan("fit " + q("fig8.csv") + " -o " + q("a") + " --no-report").exit_code, 0);
  ASSERT_EQ(runCfplan("fit " + q("fig8.csv") + " -o " + q("b") + " --no-report").exit_code, 0);
  for (const char* f : {"fig8.poly4d", "fig8.compressed", "fig8.json"}) EXPECT_EQ(read(std::string("a/") + f), read(std::string("b/") + f)) << f;
}

struct Broken {
  const char* name;
  const char* text;
  const char* expected;  // in the message, after "FILE:"
};

TEST_F(FitCli, BrokenFilesExitTwoNamingFileLineAndField) {
  const Broken cases[] = {
      {"empty", "", "empty file"},
      {"header_only", "t,x,y,z\n", "0 timed point(s)"},
      {"one_point", "t,x,y,z\n0,0,0,1\n", "1 timed point(s)"},
      {"missing_column", "t,x,y\n0,0,0\n1,1,1\n", ":1: the header `t,x,y` has no column z"},
      {"short_row", "t,x,y,z\n0,0,0,1\n1,1,1\n", ":3: point 1, column 4 (z): missing"},
      {"nan", "t,x,y,z\n0,0,0,1\n1,nan,0,1\n", ":3: point 1, column 2 (x): nan is not a finite number"},
      {"text", "t,x,y,z\n0,0,0,1\n1,0,abc,1\n", ":3: point 1, column 3 (y): `abc` is not a number"},
      {"backwards", "t,x,y,z\n0,0,0,1\n2,0,0,1\n1,0,0,1\n", ":4: point 2, t: 1 s does not come after"},
      {"equal_times", "t,x,y,z\n0,0,0,1\n0,1,0,1\n", ":3: point 1, t: 0 s does not come after"},
      {"absurd_time", "t,x,y,z\n0,0,0,1\n100000,0,0,1\n", ":3: point 1, t: 100000 s is more than 24 h"},
      {"millimetres", "t,x,y,z\n0,0,0,1000\n1,0,0,15000\n", ":3: point 1, column 4 (z): 15000 m is beyond"},
      {"polynomial_csv", "duration,x^0,x^1\n1,0,0\n", ":1: this is a trajectory of polynomial pieces"},
  };
  for (const Broken& c : cases) {
    const std::string file = write(std::string(c.name) + ".csv", c.text);
    const auto r = runCfplan("fit '" + file + "' -o " + q("out"));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(file + (c.expected[0] == ':' ? "" : ": ") + c.expected), std::string::npos) << c.name << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(path("out")));
  write("ok.csv", "t,x,y,z\n0,0,0,1\n1,1,0,1\n");
  const auto tiny = runCfplan("fit " + q("ok.csv") + " -o " + q("out") + " --tolerance 1e-9");
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_NE(tiny.err.find("--tolerance 1e-09: expected at least 1e-6 m"), std::string::npos) << tiny.err;
  const auto missing = runCfplan("fit " + q("nope.csv"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos) << missing.err;
}

TEST_F(FitCli, HeaderlessFourColumnsAndSemicolonsAreRead) {
  write("plain.csv", "0 0 0 1\n1 0.5 0 1\n2 1 0 1\n3 1.5 0 1\n");
  const auto a = runCfplan("fit " + q("plain.csv") + " -o " + q("a") + " --json --no-report");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["points"], 4);
  write("semi.csv", "\xEF\xBB\xBF# exported by a tool\nTimestamp;Pos_X;Pos_Y;Pos_Z;Heading\n0;0;0;1;0\n1;0.5;0;1;0\n2;1;0;1;0\n");
  const auto b = runCfplan("fit " + q("semi.csv") + " -o " + q("b") + " --json --no-report");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto j = nlohmann::json::parse(b.out);
  EXPECT_EQ(j["points"], 3);
  EXPECT_TRUE(j["has_yaw"].get<bool>());
}

TEST_F(FitCli, OutputPathThatIsAFileIsRefusedBeforeWork) {
  write("fig8.csv", figure8Csv(12.0));
  write("taken", "x");
  const auto r = runCfplan("fit " + q("fig8.csv") + " -o " + q("taken"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists and is not a folder"), std::string::npos) << r.err;
}

TEST_F(FitCli, NoisyPointsThatCannotFlyAtTheToleranceGetAHintWithTheirScatter) {
  // 0.3 mm of noise per axis (seeded) around a slow figure-8: a fit within 1 mm follows it.
  std::ostringstream s;
  s.precision(9);
  s << "t,x,y,z\n";
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 3e-4);
  for (int i = 0; i <= 1200; ++i) {
    const double t = i / 100.0, w = 2 * std::numbers::pi / 12.0;
    s << t << "," << std::sin(w * t) + noise(rng) << "," << 0.5 * std::sin(2 * w * t) + noise(rng) << "," << 1.0 + noise(rng) << "\n";
  }
  write("noisy.csv", s.str());
  const auto r = runCfplan("fit " + q("noisy.csv") + " -o " + q("out"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("mm rms about any smooth curve"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("try --tolerance 0.01"), std::string::npos) << r.err;  // 50 x 0.3 mm, rounded up
  EXPECT_FALSE(fs::exists(path("out")));
}

// A noisy recording (0.2 mm rms): at 1 mm the fit follows the noise and is refused with the
// hint; with --smooth it flies, and the JSON gives the residuals to the points.
TEST_F(FitCli, SmoothFliesANoisyRecordingThatTheTightFitCannot) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 2e-4);
  std::ostringstream csv;
  csv.precision(9);
  csv << "t,x,y,z\n";
  for (int i = 0; i <= 1200; ++i) {
    const double t = i / 100.0, w = 2 * std::numbers::pi / 12.0;
    csv << t << "," << std::sin(w * t) + noise(rng) << "," << 0.5 * std::sin(2 * w * t) + noise(rng) << "," << 1.0 + noise(rng) << "\n";
  }
  write("noisy.csv", csv.str());
  const auto tight = runCfplan("fit " + q("noisy.csv") + " -o " + q("tight"));
  EXPECT_EQ(tight.exit_code, 1) << tight.err;
  EXPECT_NE(tight.err.find("--smooth"), std::string::npos) << tight.err;
  const auto r = runCfplan("fit " + q("noisy.csv") + " -o " + q("smooth") + " --smooth 0.2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["smooth_window_s"], 0.2);
  EXPECT_LT(j["pieces"].get<int>(), 8);
  EXPECT_LT(j["rms_point_residual_m"].get<double>(), 1e-3);
  EXPECT_GT(j["rms_point_residual_m"].get<double>(), 2e-4);
  const auto bad = runCfplan("fit " + q("noisy.csv") + " -o " + q("bad") + " --smooth 0.02");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;  // 3 points in a window
  EXPECT_NE(bad.err.find("at least 5"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace cfplan
