// planner/fit: timed points to the fewest C3 degree-7 pieces within a certified bound.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.hpp"
#include "planner/fit.hpp"

namespace cfplan::planner {
namespace {

std::vector<TimedPoint> sample(const Trajectory& t, double rate_hz) {
  std::vector<TimedPoint> out;
  const std::size_t n = static_cast<std::size_t>(std::llround(t.duration_s() * rate_hz));
  for (std::size_t i = 0; i <= n; ++i) {
    const double ts = static_cast<double>(i) / rate_hz;
    const FlatState s = t.state(ts);
    out.push_back({ts, s.position_W, s.yaw_rad});
  }
  return out;
}

// Three C3-continuous pieces of 1 s (joins on the 100 Hz grid) whose snap jumps by several
// m/s^4 at each join (and stays within a few metres): no single degree-7 piece follows two of them within a millimetre.
Trajectory threePieces() {
  std::vector<Segment> segs;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> high(-0.4, 0.4);
  Segment first;
  first.duration_s = 1.0;
  for (std::size_t a = 0; a < 4; ++a) {
    first.axes[a].c = {0.5 * static_cast<double>(a), 0.2, 0.1, -0.1, high(rng), high(rng), high(rng), high(rng)};
  }
  segs.push_back(first);
  for (int k = 1; k < 3; ++k) {
    Segment s;
    s.duration_s = 1.0;
    const Segment& prev = segs.back();
    for (std::size_t a = 0; a < 4; ++a) {
      double factorial = 1.0;
      for (int d = 0; d < 4; ++d) {
        if (d > 0) factorial *= d;
        s.axes[a].c[static_cast<std::size_t>(d)] = prev.axes[a].evaluate(prev.duration_s, d) / factorial;
      }
      for (std::size_t d = 4; d < 8; ++d) s.axes[a].c[d] = high(rng);
    }
    segs.push_back(s);
  }
  return Trajectory(segs);
}

// The largest distance between two trajectories on a dense grid (independent of the
// certificate: plain evaluation, 20 samples per 10 ms).
double sampledDistance(const Trajectory& a, const Trajectory& b, double* yaw = nullptr) {
  double worst = 0.0, worst_yaw = 0.0;
  const double d = std::min(a.duration_s(), b.duration_s());
  for (int i = 0; i <= static_cast<int>(d * 2000.0); ++i) {
    const double t = std::min(d, i / 2000.0);
    const FlatState sa = a.state(t), sb = b.state(t);
    worst = std::max(worst, (sa.position_W - sb.position_W).norm());
    worst_yaw = std::max(worst_yaw, std::abs(sa.yaw_rad - sb.yaw_rad));
  }
  if (yaw) *yaw = worst_yaw;
  return worst;
}

TEST(Fit, SamplesOfADegree7TrajectoryGiveBackItsPiecesAndCoefficients) {
  const Trajectory original = threePieces();
  const FitResult fit = fitTimedPoints(sample(original, 100.0));
  ASSERT_EQ(fit.trajectory.size(), original.size()) << ::testing::PrintToString(fit.knots) << " bound " << fit.deviation_bound_m;
  for (std::size_t k = 0; k < original.size(); ++k) {
    EXPECT_NEAR(fit.trajectory.startTime(k), original.startTime(k), 1e-9) << "piece " << k;
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t c = 0; c < 8; ++c) {
        // Coefficient c of a 1 s piece moves the curve by at most its change: 1e-6 is a
        // micrometre, far inside the millimetre tolerance.
        EXPECT_NEAR(fit.trajectory.segment(k).axes[a].c[c], original.segment(k).axes[a].c[c], 1e-6)
            << "piece " << k << " axis " << a << " coefficient " << c;
      }
    }
  }
  EXPECT_LE(fit.deviation_bound_m, 1e-3);
  EXPECT_LT(sampledDistance(fit.trajectory, original), 1e-5);
}

TEST(Fit, JoinsAreC3Continuous) {
  const Trajectory original = threePieces();
  const FitResult fit = fitTimedPoints(sample(original, 100.0), {.tolerance_m = 1e-4, .yaw_tolerance_rad = 1e-4});
  for (int order = 0; order <= 3; ++order) EXPECT_LT(fit.trajectory.maxContinuityError(order), 1e-8) << "order " << order;
}

// Crazyswarm's figure-8 shape: x = a sin(2 pi t / T), y = b sin(4 pi t / T), at 1 m height,
// yaw turning slowly, sampled at 100 Hz.
std::vector<TimedPoint> figure8(double period_s, double rate_hz, double start_s = 0.0) {
  std::vector<TimedPoint> out;
  const int n = static_cast<int>(std::llround(period_s * rate_hz));
  for (int i = 0; i <= n; ++i) {
    const double t = i / rate_hz;
    const double w = 2 * std::numbers::pi / period_s;
    out.push_back({start_s + t, {1.0 * std::sin(w * t), 0.5 * std::sin(2 * w * t), 1.0}, 0.3 * std::sin(w * t)});
  }
  return out;
}

