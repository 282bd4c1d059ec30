// End-to-end: `cfplan info` and `cfplan export` on a Crazyswarm-style figure-eight CSV,
// with the outputs flown by the firmware's rules (tests/export/firmware_evaluator.hpp).
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "export/csv.hpp"
#include "export/firmware_evaluator.hpp"
#include "support/run_binary.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

const std::string kFigure8 = std::string(CFPLAN_TESTS_DIR) + "/data/figure8_cfplan.csv";

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cfplan_export_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static Trajectory figure8() { return firmware::readCsv(readFile(kFigure8), kFigure8); }
  fs::path dir_;
};

std::vector<std::uint8_t> bytesOf(const std::string& p) {
  const std::string s = readFile(p);
  return {s.begin(), s.end()};
}

TEST_F(ExportCli, InfoDescribesTheFigureEight) {
  const auto r = runCfplan("info '" + kFigure8 + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("10 pieces, 10 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poly4d: 1320 bytes, fits in one blob"), std::string::npos) << r.out;

  const auto j = runCfplan("info --json '" + kFigure8 + "'");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);  // stdout holds JSON only
  EXPECT_EQ(doc["pieces"], 10);
  EXPECT_DOUBLE_EQ(doc["duration_s"].get<double>(), 10.0);
  EXPECT_EQ(doc["degree"]["x"]["max"], 7);
  EXPECT_EQ(doc["degree"]["z"]["max"], 0);
  EXPECT_LT(doc["continuity"]["c3"]["max_jump"].get<double>(), 1e-6);  // Hermite knots: C3
  EXPECT_EQ(doc["formats"][0]["bytes"], 1320);
  EXPECT_EQ(doc["formats"][1]["fits"], true);
  EXPECT_EQ(doc["compressed"]["within_tolerance"], true);
}

