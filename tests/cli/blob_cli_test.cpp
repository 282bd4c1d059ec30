// End-to-end: flights longer than the trajectory memory as double-buffered blobs with one
// manifest per format, read back by `info` and `check` as one flight, and the host script.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "support/run_binary.hpp"
#include "support/crazyswarm_csv.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;
using testing::runCfplan;

/// `pieces` rest-to-rest moves of 1 m along x and back, 3 s each, at z = 1 (peak 0.73 m/s),
/// as a Crazyswarm CSV: every join is a rest, so any cut is a hand-over at rest.
std::string shuttleCsv(int pieces) {
  std::vector<testing::XMove> moves;
  for (int p = 0; p < pieces; ++p) moves.push_back({3.0, p % 2 == 0 ? 0.0 : 1.0, p % 2 == 0 ? 1.0 : -1.0, 1.0});
  return testing::restToRestCsv(moves);
}

class BlobCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    writeFileAtomically(path("shuttle.csv"), shuttleCsv(40));  // 5280 poly4d bytes: 15 + 15 + 10
  }
  /// Quoted for the shell (appended: GCC 12 gives a false -Wrestrict for "'" + path here).
  std::string q(const std::string& name) const {
    std::string quoted(1, '\'');
    quoted.append(path(name)).push_back('\'');
    return quoted;
  }
  nlohmann::json json(const std::string& name) const { return nlohmann::json::parse(readFile(path(name))); }

  /// Exports the shuttle as three poly4d blobs, rewrites the manifest with `edit` applied.
  void tamper(const std::function<void(nlohmann::json&)>& edit) {
    ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
    nlohmann::json doc = json("out/s.poly4d.manifest.json");
    edit(doc);
    writeFileAtomically(path("out/s.poly4d.manifest.json"), doc.dump(1));
  }
};

TEST_F(BlobCli, OneExportPerFormatGivesTwoManifestsThatDoNotCollide) {
  // 600 bytes of memory: compressed (17 bytes a piece here) must split too.
  for (const char* f : {"poly4d", "compressed"}) {
    const auto r = runCfplan("export --json " + q("shuttle.csv") + " --to " + f + " --memory-bytes 600 -o " + q(std::string("out/s.") + f));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["manifest"], path(std::string("out/s.") + f + ".manifest.json"));
  }
  const auto p = json("out/s.poly4d.manifest.json"), c = json("out/s.compressed.manifest.json");
  EXPECT_EQ(p["trajectory_format"], "poly4d");
  EXPECT_EQ(c["trajectory_format"], "compressed");
  EXPECT_EQ(p["blobs"].size(), 20u);  // regions of 264 bytes: 2 pieces
  EXPECT_GE(c["blobs"].size(), 3u);
  for (const auto* m : {&p, &c}) {
    for (std::size_t k = 0; k < (*m)["blobs"].size(); ++k) {
      const auto& b = (*m)["blobs"][k];
      EXPECT_EQ(b["trajectory_id"], k % 2);
      const fs::path file = fs::path(path("out")) / b["file"].get<std::string>();
      EXPECT_EQ(file.extension().string().substr(1), (*m)["trajectory_format"].get<std::string>());
      EXPECT_TRUE(fs::exists(file)) << file;
    }
  }
  EXPECT_FALSE(fs::exists(path("out/s.manifest.json")));  // the old shared name
}

