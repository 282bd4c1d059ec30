// Certified feasibility check: time per segment and agreement with 0.1 ms dense sampling,
// on 1000 random min-snap-like segments (degree-7 Hermite pieces between random points in
// a 10 m cube, random boundary derivatives, durations from a speed heuristic).
//   build/bench/bench_feasibility            (Google Benchmark timing + agreement table)
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <random>

#include "core/feasibility.hpp"
#include "core/flatness.hpp"
#include "export/csv.hpp"

namespace {

using namespace cfplan;

// Degree-7 polynomial on [0, T] with value and derivatives 1..3 given at both ends.
Polynomial hermite7(const std::array<double, 4>& start, const std::array<double, 4>& end, double T) {
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> b;
  for (int d = 0; d < 4; ++d) {
    for (int k = d; k < 8; ++k) {
      double f = 1;
      for (int m = 0; m < d; ++m) f *= k - m;
      A(d, k) = (k == d) ? f : 0.0;
      A(4 + d, k) = f * std::pow(T, k - d);
    }
    b(d) = start[static_cast<std::size_t>(d)];
    b(4 + d) = end[static_cast<std::size_t>(d)];
  }
  Eigen::Matrix<double, 8, 1> c = A.fullPivLu().solve(b);
  Polynomial p;
  for (int k = 0; k < 8; ++k) p.c[static_cast<std::size_t>(k)] = c(k);
  return p;
}

std::vector<Trajectory> randomSegments(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 10.0), unit(-1.0, 1.0);
  std::vector<Trajectory> out;
  while (static_cast<int>(out.size()) < count) {
    Eigen::Vector3d p0(pos(rng), pos(rng), pos(rng)), p1(pos(rng), pos(rng), pos(rng));
    const double d = (p1 - p0).norm();
    if (d < 0.5) continue;
    const double T = 2.0 * d / 2.0 * (1.0 + 6.5 * std::exp(-2.0 * d / 2.0));  // Nfabian-like with v = a = 2
    Segment s;
    s.duration_s = T;
    for (int a = 0; a < 3; ++a) {
      const double dir = (p1 - p0)[a] / d;
      std::array<double, 4> st{p0[a], 1.2 * dir + 0.3 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)};
      std::array<double, 4> en{p1[a], 1.2 * dir + 0.3 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)};
      s.axes[static_cast<std::size_t>(a)] = hermite7(st, en, T);
    }
    s.axes[3] = hermite7({unit(rng), 0.3 * unit(rng), 0, 0}, {unit(rng), 0.3 * unit(rng), 0, 0}, T);
    out.push_back(Trajectory({s}));
  }
  return out;
}

// Random 10-piece files like a fleet's (issue 16's measurement: 200 of them): degree-7
// Hermite pieces through random points in a 10 m cube, continuous in position .. jerk at the
// joins, at rest at both ends.
std::vector<Trajectory> randomFiles(int count, int pieces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 10.0), unit(-1.0, 1.0);
  std::vector<Trajectory> out;
  for (int f = 0; f < count; ++f) {
    std::vector<Segment> segments;
    Eigen::Vector3d p0(pos(rng), pos(rng), pos(rng));
    std::array<std::array<double, 4>, 4> start{};  // per axis (x, y, z, yaw): value, 1st..3rd derivative
    for (int a = 0; a < 3; ++a) start[static_cast<std::size_t>(a)] = {p0[a], 0, 0, 0};
    start[3] = {unit(rng), 0, 0, 0};
    for (int k = 0; k < pieces; ++k) {
      Eigen::Vector3d p1(pos(rng), pos(rng), pos(rng));
      const double d = std::max(0.5, (p1 - p0).norm());
      const double T = 2.0 * d / 2.0 * (1.0 + 6.5 * std::exp(-2.0 * d / 2.0));
      const bool last = k + 1 == pieces;
      Segment s;
      s.duration_s = T;
      std::array<std::array<double, 4>, 4> end{};
      for (int a = 0; a < 3; ++a) {
        const double dir = (p1 - p0)[a] / d;
        end[static_cast<std::size_t>(a)] = last ? std::array<double, 4>{p1[a], 0, 0, 0}
                                                : std::array<double, 4>{p1[a], 1.2 * dir + 0.3 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)};
      }
      end[3] = last ? std::array<double, 4>{unit(rng), 0, 0, 0} : std::array<double, 4>{unit(rng), 0.3 * unit(rng), 0, 0};
      for (std::size_t a = 0; a < 4; ++a) s.axes[a] = hermite7(start[a], end[a], T);
      segments.push_back(s);
      start = end;
      p0 = p1;
    }
    out.push_back(Trajectory(segments));
  }
  return out;
}

