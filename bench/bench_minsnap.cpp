// Min-snap benchmarks (issue 5): fixed-time solve and weighted time allocation for
// N = 10, 100, 1000 random waypoints in a 10 m cube, and the fastest mode on a small
// demo-like mission. Anchors (trajectory-methods.md section 3, same class of machine):
//   fixed-time MINCO 0.003 / 0.035 / 0.36 ms; MINCO + L-BFGS, J = E + 500 T: 0.13 / 1.7 / 24 ms.
// The counters report the cost, and for N <= 100 its relative difference from a dense
// null-space QR solve of the same problem.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"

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

double falling(int k, int d) {
  double f = 1.0;
  for (int i = 0; i < d; ++i) f *= static_cast<double>(k - i);
  return d > k ? 0.0 : f;
}

// Dense reference for one position axis: normalised coefficients of every piece, C3
// continuity, positions at every knot, rest at both ends; null space by Householder QR.
double denseAxisCost(const std::vector<Knot>& knots, const std::vector<double>& durations, int axis) {
  const int m = static_cast<int>(durations.size()), n = 8 * m;
  auto row = [](double s, int d) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(8);
    for (int k = d; k < 8; ++k) r(k) = falling(k, d) * std::pow(s, k - d);
    return r;
  };
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  auto add = [&](int piece, const Eigen::RowVectorXd& r8, double value) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r.segment(8 * piece, 8) = r8;
    rows.push_back(r);
    rhs.push_back(value);
  };
  for (int d = 0; d < 4; ++d) add(0, row(0.0, d), d == 0 ? knots.front().position_W(axis) : 0.0);
  for (int d = 0; d < 4; ++d) add(m - 1, row(1.0, d), d == 0 ? knots.back().position_W(axis) : 0.0);
  for (int k = 1; k < m; ++k) {
    add(k, row(0.0, 0), knots[static_cast<std::size_t>(k)].position_W(axis));
    const double tl = durations[static_cast<std::size_t>(k - 1)], tr = durations[static_cast<std::size_t>(k)];
    for (int d = 0; d < 4; ++d) {
      const double scale = std::pow(tl * tr, 0.5 * d);
      Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
      r.segment(8 * (k - 1), 8) = scale * std::pow(tl, -d) * row(1.0, d);
      r.segment(8 * k, 8) = -scale * std::pow(tr, -d) * row(0.0, d);
      rows.push_back(r);
      rhs.push_back(0.0);
    }
  }
  const int c = static_cast<int>(rows.size());
  Eigen::MatrixXd a(c, n);
  Eigen::VectorXd b(c);
  for (int r = 0; r < c; ++r) {
    a.row(r) = rows[static_cast<std::size_t>(r)];
    b(r) = rhs[static_cast<std::size_t>(r)];
  }
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < m; ++i) {
    for (int k = 4; k < 8; ++k) {
      for (int l = 4; l < 8; ++l) {
        g(8 * i + k, 8 * i + l) = falling(k, 4) * falling(l, 4) / (k + l - 7) * std::pow(durations[static_cast<std::size_t>(i)], -7);
      }
    }
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a.transpose());
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd r = qr.matrixQR().topLeftCorner(c, c).triangularView<Eigen::Upper>();
  const Eigen::VectorXd particular = q.leftCols(c) * r.transpose().triangularView<Eigen::Lower>().solve(b);
  const Eigen::MatrixXd z = q.rightCols(n - c);
  const Eigen::VectorXd y = (z.transpose() * g * z).ldlt().solve(-z.transpose() * g * particular);
  const Eigen::VectorXd coef = particular + z * y;
  return coef.dot(g * coef);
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
  FastestOptions options;
  options.limits.speed_mps = 1.0;
  options.limits.acceleration_mps2 = 2.0;
  options.limits.tilt_rad = 0.7;
  options.limits.thrust_min_mps2 = 2.0;
  options.limits.thrust_max_mps2 = 20.0;
  options.limits.roll_pitch_rate_radps = 6.0;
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
BENCHMARK(BM_TimeAllocationWeighted500)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastestWithinLimits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
