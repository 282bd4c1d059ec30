// A blob sequence flown by the firmware's rules (firmware_evaluator.hpp): the host uploads
// each blob at the earliest moment of its window, into the live trajectory memory, and
// starts blob k + 1 a latency after blob k ended, while the firmware holds blob k's end
// point at zero velocity. The setpoint must never jump and must follow the plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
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

/// Flies `plan` of `original` with each start `latency_s` after the previous blob ended (as
/// the host sees it). The firmware processes every start `start_delay_s` after the host sent
/// it, while memory writes take effect at once: cflib's start is fire-and-forget and writes
/// travel on another port, so a write sent after a start can overtake it. The host follows
/// the plan's upload windows: blob k + 1 (k >= 1) is written upload_after_s - start_time_s(k)
/// after blob k's start was sent, and blob k + 1 is started only once it is written.
Flight fly(const MemoryPlan& plan, const Trajectory& original, double latency_s, double start_delay_s = 0.0) {
  test::FwCommander fw;
  const int type = plan.format == OutputFormat::kPoly4d ? 0 : 1;
  auto upload = [&](std::size_t k) {
    const Blob& b = plan.blobs[k];
    fw.write(b.upload_offset, b.bytes);
    fw.define(b.trajectory_id, type, b.upload_offset, static_cast<int>(b.piece_count));
  };
  auto ticks = [](double s) { return static_cast<long>(std::ceil(s / kTick_s - 1e-9)); };
  const std::size_t n = plan.blobs.size();
  upload(0);
  if (n > 1) upload(1);  // region 1 is free before take-off

  // Host ticks: start k + 1 a latency after blob k ended as the host sees it (its own start
  // plus the duration) and not before blob k + 1 is written; blob k + 1 is written
  // the window's margin after blob k's start was sent.
  std::vector<long> host_start(n, 0), upload_tick(n, -1), fw_start(n, 0);
  for (std::size_t k = 1; k < n; ++k) {
    long earliest = ticks(static_cast<double>(host_start[k - 1]) * kTick_s + plan.blobs[k - 1].duration_s + latency_s);
    if (k >= 2) {
      const Blob& b = plan.blobs[k];
      const double wait = b.upload_after_s.value_or(plan.blobs[k - 1].start_time_s) - plan.blobs[k - 1].start_time_s;
      upload_tick[k] = host_start[k - 1] + ticks(std::max(wait, 0.0));
      earliest = std::max(earliest, upload_tick[k] + 1);
    }
    host_start[k] = earliest;
  }
  for (std::size_t k = 0; k < n; ++k) fw_start[k] = host_start[k] + ticks(start_delay_s);
  // Until the last blob ends: then the flight is over and the firmware holds its end point.
  const long last_tick = fw_start.back() + static_cast<long>(plan.blobs.back().duration_s / kTick_s);
  auto nearHandover = [&](long tick) {
    for (std::size_t k = 1; k < n; ++k) {
      const long end = fw_start[k - 1] + static_cast<long>(plan.blobs[k - 1].duration_s / kTick_s);
      if (tick >= end && tick <= fw_start[k] + 2) return true;
    }
    return false;
  };

  Flight f;
  std::size_t next = 0;  // next blob the firmware starts
  std::optional<test::FwSetpoint> previous;
  for (long tick = 0; tick <= last_tick; ++tick) {
    const double now = static_cast<double>(tick) * kTick_s;
    for (std::size_t k = 2; k < n; ++k) {
      if (tick == upload_tick[k]) upload(k);  // a write takes effect before a start of the same tick
    }
    if (next < n && tick == fw_start[next]) {
      fw.start(plan.blobs[next].trajectory_id, static_cast<float>(now));
      ++next;
    }
    const auto sp = fw.evaluate(static_cast<float>(now));
    if (!sp) continue;
    // Where the plan is now: inside the blob flying, or holding the end of the last one.
    const std::size_t k = next - 1;
    const double local = std::min(now - static_cast<double>(fw_start[k]) * kTick_s, plan.blobs[k].duration_s);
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

// Issue 21 item 4: a start that the firmware processes after the next upload. Blob k + 1 is
// written into blob k - 1's region; until blob k's start takes effect, blob k - 1 is the
// active trajectory and holds its end point by reading its pieces from live memory. The
// plan's upload windows open upload_margin_s after the start, so starts processed up to
// that late fly as planned.
TEST(BlobSequence, AStartProcessedAfterTheNextUploadNeverJumps) {
  std::mt19937_64 rng(12);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 50, 7);
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d);
  ASSERT_GE(plan.blobs.size(), 3u);
  EXPECT_GT(plan.options.upload_margin_s, 0.25);
  for (std::size_t k = 2; k < plan.blobs.size(); ++k) {
    ASSERT_TRUE(plan.blobs[k].upload_after_s);
    EXPECT_GE(*plan.blobs[k].upload_after_s - plan.blobs[k - 1].start_time_s, plan.options.upload_margin_s - 1e-12) << "blob " << k;
  }
  for (double delay : {0.010, 0.100, 0.250}) {
    const Flight f = fly(plan, t, 0.010, delay);
    std::printf("poly4d, %zu blobs, starts processed %.0f ms after sending: worst jump %.3g m, %.3g m/s; tracking %.3g m\n",
                plan.blobs.size(), delay * 1000, f.position_jump_m, f.velocity_jump_mps, f.tracking_error_m);
    EXPECT_LE(f.position_jump_m, kPositionJumpLimit_m) << "delay " << delay;
    EXPECT_LE(f.velocity_jump_mps, kVelocityJumpLimit_mps) << "delay " << delay << " at t = " << f.jump_time_s;
    EXPECT_LE(f.tracking_error_m, 1e-4) << "delay " << delay;
  }
  // The same flight uploaded right after each start (no margin, the windows before issue
  // 21): the finished blob is held from overwritten memory, a jump the evaluator sees.
  MemoryPlanOptions eager;
  eager.upload_margin_s = 0.0;
  const Flight bad = fly(planMemory(t, OutputFormat::kPoly4d, eager), t, 0.010, 0.100);
  std::printf("uploaded at once, starts processed 100 ms late: worst jump %.3g m, tracking %.3g m\n", bad.position_jump_m,
              bad.tracking_error_m);
  EXPECT_GT(bad.position_jump_m, 0.05);
}

