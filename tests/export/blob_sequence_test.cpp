// A blob sequence flown by the firmware's rules (firmware_evaluator.hpp): the host uploads
// each blob at the earliest moment of its window, into the live trajectory memory, and
// starts blob k + 1 a latency after blob k ended, while the firmware holds blob k's end
// point at zero velocity. The setpoint must never jump and must follow the plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "export/memory_plan.hpp"
#include "export/poly4d.hpp"
#include "firmware_evaluator.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

constexpr double kTick_s = 0.001;              // finer than the firmware's 100 Hz: a stricter check
constexpr double kPositionJumpLimit_m = 1e-3;  // "continuous within 1 mm"
constexpr double kVelocityJumpLimit_mps = 1e-2;

struct Flight {
  double position_jump_m = 0.0;    ///< worst |p1 - (p0 + v0 dt + a0 dt^2 / 2)| over a tick
  double velocity_jump_mps = 0.0;  ///< worst |v1 - (v0 + a0 dt)|
  double tracking_error_m = 0.0;   ///< worst distance from the plan, shifted by the latencies
  double jump_time_s = 0.0;        ///< where velocity_jump_mps is
  /// The same jumps over the ticks around each hand-over only: from the last tick of blob
  /// k to the second of blob k + 1.
  double handover_position_jump_m = 0.0;
  double handover_velocity_jump_mps = 0.0;
};

Eigen::Vector3d vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

/// Flies `plan` of `original` with each start `latency_s` after the previous blob ended.
Flight fly(const MemoryPlan& plan, const Trajectory& original, double latency_s) {
  test::FwCommander fw;
  const int type = plan.format == OutputFormat::kPoly4d ? 0 : 1;
  auto upload = [&](std::size_t k) {
    const Blob& b = plan.blobs[k];
    fw.write(b.upload_offset, b.bytes);
    fw.define(b.trajectory_id, type, b.upload_offset, static_cast<int>(b.piece_count));
  };
  const std::size_t n = plan.blobs.size();
  upload(0);
  if (n > 1) upload(1);  // region 1 is free before take-off

  // Host start ticks: blob k + 1 at the first tick a latency after blob k ended as flown.
  std::vector<long> start_tick(n, 0);
  for (std::size_t k = 1; k < n; ++k) {
    const double end = static_cast<double>(start_tick[k - 1]) * kTick_s + plan.blobs[k - 1].duration_s;
    start_tick[k] = static_cast<long>(std::ceil((end + latency_s) / kTick_s - 1e-9));
  }
  // Until the last blob ends: then the flight is over and the firmware holds its end point.
  const long last_tick = start_tick.back() + static_cast<long>(plan.blobs.back().duration_s / kTick_s);
  auto nearHandover = [&](long tick) {
    for (std::size_t k = 1; k < n; ++k) {
      const long end = start_tick[k - 1] + static_cast<long>(plan.blobs[k - 1].duration_s / kTick_s);
      if (tick >= end && tick <= start_tick[k] + 2) return true;
    }
    return false;
  };

  Flight f;
  std::size_t next = 0;  // next blob to start
  std::optional<test::FwSetpoint> previous;
  for (long tick = 0; tick <= last_tick; ++tick) {
    const double now = static_cast<double>(tick) * kTick_s;
    if (next < n && tick == start_tick[next]) {
      fw.start(plan.blobs[next].trajectory_id, static_cast<float>(now));
      // The window of blob next + 1 opens: its region's tenant, blob next - 1, is no longer read.
      if (next >= 1 && next + 1 < n) upload(next + 1);
      ++next;
    }
    const auto sp = fw.evaluate(static_cast<float>(now));
    if (!sp) continue;
    // Where the plan is now: inside the blob flying, or holding the end of the last one.
    const std::size_t k = next - 1;
    const double local = std::min(now - static_cast<double>(start_tick[k]) * kTick_s, plan.blobs[k].duration_s);
    const Eigen::Vector3d expected = original.state(plan.blobs[k].start_time_s + local).position_W;
    f.tracking_error_m = std::max(f.tracking_error_m, (vec(sp->position) - expected).norm());
    if (previous) {
      const Eigen::Vector3d p0 = vec(previous->position), v0 = vec(previous->velocity), a0 = vec(previous->acceleration);
      const double dp = (vec(sp->position) - (p0 + v0 * kTick_s + 0.5 * a0 * kTick_s * kTick_s)).norm();
      const double dv = (vec(sp->velocity) - (v0 + a0 * kTick_s)).norm();
      if (dv > f.velocity_jump_mps) f.jump_time_s = now;
      f.position_jump_m = std::max(f.position_jump_m, dp);
      f.velocity_jump_mps = std::max(f.velocity_jump_mps, dv);
      if (nearHandover(tick)) {
        f.handover_position_jump_m = std::max(f.handover_position_jump_m, dp);
        f.handover_velocity_jump_mps = std::max(f.handover_velocity_jump_mps, dv);
      }
    }
    previous = sp;
  }
  return f;
}

/// The old layout: every blob at offset 0 under id 0.
MemoryPlan sharedSlot(MemoryPlan plan) {
  for (Blob& b : plan.blobs) {
    b.upload_offset = 0;
    b.trajectory_id = 0;
  }
  return plan;
}