TEST_F(BlobCli, ReExportIntoAUsedFolderLeavesNoStaleBlob) {
  ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
  EXPECT_TRUE(fs::exists(path("out/s-2.poly4d")));
  writeFileAtomically(path("short.csv"), shuttleCsv(33));  // 15 + 15 + 3: still three
  writeFileAtomically(path("shorter.csv"), shuttleCsv(20));  // fits: one blob
  ASSERT_EQ(runCfplan("export --quiet " + q("shorter.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
  EXPECT_TRUE(fs::exists(path("out/s.poly4d")));
  for (const char* stale : {"out/s-0.poly4d", "out/s-1.poly4d", "out/s-2.poly4d", "out/s.poly4d.manifest.json"}) {
    EXPECT_FALSE(fs::exists(path(stale))) << stale;
  }
  ASSERT_EQ(runCfplan("export --quiet " + q("short.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
  EXPECT_FALSE(fs::exists(path("out/s.poly4d")));
  EXPECT_EQ(json("out/s.poly4d.manifest.json")["blobs"].size(), 3u);
}

TEST_F(BlobCli, InfoAndCheckReadTheManifestAsOneFlight) {
  ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
  const auto info = runCfplan("info " + q("out/s.poly4d.manifest.json"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("40 pieces, 120 s"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("manifest: 3 poly4d blobs in 2 regions"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("blob 1: s-1.poly4d, region 1 at offset 1980, id 1, 1980 bytes, 15 pieces, t = 45 .. 90 s"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("hand-over 1 -> 2 at t = 90 s: at rest"), std::string::npos) << info.out;
  // One compressed blob would do: info says so.
  EXPECT_NE(info.out.find("choice: fits one compressed blob"), std::string::npos) << info.out;

  const auto check = runCfplan("check --json " + q("out/s.poly4d.manifest.json"));
  ASSERT_EQ(check.exit_code, 0) << check.out << check.err;
  const auto doc = nlohmann::json::parse(check.out);
  EXPECT_EQ(doc["files"][0]["status"], "feasible");
  EXPECT_EQ(doc["files"][0]["pieces"], 40);
  bool saw_handover = false;
  for (const auto& c : doc["files"][0]["checks"]) {
    if (c["name"] == "handover_speed") {
      saw_handover = true;
      EXPECT_TRUE(c["ok"].get<bool>());
      EXPECT_LT(c["peak"].get<double>(), 1e-5);
    }
  }
  EXPECT_TRUE(saw_handover);
}

TEST_F(BlobCli, TamperedManifestsExitTwoNamingFileAndFieldWhileOtherFilesAreStillChecked) {
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& d) { d["blobs"][1]["trajectory_id"] = 0; }, "blobs[1].trajectory_id"},
      {[](nlohmann::json& d) { d["blobs"][2]["upload_offset"] = 3000; }, "blobs[2].upload_offset"},
      {[](nlohmann::json& d) { d["blobs"][1]["file"] = "gone.poly4d"; }, "blobs[1].file"},
      {[](nlohmann::json& d) { d["regions"][1]["offset"] = 1000; }, "regions[1].offset"},
      {[](nlohmann::json& d) { d["blobs"][1]["start_time_s"] = 44.0; }, "blobs[1].start_time_s"},
  };
  const std::string manifest = path("out/s.poly4d.manifest.json");
  for (const Case& c : cases) {
    fs::remove_all(path("out"));
    tamper(c.edit);
    const auto check = runCfplan("check --json '" + manifest + "' " + q("shuttle.csv"));
    EXPECT_EQ(check.exit_code, 2) << c.field << "\n" << check.out;
    const auto doc = nlohmann::json::parse(check.out);
    EXPECT_EQ(doc["files"][0]["status"], "error") << c.field;
    EXPECT_EQ(doc["files"][0]["message"].get<std::string>().rfind(manifest + ": " + c.field + ":", 0), 0u)
        << doc["files"][0]["message"];
    EXPECT_EQ(doc["files"][1]["status"], "feasible") << c.field;  // the other file is still checked
    const auto info = runCfplan("info '" + manifest + "'");
    EXPECT_EQ(info.exit_code, 2) << c.field;
    EXPECT_NE(info.err.find(manifest + ": " + c.field + ":"), std::string::npos) << info.err;
  }
  // A blob file removed after the export.
  fs::remove_all(path("out"));
  tamper([](nlohmann::json&) {});
  fs::remove(path("out/s-2.poly4d"));
  const auto missing = runCfplan("check '" + manifest + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("blobs[2].file"), std::string::npos) << missing.err;
}

TEST_F(BlobCli, HostScriptPrintsTheUploadDefineStartSequence) {
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d -o " + q("out/s.poly4d")).exit_code, 0);
  const std::string script = std::string(CFPLAN_SOURCE_DIR) + "/scripts/fly_manifest.py";
  const std::string out = path("steps.txt");
  ASSERT_EQ(std::system(("python3 '" + script + "' " + q("out/s.poly4d.manifest.json") + " > '" + out + "'").c_str()), 0);
  std::istringstream lines(readFile(out));
  std::vector<std::string> steps;
  for (std::string line; std::getline(lines, line);) steps.push_back(line);
  ASSERT_EQ(steps.size(), 9u) << readFile(out);  // 3 uploads, 3 defines, 3 starts
  EXPECT_NE(steps[0].find("upload  blob 0  s-0.poly4d  1980 bytes at offset 0"), std::string::npos) << steps[0];
  EXPECT_NE(steps[1].find("define  id 0  type 0 (poly4d)  offset 0  15 pieces"), std::string::npos) << steps[1];
  EXPECT_NE(steps[2].find("upload  blob 1"), std::string::npos);
  EXPECT_NE(steps[3].find("offset 1980"), std::string::npos);
  EXPECT_NE(steps[4].find("start   id 0  blob 0"), std::string::npos);
  EXPECT_EQ(steps[5].rfind("t=45.000", 0), 0u) << steps[5];
  EXPECT_NE(steps[5].find("start   id 1  blob 1"), std::string::npos);
  EXPECT_NE(steps[6].find("upload  blob 2"), std::string::npos);
  EXPECT_NE(steps[6].find("before t=90.000"), std::string::npos) << steps[6];
  EXPECT_NE(steps[8].find("start   id 0  blob 2"), std::string::npos);
  // A tampered manifest is refused with the field named.
  tamper([](nlohmann::json& d) { d["blobs"][1]["trajectory_id"] = 0; });
  EXPECT_EQ(WEXITSTATUS(std::system(("python3 '" + script + "' " + q("out/s.poly4d.manifest.json") + " 2> '" + out + "'").c_str())), 2);
  EXPECT_NE(readFile(out).find("blobs[1].trajectory_id"), std::string::npos) << readFile(out);
}

// Issue 21 item 3: a manifest records the timescale its times are for; check and simulate
// fly it at that timescale unless told otherwise, say which one they assumed, and warn when
// --timescale disagrees; the host script scales every time to its --timescale.
TEST_F(BlobCli, ManifestsRecordTheirTimescaleAndCheckSimulateAndTheHostScriptFollowIt) {
  ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d --timescale 2 -o " + q("slow/s.poly4d")).exit_code, 0);
  const nlohmann::json m = json("slow/s.poly4d.manifest.json");
  EXPECT_EQ(m["timescale"], 2.0);
  EXPECT_DOUBLE_EQ(m["blobs"][1]["start_time_s"].get<double>(), 90.0);  // 15 pieces of 3 s, at timescale 2
  EXPECT_DOUBLE_EQ(m["duration_s"].get<double>(), 240.0);
  const std::string manifest = q("slow/s.poly4d.manifest.json");

  const auto assumed = runCfplan("check --json " + manifest);
  ASSERT_EQ(assumed.exit_code, 0) << assumed.out << assumed.err;
  const auto file = nlohmann::json::parse(assumed.out)["files"][0];
  EXPECT_EQ(file["timescale"], 2.0);
  EXPECT_EQ(file["timescale_source"], "manifest");
  EXPECT_DOUBLE_EQ(file["duration_s"].get<double>(), 240.0);
  EXPECT_TRUE(file["warnings"].empty()) << file["warnings"];
  const auto text = runCfplan("check " + manifest);
  EXPECT_NE(testing::unwrapped(text.out).find("timescale 2 (the manifest's recorded timescale)"), std::string::npos) << text.out;

  const auto mismatch = runCfplan("check --json --timescale 1 " + manifest);
  const auto f1 = nlohmann::json::parse(mismatch.out)["files"][0];
  EXPECT_EQ(f1["timescale"], 1.0);
  EXPECT_EQ(f1["timescale_source"], "--timescale");
  EXPECT_EQ(f1["manifest_timescale"], 2.0);
  ASSERT_TRUE(f1.contains("warnings")) << mismatch.out;
  EXPECT_NE(mismatch.err.find("warning: "), std::string::npos) << mismatch.err;
  EXPECT_NE(mismatch.err.find("differs from the manifest's recorded timescale 2"), std::string::npos) << mismatch.err;

  const auto sim = runCfplan("simulate --json " + manifest);
  ASSERT_EQ(sim.exit_code, 0) << sim.out << sim.err;
  const auto sf = nlohmann::json::parse(sim.out)["files"][0];
  EXPECT_EQ(sf["timescale"], 2.0);
  EXPECT_EQ(sf["timescale_source"], "manifest");
  EXPECT_DOUBLE_EQ(sf["duration_s"].get<double>(), 240.0);
  const auto sim_mismatch = runCfplan("simulate --timescale 3 " + manifest);
  EXPECT_NE(sim_mismatch.err.find("differs from the manifest's recorded timescale 2"), std::string::npos) << sim_mismatch.err;
  EXPECT_NE(sim_mismatch.out.find("timescale 3 (--timescale; the manifest's times are for 2)"), std::string::npos) << sim_mismatch.out;

  // The host script: the manifest's timescale by default, or every time scaled to --timescale.
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const std::string script = std::string(CFPLAN_SOURCE_DIR) + "/scripts/fly_manifest.py";
  auto steps = [&](const std::string& args) {
    const std::string out = path("steps.txt");
    EXPECT_EQ(std::system(("python3 '" + script + "' " + args + " > '" + out + "' 2>/dev/null").c_str()), 0);
    std::istringstream lines(readFile(out));
    std::vector<std::string> v;
    for (std::string line; std::getline(lines, line);) v.push_back(line);
    return v;
  };
  const auto own = steps(manifest);
  ASSERT_EQ(own.size(), 9u);
  EXPECT_EQ(own[5].rfind("t=90.000", 0), 0u) << own[5];
  EXPECT_NE(own[5].find("time_scale=2"), std::string::npos) << own[5];
  ASSERT_EQ(runCfplan("export --quiet " + q("shuttle.csv") + " --to poly4d -o " + q("fast/s.poly4d")).exit_code, 0);
  const auto scaled = steps(q("fast/s.poly4d.manifest.json") + " --timescale 2");
  ASSERT_EQ(scaled.size(), 9u);
  EXPECT_EQ(scaled[5].rfind("t=90.000", 0), 0u) << scaled[5];  // not 45: blob 0 still flies then
  EXPECT_NE(scaled[5].find("time_scale=2"), std::string::npos) << scaled[5];
  // Blob 2 is uploaded the margin after blob 1's start was sent, not with it.
  EXPECT_EQ(scaled[6].rfind("t=91.000", 0), 0u) << scaled[6];
  EXPECT_EQ(scaled[8].rfind("t=180.000", 0), 0u) << scaled[8];
}

// Issue 21 item 2: the firmware release. A compressed table with a yaw other than 0 needs
// 2026.08 (before, each stored unit of 0.1 degree is read as 10 rad).
TEST_F(BlobCli, FirmwareTargetsRefuseOrNameWhatCompressedYawNeeds) {
  writeFileAtomically(path("yaw1.yaml"), R"(cfplan: 1
name: yaw1
start: {position: [0, 0, 1], yaw: 1.0}
limits: {velocity: 1.0, acceleration: 2.0}
solver: {order: as_given}
output: {formats: [poly4d, compressed], firmware: "2025.02"}
waypoints:
  - {id: a, position: [1, 0, 1]}
  - {id: b, position: [1, 1, 1]}
)");
  const auto refused = runCfplan("solve " + q("yaw1.yaml") + " -o " + q("old"));
  EXPECT_EQ(refused.exit_code, 2) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("output.firmware 2025.02: start.yaw is 1 rad"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(path("old")));

  std::string current = readFile(path("yaw1.yaml"));
  current.replace(current.find(", firmware: \"2025.02\""), std::string(", firmware: \"2025.02\"").size(), "");
  writeFileAtomically(path("yaw1.yaml"), current);
  const auto solved = runCfplan("solve --json " + q("yaw1.yaml") + " -o " + q("new"));
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  const auto doc = nlohmann::json::parse(solved.out);
  EXPECT_EQ(doc["firmware_target"], "2026.08");
  for (const auto& o : doc["outputs"]) {
    if (o["format"] == "compressed") {
      EXPECT_EQ(o["requires_firmware"], "2026.08") << o;
    } else {
      EXPECT_TRUE(o["requires_firmware"].is_null()) << o;  // poly4d yaw reads the same on every release
    }
  }
  const auto text = runCfplan("solve " + q("yaw1.yaml") + " -o " + q("new"));
  EXPECT_NE(testing::unwrapped(text.out).find("compressed needs firmware >= 2026.08"), std::string::npos) << text.out;

  const std::string table = q("new/yaw1.compressed");
  const auto old_check = runCfplan("check --json --limit velocity=5 --limit acceleration=10 --firmware 2025.02 " + table);
  EXPECT_EQ(old_check.exit_code, 1) << old_check.out;
  const auto f = nlohmann::json::parse(old_check.out)["files"][0];
  EXPECT_EQ(f["status"], "infeasible");
  EXPECT_NE(f["message"].get<std::string>().find("5730 rad"), std::string::npos) << f["message"];
  const auto new_check = runCfplan("check --json --limit velocity=5 --limit acceleration=10 " + table);
  EXPECT_EQ(new_check.exit_code, 0) << new_check.out;
  EXPECT_EQ(nlohmann::json::parse(new_check.out)["files"][0]["requires_firmware"], "2026.08");
  EXPECT_EQ(runCfplan("check --limit velocity=5 --limit acceleration=10 --firmware 2026.08 " + table).exit_code, 0);
  EXPECT_EQ(runCfplan("check --firmware 26.8 " + table).exit_code, 2);

  const auto exported = runCfplan("export " + q("new/yaw1.poly4d") + " --to compressed --firmware 2025.02 -o " + q("x.compressed"));
  EXPECT_EQ(exported.exit_code, 2);
  EXPECT_NE(exported.err.find("firmware 2025.02 cannot fly"), std::string::npos) << exported.err;
  EXPECT_FALSE(fs::exists(path("x.compressed")));
  EXPECT_EQ(runCfplan("export --quiet " + q("new/yaw1.poly4d") + " --to poly4d --firmware 2025.02 -o " + q("x.poly4d")).exit_code, 0);
}

TEST_F(BlobCli, SolveSplitsAFlightWithHoldsAndSaysWhenCompressedWouldFitOneBlob) {
  writeFileAtomically(path("hops.yaml"), R"(cfplan: 1
name: hops
start: {position: [0, 0, 1]}
solver: {order: as_given}
output: {memory_bytes: 1200}
waypoints:
  - {id: a, position: [1, 0, 1], hold: 0.5}
  - {id: b, position: [1, 1, 1], hold: 0.5}
  - {id: c, position: [0, 1, 1], hold: 0.5}
  - {id: d, position: [-1, 1, 1], hold: 0.5}
  - {id: e, position: [-1, 0, 1], hold: 0.5}
  - {id: f, position: [-1, -1, 1], hold: 0.5}
)");
  const auto r = runCfplan("solve " + q("hops.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("out/hops.poly4d.manifest.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("choice     fits one compressed blob"), std::string::npos) << r.out;
  const auto check = runCfplan("check --mission " + q("hops.yaml") + " " + q("out/hops.poly4d.manifest.json"));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

}  // namespace
}  // namespace cfplan

namespace cfplan {
namespace {

// A lawn-mower scan of 48 points without a single hold: solve must place the stops that
// make every blob hand-over a rest itself, and the sequence must check as one flight.
TEST_F(BlobCli, SolvePlacesStopsForHandOversAtRestInALongFlightWithoutHolds) {
  std::ostringstream m;
  m << "cfplan: 1\nname: mower\nworkspace: {min: [-1, -1, 0], max: [7, 7, 2]}\nstart: {position: [0, 0, 0]}\n"
       "solver: {order: as_given}\noutput: {formats: [poly4d, compressed, header, json]}\nwaypoints:\n";
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 8; ++col) {
      const int c = row % 2 ? 7 - col : col;
      m << "  - {id: p" << row << c << ", position: [" << 0.8 * c << ", " << 1.1 * row << ", " << (1.0 + 0.1 * (c % 3)) << "]}\n";
    }
  }
  writeFileAtomically(path("mower.yaml"), m.str());
  const auto r = runCfplan("solve --json " + q("mower.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_GT(doc["handover_stops"].get<int>(), 0);
  const auto manifest = json("out/mower.poly4d.manifest.json");
  ASSERT_GE(manifest["blobs"].size(), 3u);
  const auto check = runCfplan("check --json --mission " + q("mower.yaml") + " " + q("out/mower.poly4d.manifest.json"));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const auto info = runCfplan("info --json " + q("out/mower.poly4d.manifest.json"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto info_doc = nlohmann::json::parse(info.out);  // kept: the loop walks into it
  ASSERT_FALSE(info_doc["manifest"]["handovers"].empty());
  for (const auto& h : info_doc["manifest"]["handovers"]) EXPECT_TRUE(h["at_rest"].get<bool>()) << h.dump();
}

// Issue 21 item 8: one flight per format. The poly4d tables need hand-over stops (15 pieces
// a region); the compressed table holds this flight in one blob, so it gets its own flight
// without them, faster, and the summary says which flight each file holds.
TEST_F(BlobCli, TheCompressedTableHoldsItsOwnFasterFlightWhenPoly4dNeedsStops) {
  std::ostringstream m;
  m << "cfplan: 1\nname: mower\nworkspace: {min: [-1, -1, 0], max: [7, 7, 2]}\nstart: {position: [0, 0, 0]}\n"
       "solver: {order: as_given}\noutput: {formats: [poly4d, compressed, json]}\nwaypoints:\n";
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 8; ++col) {
      const int c = row % 2 ? 7 - col : col;
      m << "  - {id: p" << row << c << ", position: [" << 0.8 * c << ", " << 1.1 * row << ", " << (1.0 + 0.1 * (c % 3)) << "]}\n";
    }
  }
  writeFileAtomically(path("mower.yaml"), m.str());
  const auto r = runCfplan("solve --json --no-report " + q("mower.yaml") + " -o " + q("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_GT(doc["handover_stops"].get<int>(), 0);
  ASSERT_TRUE(doc["compressed_flight"].is_object()) << r.out;
  const double shared = doc["duration_s"].get<double>(), own = doc["compressed_flight"]["duration_s"].get<double>();
  EXPECT_EQ(doc["compressed_flight"]["handover_stops"], 0);
  EXPECT_LT(own, shared);
  std::printf("mower (33 points): poly4d %.3f s with %d stops, compressed %.3f s without\n", shared, doc["handover_stops"].get<int>(), own);
  for (const auto& o : doc["outputs"]) {
    if (o["format"] == "manifest") continue;
    EXPECT_DOUBLE_EQ(o["duration_s"].get<double>(), o["format"] == "compressed" ? own : shared) << o;
  }
  // The files hold what the summary says: one compressed blob of the faster flight,
  // certified against the mission, and the poly4d blobs of the one with stops.
  const auto info = nlohmann::json::parse(runCfplan("info --json " + q("out/mower.compressed")).out);
  EXPECT_NEAR(info["duration_s"].get<double>(), own, 1e-3);
  EXPECT_NEAR(json("out/mower.poly4d.manifest.json")["duration_s"].get<double>(), shared, 1e-3);
  EXPECT_EQ(runCfplan("check --quiet --mission " + q("mower.yaml") + " " + q("out/mower.compressed")).exit_code, 0);
  const auto text = runCfplan("solve --no-report " + q("mower.yaml") + " -o " + q("out"));
  EXPECT_NE(testing::unwrapped(text.out).find("the compressed table holds its own, faster flight"), std::string::npos) << text.out;
  // Compressed alone: the flight is planned for it in the first place, no second one.
  const auto alone = runCfplan("solve --json --no-report --formats compressed " + q("mower.yaml") + " -o " + q("alone"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const auto alone_doc = nlohmann::json::parse(alone.out);
  EXPECT_TRUE(alone_doc["compressed_flight"].is_null());
  EXPECT_EQ(alone_doc["handover_stops"], 0);
}

// Issue 27: the compressed table's millimetres amplify in short pieces (jerk by 210 / T^3
// per millimetre), so the shared flight's bends round the forest's pillars break its joins.
// The compressed file gets the flight planned for compressed alone (pieces of at least
// 0.5 s); poly4d keeps the shared one. Each file holds the flight its format alone gets,
// and each certifies as written.
TEST_F(BlobCli, TheCompressedTableGetsItsOwnFlightWhenItsRoundingBreaksTheShared) {
  const std::string forest = q(std::string(CFPLAN_SOURCE_DIR) + "/missions/forest.yaml");
  auto solved = [&](const std::string& formats, const std::string& out) {
    const auto r = runCfplan("solve --json --no-report --formats " + formats + " " + forest + " -o " + q(out));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto both = solved("poly4d,compressed,csv", "both");
  const auto poly4d = solved("poly4d", "poly4d");
  const auto compressed = solved("compressed", "compressed");
  ASSERT_TRUE(both["compressed_flight"].is_object()) << both.dump();
  const double shared = both["duration_s"].get<double>(), own = both["compressed_flight"]["duration_s"].get<double>();
  EXPECT_DOUBLE_EQ(shared, poly4d["duration_s"].get<double>());
  EXPECT_DOUBLE_EQ(own, compressed["duration_s"].get<double>());
  EXPECT_TRUE(compressed["compressed_flight"].is_null());
  // Slowing the shared flight until its compressed table certified cost 15 % here; the
  // compressed flight of its own costs 1 to 2 % (1.0 % at 26.34 s shared, 1.03 % at 26.06 s).
  EXPECT_LT(own, 1.02 * shared);
  for (const auto& o : both["outputs"]) EXPECT_DOUBLE_EQ(o["duration_s"].get<double>(), o["format"] == "compressed" ? own : shared) << o;
  for (const char* file : {"both/forest.poly4d", "both/forest.compressed", "both/forest.csv"}) {
    EXPECT_EQ(runCfplan("check --quiet --mission " + forest + " " + q(file)).exit_code, 0) << file;
  }
  // The compressed table of the shared flight is the one that fails (a join's jerk).
  EXPECT_EQ(runCfplan("export " + q("both/forest.csv") + " --to compressed -o " + q("fast.compressed")).exit_code, 0);
  const auto check = runCfplan("check --json --mission " + forest + " " + q("fast.compressed"));
  EXPECT_EQ(check.exit_code, 1) << check.out;
  EXPECT_NE(check.out.find("continuity"), std::string::npos);
  const auto text = runCfplan("solve --no-report --formats poly4d,compressed " + forest + " -o " + q("text"));
  EXPECT_NE(testing::unwrapped(text.out).find("the compressed table holds its own"), std::string::npos) << text.out;
  std::printf("forest: poly4d %.3f s, compressed %.3f s\n", shared, own);
}

}  // namespace
}  // namespace cfplan
