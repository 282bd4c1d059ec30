// Random trajectories of 1 to 200 pieces (fixed seed) through every format, flown by the
// firmware's rules. CFPLAN_PROPERTY_CASES in the environment raises the case count.
#include <cstdlib>

#include <gtest/gtest.h>

#include "export/compressed.hpp"
#include "export/csv.hpp"
#include "export/json_trajectory.hpp"
#include "export/memory_plan.hpp"
#include "export/poly4d.hpp"
#include "firmware_evaluator.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

constexpr std::uint64_t kSeed = 20260821;
constexpr double kPoly4dFirmwareTolerance_m = 1e-4;     // issue 3: <= 1e-4 m for poly4d
constexpr double kFloatEvaluationAllowance_m = 1e-4;    // on top of the certified compressed bound

int caseCount() {
  const char* env = std::getenv("CFPLAN_PROPERTY_CASES");
  return env ? std::max(1, std::atoi(env)) : 12;
}

TEST(ExportProperty, RandomTrajectoriesSurviveEveryFormatAndFlyTheSameCurve) {
  std::mt19937_64 rng(kSeed);
  double worst_poly4d = 0.0;
  double worst_compressed_margin = -1.0;
  double largest_bound = 0.0;
  for (int round = 0; round < caseCount(); ++round) {
    const std::size_t pieces = round == 0 ? 1 : round == 1 ? 200 : 1 + rng() % 200;
    // Flights longer than the memory stop every few pieces, as solve plans them, so that
    // they can be cut into blobs; shorter ones vary their yaw kind for the compressed degrees.
    const Trajectory t = pieces <= poly4dPiecesPerBlob(kTrajectoryMemoryBytes)
                             ? test::randomSmoothTrajectory(rng, pieces)
                             : test::randomTrajectoryWithRests(rng, pieces, 3 + rng() % 13);
    SCOPED_TRACE("round " + std::to_string(round) + ", " + std::to_string(pieces) + " pieces");

    // Text formats: bit-exact.
    const Trajectory from_csv = readCsv(writeCsv(t), "csv");
    const Trajectory from_json = readJsonTrajectory(writeJsonTrajectory(t, {}), "json").trajectory;
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_EQ(from_csv.segment(i), t.segment(i));
      ASSERT_EQ(from_json.segment(i), t.segment(i));
    }

    // poly4d: the float32 pieces re-encode to the same bytes; split to the memory (at most
    // 15 pieces a double-buffered blob, as flown: the firmware walks a blob in float local time), every blob
    // flies within 1e-4 m of the original.
    const auto bytes = encodePoly4d(t);
    ASSERT_EQ(encodePoly4d(decodePoly4d(bytes, "poly4d")), bytes);
    for (const Blob& b : planMemory(t, OutputFormat::kPoly4d).blobs) {
      const auto fw_pieces = test::fwParsePoly4d(b.bytes);
      for (double local = 0.0; local <= b.duration_s; local += b.duration_s / 1000.0) {
        const auto fw = test::fwEvalPoly4d(fw_pieces, static_cast<float>(local));
        const Eigen::Vector3d got(fw.position[0], fw.position[1], fw.position[2]);
        const double error = (got - t.state(b.start_time_s + local).position_W).norm();
        worst_poly4d = std::max(worst_poly4d, error);
        ASSERT_LE(error, kPoly4dFirmwareTolerance_m) << local;
      }
    }

    // compressed, split to the 4096-byte memory: every blob within its certified bound and
    // its region.
    const MemoryPlan plan = planMemory(t, OutputFormat::kCompressed);
    for (const Blob& b : plan.blobs) {
      ASSERT_LE(b.bytes.size(), plan.regions[b.region].size_bytes);
      const double bound = b.compressed->position_deviation_bound_m;
      largest_bound = std::max(largest_bound, bound);
      test::FwCompressedPlayer player(b.bytes);
      for (double local = 0.0; local <= b.duration_s; local += b.duration_s / 500.0) {
        const auto fw = player.evaluate(static_cast<float>(local));
        const Eigen::Vector3d got(fw.position[0], fw.position[1], fw.position[2]);
        const double error = (got - t.state(b.start_time_s + local).position_W).norm();
        worst_compressed_margin = std::max(worst_compressed_margin, error - bound);
        ASSERT_LE(error, bound + kFloatEvaluationAllowance_m) << local;
      }
    }
  }
  RecordProperty("max_poly4d_firmware_error_m", std::to_string(worst_poly4d));
  RecordProperty("largest_compressed_bound_m", std::to_string(largest_bound));
  RecordProperty("worst_compressed_error_minus_bound_m", std::to_string(worst_compressed_margin));
  std::printf("poly4d max firmware-rule error %.3g m; compressed largest bound %.3g m, worst (error - bound) %.3g m\n",
              worst_poly4d, largest_bound, worst_compressed_margin);
}

}  // namespace
}  // namespace cfplan::firmware
