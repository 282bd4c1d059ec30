#include "export/poly4d.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "firmware_evaluator.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

using test::fwEvalPoly4d;
using test::fwParsePoly4d;

// Float32 coefficients evaluated in float: the note measured 2e-5..5e-5 m on wiggly pieces.
constexpr double kFirmwarePositionTolerance_m = 1e-4;

void putFloatAt(std::vector<std::uint8_t>& bytes, std::size_t offset, float v) {
  std::memcpy(bytes.data() + offset, &v, 4);
}

TEST(Poly4d, WorkedExampleEncodesToTheGoldenBytes) {
  EXPECT_EQ(encodePoly4d(test::poly4dExample()), test::readBytes(test::goldenPath("poly4d_example_3_1.bin")));
}

TEST(Poly4d, GoldenBytesEvaluateToTheFirmwaresStatedValuesAtOneSecond) {
  const auto pieces = fwParsePoly4d(test::readBytes(test::goldenPath("poly4d_example_3_1.bin")));
  ASSERT_EQ(pieces.size(), 1u);
  const auto s = fwEvalPoly4d(pieces, 1.0f);
  EXPECT_NEAR(s.position[0], 1.5, 1e-6);
  EXPECT_NEAR(s.position[1], 0.9, 1e-6);
  EXPECT_NEAR(s.position[2], 1.0, 1e-6);
  EXPECT_NEAR(s.yaw, 0.1, 1e-6);
  EXPECT_NEAR(s.velocity[0], 0.5, 1e-6);
  EXPECT_NEAR(s.velocity[1], 1.7, 1e-6);
  EXPECT_NEAR(s.velocity[2], 0.0, 1e-6);
  EXPECT_NEAR(s.acceleration[1], 1.4, 1e-6);
}

TEST(Poly4d, DecodingTheGoldenBytesGivesBackTheExampleWithinFloatRounding) {
  const Trajectory t = decodePoly4d(test::readBytes(test::goldenPath("poly4d_example_3_1.bin")), "golden");
  const Trajectory original = test::poly4dExample();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.segment(0).duration_s, 2.0);
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t k = 0; k < 8; ++k) {
      EXPECT_EQ(t.segment(0).axes[a].c[k], static_cast<float>(original.segment(0).axes[a].c[k])) << a << " " << k;
    }
  }
}

TEST(Poly4d, FirmwareRuleEvaluationFollowsARandomTrajectoryWithinATenthOfAMillimetre) {
  std::mt19937_64 rng(7);
  const Trajectory t = test::randomSmoothTrajectory(rng, 25);
  const auto pieces = fwParsePoly4d(encodePoly4d(t));
  double worst = 0.0;
  for (double time = 0.0; time <= t.duration_s() + 1.0; time += 0.001) {
    const auto fw = fwEvalPoly4d(pieces, static_cast<float>(time));
    const FlatState ref = t.state(time);
    for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(fw.position[static_cast<std::size_t>(a)] - ref.position_W[a]));
    worst = std::max(worst, std::abs(fw.yaw - ref.yaw_rad));
  }
  EXPECT_LE(worst, kFirmwarePositionTolerance_m);
  RecordProperty("max_firmware_rule_error_m", std::to_string(worst));
}

TEST(Poly4d, PastTheEndTheFirmwareHoldsTheLastPointWithZeroVelocity) {
  const auto pieces = fwParsePoly4d(encodePoly4d(test::poly4dExample()));
  const auto s = fwEvalPoly4d(pieces, 5.0f);
  EXPECT_NEAR(s.position[0], 2.0, 1e-6);
  EXPECT_NEAR(s.position[1], 4.0 - 0.8, 1e-6);
  EXPECT_EQ(s.velocity[1], 0.0f);
  EXPECT_EQ(s.acceleration[1], 0.0f);
}

TEST(Poly4d, EncoderRefusesACoefficientBeyondFloat32) {
  Segment s;
  s.duration_s = 1.0;
  s[Axis::kZ] = Polynomial::fromCoefficients({1.0, 1e300});
  EXPECT_THROW(encodePoly4d(Trajectory({s})), InputError);
}

TEST(Poly4d, ReaderRefusesAnEmptyFile) { EXPECT_THROW(decodePoly4d({}, "f.bin"), InputError); }

TEST(Poly4d, ReaderNamesTheTruncatedPieceAndItsOffset) {
  auto bytes = encodePoly4d(test::compressedExample());
  bytes.resize(bytes.size() - 5);
  try {
    decodePoly4d(bytes, "f.bin");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("f.bin"), std::string::npos) << m;
    EXPECT_NE(m.find("piece 1"), std::string::npos) << m;
    EXPECT_NE(m.find("byte offset 132"), std::string::npos) << m;
  }
}

TEST(Poly4d, ReaderRefusesNanAndInfinityWithTheirOffset) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    auto bytes = encodePoly4d(test::compressedExample());
    putFloatAt(bytes, 132 + 4 * 9, bad);  // piece 1, y coefficient 1
    try {
      decodePoly4d(bytes, "f.bin");
      FAIL() << "no error";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("piece 1 at byte offset 168"), std::string::npos) << m;
      EXPECT_NE(m.find("y coefficient 1"), std::string::npos) << m;
    }
  }
}

TEST(Poly4d, ReaderRefusesZeroNegativeAndNonFiniteDurations) {
  for (float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
    auto bytes = encodePoly4d(test::poly4dExample());
    putFloatAt(bytes, 128, bad);
    try {
      decodePoly4d(bytes, "f.bin");
      FAIL() << "no error for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("byte offset 128: duration"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cfplan::firmware
