#include "export/memory_plan.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "export/poly4d.hpp"
#include "firmware_evaluator.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

TEST(MemoryPlan, ThirtyOnePoly4dPiecesFitTheFirmwaresMemory) { EXPECT_EQ(poly4dPiecesPerBlob(4096), 31u); }

TEST(MemoryPlan, SplitsSeventyPoly4dPiecesIntoBlobsOf31_31_8) {
  std::mt19937_64 rng(1);
  const Trajectory t = test::randomSmoothTrajectory(rng, 70);
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d);
  ASSERT_EQ(plan.blobs.size(), 3u);
  EXPECT_EQ(plan.blobs[0].piece_count, 31u);
  EXPECT_EQ(plan.blobs[1].piece_count, 31u);
  EXPECT_EQ(plan.blobs[2].piece_count, 8u);
  EXPECT_EQ(plan.blobs[0].bytes.size(), 4092u);
  EXPECT_EQ(plan.regions, 1u);
  std::vector<std::uint8_t> joined;
  for (const auto& b : plan.blobs) joined.insert(joined.end(), b.bytes.begin(), b.bytes.end());
  EXPECT_EQ(joined, encodePoly4d(t));  // consecutive, nothing lost or repeated
  EXPECT_DOUBLE_EQ(plan.blobs[1].start_time_s, t.startTime(31));
  EXPECT_DOUBLE_EQ(plan.blobs[2].start_time_s + plan.blobs[2].duration_s, t.duration_s());
}

TEST(MemoryPlan, SmallerBudgetsAlternateRegionsForDoubleBuffering) {
  std::mt19937_64 rng(2);
  const Trajectory t = test::randomSmoothTrajectory(rng, 40);
  MemoryPlanOptions options;
  options.memory_bytes = 2048;
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d, options);
  EXPECT_EQ(plan.regions, 2u);
  ASSERT_GE(plan.blobs.size(), 3u);
  EXPECT_EQ(plan.blobs[0].upload_offset, 0u);
  EXPECT_EQ(plan.blobs[1].upload_offset, 2048u);
  EXPECT_EQ(plan.blobs[2].upload_offset, 0u);
  EXPECT_EQ(plan.blobs[1].trajectory_id, 1);
  for (const auto& b : plan.blobs) EXPECT_LE(b.bytes.size(), 2048u);
}

TEST(MemoryPlan, CompressedBlobsStayWithinTheBudgetAndFlyTheSameCurveBackToBack) {
  std::mt19937_64 rng(9);
  const Trajectory t = test::randomSmoothTrajectory(rng, 150);
  const MemoryPlan plan = planMemory(t, OutputFormat::kCompressed);
  ASSERT_GE(plan.blobs.size(), 2u);
  std::size_t pieces = 0;
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    const Blob& b = plan.blobs[k];
    EXPECT_LE(b.bytes.size(), 4096u);
    EXPECT_EQ(b.first_piece, pieces);
    pieces += b.piece_count;
    if (k > 0) {
      EXPECT_DOUBLE_EQ(b.start_time_s, plan.blobs[k - 1].start_time_s + plan.blobs[k - 1].duration_s);
    }
    // Each blob, started at its start time, follows the original within its bound.
    test::FwCompressedPlayer player(b.bytes);
    ASSERT_TRUE(b.compressed.has_value());
    for (double local = 0.0; local < b.duration_s; local += 0.005) {
      const auto fw = player.evaluate(static_cast<float>(local));
      const Eigen::Vector3d ref = t.state(b.start_time_s + local).position_W;
      const Eigen::Vector3d got(fw.position[0], fw.position[1], fw.position[2]);
      EXPECT_LE((got - ref).norm(), b.compressed->position_deviation_bound_m + 1e-4) << k << " " << local;
    }
  }
  EXPECT_EQ(pieces, t.size());
}

TEST(MemoryPlan, RefusesABudgetSmallerThanOnePiece) {
  MemoryPlanOptions options;
  options.memory_bytes = 100;
  EXPECT_THROW(planMemory(test::poly4dExample(), OutputFormat::kPoly4d, options), InputError);
  options.memory_bytes = 20;
  EXPECT_THROW(planMemory(test::compressedExample(), OutputFormat::kCompressed, options), InputError);
  EXPECT_THROW(planMemory(test::poly4dExample(), OutputFormat::kCsv), InputError);
}

TEST(MemoryPlan, ManifestListsWhatAHostNeedsPerBlob) {
  std::mt19937_64 rng(1);
  const Trajectory t = test::randomSmoothTrajectory(rng, 40);
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d);
  const auto doc = nlohmann::json::parse(manifestJson(plan, {"a-0.bin", "a-1.bin"}));
  EXPECT_EQ(doc["format"], "cfplan-blob-manifest");
  EXPECT_EQ(doc["pieces"], 40);
  ASSERT_EQ(doc["blobs"].size(), 2u);
  const auto& b = doc["blobs"][1];
  EXPECT_EQ(b["file"], "a-1.bin");
  EXPECT_EQ(b["format"], "poly4d");
  EXPECT_EQ(b["bytes"], 9 * 132);
  EXPECT_EQ(b["pieces"], 9);
  EXPECT_EQ(b["trajectory_id"], 0);
  EXPECT_EQ(b["upload_offset"], 0);
  EXPECT_DOUBLE_EQ(b["start_time_s"].get<double>(), t.startTime(31));
  EXPECT_DOUBLE_EQ(b["duration_s"].get<double>(), t.duration_s() - t.startTime(31));
  EXPECT_THROW(manifestJson(plan, {"only-one"}), LogicError);
}

}  // namespace
}  // namespace cfplan::firmware
