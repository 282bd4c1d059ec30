// The priority-TSP genetic algorithm: feasibility, finish modes, optimality on small instances
// (against brute force), TSPLIB quality and determinism.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "solvers/distance_matrix.hpp"
#include "solvers/tsp.hpp"
#include "solvers/tsplib.hpp"

namespace cfplan::solvers {
namespace {

// Tolerance for comparing route lengths that are sums of a few dozen doubles.
constexpr double kLengthTolerance = 1e-9;

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, std::uint64_t seed, double side_m = 10.0) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p) {
    for (int k = 0; k < 3; ++k) q[k] = side_m * static_cast<double>(rng() % 1000000) / 1e6;
  }
  return p;
}

std::vector<int> blockPriorities(std::size_t waypoints, int classes) {
  std::vector<int> pr(waypoints);
  for (std::size_t i = 0; i < waypoints; ++i) pr[i] = 1 + static_cast<int>(i * static_cast<std::size_t>(classes) / waypoints);
  return pr;
}

// Every feasible order, by brute force over permutations within each class.
double bruteForceLength(const TspProblem& p) {
  std::vector<std::size_t> idx(p.waypoints.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  auto prio = [&](std::size_t i) { return p.priorities.empty() ? 1 : p.priorities[i]; };
  std::sort(idx.begin(), idx.end());
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<std::size_t> order;
    bool ok = true;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      if (k > 0 && prio(idx[k]) < prio(idx[k - 1])) {
        ok = false;
        break;
      }
      order.push_back(p.waypoints[idx[k]]);
    }
    if (ok) best = std::min(best, routeLength(p, order));
  } while (std::next_permutation(idx.begin(), idx.end()));
  return best;
}

TspOptions quickOptions(std::uint64_t seed = 1) {
  TspOptions o;
  o.seed = seed;
  o.time_limit_s = 0.0;  // tests are decided by generation budgets, never by the clock
  o.max_generations = 300;
  return o;
}

TspProblem randomProblem(std::size_t waypoints, RouteEnd end, int classes, std::uint64_t seed) {
  const std::size_t extra = end == RouteEnd::kFixedFinish ? 2 : 1;
  const auto pts = randomPoints(waypoints + extra, seed);
  return TspProblem::fromMatrix(DistanceMatrix::fromPoints(pts), end, blockPriorities(waypoints, classes));
}

TEST(DistanceMatrix, FromPointsIsSymmetricWithStraightLineDistances) {
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {3, 4, 0}, {3, 4, 12}};
  const auto d = DistanceMatrix::fromPoints(p);
  EXPECT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d(0, 1), 5.0);
  EXPECT_DOUBLE_EQ(d(1, 0), 5.0);
  EXPECT_DOUBLE_EQ(d(0, 2), 13.0);
  EXPECT_DOUBLE_EQ(d(2, 2), 0.0);
}

TEST(DistanceMatrix, RejectsNegativeAndNonFiniteDistances) {
  DistanceMatrix d(3);
  EXPECT_THROW(d.set(0, 1, -1.0), InputError);
  EXPECT_THROW(d.set(0, 1, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(d.set(1, 1, 2.0), InputError);
  EXPECT_THROW(d.set(0, 3, 1.0), InputError);
}

TEST(TspProblem, RejectsBadNodesAndPriorities) {
  auto p = randomProblem(5, RouteEnd::kReturnToStart, 1, 3);
  p.priorities = {1, 2, 0, 1, 1};
  EXPECT_THROW(solveTsp(p, quickOptions()), InputError);
  p.priorities = {1, 2};
  EXPECT_THROW(solveTsp(p, quickOptions()), InputError);
  p.priorities.clear();
  p.waypoints.push_back(p.start);
  EXPECT_THROW(solveTsp(p, quickOptions()), InputError);
}

TEST(TspOptions, RejectsAPopulationOfOne) {
  TspOptions o;
  o.population = 1;
  EXPECT_FALSE(o.validate().empty());
  EXPECT_TRUE(TspOptions{}.validate().empty());
}

TEST(Tsp, OrderIsAPermutationOfTheWaypointsThatRespectsPriorities) {
  for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen, RouteEnd::kFixedFinish}) {
    for (int classes : {1, 2, 4}) {
      const auto p = randomProblem(60, end, classes, 11u + static_cast<unsigned>(classes));
      const auto s = solveTsp(p, quickOptions());
      ASSERT_EQ(s.order.size(), p.waypoints.size());
      auto sorted = s.order;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(sorted, p.waypoints) << routeEndName(end) << " classes " << classes;
      EXPECT_TRUE(isFeasibleOrder(p, s.order)) << routeEndName(end) << " classes " << classes;
      EXPECT_NEAR(s.length_m, routeLength(p, s.order), kLengthTolerance);
    }
  }
}

