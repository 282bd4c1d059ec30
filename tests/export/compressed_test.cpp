#include "export/compressed.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "firmware_evaluator.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

using test::FwCompressedPlayer;

// The bound is certified in exact arithmetic; the firmware's float32 decoding and
// evaluation add about 1e-5 m (firmware-formats.md section 4.2), allowed for here.
constexpr double kFloatEvaluationAllowance_m = 1e-4;

std::vector<std::uint8_t> golden() { return test::readBytes(test::goldenPath("compressed_example_4_5.bin")); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// Largest |firmware-rule evaluation of `bytes` - original| over dense times (m, rad).
std::pair<double, double> measuredDeviation(const std::vector<std::uint8_t>& bytes, const Trajectory& t, double step_s = 0.001) {
  FwCompressedPlayer player(bytes);
  double position = 0.0;
  double yaw = 0.0;
  for (double time = 0.0; time <= t.duration_s() + 0.5; time += step_s) {
    const auto fw = player.evaluate(static_cast<float>(time));
    const FlatState ref = t.state(time);
    double squared = 0.0;
    for (int a = 0; a < 3; ++a) squared += std::pow(fw.position[static_cast<std::size_t>(a)] - ref.position_W[a], 2);
    position = std::max(position, std::sqrt(squared));
    yaw = std::max(yaw, std::abs(fw.yaw - ref.yaw_rad));
  }
  return {position, yaw};
}

TEST(Compressed, WorkedExampleTrajectoryEncodesToTheGolden55Bytes) {
  const CompressedEncoding enc = encodeCompressed(test::compressedExample());
  EXPECT_EQ(enc.bytes, golden());
  ASSERT_EQ(enc.pieces.size(), 2u);
  EXPECT_EQ(enc.pieces[0].bezier_degree, (std::array<int, 4>{1, 3, 0, 1}));
  EXPECT_EQ(enc.pieces[1].bezier_degree, (std::array<int, 4>{7, 0, 7, 0}));
  EXPECT_LT(enc.position_deviation_bound_m, 1e-6);  // every control point lies on the mm grid
}

TEST(Compressed, GoldenBytesDecodeToTheFirmwaresCoefficients) {
  const CompressedBlob blob = decodeCompressedBlob(golden(), "golden");
  ASSERT_EQ(blob.pieces.size(), 2u);
  EXPECT_EQ(blob.bytes_used, 55u);
  const auto& y = blob.pieces[0].axes[1];
  EXPECT_NEAR(y[0], 0.0, 1e-7);
  EXPECT_NEAR(y[1], 0.75, 1e-6);
  EXPECT_NEAR(y[2], 0.375, 1e-6);
  EXPECT_NEAR(y[3], -0.125, 1e-6);
  EXPECT_NEAR(blob.pieces[0].axes[3][1], std::numbers::pi / 4.0, 1e-6);
}

TEST(Compressed, GoldenBytesEvaluateToTheFirmwaresStatedValues) {
  FwCompressedPlayer player(golden());
  auto s = player.evaluate(1.0f);
  EXPECT_NEAR(s.position[0], 1.5, 1e-5);
  EXPECT_NEAR(s.position[1], 1.0, 1e-5);
  EXPECT_NEAR(s.position[2], 1.0, 1e-5);
  EXPECT_NEAR(s.yaw, 0.7854, 1e-4);
  EXPECT_NEAR(s.velocity[0], 0.5, 1e-5);
  EXPECT_NEAR(s.velocity[1], 1.125, 1e-5);
  EXPECT_NEAR(s.acceleration[1], 0.0, 1e-5);
  s = player.evaluate(2.75f);
  EXPECT_NEAR(s.position[0], 2.2625, 1e-4);
  EXPECT_NEAR(s.position[1], 2.0, 1e-5);
  EXPECT_NEAR(s.position[2], 1.1711, 1e-4);
  EXPECT_NEAR(s.yaw, std::numbers::pi / 2.0, 1e-5);
  for (float t : {3.5f, 4.0f, 100.0f}) {
    s = player.evaluate(t);
    // The note: "about 1e-5 m" of float error carried out of a 7th-degree piece; 3.9e-5 here.
    EXPECT_NEAR(s.position[0], 2.0, 5e-5);
    EXPECT_NEAR(s.position[1], 2.0, 1e-5);
    EXPECT_NEAR(s.position[2], 1.2, 5e-5);
    EXPECT_EQ(s.velocity[0], 0.0f);
  }
  s = player.evaluate(0.5f);  // going back rewinds
  EXPECT_NEAR(s.position[0], 1.25, 1e-5);
}

TEST(Compressed, LibraryDecoderAgreesWithTheTestEvaluatorToFloatRounding) {
  std::mt19937_64 rng(11);
  const Trajectory t = test::randomSmoothTrajectory(rng, 30);
  const CompressedEncoding enc = encodeCompressed(t);
  const Trajectory decoded = decodeCompressed(enc.bytes, "mem");
  FwCompressedPlayer player(enc.bytes);
  for (double time = 0.0005; time < decoded.duration_s(); time += 0.01) {
    const auto fw = player.evaluate(static_cast<float>(time));
    const FlatState lib = decoded.state(time);
    // At ~40 s a float time step is 4 us and the play-head sums piece starts in float, so
    // agreement is a few 1e-5 m there, not bit-exact.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(fw.position[static_cast<std::size_t>(a)], lib.position_W[a], 1e-4) << time;
  }
}

TEST(Compressed, RandomTrajectoriesStayWithinTheCertifiedBoundWhenFlownByFirmwareRules) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 5; ++round) {
    const Trajectory t = test::randomSmoothTrajectory(rng, 12);
    const CompressedEncoding enc = encodeCompressed(t);
    const auto [position, yaw] = measuredDeviation(enc.bytes, t);
    EXPECT_LE(position, enc.position_deviation_bound_m + kFloatEvaluationAllowance_m) << round;
    EXPECT_LE(yaw, enc.yaw_deviation_bound_rad + kFloatEvaluationAllowance_m) << round;
    EXPECT_LE(enc.position_deviation_bound_m, 0.002);
  }
}

