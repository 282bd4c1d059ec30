#include "export/c_header.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "export/poly4d.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

TrajectoryMetadata figureEightMetadata() {
  TrajectoryMetadata m;
  m.mission_name = "figure */ eight";  // must not end the comment early
  m.vehicle_preset = "cf21";
  return m;
}

TEST(CHeader, CarriesTheExactPoly4dBytes) {
  const Trajectory t = test::compressedExample();
  const std::string text = writeCHeader(t, figureEightMetadata(), "figure8");
  std::vector<std::uint8_t> bytes;
  const std::string body = text.substr(text.find("figure8_poly4d[264] = {"));
  // Every "0xHH," of the array, in order (plain scanning: std::regex trips GCC 12 warnings).
  for (std::size_t at = body.find("0x"); at != std::string::npos && at + 4 < body.size(); at = body.find("0x", at + 1)) {
    if (body[at + 4] != ',') continue;
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(body.substr(at + 2, 2), nullptr, 16)));
  }
  EXPECT_EQ(bytes, encodePoly4d(t));
  EXPECT_NE(text.find("#define FIGURE8_PIECE_COUNT 2u"), std::string::npos);
  EXPECT_NE(text.find("#define FIGURE8_DURATION_S 3.5f"), std::string::npos);
  EXPECT_NE(text.find("#define FIGURE8_BYTES 264u"), std::string::npos);
}

TEST(CHeader, CommentNamesMissionVehicleAndVersion) {
  const std::string text = writeCHeader(test::poly4dExample(), figureEightMetadata());
  EXPECT_NE(text.find(" * mission: figure * / eight"), std::string::npos) << text;
  EXPECT_NE(text.find(" * vehicle: cf21"), std::string::npos);
  EXPECT_NE(text.find(std::string(" * cfplan version: ") + CFPLAN_VERSION), std::string::npos);
  EXPECT_EQ(text.find("*/ eight"), std::string::npos);
}

TEST(CHeader, SymbolsAreMadeIntoCIdentifiers) {
  EXPECT_EQ(cIdentifier("figure-8.traj"), "figure_8_traj");
  EXPECT_EQ(cIdentifier("8shape"), "_8shape");
  EXPECT_EQ(cIdentifier(""), "_");
}

TEST(CHeader, WholeNumberDurationIsStillAFloatLiteral) {
  Segment s;
  s.duration_s = 2.0;
  EXPECT_NE(writeCHeader(Trajectory({s}), {}).find("_DURATION_S 2.0f"), std::string::npos);
}

TEST(CHeader, CompilesAsC) {
  if (std::system("command -v cc > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc) on PATH";
  const auto dir = std::filesystem::temp_directory_path() / ("cfplan_header_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::mt19937_64 rng(8);
  {
    std::ofstream(dir / "traj.h") << writeCHeader(test::randomSmoothTrajectory(rng, 5), figureEightMetadata(), "my-traj");
    std::ofstream(dir / "use.c") << "#include \"traj.h\"\n"
                                    "unsigned first(void) { return my_traj_poly4d[0] + MY_TRAJ_PIECE_COUNT + MY_TRAJ_BYTES; }\n"
                                    "float total(void) { return MY_TRAJ_DURATION_S; }\n"
                                    "typedef char size_ok[sizeof my_traj_poly4d == MY_TRAJ_BYTES ? 1 : -1];\n";
  }
  const std::string cmd = "cc -std=c99 -Wall -Wextra -pedantic -Werror -fsyntax-only " + (dir / "use.c").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cfplan::firmware