TEST(Tsp, ClassesWithInterleavedIndicesAreStillVisitedInPriorityOrder) {
  auto p = randomProblem(40, RouteEnd::kReturnToStart, 1, 5);
  for (std::size_t i = 0; i < p.priorities.size(); ++i) p.priorities[i] = 1 + static_cast<int>((i * 7) % 3) * 2;
  const auto s = solveTsp(p, quickOptions());
  ASSERT_TRUE(isFeasibleOrder(p, s.order));
  ASSERT_EQ(s.classes.size(), 3u);
  EXPECT_EQ(s.classes[0].priority, 1);
  EXPECT_EQ(s.classes[1].priority, 3);
  EXPECT_EQ(s.classes[2].priority, 5);
  double total = s.final_leg_m;
  for (const auto& c : s.classes) total += c.length_m;
  EXPECT_NEAR(total, s.length_m, kLengthTolerance);
}

TEST(Tsp, StartIsFixedEvenWhenAnotherPointIsTheNaturalBeginning) {
  // Points on a line with the start in the middle: an open route must still leave from it.
  std::vector<Eigen::Vector3d> pts;
  pts.emplace_back(5.0, 0.0, 0.0);
  for (int i = 0; i < 11; ++i) pts.emplace_back(static_cast<double>(i), 0.0, 0.0);
  auto p = TspProblem::fromMatrix(DistanceMatrix::fromPoints(pts), RouteEnd::kOpen, {});
  const auto s = solveTsp(p, quickOptions());
  // Best: go to one end, then sweep to the other: 5 + 10 = 15 m.
  EXPECT_NEAR(s.length_m, 15.0, kLengthTolerance);
  EXPECT_NEAR(s.classes.front().length_m, 15.0, kLengthTolerance);
  EXPECT_DOUBLE_EQ(s.final_leg_m, 0.0);
}

TEST(Tsp, EachFinishModeMeasuresItsOwnFinalLeg) {
  // start (0,0,0), waypoints on x = 1..4, finish at (10, 0, 0).
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {10, 0, 0}};
  const auto d = DistanceMatrix::fromPoints(pts);
  TspProblem p;
  p.distances = d;
  p.start = 0;
  p.waypoints = {3, 1, 4, 2};
  p.end = RouteEnd::kReturnToStart;
  auto s = solveTsp(p, quickOptions());
  EXPECT_NEAR(s.length_m, 8.0, kLengthTolerance);
  EXPECT_NEAR(s.final_leg_m, d(s.order.back(), 0), kLengthTolerance);
  p.end = RouteEnd::kOpen;
  s = solveTsp(p, quickOptions());
  EXPECT_NEAR(s.length_m, 4.0, kLengthTolerance);
  EXPECT_EQ(s.order, (std::vector<std::size_t>{1, 2, 3, 4}));
  p.end = RouteEnd::kFixedFinish;
  p.finish = 5;
  s = solveTsp(p, quickOptions());
  EXPECT_NEAR(s.length_m, 10.0, kLengthTolerance);
  EXPECT_NEAR(s.final_leg_m, 6.0, kLengthTolerance);
  // With the finish behind the start, the route sweeps away and comes back.
  p.priorities = {2, 1, 2, 1};  // 1 and 3 before 2 and 4
  s = solveTsp(p, quickOptions());
  EXPECT_TRUE(isFeasibleOrder(p, s.order));
  EXPECT_NEAR(s.length_m, bruteForceLength(p), kLengthTolerance);
}