TEST_F(ExportCli, Poly4dExportFliesTheSameCurveByFirmwareRules) {
  const auto r = runCfplan("export '" + kFigure8 + "' --to poly4d -o '" + path("f8.bin") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto bytes = bytesOf(path("f8.bin"));
  ASSERT_EQ(bytes.size(), 1320u);
  const Trajectory t = figure8();
  const auto pieces = test::fwParsePoly4d(bytes);
  double worst = 0.0;
  for (double time = 0.0; time <= 11.0; time += 0.001) {
    const auto fw = test::fwEvalPoly4d(pieces, static_cast<float>(time));
    worst = std::max(worst, (Eigen::Vector3d(fw.position[0], fw.position[1], fw.position[2]) - t.state(time).position_W).norm());
  }
  EXPECT_LE(worst, 1e-4);
}

TEST_F(ExportCli, CompressedExportStaysWithinItsReportedBound) {
  const auto r = runCfplan("export --json '" + kFigure8 + "' --to compressed -o '" + path("f8.cbin") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const double bound = doc["compressed"]["position_deviation_bound_m"].get<double>();
  EXPECT_LE(bound, 0.002);
  EXPECT_EQ(doc["outputs"][0]["bytes"], fs::file_size(path("f8.cbin")));
  const Trajectory t = figure8();
  test::FwCompressedPlayer player(bytesOf(path("f8.cbin")));
  for (double time = 0.0; time <= 11.0; time += 0.001) {
    const auto fw = player.evaluate(static_cast<float>(time));
    const double error = (Eigen::Vector3d(fw.position[0], fw.position[1], fw.position[2]) - t.state(time).position_W).norm();
    ASSERT_LE(error, bound + 1e-4) << time;
  }
  // Reading the blob back gives the same number of pieces.
  const auto info = runCfplan("info --json '" + path("f8.cbin") + "'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["pieces"], 10);
}

TEST_F(ExportCli, HeaderJsonAndCsvExportsRoundTrip) {
  ASSERT_EQ(runCfplan("export '" + kFigure8 + "' --to header -o '" + path("figure8.h") + "'").exit_code, 0);
  const std::string header = readFile(path("figure8.h"));
  EXPECT_NE(header.find("#define FIGURE8_PIECE_COUNT 10u"), std::string::npos);
  EXPECT_NE(header.find("static const uint8_t figure8_poly4d[1320]"), std::string::npos);
  ASSERT_EQ(runCfplan("export '" + kFigure8 + "' --to json -o '" + path("f8.json") + "'").exit_code, 0);
  ASSERT_EQ(runCfplan("export '" + path("f8.json") + "' --to csv -o '" + path("back.csv") + "'").exit_code, 0);
  const Trajectory back = firmware::readCsv(readFile(path("back.csv")), "back.csv");
  const Trajectory t = figure8();
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(back.segment(i), t.segment(i));
}

// The figure eight never stops, so a memory too small for it cannot be used blob after blob.
TEST_F(ExportCli, LongFlightsWithoutRestsAreRefusedNotCutWhileMoving) {
  const auto r = runCfplan("export '" + kFigure8 + "' --to poly4d --memory-bytes 600 -o '" + path("f8.bin") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(kFigure8 + ": " + path("f8.bin") + ": poly4d: "), std::string::npos) << r.err;  // input, output, format
  EXPECT_NE(r.err.find("pieces 0..1 "), std::string::npos) << r.err;  // regions of 300 bytes: 2 pieces
  EXPECT_NE(r.err.find("velocity jump"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

// 40 hovering pieces of 50 ms, every join at rest: blobs of 15 pieces fly 0.75 s, less
// than the 1 s upload margin, so blob 2 can be written only 0.25 s after it should start.
// The export, its JSON and a check of the manifest say so; the blobs are written anyway
// (a late start is a hover at rest).
TEST_F(ExportCli, BlobsShorterThanTheUploadMarginAreWarnedAbout) {
  std::string csv = "duration";
  for (const char* axis : {"x", "y", "z", "yaw"}) {
    for (int k = 0; k < 8; ++k) csv += std::string(",") + axis + "^" + std::to_string(k);
  }
  csv += "\n";
  for (int piece = 0; piece < 40; ++piece) {
    csv += "0.05";
    for (int c = 0; c < 32; ++c) csv += c == 16 ? ",1" : ",0";  // z = 1 m
    csv += "\n";
  }
  writeFileAtomically(path("hover.csv"), csv);
  const auto text = runCfplan("export '" + path("hover.csv") + "' --to poly4d -o '" + path("h.bin") + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.err.find("warning: 1 blob (2) cannot be uploaded before it starts"), std::string::npos) << text.err;
  EXPECT_NE(text.err.find("up to 0.25 s longer (blob 2 at t = 1.5 s)"), std::string::npos) << text.err;
  EXPECT_NE(text.err.find("the end by 0.25 s"), std::string::npos) << text.err;
  const auto json = runCfplan("--json export '" + path("hover.csv") + "' --to poly4d -o '" + path("h.bin") + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto doc = nlohmann::json::parse(json.out);
  ASSERT_EQ(doc["warnings"].size(), 1u);
  EXPECT_NE(doc["warnings"][0].get<std::string>().find("blob (2)"), std::string::npos);
  const auto check = runCfplan("--json check '" + path("h.poly4d.manifest.json") + "'");
  const auto report = nlohmann::json::parse(check.out);
  ASSERT_EQ(report["files"][0]["warnings"].size(), 1u) << check.out;
  EXPECT_NE(report["files"][0]["warnings"][0].get<std::string>().find("cannot be uploaded before it starts"), std::string::npos);
  // Slower pieces make longer blobs: no warning.
  const auto slow = runCfplan("export '" + path("hover.csv") + "' --to poly4d --timescale 2 -o '" + path("s.bin") + "'");
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  EXPECT_EQ(slow.err.find("warning"), std::string::npos) << slow.err;
}

TEST_F(ExportCli, CompressedRefusalExitsTwoWithTheFigure) {
  const auto r = runCfplan("export '" + kFigure8 + "' --to compressed --tolerance-mm 0.01 -o '" + path("f8.cbin") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exceeds the tolerance of 0.01 mm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("f8.cbin")));
}

TEST_F(ExportCli, BadInputExitsTwoAndUnwritableOutputExitsFour) {
  EXPECT_EQ(runCfplan("info '" + path("missing.csv") + "'").exit_code, 2);
  EXPECT_EQ(runCfplan("export '" + kFigure8 + "' --to yaml -o '" + path("x") + "'").exit_code, 2);
  writeFileAtomically(path("bad.csv"), "duration\n1,2,3\n");
  const auto bad = runCfplan("info '" + path("bad.csv") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.csv:2"), std::string::npos) << bad.err;
  writeFileAtomically(path("file"), "x");
  EXPECT_EQ(runCfplan("export '" + kFigure8 + "' --to csv -o '" + path("file") + "/out.csv'").exit_code, 4);
}

}  // namespace
}  // namespace cfplan