// Tight limits (many segments violate something, peaks close to the bounds: the hard case)
// and loose ones like the mav_trajectory_generation comparison (v 3.5, rates pi/2).
Limits benchLimits(bool tight = true) {
  Limits l;
  if (!tight) {
    l.velocity_mps = 3.5;
    l.acceleration_mps2 = 5.0;
    l.roll_pitch_rate_radps = 1.5708;
    l.yaw_rate_radps = 3.0;
    l.tilt_rad = 0.7;
    l.motor_thrust_fraction = 1.0;
    return l;
  }
  l.velocity_mps = 2.0;
  l.acceleration_mps2 = 2.0;
  l.roll_pitch_rate_radps = 1.0;
  l.yaw_rate_radps = 0.5;
  l.tilt_rad = 0.2;
  l.motor_thrust_fraction = 0.8;
  return l;
}

const Vehicle kVehicle = *Vehicle::fromPreset("cf21");

// range(0) = 0: verdicts only (what mav_trajectory_generation's checks deliver);
// 1: verdicts plus every peak refined to 1e-4 of its limit (what `cfplan check` reports).
void BM_CertifiedCheckPerSegment(benchmark::State& state) {
  static const std::vector<Trajectory> segments = randomSegments(1000, 42);
  const Limits limits = benchLimits(state.range(1) != 0);
  FeasibilityOptions options;
  options.refine_peaks = state.range(0) != 0;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(checkFeasibility(segments[i % segments.size()], kVehicle, limits, std::nullopt, options));
    ++i;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
// Args: {refine peaks, tight limits}
BENCHMARK(BM_CertifiedCheckPerSegment)->Args({0, 1})->Args({1, 1})->Args({0, 0})->Args({1, 0})->Unit(benchmark::kMicrosecond);

// What `cfplan check` does per file: range(0) = 0 verdicts only (--fast), 1 refined peaks
// (the default); range(1) = 1 the tight limits, 0 check's defaults (Limits{}).
void BM_CheckTenPieceFiles(benchmark::State& state) {
  static const std::vector<Trajectory> files = randomFiles(200, 10, 7);
  const Limits limits = state.range(1) != 0 ? benchLimits(true) : Limits{};
  FeasibilityOptions options;
  options.refine_peaks = state.range(0) != 0;
  std::size_t i = 0, segments = 0;
  for (auto _ : state) {
    const Trajectory& t = files[i % files.size()];
    benchmark::DoNotOptimize(checkFeasibility(t, kVehicle, limits, std::nullopt, options));
    segments += t.size();
    ++i;
  }
  // segments / 1e6 per second, inverted: microseconds per segment.
  state.counters["us_per_segment"] = benchmark::Counter(static_cast<double>(segments) * 1e-6,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CheckTenPieceFiles)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond);

// One long file of N rest-to-rest pieces between random points, refined peaks (the
// default check): the time per segment must stay flat from 10 to 40000 pieces. Choosing the
// next segment to refine by a scan over all of them made 6400 pieces take 5.4 s, 1600 0.6 s.
void BM_CheckLongFile(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double k[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  std::vector<Segment> pieces;
  Eigen::Vector3d p(0, 0, 1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), 1.0 + 0.5 * u(rng));
    Segment s;
    s.duration_s = 2.0;
    for (int a = 0; a < 3; ++a) {
      s.axes[static_cast<std::size_t>(a)].c[0] = p[a];
      for (int j = 4; j < 8; ++j) s.axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(j)] = (q[a] - p[a]) * k[j] / std::pow(2.0, j);
    }
    pieces.push_back(s);
    p = q;
  }
  const Trajectory t(pieces);
  for (auto _ : state) benchmark::DoNotOptimize(checkFeasibility(t, kVehicle, Limits{}, std::nullopt, {}));
  state.counters["us_per_segment"] = benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CheckLongFile)->Arg(10)->Arg(100)->Arg(1000)->Arg(6400)->Arg(40000)->Unit(benchmark::kMillisecond)->Iterations(1);