TEST(Compressed, BoundStaysHonestAcrossAPositionJumpItCannotRepresent) {
  Segment a;
  a.duration_s = 1.0;
  a[Axis::kX] = Polynomial::fromCoefficients({0.0, 1.0});
  Segment b = a;
  b[Axis::kX] = Polynomial::fromCoefficients({1.005, 1.0});  // 5 mm jump at the join
  const Trajectory t({a, b});
  CompressedOptions loose;
  loose.position_tolerance_m = 0.01;
  const CompressedEncoding enc = encodeCompressed(t, loose);
  EXPECT_GE(enc.position_deviation_bound_m, 0.0049);
  EXPECT_LE(measuredDeviation(enc.bytes, t).first, enc.position_deviation_bound_m + kFloatEvaluationAllowance_m);
}

TEST(Compressed, RefusesBeyondTheToleranceWithTheFigureInTheMessage) {
  Segment a;
  a.duration_s = 1.0;
  a[Axis::kX] = Polynomial::fromCoefficients({0.0, 1.0});
  Segment b = a;
  b[Axis::kX] = Polynomial::fromCoefficients({1.005, 1.0});
  const Trajectory t({a, b});
  const std::string m = messageOf([&] { encodeCompressed(t); });
  EXPECT_NE(m.find("mm"), std::string::npos) << m;
  EXPECT_NE(m.find("exceeds the tolerance of 2 mm"), std::string::npos) << m;
  EXPECT_NE(m.find("up to 5 mm"), std::string::npos) << m;
}

TEST(Compressed, RoundsToTheNearestMillimetreAndMillisecondInsteadOfTruncating) {
  Segment s;
  s.duration_s = 1.9996;
  s[Axis::kX] = Polynomial::constant(0.9996);
  s[Axis::kY] = Polynomial::constant(-0.0004);
  s[Axis::kZ] = Polynomial::fromCoefficients({1.0, 0.2});
  const CompressedEncoding enc = encodeCompressed(Trajectory({s}));
  const auto blob = decodeCompressedBlob(enc.bytes, "mem");
  EXPECT_FLOAT_EQ(blob.start[0], 1.0f);  // truncation would give 0.999
  EXPECT_FLOAT_EQ(blob.start[1], 0.0f);
  EXPECT_EQ(enc.pieces[0].duration_ms, 2000);
  EXPECT_EQ(enc.bytes.size(), 8u + 5u + 3u);  // x, y constant, z linear, yaw constant
}