TEST(Fit, Figure8At100HzIsWithinAMillimetreOnDenseIndependentSamples) {
  const double period = 8.0;
  const std::vector<TimedPoint> pts = figure8(period, 100.0);
  const FitResult fit = fitTimedPoints(pts);
  EXPECT_LE(fit.deviation_bound_m, 1e-3);
  EXPECT_LE(fit.yaw_deviation_bound_rad, 1e-3);
  EXPECT_NEAR(fit.trajectory.duration_s(), period, 1e-9);
  // Far fewer pieces than points (a degree-7 piece follows a second or so of it).
  EXPECT_LT(fit.trajectory.size(), 40u);
  EXPECT_GT(fit.trajectory.size(), 1u);
  // Against the exact curve, 20 000 times per second: within the tolerance (plus the
  // reference's own error against the sine, which is far below it at 100 Hz).
  double worst = 0.0, worst_yaw = 0.0;
  const double w = 2 * std::numbers::pi / period;
  for (int i = 0; i <= static_cast<int>(period * 20000); ++i) {
    const double t = i / 20000.0;
    const FlatState s = fit.trajectory.state(t);
    worst = std::max(worst, (s.position_W - Eigen::Vector3d(std::sin(w * t), 0.5 * std::sin(2 * w * t), 1.0)).norm());
    worst_yaw = std::max(worst_yaw, std::abs(s.yaw_rad - 0.3 * std::sin(w * t)));
  }
  EXPECT_LE(worst, 1e-3);
  EXPECT_LE(worst_yaw, 1e-3);
  // The certificate bounds the sampled distance to the reference.
  double yaw = 0.0;
  EXPECT_LE(sampledDistance(fit.trajectory, fit.reference, &yaw), fit.deviation_bound_m);
  EXPECT_LE(yaw, fit.yaw_deviation_bound_rad);
  EXPECT_LE(fit.max_point_residual_m, fit.deviation_bound_m);
}

TEST(Fit, TighterToleranceNeedsMorePiecesAndKeepsIt) {
  const std::vector<TimedPoint> pts = figure8(8.0, 100.0);
  const FitResult coarse = fitTimedPoints(pts, {.tolerance_m = 1e-2, .yaw_tolerance_rad = 1e-2});
  const FitResult fine = fitTimedPoints(pts, {.tolerance_m = 1e-4, .yaw_tolerance_rad = 1e-4});
  EXPECT_LE(coarse.deviation_bound_m, 1e-2);
  EXPECT_LE(fine.deviation_bound_m, 1e-4);
  EXPECT_LT(coarse.trajectory.size(), fine.trajectory.size());
}

TEST(Fit, StartTimeIsSubtractedAndCertifiedDeviationAgrees) {
  const FitResult fit = fitTimedPoints(figure8(6.0, 50.0, 1234.5));
  EXPECT_DOUBLE_EQ(fit.start_time_s, 1234.5);
  EXPECT_NEAR(fit.trajectory.duration_s(), 6.0, 1e-9);
  const DeviationBound d = certifiedDeviation(fit.trajectory, fit.reference);
  EXPECT_NEAR(d.position_m, fit.deviation_bound_m, 1e-9);
}

TEST(Fit, SparseKeyframesPassThroughEveryPoint) {
  // Blender-style keyframes: five points a second apart.
  std::vector<TimedPoint> pts = {{0, {0, 0, 1}, 0}, {1, {1, 0, 1}, 0}, {2, {1, 1, 1.5}, 0.5}, {3, {0, 1, 1}, 1}, {4, {0, 0, 1}, 0}};
  const FitResult fit = fitTimedPoints(pts);
  EXPECT_LE(fit.deviation_bound_m, 1e-3);
  for (const TimedPoint& p : pts) EXPECT_LE((fit.trajectory.state(p.t_s).position_W - p.p_W).norm(), 1e-3);
  EXPECT_LE(fit.trajectory.size(), pts.size() - 1);
}

