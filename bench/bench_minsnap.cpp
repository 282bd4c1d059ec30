// Min-snap benchmarks (issues 5 and 27): fixed-time solve and weighted time allocation for
// N = 10, 100, 1000 random waypoints in a 10 m cube, and the fastest mode on a small
// demo-like mission. Anchors (trajectory-methods.md section 3, same class of machine):
//   fixed-time MINCO 0.003 / 0.035 / 0.36 ms; MINCO + L-BFGS, J = E + 500 T: 0.13 / 1.7 / 24 ms.
// BM_MincoReference runs MINCO's fixed-time solve and trajectory side by side
// (bench/support/minco_reference.hpp): BM_MinSnapFullSolution, everything solveMinSnap
// returns, is the figure to hold against it.
// The counters report the cost, and for N <= 100 its relative difference from a dense
// null-space QR solve of the same problem.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"
#include "support/demo_limits.hpp"
#include "support/dense_minsnap.hpp"
#include "support/minco_reference.hpp"

namespace {

using namespace cfplan::solvers;

// Waypoints uniform in [0, 10]^3, each at least 0.5 m from the previous one.
std::vector<Knot> randomWaypoints(int count) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Eigen::Vector3d> points;
  while (static_cast<int>(points.size()) < count) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (points.empty() || (p - points.back()).norm() >= 0.5) points.push_back(p);
  }
  return knotsThrough(points);
}

std::vector<double> speedHeuristic(const std::vector<Knot>& knots) { return heuristicDurations(knots, 2.0, 2.0); }

// The dense reference of the tests for one position axis: positions at every knot, rest
// (v = a = j = 0) at both ends, everything else free.
double denseAxisCost(const std::vector<Knot>& knots, const std::vector<double>& durations, int axis) {
  std::vector<Eigen::Vector4d> fixed(knots.size(), Eigen::Vector4d::Zero()), is_fixed(knots.size(), Eigen::Vector4d(1, 0, 0, 0));
  for (std::size_t k = 0; k < knots.size(); ++k) fixed[k](0) = knots[k].position_W(axis);
  is_fixed.front() = is_fixed.back() = Eigen::Vector4d::Ones();
  return cfplan::testing::denseReference(durations, fixed, is_fixed).cost;
}

void reportDenseAgreement(benchmark::State& state, const std::vector<Knot>& knots, const std::vector<double>& durations,
                          double cost) {
  if (knots.size() > 100) return;
  double dense = 0.0;
  for (int a = 0; a < 3; ++a) dense += denseAxisCost(knots, durations, a);
  state.counters["dense_rel_diff"] = std::abs(cost - dense) / dense;
}

// The solve alone: knot states, and J summed over the pieces (what time allocation calls).
void BM_MinSnapFixedTime(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  double cost = 0.0;
  for (auto _ : state) {
    cost = problem.cost(durations);
    benchmark::DoNotOptimize(cost);
  }
  state.counters["pieces"] = static_cast<double>(problem.pieceCount());
  state.counters["J"] = cost;
  reportDenseAgreement(state, knots, durations, cost);
}

// The same plus the duration gradient (one time-allocation evaluation).
void BM_MinSnapCostAndGradient(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  std::vector<double> gradient(problem.pieceCount());
  for (auto _ : state) {
    benchmark::DoNotOptimize(problem.cost(durations, gradient));
    benchmark::ClobberMemory();
  }
}

// Everything a caller gets: Trajectory with firmware coefficients, all gradients.
void BM_MinSnapFullSolution(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  for (auto _ : state) {
    MinSnapSolution s = problem.solve(durations);
    benchmark::DoNotOptimize(s.cost);
  }
}

// The phases of a solve apart (issue 27): the knot states alone (the banded solve), the
// coefficients of every piece from given states, and the value of the trajectory at 100
// instants per piece (what a caller evaluating it pays).
void BM_MinSnapPhaseStates(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  for (auto _ : state) {
    std::vector<KnotState> states = problem.knotStates(durations);
    benchmark::DoNotOptimize(states.data());
  }
}

void BM_MinSnapPhaseCoefficients(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  const std::vector<KnotState> states = problem.knotStates(durations);
  for (auto _ : state) {
    cfplan::Trajectory t = problem.buildTrajectory(durations, states);
    benchmark::DoNotOptimize(t.segments().data());
  }
}