TEST(Compressed, RoundsTheRunningTimeSoJoinsStayWithinHalfAMillisecond) {
  std::vector<Segment> segments(3);
  for (auto& s : segments) {
    s.duration_s = 1.0 / 3.0;
    s[Axis::kZ] = Polynomial::constant(1.0);
  }
  const CompressedEncoding enc = encodeCompressed(Trajectory(segments));
  EXPECT_EQ(enc.pieces[0].duration_ms + enc.pieces[1].duration_ms + enc.pieces[2].duration_ms, 1000);
  EXPECT_DOUBLE_EQ(enc.duration_s, 1.0);
}

TEST(Compressed, ControlPointsAreComputedForTheRoundedDuration) {
  // A straight 1 m/s line over 0.9996 s: stored as 1000 ms, the decoded end must be the
  // original's value at the rounded end time, not at 0.9996 s.
  Segment s;
  s.duration_s = 0.9996;
  s[Axis::kX] = Polynomial::fromCoefficients({0.0, 1.0});
  const CompressedEncoding enc = encodeCompressed(Trajectory({s}));
  const auto blob = decodeCompressedBlob(enc.bytes, "mem");
  EXPECT_NEAR(firmwarePolyval(blob.pieces[0].axes[0], 1.0f), 1.0, 1e-6);
  EXPECT_NEAR(blob.pieces[0].axes[0][1], 1.0, 1e-6);  // velocity kept at 1 m/s
}

TEST(Compressed, KeepsVelocityAndAccelerationAtSmoothJoinsBetterThanPlainRounding) {
  std::mt19937_64 rng(5);
  const Trajectory t = test::randomSmoothTrajectory(rng, 40);
  CompressedOptions plain;
  plain.keep_join_continuity = false;
  auto worstJumps = [&](const CompressedEncoding& enc) {
    const auto pieces = decodeCompressedBlob(enc.bytes, "mem").pieces;
    std::pair<double, double> worst{0.0, 0.0};
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
      const Segment l = toSegment(pieces[i]);
      const Segment r = toSegment(pieces[i + 1]);
      for (std::size_t a = 0; a < 3; ++a) {
        worst.first = std::max(worst.first, std::abs(l.axes[a].evaluate(l.duration_s, 1) - r.axes[a].evaluate(0.0, 1)));
        worst.second = std::max(worst.second, std::abs(l.axes[a].evaluate(l.duration_s, 2) - r.axes[a].evaluate(0.0, 2)));
      }
    }
    return worst;
  };
  const CompressedEncoding kept = encodeCompressed(t);
  const CompressedEncoding rounded = encodeCompressed(t, plain);
  const auto [v_kept, a_kept] = worstJumps(kept);
  const auto [v_rounded, a_rounded] = worstJumps(rounded);
  EXPECT_LT(v_kept, v_rounded);
  EXPECT_LT(a_kept, a_rounded);
  std::printf("decoded join jumps, kept vs plain rounding: velocity %.3g vs %.3g m/s, acceleration %.3g vs %.3g m/s^2\n",
              v_kept, v_rounded, a_kept, a_rounded);
  std::size_t matched = 0;
  for (const auto& p : kept.pieces) matched += static_cast<std::size_t>(p.velocity_matched[0] + p.velocity_matched[1] + p.velocity_matched[2]);
  EXPECT_GT(matched, 3u * 39u / 2u);  // most joins: the grid usually allows it
}

TEST(Compressed, RefusesControlPointsOutsideInt16) {
  Segment s;
  s.duration_s = 1.0;
  s[Axis::kX] = Polynomial::fromCoefficients({32.0, 1.0});
  const std::string m = messageOf([&] { encodeCompressed(Trajectory({s})); });
  EXPECT_NE(m.find("piece 0: x control point P1"), std::string::npos) << m;
  EXPECT_NE(m.find("int16"), std::string::npos) << m;
}

TEST(Compressed, CutsPiecesLongerThanTheMillisecondFieldAndRefusesTooShortOnes) {
  Segment s;
  s.duration_s = 150.0;  // three pieces of 50 s on the 65535 ms field
  s[Axis::kX] = Polynomial::fromCoefficients({0.5, 0.01, -1e-4});
  s[Axis::kZ] = Polynomial::fromCoefficients({1.0, 0.0, 1e-5, -5e-8});
  s[Axis::kYaw] = Polynomial::fromCoefficients({0.0, 0.01});
  const Trajectory t({s});
  const auto pieces = decodeCompressedBlob(encodeCompressed(t).bytes, "mem").pieces;
  ASSERT_EQ(pieces.size(), 3u);
  double clock = 0.0, worst = 0.0;
  for (const auto& p : pieces) {
    const Segment d = toSegment(p);
    EXPECT_NEAR(d.duration_s, 50.0, 1e-3);
    for (double u = 0.0; u <= d.duration_s; u += 0.5) {
      worst = std::max(worst, (d.position(u) - s.position(clock + u)).norm());
    }
    clock += d.duration_s;
  }
  EXPECT_NEAR(clock, 150.0, 1e-3);
  EXPECT_LT(worst, 2e-3);
  // Encoding one piece as it is still refuses the duration; too short pieces always do.
  EXPECT_NE(messageOf([&] { planCompressed(t, 0, 1); }).find("1 to 65535 ms"), std::string::npos);
  s.duration_s = 0.0004;
  EXPECT_NE(messageOf([&] { encodeCompressed(Trajectory({s})); }).find("0 ms"), std::string::npos);
}