TEST(Fit, TwoPointsGiveOnePiece) {
  const FitResult fit = fitTimedPoints({{0, {0, 0, 0}, 0}, {2, {1, 2, 3}, 0}});
  ASSERT_EQ(fit.trajectory.size(), 1u);
  EXPECT_LE((fit.trajectory.state(2.0).position_W - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
  EXPECT_LE((fit.trajectory.state(1.0).position_W - Eigen::Vector3d(0.5, 1, 1.5)).norm(), 1e-9);  // the line between them
}

TEST(Fit, YawWrappingAtPiIsUnwrapped) {
  std::vector<TimedPoint> pts;
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 100.0;
    const double yaw = std::remainder(2.0 + 1.5 * t, 2 * std::numbers::pi);  // wraps once, at pi
    pts.push_back({t, {0, 0, 1}, yaw});
  }
  const FitResult fit = fitTimedPoints(pts);
  EXPECT_TRUE(fit.yaw_unwrapped);
  EXPECT_EQ(fit.trajectory.size(), 1u);  // a straight yaw ramp: one piece
  EXPECT_NEAR(fit.trajectory.state(2.0).yaw_rad, 5.0, 1e-3);
}

TEST(Fit, RejectsTooFewPointsAndNonIncreasingTimes) {
  EXPECT_THROW(fitTimedPoints({{0, {0, 0, 0}, 0}}), InputError);
  EXPECT_THROW(fitTimedPoints({{0, {0, 0, 0}, 0}, {0, {1, 0, 0}, 0}}), InputError);
  EXPECT_THROW(fitTimedPoints({{0, {0, 0, 0}, 0}, {1, {1, 0, 0}, 0}}, {.tolerance_m = 0.0}), InputError);
}

TEST(Fit, NoisyRecordingStaysWithinTheToleranceOfItsPoints) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-4);  // 0.1 mm, a good mocap system
  std::vector<TimedPoint> pts = figure8(8.0, 100.0);
  for (TimedPoint& p : pts) p.p_W += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const FitResult fit = fitTimedPoints(pts);
  EXPECT_LE(fit.deviation_bound_m, 1e-3);
  for (const TimedPoint& p : pts) EXPECT_LE((fit.trajectory.state(p.t_s).position_W - p.p_W).norm(), 1e-3);
  EXPECT_LT(fit.trajectory.size(), 200u);
}

TEST(Fit, ThePointsScatterEstimatesTheRecordingsNoise) {
  // The samples of a smooth curve scatter by rounding only; with noise of sigma per axis,
  // by about sigma (the median window's residual, its degrees of freedom counted).
  EXPECT_LT(fitTimedPoints(figure8(8.0, 100.0)).point_scatter_rms_m, 1e-9);
  for (double sigma : {5e-5, 2e-4}) {
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<TimedPoint> pts = figure8(8.0, 100.0);
    for (TimedPoint& p : pts) p.p_W += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    FitOptions loose;
    loose.tolerance_m = 0.01;
    const double scatter = fitTimedPoints(pts, loose).point_scatter_rms_m;
    EXPECT_GT(scatter, 0.7 * sigma) << sigma;
    EXPECT_LT(scatter, 1.3 * sigma) << sigma;
  }
}

// --smooth: a figure-8 recorded at 100 Hz with 0.2 mm of noise per axis. Fitted to the
// points at 1 mm it follows the noise; fitted to the smoothed points it takes a few pieces,
// certified against the smoothed curve, and lies near the noise-free curve.
TEST(Fit, SmoothingANoisyRecordingGivesFewPiecesNearTheTrueCurve) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 2e-4);
  const double period = 12.0, w = 2 * std::numbers::pi / period;
  auto truth = [&](double t) { return Eigen::Vector3d(std::sin(w * t), 0.5 * std::sin(2 * w * t), 1.0); };
  std::vector<TimedPoint> points;
  for (int i = 0; i <= 1200; ++i) {
    TimedPoint p;
    p.t_s = i / 100.0;
    p.p_W = truth(p.t_s) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    points.push_back(p);
  }
  const FitResult raw = fitTimedPoints(points, {1e-3, 1e-3});
  FitOptions smooth{1e-3, 1e-3};
  smooth.smooth_window_s = 0.2;
  const FitResult f = fitTimedPoints(points, smooth);
  EXPECT_TRUE(f.smoothed);
  EXPECT_LE(f.deviation_bound_m, 1e-3);
  EXPECT_LT(f.trajectory.size(), 8u);
  EXPECT_GT(raw.trajectory.size(), 5 * f.trajectory.size());  // the unsmoothed fit follows the noise
  // The residuals to the points: the noise's (sqrt(3) x 0.2 mm rms in 3-D), which a few
  // pieces cannot follow, plus the fit's own deviation, well below the tolerance.
  EXPECT_GT(f.rms_point_residual_m, 0.8 * std::sqrt(3.0) * 2e-4);
  EXPECT_LT(f.rms_point_residual_m, 0.75e-3);
  EXPECT_NEAR(f.point_scatter_rms_m, 2e-4, 0.5e-4);
  double worst = 0.0;
  for (int i = 0; i <= 24000; ++i) {
    const double t = 12.0 * i / 24000;
    worst = std::max(worst, (f.trajectory.state(t).position_W - truth(t)).norm());
  }
  EXPECT_LT(worst, 1e-3);  // within the tolerance of the noise-free curve
}

TEST(Fit, ASmoothingWindowOfTooFewPointsIsRefused) {
  std::vector<TimedPoint> points;
  for (int i = 0; i <= 100; ++i) points.push_back({i * 0.1, Eigen::Vector3d(i * 0.01, 0, 1), 0.0});
  FitOptions o;
  o.smooth_window_s = 0.25;  // 3 points in each window
  EXPECT_THROW(fitTimedPoints(points, o), InputError);
  o.smooth_window_s = 0.45;  // 5, one-sided at the ends
  EXPECT_NO_THROW(fitTimedPoints(points, o));
}

}  // namespace
}  // namespace cfplan::planner