/// Blobs of `per_blob` pieces cut wherever, in the double-buffered regions.
MemoryPlan cutAnywhere(const Trajectory& t, std::size_t per_blob) {
  MemoryPlan plan;
  plan.regions = doubleBufferRegions(OutputFormat::kPoly4d, kTrajectoryMemoryBytes);
  const std::vector<std::uint8_t> all = encodePoly4d(t);
  for (std::size_t first = 0, k = 0; first < t.size(); first += per_blob, ++k) {
    Blob b;
    b.first_piece = first;
    b.piece_count = std::min(per_blob, t.size() - first);
    b.bytes.assign(all.begin() + static_cast<std::ptrdiff_t>(first * 132),
                   all.begin() + static_cast<std::ptrdiff_t>((first + b.piece_count) * 132));
    b.start_time_s = t.startTime(first);
    b.duration_s = t.startTime(first + b.piece_count) - b.start_time_s;
    b.region = k % 2;
    b.trajectory_id = static_cast<int>(k % 2);
    b.upload_offset = plan.regions[k % 2].offset_bytes;
    plan.blobs.push_back(std::move(b));
  }
  return plan;
}

TEST(BlobSequence, Poly4dHandOversNeverJumpWhenStartsComeLate) {
  std::mt19937_64 rng(12);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 50, 7);
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d);
  ASSERT_GE(plan.blobs.size(), 3u);
  for (double latency : {0.0, 0.010, 0.050}) {
    const Flight f = fly(plan, t, latency);
    std::printf("poly4d, %zu blobs, starts %.0f ms late: worst jump %.3g m, %.3g m/s (hand-overs %.3g m, %.3g m/s); tracking %.3g m\n",
                plan.blobs.size(), latency * 1000, f.position_jump_m, f.velocity_jump_mps, f.handover_position_jump_m,
                f.handover_velocity_jump_mps, f.tracking_error_m);
    EXPECT_LE(f.position_jump_m, kPositionJumpLimit_m) << "latency " << latency;
    EXPECT_LE(f.velocity_jump_mps, kVelocityJumpLimit_mps) << "latency " << latency << " at t = " << f.jump_time_s;
    EXPECT_LE(f.handover_velocity_jump_mps, kVelocityJumpLimit_mps) << "latency " << latency;
    EXPECT_LE(f.tracking_error_m, 1e-4) << "latency " << latency;  // float32 tables
  }
}

TEST(BlobSequence, CompressedHandOversNeverJumpWhenStartsComeLate) {
  std::mt19937_64 rng(13);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 40, 4);
  MemoryPlanOptions options;
  options.memory_bytes = 1024;  // regions of 512 bytes: several blobs from a short flight
  const MemoryPlan plan = planMemory(t, OutputFormat::kCompressed, options);
  ASSERT_GE(plan.blobs.size(), 3u);
  for (double latency : {0.0, 0.010, 0.050}) {
    const Flight f = fly(plan, t, latency);
    std::printf("compressed, %zu blobs, starts %.0f ms late: worst jump %.3g m, %.3g m/s (hand-overs %.3g m, %.3g m/s); tracking %.3g m\n",
                plan.blobs.size(), latency * 1000, f.position_jump_m, f.velocity_jump_mps, f.handover_position_jump_m,
                f.handover_velocity_jump_mps, f.tracking_error_m);
    EXPECT_LE(f.handover_position_jump_m, kPositionJumpLimit_m) << "latency " << latency;
    EXPECT_LE(f.handover_velocity_jump_mps, kVelocityJumpLimit_mps) << "latency " << latency;
    // Inside a blob the joins carry the format's 1 mm control-point rounding (the
    // continuity check allows 1 mm and 2 cm/s for it); the hand-overs add nothing.
    EXPECT_LE(f.position_jump_m, kPositionJumpLimit_m) << "latency " << latency;
    EXPECT_LE(f.velocity_jump_mps, 0.02) << "latency " << latency << " at t = " << f.jump_time_s;
    EXPECT_LE(f.tracking_error_m, plan.positionDeviationBound_m() + 1e-4) << "latency " << latency;
  }
}

// The two failures of issue 12, so that the checks above are known to catch them.
TEST(BlobSequence, TheEvaluatorSeesTheOldSharedSlotAndMovingHandOvers) {
  std::mt19937_64 rng(12);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 50, 7);
  // One slot: uploading blob k + 1 while blob k flies rewrites blob k under the vehicle.
  const Flight shared = fly(sharedSlot(planMemory(t, OutputFormat::kPoly4d)), t, 0.0);
  std::printf("one slot at offset 0: tracking error %.3g m\n", shared.tracking_error_m);
  EXPECT_GT(shared.tracking_error_m, 0.1);
  // Cut while moving: the held end point is a velocity step once the start comes 10 ms late.
  std::mt19937_64 rng2(12);
  const Trajectory moving = test::randomSmoothTrajectory(rng2, 45);
  EXPECT_LE(fly(cutAnywhere(moving, 15), moving, 0.0).handover_velocity_jump_mps, kVelocityJumpLimit_mps);
  const Flight late = fly(cutAnywhere(moving, 15), moving, 0.010);
  std::printf("cut while moving, starts 10 ms late: hand-over velocity jump %.3g m/s\n", late.handover_velocity_jump_mps);
  EXPECT_GT(late.handover_velocity_jump_mps, 0.05);
}

}  // namespace
}  // namespace cfplan::firmware