TEST(Segment, PartIsTheSameCurveShifted) {
  Segment s;
  s.duration_s = 3.0;
  s[Axis::kX] = Polynomial::fromCoefficients({1.0, -2.0, 0.5, 0.3, -0.1, 0.02, -0.003, 1e-4});
  s[Axis::kYaw] = Polynomial::fromCoefficients({0.2, 0.1, -0.05});
  const Segment p = s.part(1.25, 1.0);
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    for (int order = 0; order < 4; ++order) {
      EXPECT_NEAR(p[Axis::kX].evaluate(u, order), s[Axis::kX].evaluate(1.25 + u, order), 1e-12);
      EXPECT_NEAR(p[Axis::kYaw].evaluate(u, order), s[Axis::kYaw].evaluate(1.25 + u, order), 1e-12);
    }
  }
  const Trajectory cut = Trajectory({s}).withPiecesAtMost(1.0);
  EXPECT_EQ(cut.size(), 3u);
  EXPECT_NEAR(cut.duration_s(), 3.0, 1e-12);
}

TEST(Compressed, ReaderRefusesAFileShorterThanTheStartPoint) {
  auto bytes = golden();
  bytes.resize(5);
  EXPECT_NE(messageOf([&] { decodeCompressedBlob(bytes, "c.cbin"); }).find("c.cbin: 5 bytes is shorter"), std::string::npos);
}

TEST(Compressed, ReaderNamesATruncatedHeaderAndBody) {
  auto bytes = golden();
  bytes.resize(0x17);  // piece B's header cut after 2 bytes
  EXPECT_NE(messageOf([&] { decodeCompressedBlob(bytes, "c"); }).find("piece 1 at byte offset 21: truncated piece header"),
            std::string::npos);
  bytes = golden();
  bytes.resize(0x30);  // in piece B's body
  EXPECT_NE(messageOf([&] { decodeCompressedBlob(bytes, "c"); }).find("piece 1 at byte offset 21: truncated piece body"),
            std::string::npos);
}

TEST(Compressed, ReaderRefusesAMissingTerminator) {
  auto bytes = golden();
  bytes.resize(bytes.size() - 3);
  const std::string m = messageOf([&] { decodeCompressedBlob(bytes, "c"); });
  EXPECT_NE(m.find("piece 2 at byte offset 52: missing terminator"), std::string::npos) << m;
}

TEST(Compressed, ReaderRefusesATerminatorBeforeAnyPiece) {
  std::vector<std::uint8_t> bytes(11, 0);
  EXPECT_NE(messageOf([&] { decodeCompressedBlob(bytes, "c"); }).find("no pieces"), std::string::npos);
}

TEST(Compressed, ReaderAcceptsZeroPaddingButNotStaleDataAfterTheTerminator) {
  auto bytes = golden();
  bytes.resize(64, 0);
  EXPECT_EQ(decodeCompressedBlob(bytes, "c").pieces.size(), 2u);
  bytes[60] = 0x33;
  EXPECT_NE(messageOf([&] { decodeCompressedBlob(bytes, "c"); }).find("byte offset 60: unexpected data after the terminator"),
            std::string::npos);
}

TEST(Compressed, PieceSizeFollowsTheTypeByte) {
  EXPECT_EQ(compressedPieceBytes(0x00), 3u);
  EXPECT_EQ(compressedPieceBytes(0x15), 9u);    // x, y, z linear
  EXPECT_EQ(compressedPieceBytes(0x2a), 21u);   // x, y, z cubic
  EXPECT_EQ(compressedPieceBytes(0xff), 59u);   // all seventh degree
}

}  // namespace
}  // namespace cfplan::firmware