// A blob shorter than the margin: its successor's window opens after it has ended, so the
// host uploads late and starts the successor after the upload (a longer hover at rest).
TEST(BlobSequence, ShortBlobsWaitForTheUploadInsteadOfOverwriting) {
  std::mt19937_64 rng(14);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 50, 7);
  MemoryPlanOptions slow;
  slow.upload_margin_s = 30.0;  // longer than any blob here
  const MemoryPlan plan = planMemory(t, OutputFormat::kPoly4d, slow);
  ASSERT_GE(plan.blobs.size(), 3u);
  EXPECT_GT(*plan.blobs[2].upload_after_s, plan.blobs[2].upload_before_s);
  // lateStarts names exactly the blobs whose window closes before it opens, and by how much.
  std::vector<double> starts;
  for (const Blob& b : plan.blobs) starts.push_back(b.start_time_s);
  const std::vector<LateStart> late = lateStarts(starts, slow.upload_margin_s);
  std::size_t listed = 0;
  for (std::size_t k = 2; k < plan.blobs.size(); ++k) {
    const Blob& b = plan.blobs[k];
    if (!(*b.upload_after_s > b.upload_before_s)) continue;
    ASSERT_LT(listed, late.size());
    EXPECT_EQ(late[listed].blob, k);
    EXPECT_NEAR(late[listed].late_s(), *b.upload_after_s - b.upload_before_s, 1e-9);
    ++listed;
  }
  EXPECT_EQ(listed, late.size());
  // Each hand-over hovers the margin less the blob before it; the end comes by their sum.
  double total_s = 0.0;
  for (const LateStart& l : late) total_s += l.late_s();
  EXPECT_NEAR(total_s, [&] {
    double sum = 0.0;
    for (std::size_t k = 2; k < plan.blobs.size(); ++k) sum += std::max(0.0, slow.upload_margin_s - plan.blobs[k - 1].duration_s);
    return sum;
  }(), 1e-9);
  const std::string note = lateStartNote(late, slow.upload_margin_s);
  EXPECT_NE(note.find(late.size() == 1 ? "cannot be uploaded before it starts" : "cannot be uploaded before they start"), std::string::npos) << note;
  EXPECT_TRUE(lateStarts(starts, 0.0).empty());
  EXPECT_EQ(lateStartNote({}, 1.0), "");
  const Flight f = fly(plan, t, 0.0, 0.5);
  EXPECT_LE(f.position_jump_m, kPositionJumpLimit_m);
  EXPECT_LE(f.velocity_jump_mps, kVelocityJumpLimit_mps);
  EXPECT_LE(f.tracking_error_m, 1e-4);
}

// The manifest records the timescale its times are for: blob times scale with it, the
// margin (wall clock) does not, and compressed refuses any timescale but 1.
TEST(BlobSequence, TimesAreFlightTimesAtTheTimescale) {
  std::mt19937_64 rng(12);
  const Trajectory t = test::randomTrajectoryWithRests(rng, 50, 7);
  MemoryPlanOptions twice;
  twice.timescale = 2.0;
  const MemoryPlan one = planMemory(t, OutputFormat::kPoly4d);
  const MemoryPlan two = planMemory(t, OutputFormat::kPoly4d, twice);
  ASSERT_EQ(one.blobs.size(), two.blobs.size());
  for (std::size_t k = 0; k < one.blobs.size(); ++k) {
    EXPECT_EQ(one.blobs[k].bytes, two.blobs[k].bytes);  // the firmware stretches; the files do not change
    EXPECT_NEAR(two.blobs[k].start_time_s, 2.0 * one.blobs[k].start_time_s, 1e-9);
    EXPECT_NEAR(two.blobs[k].duration_s, 2.0 * one.blobs[k].duration_s, 1e-9);
    if (k >= 2) {
      EXPECT_NEAR(*two.blobs[k].upload_after_s, two.blobs[k - 1].start_time_s + two.options.upload_margin_s, 1e-9);
    }
  }
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f", "g", "h"};
  const std::string json = manifestJson(two, std::vector<std::string>(names.begin(), names.begin() + static_cast<long>(two.blobs.size())));
  EXPECT_NE(json.find("\"timescale\": 2"), std::string::npos) << json;
  EXPECT_THROW(planMemory(t, OutputFormat::kCompressed, twice), InputError);
}

}  // namespace
}  // namespace cfplan::firmware
