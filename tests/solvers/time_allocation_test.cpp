// Time allocation: the weighted snap + time optimum, stretching to an oracle, and the
// fastest trajectory within limits with both NLP backends.
#include "solvers/time_allocation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "support/demo_limits.hpp"

namespace cfplan::solvers {
namespace {

std::vector<Knot> squareWithHold() {
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {2, 0, 1}, {2, 2, 1.5}, {0, 2, 1}, {0, 0, 1}});
  knots[0].yaw_rad = 0.0;
  knots[2].hold_s = 1.0;
  knots[4].yaw_rad = 0.0;
  return knots;
}

std::vector<Knot> randomKnots(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 4.0);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < count; ++k) points.emplace_back(pos(rng), pos(rng), 0.5 + 0.5 * pos(rng));
  return knotsThrough(points);
}

TEST(HeuristicDurations, UseATrapezoidWhenCruiseSpeedIsReachedAndATriangleOtherwise) {
  const std::vector<Knot> knots = knotsThrough({{0, 0, 0}, {4, 0, 0}, {4, 0.25, 0}});
  const std::vector<double> t = heuristicDurations(knots, 1.0, 2.0);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0], 4.0 / 1.0 + 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(t[1], 2.0 * std::sqrt(0.25 / 2.0));
}

TEST(WeightedTimeAllocation, FindsTheAnalyticOptimumOfOneRestToRestPiece) {
  // J(T) = C / T^7 + w T is minimal at T* = (7 C / w)^(1/8).
  const MinSnapProblem problem(knotsThrough({{0, 0, 1}, {3, 1, 2}}));
  const double c = problem.cost(std::vector<double>{1.0});
  WeightedTimeOptions options;
  options.time_weight = 500.0;
  const TimeAllocationResult r = allocateTimeWeighted(problem, std::vector<double>{5.0}, options);
  EXPECT_NEAR(r.durations_s[0], std::pow(7.0 * c / 500.0, 1.0 / 8.0), 1e-5);
  EXPECT_EQ(r.summary.termination, NlpTermination::kConverged) << r.summary.message;
}

TEST(WeightedTimeAllocation, LowersJAndEndsAtAStationaryPoint) {
  const MinSnapProblem problem(randomKnots(12, 4));
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 1.0);
  WeightedTimeOptions options;
  const TimeAllocationResult r = allocateTimeWeighted(problem, start, options);
  EXPECT_LT(r.summary.final_objective, 0.9 * r.summary.initial_objective) << r.summary.brief();
  // dJ/dln T_i = T_i (dJ_snap/dT_i + w) vanishes at the optimum.
  std::vector<double> gradient(problem.pieceCount());
  problem.cost(r.durations_s, gradient);
  for (std::size_t i = 0; i < gradient.size(); ++i) {
    EXPECT_LT(std::abs(r.durations_s[i] * (gradient[i] + options.time_weight)), 1e-3 * r.summary.final_objective) << i;
  }
  EXPECT_NEAR(r.summary.final_objective, r.summary.snap_cost + options.time_weight * r.summary.total_duration_s,
              1e-9 * r.summary.final_objective);
}

// The search starts with a step along the start's ray (every duration scaled alike), so a
// start ten times too slow or too fast ends where the heuristic's does.
TEST(WeightedTimeAllocation, StartsTenTimesTooSlowOrFastEndAtTheSameOptimum) {
  const MinSnapProblem problem(randomKnots(12, 7));
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 1.0);
  const TimeAllocationResult reference = allocateTimeWeighted(problem, start);
  for (double factor : {0.1, 10.0}) {
    std::vector<double> scaled = start;
    for (double& t : scaled) t *= factor;
    const TimeAllocationResult r = allocateTimeWeighted(problem, scaled);
    EXPECT_NEAR(r.summary.final_objective, reference.summary.final_objective, 1e-4 * reference.summary.final_objective) << factor;
    EXPECT_NEAR(r.summary.total_duration_s, reference.summary.total_duration_s, 1e-3 * reference.summary.total_duration_s) << factor;
  }
}

TEST(WeightedTimeAllocation, IncludesHoldsInTheDurationButDoesNotMoveThem) {
  const MinSnapProblem problem(squareWithHold());
  const TimeAllocationResult r = allocateTimeWeighted(problem, heuristicDurations(problem.knots(), 1.0, 2.0));
  ASSERT_EQ(r.trajectory.size(), 5u);
  EXPECT_DOUBLE_EQ(r.trajectory.segment(2).duration_s, 1.0);
  double moving = 0.0;
  for (double t : r.durations_s) moving += t;
  EXPECT_NEAR(r.summary.total_duration_s, moving + 1.0, 1e-12);
}