TEST(Tsp, MatchesBruteForceOnSmallInstancesForEveryFinishModeAndClassSplit) {
  int cases = 0;
  for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen, RouteEnd::kFixedFinish}) {
    for (std::size_t n = 3; n <= 9; n += 2) {
      for (int classes : {1, 2, 3}) {
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
          const auto p = randomProblem(n, end, classes, 100 * n + 10 * seed + static_cast<std::uint64_t>(classes));
          const auto s = solveTsp(p, quickOptions(seed));
          ASSERT_TRUE(isFeasibleOrder(p, s.order));
          EXPECT_NEAR(s.length_m, bruteForceLength(p), kLengthTolerance)
              << routeEndName(end) << " n=" << n << " classes=" << classes << " seed=" << seed;
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 3 * 4 * 3 * 3);
}

TEST(Tsp, HandlesZeroOneAndTwoWaypoints) {
  for (std::size_t n : {0u, 1u, 2u}) {
    for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen, RouteEnd::kFixedFinish}) {
      const auto p = randomProblem(n, end, 1, 7 + n);
      const auto s = solveTsp(p, quickOptions());
      EXPECT_EQ(s.order.size(), n);
      EXPECT_TRUE(isFeasibleOrder(p, s.order));
      EXPECT_NEAR(s.length_m, bruteForceLength(p), kLengthTolerance);
      EXPECT_EQ(s.termination, TspTermination::kTrivial);
    }
  }
}

TEST(Tsp, DuplicatePositionsAndTiedDistancesAreHandled) {
  // A 3 x 3 grid (many equal distances), each point twice, plus the start at a grid corner.
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}};
  for (int copy = 0; copy < 2; ++copy)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) pts.emplace_back(i, j, 1.0);
  pts.emplace_back(0, 0, 0);  // a waypoint exactly at the start
  for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen}) {
    auto p = TspProblem::fromMatrix(DistanceMatrix::fromPoints(pts), end, {});
    const auto s = solveTsp(p, quickOptions());
    EXPECT_TRUE(isFeasibleOrder(p, s.order));
    // Copies cost nothing. Open: up 1 m, then a Hamiltonian path of 8 unit steps. Return: the
    // grid has no Hamiltonian cycle; the best is up at the corner, 8 unit steps ending at the
    // centre (same colour as the corner), and sqrt(3) back down.
    const double expected = end == RouteEnd::kReturnToStart ? 1.0 + 8.0 + std::sqrt(3.0) : 1.0 + 8.0;
    EXPECT_NEAR(s.length_m, expected, 1e-9) << routeEndName(end);
  }
}

TEST(Tsp, SameSeedGivesTheSameTour) {
  const auto p = randomProblem(120, RouteEnd::kReturnToStart, 3, 42);
  auto o = quickOptions(7);
  o.max_generations = 40;
  const auto a = solveTsp(p, o);
  const auto b = solveTsp(p, o);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.generations, b.generations);
  EXPECT_DOUBLE_EQ(a.length_m, b.length_m);
}

TEST(Tsp, GenerationLimitIsReported) {
  const auto p = randomProblem(150, RouteEnd::kOpen, 2, 9);
  auto o = quickOptions();
  o.max_generations = 3;
  const auto s = solveTsp(p, o);
  EXPECT_EQ(s.generations, 3);
  EXPECT_EQ(s.termination, TspTermination::kGenerationLimit);
}

TEST(Tsp, ProgressIsReportedOncePerGenerationWithANonIncreasingBest) {
  const auto p = randomProblem(80, RouteEnd::kReturnToStart, 2, 21);
  auto o = quickOptions();
  std::vector<TspProgress> seen;
  o.progress = [&](const TspProgress& pr) { seen.push_back(pr); };
  o.lower_bound_iterations = 30;
  const auto s = solveTsp(p, o);
  ASSERT_EQ(static_cast<int>(seen.size()), s.generations);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].generation, seen[i - 1].generation + 1);
    EXPECT_LE(seen[i].best_length_m, seen[i - 1].best_length_m + kLengthTolerance);
  }
  EXPECT_NEAR(seen.back().best_length_m, s.length_m, 1e-6);
  ASSERT_TRUE(s.lower_bound_m.has_value());
  EXPECT_LE(*s.lower_bound_m, s.length_m);
}

TEST(Tsp, LowerBoundIsBelowTheBruteForceOptimum) {
  for (int classes : {1, 2}) {
    const auto p = randomProblem(8, RouteEnd::kReturnToStart, classes, 77);
    auto o = quickOptions();
    o.lower_bound_iterations = 100;
    const auto s = solveTsp(p, o);
    ASSERT_TRUE(s.lower_bound_m.has_value());
    EXPECT_LE(*s.lower_bound_m, bruteForceLength(p) + kLengthTolerance);
    if (classes == 1) {
      EXPECT_GT(*s.lower_bound_m, 0.8 * bruteForceLength(p));
    }
  }
}

