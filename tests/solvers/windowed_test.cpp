// Long flights: cutting at rests, run-by-run stretching and the windowed fastest NLP.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "solvers/time_allocation.hpp"
#include "support/demo_limits.hpp"

namespace cfplan::solvers {
namespace {

// A zig-zag of `count` knots with a hold every `hold_every` knots (0: none).
std::vector<Knot> zigzag(int count, int hold_every, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < count; ++k) points.emplace_back(0.8 * k, (k % 2) * 1.2 + jitter(rng), 1.0 + 0.5 * jitter(rng));
  std::vector<Knot> knots = knotsThrough(points);
  for (int k = 1; hold_every > 0 && k + 1 < count; ++k) {
    if (k % hold_every == 0) knots[static_cast<std::size_t>(k)].hold_s = 0.5;
  }
  knots[3].yaw_rad = 0.5;
  return knots;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(RestDelimitedRuns, CutAtHoldsAndRestsAndCoverEveryPieceOnce) {
  std::vector<Knot> knots = zigzag(12, 4, 1);
  knots[6].rest = true;
  const MinSnapProblem problem(knots);
  const std::vector<PieceRange> runs = restDelimitedRuns(problem);
  ASSERT_EQ(runs.size(), 4u);  // rests at 4, 6, 8 (holds at 4 and 8)
  EXPECT_EQ(runs[0].first, 0u);
  EXPECT_EQ(runs[0].end, 4u);
  EXPECT_EQ(runs[1].end, 6u);
  EXPECT_EQ(runs[2].end, 8u);
  EXPECT_EQ(runs.back().end, problem.pieceCount());
  for (std::size_t r = 1; r < runs.size(); ++r) EXPECT_EQ(runs[r].first, runs[r - 1].end);
}

TEST(WindowProblem, KeepsTheUnwrappedYawsAndRestsAtItsEnds) {
  std::vector<Knot> knots = zigzag(8, 0, 2);
  knots[1].yaw_rad = 3.0;
  knots[5].yaw_rad = -3.0;  // unwrapped to 2 pi - 3 after 3.0
  const MinSnapProblem problem(knots);
  const MinSnapProblem window = windowProblem(problem, {4, 7});
  ASSERT_EQ(window.knotCount(), 4u);
  EXPECT_TRUE(window.knots().front().rest);
  EXPECT_TRUE(window.knots().back().rest);
  EXPECT_NEAR(window.fixedStates()[1](3, 0), problem.fixedStates()[5](3, 0), 1e-12);
  EXPECT_NEAR(window.fixedStates()[1](3, 0), 2.0 * std::numbers::pi - 3.0, 1e-12);
}

TEST(StretchEachRun, SlowsOnlyTheRunThatNeedsItAndKeepsTheRestsAtRest) {
  const MinSnapProblem problem(zigzag(13, 6, 3));  // runs: pieces 0..6, 6..12
  std::vector<double> durations(problem.pieceCount(), 1.0);
  for (std::size_t i = 6; i < 12; ++i) durations[i] = 0.4;  // the second run is far too fast
  const std::vector<KnotState> states = problem.knotStates(durations);
  const FeasibilityOracle oracle = sampledOracle(testing::demoLimits().limits, 60);
  const StretchResult by_run = stretchEachRunUntilFeasible(problem, durations, states, oracle);
  const StretchResult uniform = stretchUntilFeasible(problem, durations, states, oracle);
  ASSERT_TRUE(by_run.feasible);
  ASSERT_TRUE(uniform.feasible);
  EXPECT_LE(oracle(by_run.trajectory), 1.0);
  EXPECT_LT(by_run.trajectory.duration_s(), uniform.trajectory.duration_s());
  // Each run on its own: the first run comes out as it does when the second is not too
  // fast, and the second is slowed by more.
  std::vector<double> easy = durations;
  std::fill(easy.begin() + 6, easy.end(), 1.0);
  const StretchResult reference = stretchEachRunUntilFeasible(problem, easy, problem.knotStates(easy), oracle);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(by_run.durations_s[i], reference.durations_s[i]) << i;
  auto slowdown = [&](std::size_t first, std::size_t end) {
    double in = 0.0, out = 0.0;
    for (std::size_t i = first; i < end; ++i) {
      in += durations[i];
      out += by_run.durations_s[i];
    }
    return out / in;
  };
  EXPECT_GT(slowdown(6, 12), 1.5 * slowdown(0, 6));
  // The rest between them stays a rest.
  EXPECT_LT((by_run.knot_states[6].block<4, 3>(0, 1)).norm(), 1e-12);
  EXPECT_LT(by_run.trajectory.maxContinuityError(3), 1e-9);
}

// One run of 40 pieces (no rest inside, as a CSV flight without holds), too fast only at
// pieces 20..23: stretched in parts, the far pieces are not slowed with them; without
// parts the run is one stretch.
TEST(StretchEachRun, SlowsALongRunOnlyWhereItNeedsIt) {
  const MinSnapProblem problem(zigzag(41, 0, 5));
  ASSERT_EQ(restDelimitedRuns(problem).size(), 1u);
  std::vector<double> durations(problem.pieceCount(), 3.0);  // feasible but for the next four
  for (std::size_t i = 20; i < 24; ++i) durations[i] = 0.5;
  const std::vector<KnotState> states = problem.knotStates(durations);
  const FeasibilityOracle oracle = sampledOracle(testing::demoLimits().limits, 60);
  ASSERT_GT(oracle(problem.buildTrajectory(durations, states)), 1.5);
  StretchOptions in_parts;
  in_parts.in_parts = true;
  const StretchResult local = stretchEachRunUntilFeasible(problem, durations, states, oracle, in_parts);
  const StretchResult uniform = stretchEachRunUntilFeasible(problem, durations, states, oracle);
  ASSERT_TRUE(local.feasible);
  ASSERT_TRUE(uniform.feasible);
  EXPECT_LE(oracle(local.trajectory), 1.0);
  EXPECT_LT(local.trajectory.duration_s(), 0.8 * uniform.trajectory.duration_s());
  // The hard pieces are slowed, the first and last parts are not (by more than rounding).
  for (std::size_t i = 20; i < 24; ++i) EXPECT_GT(local.durations_s[i], 1.5 * durations[i]) << i;
  for (std::size_t i = 0; i < 8; ++i) EXPECT_LE(local.durations_s[i], 1.001 * durations[i]) << i;
  for (std::size_t i = 32; i < 40; ++i) EXPECT_LE(local.durations_s[i], 1.001 * durations[i]) << i;
  // The same knots, joined as smoothly as inside a piece, at rest at both ends.
  EXPECT_LT(local.trajectory.maxContinuityError(3), 1e-9);
  for (std::size_t k = 0; k < problem.knotCount(); ++k) {
    EXPECT_LT((local.knot_states[k].block<3, 1>(0, 0) - problem.knots()[k].position_W).norm(), 1e-12) << k;
  }
  EXPECT_LT((local.knot_states.back().block<4, 3>(0, 1)).norm(), 1e-12);
}

// An oracle that never accepts (NaN, as a broken check might give, or infinity) ends the
// stretch, plain or in parts, not feasible, instead of scaling the durations by NaN (the
// plain one threw an input error from the min-snap solve).
TEST(StretchEachRun, GivesUpOnAnOracleThatNeverAccepts) {
  const MinSnapProblem problem(zigzag(21, 0, 6));
  const std::vector<double> durations(problem.pieceCount(), 1.0);
  const std::vector<KnotState> states = problem.knotStates(durations);
  StretchOptions in_parts;
  in_parts.in_parts = true;
  for (const double answer : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const FeasibilityOracle never = [answer](const Trajectory&) { return answer; };
    const StretchResult r = stretchEachRunUntilFeasible(problem, durations, states, never, in_parts);
    EXPECT_FALSE(r.feasible) << answer;
    for (const double d : r.durations_s) EXPECT_TRUE(std::isfinite(d)) << answer;
  }
}

TEST(FastestWindowed, ShortensAFeasibleStartAndKeepsItContinuousAtEveryWindowJoin) {
  const MinSnapProblem problem(zigzag(61, 25, 4));  // runs of 25, 25 and 10 pieces
  FastestOptions fastest = testing::demoLimits();
  fastest.backend = NlpBackend::kNlopt;
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 2.0);
  const FeasibilityOracle sampled = sampledOracle(fastest.limits, fastest.samples_per_piece);
  const StretchResult feasible = stretchEachRunUntilFeasible(problem, start, stopAtEveryKnot(problem, start), sampled);
  ASSERT_TRUE(feasible.feasible);
  WindowedOptions options;
  options.fastest = fastest;
  options.window_pieces = 12;  // the runs of 25 need overlapping windows
  const TimeAllocationResult r = allocateTimeFastestWindowed(problem, feasible.durations_s, feasible.knot_states, options);
  EXPECT_LT(sum(r.durations_s), 0.8 * sum(feasible.durations_s)) << r.summary.message;
  EXPECT_LT(r.summary.max_sampled_violation, 1e-3) << r.summary.message;
  EXPECT_EQ(r.summary.evaluations, 4 + 4 + 1) << r.summary.message;  // at 0, 6, 12 and 13 in each run of 25
  // Pinned ends: the flight is as smooth across window joins as inside a piece's knots.
  EXPECT_LT(r.trajectory.maxContinuityError(3), 1e-9);
  for (std::size_t k = 0; k < problem.knotCount(); ++k) {
    EXPECT_LT((r.knot_states[k].block<3, 1>(0, 0) - problem.knots()[k].position_W).norm(), 1e-12) << k;
  }
  // Rests stay rests.
  for (const PieceRange& run : restDelimitedRuns(problem)) {
    EXPECT_LT((r.knot_states[run.end].block<4, 3>(0, 1)).norm(), 1e-12);
  }
}

// Runs between rests are solved on threads of their own: the same flight, to the bit, on
// one thread and on three.
TEST(FastestWindowed, TheSameFlightOnAnyNumberOfThreads) {
  const MinSnapProblem problem(zigzag(61, 25, 4));  // runs of 25, 25 and 10 pieces
  FastestOptions fastest = testing::demoLimits();
  fastest.backend = NlpBackend::kNlopt;
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 2.0);
  const StretchResult feasible = stretchEachRunUntilFeasible(problem, start, stopAtEveryKnot(problem, start),
                                                             sampledOracle(fastest.limits, fastest.samples_per_piece));
  ASSERT_TRUE(feasible.feasible);
  WindowedOptions options;
  options.fastest = fastest;
  options.window_pieces = 12;
  options.threads = 1;
  const TimeAllocationResult one = allocateTimeFastestWindowed(problem, feasible.durations_s, feasible.knot_states, options);
  options.threads = 3;
  const TimeAllocationResult three = allocateTimeFastestWindowed(problem, feasible.durations_s, feasible.knot_states, options);
  EXPECT_LT(sum(one.durations_s), 0.8 * sum(feasible.durations_s));
  EXPECT_EQ(one.durations_s, three.durations_s);
  ASSERT_EQ(one.knot_states.size(), three.knot_states.size());
  for (std::size_t k = 0; k < one.knot_states.size(); ++k) EXPECT_EQ(one.knot_states[k], three.knot_states[k]) << k;
  EXPECT_EQ(one.summary.message, three.summary.message);
  EXPECT_EQ(one.summary.termination, three.summary.termination);
}

TEST(FastestWindowed, OneWindowPerShortRunMatchesTheWholeNlpThere) {
  const MinSnapProblem problem(zigzag(9, 0, 5));
  FastestOptions fastest = testing::demoLimits();
  fastest.backend = NlpBackend::kNlopt;
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 2.0);
  const StretchResult feasible = stretchUntilFeasible(problem, start, stopAtEveryKnot(problem, start),
                                                      sampledOracle(fastest.limits, fastest.samples_per_piece));
  WindowedOptions options;
  options.fastest = fastest;
  const TimeAllocationResult windowed = allocateTimeFastestWindowed(problem, feasible.durations_s, feasible.knot_states, options);
  const TimeAllocationResult whole = allocateTimeFastest(problem, feasible.durations_s, fastest, &feasible.knot_states);
  EXPECT_EQ(windowed.summary.evaluations, 1);
  // The same NLP but for the last knot's yaw, which the window pins.
  EXPECT_NEAR(sum(windowed.durations_s), sum(whole.durations_s), 5e-3 * sum(whole.durations_s));
}

}  // namespace
}  // namespace cfplan::solvers