double sampled(const FlatState& s, const std::string& name) {
  const FlatnessOutputs f = flatnessMap(s, kVehicle);
  if (name == "velocity") return s.velocity_W.norm();
  if (name == "acceleration") return s.acceleration_W.norm();
  if (name == "tilt") return f.tilt_rad;
  if (name == "roll_pitch_rate") return std::hypot(f.omega_B.x(), f.omega_B.y());
  if (name == "yaw_rate") return std::abs(f.omega_B.z());
  if (name == "motor_thrust_max") return f.motor_thrust_N.maxCoeff();
  if (name == "motor_thrust_min") return -f.motor_thrust_N.minCoeff();
  return 0;
}

void agreementTable() {
  const std::vector<Trajectory> segments = randomSegments(1000, 42);
  const Limits limits = benchLimits();
  const std::vector<std::string> names = {"velocity", "acceleration", "tilt", "roll_pitch_rate", "yaw_rate", "motor_thrust_max",
                                          "motor_thrust_min"};
  std::printf("\nAgreement with 0.1 ms dense sampling, 1000 segments (v 2 m/s, a 2 m/s^2, rp 1 rad/s, yaw 0.5 rad/s,\n"
              "tilt 0.2 rad, motors <= 0.8 x 0.12 N, cf21):\n");
  std::printf("%-18s %9s %9s %9s %14s %14s\n", "limit", "violated", "satisfied", "indeterm.", "missed by us", "false witness");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<FeasibilityReport> reports;
  FeasibilityOptions verdicts_only;
  verdicts_only.refine_peaks = false;
  for (const auto& t : segments) reports.push_back(checkFeasibility(t, kVehicle, limits, std::nullopt, verdicts_only));
  const double per_segment_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 1000.0;
  int total_missed = 0, total_false = 0;
  for (const auto& name : names) {
    int violated = 0, satisfied = 0, indeterminate = 0, missed = 0, false_witness = 0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const LimitCheck* c = reports[i].find(name);
      const double lim = (name == "motor_thrust_min") ? -c->limit : c->limit;
      const Trajectory& t = segments[i];
      double worst = -1e300;
      for (double ts = 0; ts <= t.duration_s(); ts += 1e-4) worst = std::max(worst, sampled(t.state(ts), name));
      if (c->verdict == Verdict::kViolated) {
        ++violated;
        if (!(sampled(t.state(c->time_s), name) > lim)) ++false_witness;
      } else if (c->verdict == Verdict::kSatisfied) {
        ++satisfied;
        if (worst > lim) ++missed;
      } else {
        ++indeterminate;
      }
    }
    total_missed += missed;
    total_false += false_witness;
    std::printf("%-18s %9d %9d %9d %14d %14d\n", name.c_str(), violated, satisfied, indeterminate, missed, false_witness);
  }
  std::printf("total disagreements: %d missed violations, %d false witnesses; %.2f us per segment (all limits, verdicts only)\n", total_missed,
              total_false, per_segment_us);
}

// The 200 random 10-piece files of BM_CheckTenPieceFiles as CSV (f0000.csv, ...), so that
// bench/check_cli.py --files=DIR measures the CLI on the same flights as the library.
int writeFiles(const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::vector<Trajectory> files = randomFiles(200, 10, 7);
  for (std::size_t i = 0; i < files.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "f%04zu.csv", i);
    std::ofstream(std::filesystem::path(folder) / name) << firmware::writeCsv(files[i]);
  }
  std::printf("%zu files in %s\n", files.size(), folder.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // --no-agreement skips the (slow) dense-sampling comparison, e.g. for profiling;
  // --write-files=DIR writes the 10-piece files and exits.
  bool agreement = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-agreement") agreement = false;
    if (arg.rfind("--write-files=", 0) == 0) return writeFiles(arg.substr(14));
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  if (agreement) agreementTable();
  return 0;
}