TEST(Tsplib, ReadsEil51WithItsOptimalTour) {
  const std::string dir = std::string(CFPLAN_TESTS_DIR) + "/data/tsplib/";
  const auto inst = readTsplib(dir + "eil51.tsp");
  EXPECT_EQ(inst.name, "eil51");
  ASSERT_EQ(inst.points.size(), 51u);
  const auto d = inst.roundedDistances();
  const auto tour = readTsplibTour(dir + "eil51.opt.tour");
  ASSERT_EQ(tour.size(), 51u);
  double len = 0.0;
  for (std::size_t i = 0; i < tour.size(); ++i) len += d(tour[i], tour[(i + 1) % tour.size()]);
  EXPECT_DOUBLE_EQ(len, 426.0);
}

TEST(Tsp, Eil51IsWithinOnePercentOfItsOptimum) {
  const auto inst = readTsplib(std::string(CFPLAN_TESTS_DIR) + "/data/tsplib/eil51.tsp");
  const auto p = TspProblem::closedTour(inst.roundedDistances());
  const auto s = solveTsp(p, quickOptions(3));
  EXPECT_EQ(s.order.size(), 50u);
  EXPECT_LE(s.length_m, 426.0 * 1.01);
  EXPECT_GE(s.length_m, 426.0);
}

TEST(Tsp, ReachesTheProvenOptimaOfOrderedClusteredTsplibInstances) {
  // Ahmed (2014): depot = node 1, clusters by consecutive labels; optima proven by an exact
  // solver (shared/notes/tsp.md, table 2.3). His GA's best was 10422 and 916 here too, but it
  // averaged worse; ours must hit the optimum for every seed tried.
  struct Case {
    const char* name;
    std::vector<int> sizes;
    double optimum;
  };
  for (const Case& c : {Case{"berlin52", {25, 26}, 10422}, Case{"st70", {34, 35}, 916}}) {
    const auto inst = readTsplib(std::string(CFPLAN_TESTS_DIR) + "/data/tsplib/" + c.name + ".tsp");
    std::vector<int> pr;
    for (std::size_t k = 0; k < c.sizes.size(); ++k) pr.insert(pr.end(), static_cast<std::size_t>(c.sizes[k]), static_cast<int>(k) + 1);
    const auto p = TspProblem::fromMatrix(inst.roundedDistances(), RouteEnd::kReturnToStart, pr);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto s = solveTsp(p, quickOptions(seed));
      EXPECT_TRUE(isFeasibleOrder(p, s.order));
      EXPECT_DOUBLE_EQ(s.length_m, c.optimum) << c.name << " seed " << seed;
    }
  }
}

TEST(Tsp, DifferentSeedsExploreDifferentlyButAllStayFeasible) {
  const auto p = randomProblem(90, RouteEnd::kFixedFinish, 3, 8);
  std::vector<std::vector<std::size_t>> orders;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto o = quickOptions(seed);
    o.max_generations = 2;  // stop early so that the runs have not all met at the optimum
    const auto s = solveTsp(p, o);
    EXPECT_TRUE(isFeasibleOrder(p, s.order));
    orders.push_back(s.order);
  }
  std::sort(orders.begin(), orders.end());
  EXPECT_GT(std::unique(orders.begin(), orders.end()) - orders.begin(), 1);
}

TEST(Tsp, LocalSearchOnOffspringKeepsToursFeasibleAndOptimalOnSmallInstances) {
  TspOptions o = quickOptions(4);
  o.local_search_offspring = true;
  for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen, RouteEnd::kFixedFinish}) {
    const auto p = randomProblem(9, end, 3, 123);
    const auto s = solveTsp(p, o);
    EXPECT_TRUE(isFeasibleOrder(p, s.order));
    EXPECT_NEAR(s.length_m, bruteForceLength(p), kLengthTolerance) << routeEndName(end);
  }
  const auto big = randomProblem(150, RouteEnd::kOpen, 3, 124);
  EXPECT_TRUE(isFeasibleOrder(big, solveTsp(big, o).order));
}

TEST(Tsp, GreedySelectionAlsoSolvesSmallInstancesToOptimality) {
  TspOptions o = quickOptions(2);
  o.entropy_selection = false;
  for (RouteEnd end : {RouteEnd::kReturnToStart, RouteEnd::kOpen}) {
    const auto p = randomProblem(9, end, 2, 99);
    EXPECT_NEAR(solveTsp(p, o).length_m, bruteForceLength(p), kLengthTolerance) << routeEndName(end);
  }
}

}  // namespace
}  // namespace cfplan::solvers