TEST(StretchUntilFeasible, FindsTheSmallestAcceptedScaleToItsTolerance) {
  const MinSnapProblem problem(randomKnots(6, 2));
  const std::vector<double> durations(problem.pieceCount(), 0.4);  // far too fast for 1 m/s
  DynamicLimits limits;
  limits.speed_mps = 1.0;
  limits.acceleration_mps2 = 2.0;
  const FeasibilityOracle oracle = sampledOracle(limits, 40);
  StretchOptions options;
  options.scale_tolerance = 1e-4;
  const StretchResult r = stretchUntilFeasible(problem, durations, problem.knotStates(durations), oracle, options);
  ASSERT_TRUE(r.feasible);
  EXPECT_GT(r.scale, 1.0);
  EXPECT_LE(oracle(r.trajectory), 1.0);
  // Slightly faster than the answer is rejected.
  std::vector<double> faster = durations;
  for (double& t : faster) t *= r.scale * (1.0 - 2e-4);
  EXPECT_GT(oracle(problem.solve(faster).trajectory), 1.0);
  // Stretching a min-snap trajectory gives the min-snap trajectory of the stretched times.
  const MinSnapSolution direct = problem.solve(r.durations_s);
  for (std::size_t i = 0; i < direct.trajectory.size(); ++i) {
    for (int a = 0; a < 4; ++a) {
      for (int k = 0; k < 8; ++k) {
        const double expected = direct.trajectory.segment(i).axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)];
        EXPECT_NEAR(r.trajectory.segment(i).axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)], expected,
                    1e-9 * std::max(1.0, std::abs(expected)));
      }
    }
  }
}

TEST(StretchUntilFeasible, ShrinksASlowTrajectoryWhenAllowed) {
  const MinSnapProblem problem(randomKnots(5, 3));
  const std::vector<double> durations(problem.pieceCount(), 20.0);
  DynamicLimits limits;
  limits.speed_mps = 1.0;
  const FeasibilityOracle oracle = sampledOracle(limits, 40);
  const StretchResult r = stretchUntilFeasible(problem, durations, problem.knotStates(durations), oracle);
  ASSERT_TRUE(r.feasible);
  EXPECT_LT(r.scale, 0.5);
  EXPECT_GT(r.worst_ratio, 0.99);  // speed is the binding limit and it is nearly reached
  StretchOptions keep;
  keep.allow_shrink = false;
  EXPECT_DOUBLE_EQ(stretchUntilFeasible(problem, durations, problem.knotStates(durations), oracle, keep).scale, 1.0);
}

TEST(StretchUntilFeasible, ReportsFailureWhenNoScaleIsAccepted) {
  const MinSnapProblem problem(randomKnots(4, 5));
  const std::vector<double> durations(problem.pieceCount(), 1.0);
  StretchOptions options;
  options.max_scale = 50.0;
  const StretchResult r = stretchUntilFeasible(problem, durations, problem.knotStates(durations),
                                               oracleFromPredicate([](const Trajectory&) { return false; }), options);
  EXPECT_FALSE(r.feasible);
  EXPECT_GT(r.worst_ratio, 1.0);
  EXPECT_LE(r.evaluations, options.max_evaluations + 1);
}

using cfplan::testing::demoLimits;

// The yaw-rate rows are the exact body yaw rate of either heading convention.
class FastestTimeNlpHeading : public ::testing::TestWithParam<HeadingConvention> {};