void BM_MinSnapPhaseTrajectoryValue(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  const cfplan::Trajectory t = problem.solve(durations).trajectory;
  for (auto _ : state) {
    double sum = 0.0;
    for (const cfplan::Segment& s : t.segments()) {
      for (int k = 0; k < 100; ++k) sum += s.position(s.duration_s * k / 100.0).sum();
    }
    benchmark::DoNotOptimize(sum);
  }
}

// MINCO's fixed-time solve and trajectory, as a reference beside BM_MinSnapFullSolution
// (bench/support/minco_reference.hpp). The counter is the largest difference between its
// position coefficients and solveMinSnap's, relative to the largest coefficient.
void BM_MincoReference(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> durations = speedHeuristic(knots);
  std::vector<Eigen::Vector3d> points;
  for (const Knot& k : knots) points.push_back(k.position_W);
  cfplan::bench::MincoSnapReference minco;
  std::vector<cfplan::bench::MincoPiece> pieces;
  for (auto _ : state) {
    minco.setParameters(points, durations);
    pieces = minco.getTrajectory();
    benchmark::DoNotOptimize(pieces.data());
  }
  const cfplan::Trajectory ours = solveMinSnap(knots, durations).trajectory;
  double largest = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < 8; ++k) {
        const double c = ours.segments()[i].axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)];
        largest = std::max(largest, std::abs(c));
        difference = std::max(difference, std::abs(c - pieces[i].coefficients(a, 7 - k)));
      }
    }
  }
  state.counters["coeff_rel_diff"] = difference / largest;
}

void BM_TimeAllocationWeighted500(benchmark::State& state) {
  const std::vector<Knot> knots = randomWaypoints(static_cast<int>(state.range(0)));
  const std::vector<double> start = speedHeuristic(knots);
  const MinSnapProblem problem(knots);
  WeightedTimeOptions options;
  options.time_weight = 500.0;
  options.relative_tolerance = 1e-5;  // near GCOPTER's Δ 1e-5 stopping rule
  TimeAllocationSummary summary;
  for (auto _ : state) {
    TimeAllocationResult r = allocateTimeWeighted(problem, start, options);
    summary = r.summary;
    benchmark::DoNotOptimize(r.durations_s.data());
  }
  state.counters["J_start"] = summary.initial_objective;
  state.counters["J"] = summary.final_objective;
  state.counters["T_total_s"] = summary.total_duration_s;
  state.counters["evals"] = summary.evaluations;
}

// A demo-like indoor mission: a 2 m square at 1 m with one hold, Crazyflie-like limits.
void BM_FastestWithinLimits(benchmark::State& state) {
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {2, 0, 1}, {2, 2, 1.5}, {0, 2, 1}, {0, 0, 1}, {1, 1, 1.2}});
  knots[0].yaw_rad = 0.0;
  knots[2].hold_s = 1.0;
  const MinSnapProblem problem(knots);
  const std::vector<double> start = heuristicDurations(knots, 1.0, 2.0);
  FastestOptions options = cfplan::testing::demoLimits();
  options.backend = state.range(0) == 0 ? NlpBackend::kIpopt : NlpBackend::kNlopt;
  const FeasibilityOracle oracle = sampledOracle(options.limits, 400);
  double duration = 0.0, raw = 0.0;
  for (auto _ : state) {
    const TimeAllocationResult r = allocateTimeFastest(problem, start, options);
    const StretchResult s = stretchUntilFeasible(problem, r.durations_s, r.knot_states, oracle);
    raw = r.summary.total_duration_s;
    duration = s.trajectory.duration_s();
  }
  const StretchResult reference = stretchUntilFeasible(problem, start, problem.knotStates(start), oracle);
  state.SetLabel(options.backend == NlpBackend::kIpopt ? "Ipopt" : "NLopt");
  state.counters["T_nlp_s"] = raw;
  state.counters["T_after_stretch_s"] = duration;
  state.counters["T_minsnap_stretched_s"] = reference.trajectory.duration_s();
}

}  // namespace

BENCHMARK(BM_MinSnapFixedTime)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MinSnapCostAndGradient)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MinSnapFullSolution)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MinSnapPhaseStates)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MinSnapPhaseCoefficients)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MinSnapPhaseTrajectoryValue)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MincoReference)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeAllocationWeighted500)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastestWithinLimits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
