// What a person reads (issue 24): bounded summary lines, one error prefix, verdict colours on
// a terminal only, meaningful --help placeholders, units in the text, the millimetre hint.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/app.hpp"
#include "cli/terminal.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

#include <sys/wait.h>
#include <unistd.h>

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using cli::Terminal;
using testing::runCfplan;

class SummaryLines : public testing::TempDirTest {};
class Colour : public testing::TempDirTest {};
class Errors : public testing::TempDirTest {};
class Help : public testing::TempDirTest {};
class Units : public testing::TempDirTest {};
class Timings : public testing::TempDirTest {};
class MillimetreMeshes : public testing::TempDirTest {};

// A shell command's stdout (stderr dropped) and exit code.
testing::RunResult shell(const std::string& cmd) {
  const fs::path out = fs::temp_directory_path() / ("cfplan-shell-" + std::to_string(::getpid()));
  testing::RunResult r;
  const int status = std::system((cmd + " >'" + out.string() + "' 2>/dev/null </dev/null").c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::slurp(out.string());
  fs::remove(out);
  return r;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t longestLine(const std::string& text) {
  std::size_t n = 0;
  for (const auto& l : linesOf(text)) n = std::max(n, l.size());
  return n;
}

std::vector<std::string> ids(int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back(std::string("w").append(std::to_string(i)));  // (append: GCC 12 warns falsely about "w" + s)
  return v;
}

// runMain in-process, told what the terminal is.
struct InProcess {
  int code = -1;
  std::string out, err;
};
InProcess run(std::vector<std::string> args, const Terminal& terminal) {
  args.insert(args.begin(), "cfplan");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  InProcess r;
  r.code = cli::runMain(static_cast<int>(argv.size()), argv.data(), out, err, terminal);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// A mission of n waypoints on a grid, flown as given (no GA: the order command is instant).
std::string gridMission(int n) {
  std::ostringstream m;
  m << "cfplan: 1\nname: grid\nworkspace: {min: [-1, -1, 0], max: [30, 30, 3]}\nstart: {position: [0, 0, 1]}\n"
    << "solver: {order: as_given}\nwaypoints:\n";
  for (int i = 0; i < n; ++i) m << "  - {id: waypoint-" << i << ", position: [" << 1 + (i % 15) << ", " << 1 + i / 15 << ", 1]}\n";
  return m.str();
}

TEST_F(SummaryLines, AListWrapsWithinTheWidthAndKeepsEveryItemWhenPiped) {
  const std::string text = cli::listLines("  order      ", ids(200), Terminal{false, false}, "ids");
  const auto lines = linesOf(text);
  EXPECT_GT(lines.size(), 5u);
  EXPECT_LE(longestLine(text), cli::kWrapChars);
  std::string joined = " ";
  for (const auto& l : lines) joined += l.substr(13) + " ";  // every line is label-wide indented
  for (const auto& id : ids(200)) EXPECT_NE(joined.find(" " + id + " "), std::string::npos) << id;  // (the label ends in a blank)
  EXPECT_EQ(text.find("see --json"), std::string::npos);
}

TEST_F(SummaryLines, OnATerminalALongListIsShortenedWithAPointerToJson) {
  const std::string text = cli::listLines("  order      ", ids(200), Terminal{true, false}, "ids");
  const auto lines = linesOf(text);
  ASSERT_EQ(lines.size(), cli::kMaxListLines + 1);
  EXPECT_EQ(lines.back(), "             ... 200 ids in all, see --json");
  EXPECT_LE(longestLine(text), cli::kMaxLineChars);
  // A short list is the same on a terminal and in a pipe.
  EXPECT_EQ(cli::listLines("  order ", ids(5), Terminal{true, true}), cli::listLines("  order ", ids(5), Terminal{false, false}));
  EXPECT_EQ(cli::listLines("  order ", ids(3), Terminal{}), "  order w0 w1 w2");
}

TEST_F(SummaryLines, AnItemLongerThanTheLimitIsCut) {
  const std::string text = cli::listLines("  outputs    ", {"short", std::string(500, 'x'), "tail"}, Terminal{});
  EXPECT_LE(longestLine(text), cli::kMaxLineChars);
  EXPECT_NE(text.find("tail"), std::string::npos);
}

TEST_F(SummaryLines, OrderOf250WaypointsStaysWithin200CharactersAndJsonKeepsThemAll) {
  const std::string m = write("grid.yaml", gridMission(250));
  const InProcess tty = run({"order", m}, Terminal{true, false});
  ASSERT_EQ(tty.code, 0) << tty.err;
  EXPECT_LE(longestLine(tty.out), cli::kMaxLineChars) << tty.out;
  EXPECT_NE(tty.out.find("... 250 ids in all, see --json"), std::string::npos) << tty.out;
  const InProcess piped = run({"order", m}, Terminal{false, false});
  ASSERT_EQ(piped.code, 0);
  EXPECT_LE(longestLine(piped.out), cli::kMaxLineChars) << piped.out;
  EXPECT_NE(piped.out.find("waypoint-249"), std::string::npos);
  EXPECT_EQ(piped.out.find("see --json"), std::string::npos);
  const InProcess json = run({"order", "--json", m}, Terminal{true, true});
  ASSERT_EQ(json.code, 0);
  EXPECT_EQ(nlohmann::json::parse(json.out)["order"].size(), 250u);
  EXPECT_EQ(json.out.find('\033'), std::string::npos);
}

TEST_F(SummaryLines, EveryBundledMissionSolvesToLinesOfAtMost200Characters) {
  for (const auto& [file, name] : std::vector<std::pair<std::string, std::string>>{{"figure8", "figure8"}, {"window", "window"}, {"photo_tour", "photo-tour"}}) {
    const InProcess r = run({"solve", std::string(CFPLAN_SOURCE_DIR) + "/missions/" + file + ".yaml", "-o", path("out")}, Terminal{});
    ASSERT_EQ(r.code, 0) << file << r.err;
    EXPECT_LE(longestLine(r.out), cli::kMaxLineChars) << r.out;
    EXPECT_NE(r.out.find(std::string("/").append(name).append(".report.html")), std::string::npos) << r.out;
  }
}

TEST_F(Colour, VerdictsAreColouredOnAColourTerminalOnly) {
  const std::string m = std::string(CFPLAN_SOURCE_DIR) + "/missions/figure8.yaml";
  const InProcess colour = run({"solve", "--formats", "csv", m, "-o", path("out")}, Terminal{true, true});
  ASSERT_EQ(colour.code, 0) << colour.err;
  EXPECT_NE(colour.out.find("\033[32mfeasible\033[0m"), std::string::npos) << colour.out;
  const InProcess plain = run({"solve", "--formats", "csv", m, "-o", path("out")}, Terminal{true, false});
  EXPECT_EQ(plain.out.find('\033'), std::string::npos) << plain.out;
  const InProcess check = run({"check", "--limit", "velocity=0.5", path("out/figure8.csv")}, Terminal{true, true});
  EXPECT_EQ(check.code, 1);
  EXPECT_NE(check.out.find("\033[31minfeasible\033[0m"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("\033[31mviolated\033[0m"), std::string::npos) << check.out;
  // The columns stay where they were: the colour codes are added after the padding.
  const InProcess uncoloured = run({"check", "--limit", "velocity=0.5", path("out/figure8.csv")}, Terminal{true, false});
  std::string stripped = check.out;
  for (const char* code : {"\033[31m", "\033[32m", "\033[33m", "\033[0m"}) {
    for (auto at = stripped.find(code); at != std::string::npos; at = stripped.find(code)) stripped.erase(at, std::string(code).size());
  }
  EXPECT_EQ(stripped, uncoloured.out);
  EXPECT_EQ(cli::paintStatus("indeterminate", Terminal{true, true}), "\033[33mindeterminate\033[0m");
  EXPECT_EQ(cli::paintStatus("indeterminate", Terminal{true, false}), "indeterminate");
}

// The binary through a pseudo-terminal (util-linux `script`): colour unless NO_COLOR (any
// value, even empty) or TERM=dumb; never in a pipe.
TEST_F(Colour, TheBinaryHonoursNoColorAndDumbTerminals) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no `script` to make a pseudo-terminal";
  const std::string cmd = std::string("'").append(CFPLAN_BINARY).append("' validate missions/figure8.yaml");
  auto viaPty = [&](const std::string& env) { return shell("cd '" CFPLAN_SOURCE_DIR "' && script -qec \"env " + env + " " + cmd + "\" /dev/null"); };
  EXPECT_NE(viaPty("-u NO_COLOR TERM=xterm").out.find("\033[32mvalid"), std::string::npos);
  EXPECT_EQ(viaPty("TERM=xterm NO_COLOR=").out.find("\033["), std::string::npos);
  EXPECT_EQ(viaPty("TERM=xterm NO_COLOR=1").out.find("\033["), std::string::npos);
  EXPECT_EQ(viaPty("-u NO_COLOR TERM=dumb").out.find("\033["), std::string::npos);
  EXPECT_EQ(runCfplan("validate missions/figure8.yaml").out.find("\033["), std::string::npos);  // a pipe
}

TEST_F(Errors, EveryLineHasOnePrefix) {
  // No line may say "error:" twice.
  const std::string m = write("bad.yaml", "cfplan: 1\nstart: {position: [0, 0, 1]}\nwaypoints: [{id: a, position: [1, 1]}]\nlimits: {velocty: 2}\n");
  for (const char* command : {"solve", "order", "validate"}) {
    const auto e = runCfplan(std::string(command) + " '" + m + "'");
    EXPECT_EQ(e.exit_code, 2) << command;
    const auto lines = linesOf(e.err);
    ASSERT_GE(lines.size(), 2u) << e.err;
    for (const auto& l : lines) {
      if (l.find("error") == std::string::npos) continue;
      EXPECT_EQ(l.find("error:"), l.rfind("error:")) << command << ": " << l;
      EXPECT_EQ(l.find("cfplan: error: " + m), std::string::npos) << l;
    }
    EXPECT_NE(e.err.find(m + ":3:"), std::string::npos) << e.err;
  }
  EXPECT_EQ(cli::errorText("a.yaml:3:1: error: x: y\nplain"), "a.yaml:3:1: error: x: y\ncfplan: error: plain\n");
  EXPECT_EQ(cli::warningText("in.csv: out.bin: a.yaml:2: warning: z"), "in.csv: out.bin: a.yaml:2: warning: z\n");
  const auto unknown = runCfplan("frobnicate");
  EXPECT_EQ(unknown.err.rfind("cfplan: error: unknown command 'frobnicate'", 0), 0u) << unknown.err;
  const auto usage = runCfplan("solve --seed x missions/figure8.yaml");
  EXPECT_EQ(usage.err.rfind("cfplan: error: --seed: expected an integer >= 0, got 'x'", 0), 0u) << usage.err;
}

TEST_F(Help, ShowsMeaningfulPlaceholdersInsteadOfCli11TypeNames) {
  for (const char* command : {"validate", "order", "solve", "check", "export", "info", "plot", "simulate"}) {
    const auto h = runCfplan(std::string(command) + " --help");
    ASSERT_EQ(h.exit_code, 0) << command;
    for (const char* cli11 : {" TEXT", " FLOAT", " UINT", " INT", ":POSITIVE", ":UINT", ":FILE", ":SECONDS", ":N"}) {
      EXPECT_EQ(h.out.find(cli11), std::string::npos) << command << " --help shows '" << cli11 << "':\n" << h.out;
    }
  }
  EXPECT_NE(runCfplan("check --help").out.find("--shard K/N"), std::string::npos);
  EXPECT_NE(runCfplan("check --help").out.find("--offset X,Y,Z"), std::string::npos);
  EXPECT_NE(runCfplan("order --help").out.find("--time-limit SECONDS"), std::string::npos);
  EXPECT_NE(runCfplan("solve --help").out.find("MISSION FILE"), std::string::npos);
  EXPECT_NE(runCfplan("simulate --help").out.find("--tolerance M"), std::string::npos);
}

TEST_F(Units, ThrustMinIsPrintedInNewtonsAndTheWorkspaceFigureIsExplained) {
  const std::string m = std::string(CFPLAN_SOURCE_DIR) + "/missions/figure8.yaml";
  ASSERT_EQ(runCfplan("solve --quiet --formats csv '" + m + "' -o '" + path("out") + "'").exit_code, 0);
  const auto text = runCfplan("check --mission missions/figure8.yaml '" + path("out/figure8.csv") + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const auto json = nlohmann::json::parse(runCfplan("check --json --mission missions/figure8.yaml '" + path("out/figure8.csv") + "'").out);
  double peak = 0, limit = 0, workspace = 0;
  for (const auto& c : json["files"][0]["checks"]) {
    if (c["name"] == "thrust_min") {
      EXPECT_EQ(c["unit"], "m/s^2");  // JSON as before: the thrust per kilogram
      peak = c["peak"];
      limit = c["limit"];
    }
    if (c["name"] == "workspace") workspace = c["peak"];
  }
  ASSERT_GT(peak, 0);
  std::string row;
  for (const auto& l : linesOf(text.out)) {
    if (l.rfind("  thrust_min", 0) == 0) row = l;
  }
  ASSERT_FALSE(row.empty()) << text.out;
  std::istringstream fields(row);
  std::string name, kind, verdict, unit;
  double shown_peak = 0, shown_limit = 0;
  fields >> name >> kind >> verdict >> shown_peak >> shown_limit >> unit;
  EXPECT_EQ(unit, "N") << row;
  const double mass = 0.029;  // figure8 flies the cf21 preset
  EXPECT_NEAR(shown_peak, peak * mass, 1e-3 * peak * mass) << row;
  EXPECT_NEAR(shown_limit, limit * mass, 1e-3 * limit * mass) << row;
  ASSERT_LT(workspace, 0);
  EXPECT_NE(testing::unwrapped(text.out).find("m is a distance inside: the centre stays"), std::string::npos) << text.out;
}

TEST_F(Timings, TheStagesAddUpToTheTotal) {
  const auto r = runCfplan("solve --json --formats csv missions/figure8.yaml -o '" + path("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = nlohmann::json::parse(r.out)["timings_s"];
  const double sum = t["order"].get<double>() + t["trajectory"].get<double>() + t["verify"].get<double>() + t["export"].get<double>() +
                     t["other"].get<double>();
  EXPECT_NEAR(sum, t["total"].get<double>(), 1e-9);
  EXPECT_LE(t["routes"].get<double>(), t["order"].get<double>());  // routes are part of order
  const auto text = runCfplan("solve --formats csv missions/figure8.yaml -o '" + path("out") + "'");
  EXPECT_NE(text.out.find("s of it), trajectory "), std::string::npos) << text.out;
}

TEST_F(MillimetreMeshes, APointInsideAMeshInMillimetresSaysSo) {
  fs::copy_file(std::string(CFPLAN_SOURCE_DIR) + "/missions/meshes/crate.stl", path("crate.stl"));
  const std::string room = "cfplan: 1\nworkspace: {min: [-3, -3, 0], max: [3, 3, 2.5]}\nstart: {position: [-2, -2, 0.3]}\n"
                           "waypoints:\n  - {id: a, position: [1, 1, 1]}\n  - {id: b, position: [2, 1, 1]}\nobstacles:\n  - id: crate\n"
                           "    mesh: crate.stl\n";
  const std::string mm = write("mm.yaml", room + "    scale: 1000\n");  // as a CAD export in millimetres would be
  const auto solve = runCfplan("solve '" + mm + "' -o '" + path("out") + "'");
  EXPECT_EQ(solve.exit_code, 2);
  EXPECT_NE(solve.err.find("waypoint 'a' is inside obstacle 'crate'"), std::string::npos) << solve.err;
  EXPECT_NE(solve.err.find("is this mesh in millimetres? use scale: 0.001"), std::string::npos) << solve.err;
  EXPECT_NE(solve.err.find("warning: obstacles[0].mesh: "), std::string::npos) << solve.err;  // solve warns too
  const auto validate = runCfplan("validate '" + mm + "'");
  EXPECT_EQ(validate.exit_code, 2);
  EXPECT_NE(validate.err.find("warning: obstacles[0].mesh: "), std::string::npos) << validate.err;
  // In metres, no hint.
  const std::string metres = write("m.yaml", room + "    position: [-1, 1, 0]\n");
  const auto fine = runCfplan("validate '" + metres + "'");
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(fine.err.find("millimetres"), std::string::npos) << fine.err;
}

}  // namespace
}  // namespace cfplan