TEST_P(FastestTimeNlpHeading, ConstraintJacobianAndObjectiveGradientMatchCentralDifferences) {
  const MinSnapProblem problem(squareWithHold());
  const std::vector<double> durations{1.7, 2.1, 1.9, 2.4};
  FastestOptions options = demoLimits();
  options.limits.workspace_min_W = Eigen::Vector3d(-3.0, -3.0, 0.0);  // position rows too
  options.limits.workspace_max_W = Eigen::Vector3d(3.0, 3.0, 3.0);
  options.limits.yaw_rate_radps = 2.0;  // and yaw-rate rows on the yaw variables
  options.limits.heading = GetParam();
  const NlpProblem nlp = fastestTimeNlp(problem, durations, problem.knotStates(durations), options, 0.3);
  ASSERT_EQ(nlp.problem(), "");
  const std::size_t n = static_cast<std::size_t>(nlp.variables), m = static_cast<std::size_t>(nlp.constraints);
  std::vector<double> x = nlp.x_initial;
  // Move off the min-snap point so that the snap gradient in z is not zero.
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (std::size_t i = problem.pieceCount(); i < n; ++i) x[i] += noise(rng);
  std::vector<double> values(nlp.jacobian_structure.size()), gradient(n);
  nlp.jacobian_values(x.data(), values.data());
  nlp.objective(x.data(), gradient.data());
  std::vector<double> dense(m * n, 0.0);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto [r, c] = nlp.jacobian_structure[k];
    dense[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c)] += values[k];
  }
  std::vector<double> gp(m), gm(m);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    nlp.constraint_values(xp.data(), gp.data());
    nlp.constraint_values(xm.data(), gm.data());
    for (std::size_t r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (2.0 * h);
      EXPECT_NEAR(dense[r * n + j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "row " << r << " variable " << j;
    }
    const double fd = (nlp.objective(xp.data(), nullptr) - nlp.objective(xm.data(), nullptr)) / (2.0 * h);
    EXPECT_NEAR(gradient[j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "objective, variable " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(BothHeadings, FastestTimeNlpHeading,
                         ::testing::Values(HeadingConvention::kFirmware, HeadingConvention::kSeed),
                         [](const ::testing::TestParamInfo<HeadingConvention>& i) { return std::string(headingName(i.param)); });

TEST(FastestTimeNlp, TransposedJacobianProductEqualsTheSparseJacobianAndSkipsZeroWeights) {
  const MinSnapProblem problem(squareWithHold());
  const std::vector<double> durations{1.7, 2.1, 1.9, 2.4};
  const NlpProblem nlp = fastestTimeNlp(problem, durations, problem.knotStates(durations), demoLimits(), 0.3);
  ASSERT_TRUE(nlp.jacobian_transpose_product);
  const std::size_t n = static_cast<std::size_t>(nlp.variables), m = static_cast<std::size_t>(nlp.constraints);
  std::vector<double> values(nlp.jacobian_structure.size());
  nlp.jacobian_values(nlp.x_initial.data(), values.data());
  // Weights on every third row only, the others zero (as inactive rows of an AL are).
  std::vector<double> w(m, 0.0);
  for (std::size_t r = 0; r < m; r += 3) w[r] = 0.5 + static_cast<double>(r % 7);
  std::vector<double> expected(n, 0.0), got(n, 1.0);  // got starts at 1: the product adds
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto [r, c] = nlp.jacobian_structure[k];
    expected[static_cast<std::size_t>(c)] += w[static_cast<std::size_t>(r)] * values[k];
  }
  nlp.jacobian_transpose_product(nlp.x_initial.data(), w.data(), got.data());
  for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(got[j] - 1.0, expected[j], 1e-9 * std::max(1.0, std::abs(expected[j]))) << j;
}

class FastestTimeAllocation : public ::testing::TestWithParam<NlpBackend> {};

TEST_P(FastestTimeAllocation, BeatsStretchedMinSnapAndStaysNearTheLimitsAtTheSamples) {
  const MinSnapProblem problem(squareWithHold());
  const std::vector<double> start = heuristicDurations(problem.knots(), 1.0, 2.0);
  FastestOptions options = demoLimits();
  options.backend = GetParam();
  const TimeAllocationResult r = allocateTimeFastest(problem, start, options);
  EXPECT_NE(r.summary.termination, NlpTermination::kFailed) << r.summary.brief() << " " << r.summary.message;
  EXPECT_LT(r.summary.max_sampled_violation, 1e-3) << r.summary.brief();
  // Reference: min-snap with the heuristic split, stretched until the same samples pass.
  const FeasibilityOracle oracle = sampledOracle(options.limits, 200);
  const StretchResult reference = stretchUntilFeasible(problem, start, problem.knotStates(start), oracle);
  ASSERT_TRUE(reference.feasible);
  // The certified-check stand-in here is dense sampling; stretching fixes what falls between samples.
  const StretchResult certified = stretchUntilFeasible(problem, r.durations_s, r.knot_states, oracle);
  ASSERT_TRUE(certified.feasible);
  EXPECT_LT(certified.trajectory.duration_s(), 0.95 * reference.trajectory.duration_s())
      << "fastest " << certified.trajectory.duration_s() << " s vs stretched min-snap " << reference.trajectory.duration_s() << " s";
  EXPECT_LT(r.trajectory.maxContinuityError(3), 1e-9);
  EXPECT_LT((r.trajectory.state(r.trajectory.duration_s()).position_W - problem.knots().back().position_W).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Backends, FastestTimeAllocation, ::testing::Values(NlpBackend::kIpopt, NlpBackend::kNlopt),
                         [](const auto& info) { return info.param == NlpBackend::kIpopt ? "Ipopt" : "Nlopt"; });

TEST(FastestTimeAllocation, RejectsAThrustRangeWithoutHover) {
  const MinSnapProblem problem(squareWithHold());
  FastestOptions options = demoLimits();
  options.limits.thrust_max_mps2 = 9.0;  // below g: the vehicle cannot hover
  EXPECT_THROW(allocateTimeFastest(problem, std::vector<double>(problem.pieceCount(), 2.0), options), InputError);
}

}  // namespace
}  // namespace cfplan::solvers
