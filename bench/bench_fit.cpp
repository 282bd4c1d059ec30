// `cfplan fit` benchmarks (issue 25): 1000 timed points to the fewest C3 degree-7 pieces
// within a certified tolerance; the target is at most 1 s per fit. Counters: the pieces and
// the certified deviation (mm) against the tolerance (mm).
//   figure8  Crazyswarm's figure-8 (x = sin(2 pi t / T), y = 0.5 sin(4 pi t / T)), T = 10 s, 100 Hz
//   mocap    a wandering flight (sums of sines) at 100 Hz with 0.1 mm of noise, as a good mocap system records it
//   keyframe the same flight at 10 Hz over 100 s (a Blender export of a long take)
// and the scaling to 10 000 and 100 000 points of the mocap flight.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "planner/fit.hpp"
#include "planner/shapes.hpp"

namespace {

using cfplan::TimedPoint;

constexpr int kPoints = 1000;

Eigen::Vector3d wander(double t) {
  return {1.5 * std::sin(0.31 * t) + 0.4 * std::sin(1.13 * t + 1.0), 1.2 * std::sin(0.23 * t + 0.5) + 0.3 * std::cos(0.97 * t),
          1.2 + 0.4 * std::sin(0.41 * t + 2.0)};
}

std::vector<TimedPoint> shape(int kind, int count = kPoints) {
  std::vector<TimedPoint> out;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int i = 0; i < count; ++i) {
    if (kind == 0) {
      const double t = i / 100.0, w = 2 * std::numbers::pi / 10.0;
      out.push_back({t, {std::sin(w * t), 0.5 * std::sin(2 * w * t), 1.0}, 0.0});
    } else if (kind == 1) {
      const double t = i / 100.0;
      out.push_back({t, wander(t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), 0.3 * std::sin(0.2 * t)});
    } else {
      const double t = i / 10.0;
      out.push_back({t, wander(t), 0.3 * std::sin(0.2 * t)});
    }
  }
  return out;
}

void BM_Fit(benchmark::State& state) {
  const std::vector<TimedPoint> points = shape(static_cast<int>(state.range(0)));
  const double tolerance_m = 1e-3 * std::pow(10.0, -static_cast<double>(state.range(1)) + 1.0);  // 10, 1, 0.1 mm
  cfplan::planner::FitResult fit;
  for (auto _ : state) {
    fit = cfplan::planner::fitTimedPoints(points, {.tolerance_m = tolerance_m, .yaw_tolerance_rad = tolerance_m});
    benchmark::DoNotOptimize(fit.trajectory.size());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["pieces"] = static_cast<double>(fit.trajectory.size());
  state.counters["tolerance_mm"] = tolerance_m * 1e3;
  state.counters["bound_mm"] = fit.deviation_bound_m * 1e3;
  state.SetLabel(state.range(0) == 0 ? "figure8" : state.range(0) == 1 ? "mocap" : "keyframe");
}
BENCHMARK(BM_Fit)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// Scaling: a 1000 s mocap recording (100 000 points) at 1 mm.
void BM_FitLongRecording(benchmark::State& state) {
  const std::vector<TimedPoint> points = shape(1, static_cast<int>(state.range(0)));
  cfplan::planner::FitResult fit;
  for (auto _ : state) {
    fit = cfplan::planner::fitTimedPoints(points);
    benchmark::DoNotOptimize(fit.trajectory.size());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["pieces"] = static_cast<double>(fit.trajectory.size());
  state.counters["bound_mm"] = fit.deviation_bound_m * 1e3;
}
BENCHMARK(BM_FitLongRecording)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

// Shapes (the legs of issue 25) at 1 mm, bound against the exact curve: an orbit of 0.8 m,
// 2 turns at 0.5 m/s facing the centre, and a 2 m figure-8 of period 8 s, 2 turns.
void BM_FitShape(benchmark::State& state) {
  cfplan::planner::Shape shape;
  if (state.range(0) == 0) {
    cfplan::planner::OrbitShape o;
    o.center_W = {1, 2, 1};
    o.radius_m = 0.8;
    o.turns = 2;
    o.speed_mps = 0.5;
    shape = o;
  } else {
    cfplan::planner::Figure8Shape f;
    f.turns = 2;
    shape = f;
  }
  cfplan::planner::ShapeFit fit;
  for (auto _ : state) {
    fit = cfplan::planner::fitShape(shape);
    benchmark::DoNotOptimize(fit.fit.trajectory.size());
  }
  state.counters["pieces"] = static_cast<double>(fit.fit.trajectory.size());
  state.counters["samples"] = static_cast<double>(fit.fit.reference.size() + 1);
  state.counters["bound_mm"] = fit.deviation_bound_m * 1e3;
  state.counters["remainder_mm"] = fit.remainder_bound_m * 1e3;
  state.SetLabel(state.range(0) == 0 ? "orbit" : "figure8");
}
BENCHMARK(BM_FitShape)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
