// Fixed-time min-snap: the banded solve against an independent dense KKT solve, and the
// properties the optimum must have (interpolation, smoothness, rest, holds, yaw).
#include "solvers/minsnap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "support/dense_minsnap.hpp"

namespace cfplan::solvers {
namespace {

// The dense reference solves in raw coefficients, which are worse conditioned than the
// banded solve's knot derivatives; 1e-9 relative is the contract and leaves
// about three orders of magnitude to the reference's own rounding for N <= 8.
constexpr double kReferenceTolerance = 1e-9;

using testing::AxisReference;

// The shared dense reference, with its own consistency asserted.
AxisReference denseReference(const std::vector<double>& durations, const std::vector<Eigen::Vector4d>& fixed,
                             const std::vector<Eigen::Vector4d>& is_fixed) {
  AxisReference ref = testing::denseReference(durations, fixed, is_fixed);
  EXPECT_TRUE(ref.constraints_independent) << "the reference constraints are dependent";
  EXPECT_LT(ref.constraint_residual, 1e-9 * std::max(1.0, ref.rhs_norm)) << "the reference misses its constraints";
  return ref;
}

struct RandomCase {
  std::vector<Knot> knots;
  std::vector<double> durations;

  // One letter per knot for failure messages: h = hold, r = rest, y = yaw given, - = neither.
  std::string pattern() const {
    std::string out;
    for (const Knot& k : knots) out += k.hold_s > 0 ? 'h' : k.rest ? 'r' : k.yaw_rad ? 'y' : '-';
    return out;
  }
};

// Yaws stay within +-1 rad so that unwrapping leaves them unchanged for the reference.
RandomCase randomCase(std::mt19937& rng, int pieces) {
  std::uniform_real_distribution<double> pos(-3.0, 3.0), yaw(-1.0, 1.0), dur(0.6, 2.5), coin(0.0, 1.0);
  RandomCase rc;
  for (int k = 0; k <= pieces; ++k) {
    Knot knot;
    knot.position_W = {pos(rng), pos(rng), pos(rng)};
    if (k == 0 || coin(rng) < 0.6) knot.yaw_rad = yaw(rng);
    if (k > 0 && k < pieces && coin(rng) < 0.2) knot.rest = true;
    if (k > 0 && k < pieces && coin(rng) < 0.15) knot.hold_s = 0.7;
    rc.knots.push_back(knot);
  }
  for (int i = 0; i < pieces; ++i) rc.durations.push_back(dur(rng));
  return rc;
}

// ∫_0^T f(t) dt by 4-point Gauss-Legendre: exact for polynomials up to degree 7, so for
// squared snap (degree 6) the only error is rounding.
template <class F>
double gaussIntegral(double duration, F f) {
  const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double wa = (18.0 + std::sqrt(30.0)) / 36.0, wb = (18.0 - std::sqrt(30.0)) / 36.0;
  const std::array<double, 4> nodes{-b, -a, a, b}, weights{wb, wa, wa, wb};
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) sum += weights[i] * f(0.5 * duration * (1.0 + nodes[i]));
  return 0.5 * duration * sum;
}

// |a - b| relative to the larger of the two, or to `floor` when both are smaller (an
// axis whose optimum is constant has cost 0 up to rounding).
double relativeError(double a, double b, double floor = 1e-12) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

TEST(MinSnap, EqualsADenseKktReferenceInCostAndCoefficients) {
  std::mt19937 rng(7);
  int compared = 0;
  for (int pieces = 1; pieces <= 8; ++pieces) {
    for (int repeat = 0; repeat < 6; ++repeat) {
      const RandomCase rc = randomCase(rng, pieces);
      const MinSnapSolution s = solveMinSnap(rc.knots, rc.durations);
      double total = 0.0;
      for (int a = 0; a < 4; ++a) {
        std::vector<Eigen::Vector4d> fixed, is_fixed;
        for (std::size_t k = 0; k < rc.knots.size(); ++k) {
          const Knot& knot = rc.knots[k];
          // Yaw also rests where it is given (MinSnapOptions::yaw_rests_at_given).
          const bool stop = k == 0 || k + 1 == rc.knots.size() || knot.stops() || (a == 3 && knot.yaw_rad.has_value());
          const double value = a < 3 ? knot.position_W(a) : knot.yaw_rad.value_or(0.0);
          const bool value_fixed = a < 3 || knot.yaw_rad.has_value() || k == 0;
          fixed.emplace_back(value, 0.0, 0.0, 0.0);
          is_fixed.emplace_back(value_fixed ? 1.0 : 0.0, stop, stop, stop);
        }
        const AxisReference ref = denseReference(rc.durations, fixed, is_fixed);
        total += ref.cost;
        EXPECT_LT(relativeError(s.axis_cost[static_cast<std::size_t>(a)], ref.cost), kReferenceTolerance)
            << "pieces " << pieces << " axis " << a << " knots " << rc.pattern();
        double scale = 0.0;
        for (const auto& c : ref.coefficients) {
          for (double v : c) scale = std::max(scale, std::abs(v));
        }
        for (int i = 0; i < pieces; ++i) {
          const Segment& seg = s.trajectory.segment(s.segment_of_piece[static_cast<std::size_t>(i)]);
          for (int k = 0; k < 8; ++k) {
            EXPECT_NEAR(seg.axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)],
                        ref.coefficients[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)],
                        kReferenceTolerance * scale)
                << "pieces " << pieces << " piece " << i << " axis " << a << " coefficient " << k;
          }
        }
      }
      EXPECT_LT(relativeError(s.cost, total), kReferenceTolerance);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 48);
}

TEST(MinSnap, StraightRestToRestPieceIsTheKnownSeptic) {
  const Eigen::Vector3d p0(1.0, -2.0, 0.5), p1(4.0, 2.0, 1.5);
  const double duration = 2.5;
  const MinSnapSolution s = solveMinSnap(knotsThrough({p0, p1}), {duration});
  ASSERT_EQ(s.trajectory.size(), 1u);
  // p(s) = p0 + (p1 - p0)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7), s = t / T.
  const std::array<double, 8> shape{0, 0, 0, 0, 35, -84, 70, -20};
  for (int a = 0; a < 3; ++a) {
    const Polynomial& p = s.trajectory.segment(0).axes[static_cast<std::size_t>(a)];
    for (int k = 0; k < 8; ++k) {
      const double expected = (k == 0 ? p0(a) : 0.0) + (p1(a) - p0(a)) * shape[static_cast<std::size_t>(k)] / std::pow(duration, k);
      EXPECT_NEAR(p.c[static_cast<std::size_t>(k)], expected, 1e-12 * std::max(1.0, std::abs(expected))) << a << " " << k;
    }
  }
  // J = |Δp|² / T^7 ∫_0^1 (q'''')² ds for the shape q above.
  const Polynomial q4 = Polynomial::fromCoefficients({0, 0, 0, 0, 35, -84, 70, -20}).derivative(4);
  const double integral = gaussIntegral(1.0, [&](double u) { return std::pow(q4.evaluate(u), 2); });
  EXPECT_NEAR(s.cost, (p1 - p0).squaredNorm() / std::pow(duration, 7) * integral, 1e-9 * s.cost);
}

// Derivative `order` of the segment's axis at local time t.
double derivativeAt(const Segment& s, int axis, double t, int order) {
  return s.axes[static_cast<std::size_t>(axis)].evaluate(t, order);
}

TEST(MinSnap, IsC6AtFreeJoinsAndOnePolynomialWhereYawIsFree) {
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {1, 2, 1.5}, {3, 1, 2}, {4, -1, 1}, {2, -2, 1}});
  knots[0].yaw_rad = 0.3;
  knots[2].yaw_rad = 1.2;  // yaw free at knots 1, 3 and 4
  const MinSnapSolution s = solveMinSnap(knots, {1.2, 1.7, 0.9, 1.4});
  ASSERT_EQ(s.trajectory.size(), 4u);
  for (std::size_t j = 0; j + 1 < s.trajectory.size(); ++j) {
    const Segment& l = s.trajectory.segment(j);
    const Segment& r = s.trajectory.segment(j + 1);
    for (int a = 0; a < 4; ++a) {
      const bool yaw_free = a == 3 && !knots[j + 1].yaw_rad;
      const bool yaw_given = a == 3 && knots[j + 1].yaw_rad;
      const int top = yaw_free ? 7 : (yaw_given ? 3 : 6);  // a given yaw is a rest of the yaw
      for (int d = 0; d <= top; ++d) {
        const double left = derivativeAt(l, a, l.duration_s, d), right = derivativeAt(r, a, 0.0, d);
        EXPECT_NEAR(left, right, 1e-9 * std::max(1.0, std::abs(left))) << "join " << j << " axis " << a << " order " << d;
        if (yaw_given && d > 0) {
          EXPECT_NEAR(left, 0.0, 1e-9) << "join " << j << " yaw order " << d;
        }
      }
    }
    // Derivative 7 is what the waypoint constraint lets jump: it does here.
    EXPECT_GT(std::abs(derivativeAt(l, 0, l.duration_s, 7) - derivativeAt(r, 0, 0.0, 7)), 1e-6) << "join " << j;
  }
}

// From a random sweep: a short piece into a given yaw, then long pieces with free yaw and
// holds. With free yaw derivatives at the given yaw, the short piece set a yaw rate that the
// long pieces (where snap is cheap) carried to 58 rad; resting at given yaws keeps the yaw
// between its neighbours' values.
TEST(MinSnap, YawStaysBetweenGivenYawsAcrossLongPiecesAndHolds) {
  std::vector<Knot> knots = knotsThrough({{0, 0, 0.3}, {2, 1, 1}, {2.2, 1.1, 1}, {0, 3, 2}, {-2, 2, 1}, {-1, -2, 1},
                                          {1, -2, 2}, {2, -1, 1}, {2.5, 0, 1}, {0, 0, 1}});
  knots[0].yaw_rad = 0.79;
  knots[1].yaw_rad = -0.358;
  knots[1].hold_s = 1.0;
  knots[2].yaw_rad = 0.55;
  knots[4].hold_s = 0.2;  // yaw free at the holds
  knots[6].hold_s = 1.0;
  knots[9].yaw_rad = 1.618;
  const std::vector<double> durations{60.2, 14.7, 32.6, 80.2, 5.6, 64.7, 65.0, 37.9, 15.5};
  const MinSnapSolution s = solveMinSnap(knots, durations);
  double lo = 1e9, hi = -1e9;
  for (double t = 0.0; t <= s.trajectory.duration_s(); t += 0.05) {
    const double yaw = s.trajectory.state(t).yaw_rad;
    lo = std::min(lo, yaw);
    hi = std::max(hi, yaw);
  }
  EXPECT_GE(lo, -0.358 - 1e-6);
  EXPECT_LE(hi, 1.618 + 1e-6);
}

TEST(MinSnap, PassesThroughEveryWaypointAndGivenYaw) {
  std::mt19937 rng(11);
  const RandomCase rc = randomCase(rng, 9);
  const MinSnapSolution s = solveMinSnap(rc.knots, rc.durations);
  for (std::size_t k = 0; k < rc.knots.size(); ++k) {
    const Segment& seg = s.trajectory.segment(s.segment_of_piece[std::min(k, rc.durations.size() - 1)]);
    const double t = k < rc.durations.size() ? 0.0 : seg.duration_s;
    EXPECT_LT((seg.position(t) - rc.knots[k].position_W).norm(), 1e-12) << "knot " << k;
    if (rc.knots[k].yaw_rad) {
      EXPECT_NEAR(seg.axes[3].evaluate(t), *rc.knots[k].yaw_rad, 1e-12) << "knot " << k;
    }
  }
  EXPECT_NEAR(s.trajectory.duration_s(),
              std::accumulate(rc.durations.begin(), rc.durations.end(), 0.0) + MinSnapProblem(rc.knots).holdDuration_s(), 1e-12);
}

TEST(MinSnap, RestsAtTheEndsAndStopsAndHoversAtAHold) {
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}});
  knots[1].hold_s = 1.5;
  knots[1].yaw_rad = 0.5;
  knots[2].rest = true;
  const MinSnapSolution s = solveMinSnap(knots, {1.5, 1.5, 1.5});
  ASSERT_EQ(s.trajectory.size(), 4u);  // piece, hover, piece, piece
  EXPECT_EQ(s.segment_of_piece, (std::vector<std::size_t>{0, 2, 3}));
  const Segment& hover = s.trajectory.segment(1);
  EXPECT_DOUBLE_EQ(hover.duration_s, 1.5);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(hover.axes[static_cast<std::size_t>(a)].degree(), 0) << a;
  EXPECT_LT((hover.position(0.7) - knots[1].position_W).norm(), 1e-12);
  EXPECT_NEAR(hover.axes[3].evaluate(0.7), 0.5, 1e-12);
  auto expectStill = [](const Segment& seg, double t, const char* where) {
    for (int a = 0; a < 4; ++a) {
      for (int d = 1; d <= 3; ++d) EXPECT_NEAR(seg.axes[static_cast<std::size_t>(a)].evaluate(t, d), 0.0, 1e-10) << where << " axis " << a << " order " << d;
    }
  };
  expectStill(s.trajectory.segment(0), 0.0, "start");
  expectStill(s.trajectory.segment(0), 1.5, "arrival at the hold");
  expectStill(s.trajectory.segment(2), 0.0, "departure from the hold");
  expectStill(s.trajectory.segment(2), 1.5, "arrival at the rest");
  expectStill(s.trajectory.segment(3), 0.0, "departure from the rest");
  expectStill(s.trajectory.segment(3), 1.5, "finish");
  EXPECT_LT(s.trajectory.maxContinuityError(3), 1e-10);
}

TEST(MinSnap, KeepsTheHeldYawWhenTheHoldLeavesYawFree) {
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {2, 0, 1}, {4, 0, 1}});
  knots[0].yaw_rad = 0.0;
  knots[1].hold_s = 2.0;  // yaw free here
  knots[2].yaw_rad = 1.0;
  const MinSnapSolution s = solveMinSnap(knots, {2.0, 2.0});
  ASSERT_EQ(s.trajectory.size(), 3u);
  const double held = s.trajectory.segment(1).axes[3].evaluate(0.0);
  EXPECT_NEAR(s.trajectory.segment(0).axes[3].evaluate(2.0), held, 1e-12);
  EXPECT_NEAR(s.trajectory.segment(2).axes[3].evaluate(0.0), held, 1e-12);
  // Two equal rest-to-rest yaw pieces share the turn: the optimum holds half way.
  EXPECT_NEAR(held, 0.5, 1e-9);
}

// Yaw given at the first knot only (a mission without headings): the solve skips yaw's
// chain and holds the first yaw. The dense reference, which knows nothing of that, must
// find the same optimum: zero snap, so the constant is the minimiser.
TEST(MinSnap, HoldsTheFirstYawWhenNoOtherKnotGivesOne) {
  std::mt19937 rng(11);
  for (int pieces = 1; pieces <= 6; ++pieces) {
    RandomCase rc = randomCase(rng, pieces);
    for (std::size_t k = 1; k < rc.knots.size(); ++k) rc.knots[k].yaw_rad.reset();
    rc.knots[0].yaw_rad = 0.7;
    const MinSnapSolution s = solveMinSnap(rc.knots, rc.durations);
    for (std::size_t i = 0; i < s.trajectory.size(); ++i) {
      const Polynomial& yaw = s.trajectory.segment(i).axes[3];
      EXPECT_EQ(yaw.c[0], 0.7) << rc.pattern() << " segment " << i;
      for (std::size_t c = 1; c < yaw.c.size(); ++c) EXPECT_EQ(yaw.c[c], 0.0) << rc.pattern() << " segment " << i;
    }
    EXPECT_EQ(s.axis_cost[3], 0.0);
    EXPECT_EQ(s.cost_gradient_yaws[0], 0.0);
    std::vector<Eigen::Vector4d> fixed, is_fixed;
    for (std::size_t k = 0; k < rc.knots.size(); ++k) {
      const bool stop = k == 0 || k + 1 == rc.knots.size() || rc.knots[k].stops();
      fixed.emplace_back(k == 0 ? 0.7 : 0.0, 0.0, 0.0, 0.0);
      is_fixed.emplace_back(k == 0 ? 1.0 : 0.0, stop, stop, stop);
    }
    EXPECT_LT(denseReference(rc.durations, fixed, is_fixed).cost, 1e-12) << rc.pattern();
  }
}

TEST(MinSnap, UnwrapsYawSoA179To181DegreeTurnTakesTwoDegrees) {
  const double deg = std::numbers::pi / 180.0;
  std::vector<Knot> knots = knotsThrough({{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}});
  knots[0].yaw_rad = 179 * deg;
  knots[1].yaw_rad = -179 * deg;
  knots[3].yaw_rad = 170 * deg;  // from 181 deg: the short way is back by 11 deg
  const auto yaws = unwrappedYaws(knots);
  EXPECT_NEAR(*yaws[0], 179 * deg, 1e-12);
  EXPECT_NEAR(*yaws[1], 181 * deg, 1e-12);
  EXPECT_FALSE(yaws[2].has_value());
  EXPECT_NEAR(*yaws[3], 170 * deg, 1e-12);
  const MinSnapSolution s = solveMinSnap(knots, {1.0, 1.0, 1.0});
  EXPECT_NEAR(s.trajectory.segment(0).axes[3].evaluate(1.0) - s.trajectory.segment(0).axes[3].evaluate(0.0), 2 * deg, 1e-12);
  // A 2 degree turn over 1 s never needs a large rate.
  for (double t = 0.0; t <= 1.0; t += 0.05) EXPECT_LT(std::abs(s.trajectory.segment(0).axes[3].evaluate(t, 1)), 10 * deg);
}

TEST(MinSnap, CostEqualsTheQuadratureOfSquaredSnap) {
  std::mt19937 rng(3);
  const RandomCase rc = randomCase(rng, 6);
  MinSnapOptions options;
  options.yaw_weight = 0.25;
  const MinSnapSolution s = solveMinSnap(rc.knots, rc.durations, options);
  double integral = 0.0;
  for (const Segment& seg : s.trajectory.segments()) {
    integral += gaussIntegral(seg.duration_s, [&](double t) {
      return seg.position(t, 4).squaredNorm() + options.yaw_weight * std::pow(seg.axes[3].evaluate(t, 4), 2);
    });
  }
  EXPECT_LT(relativeError(s.cost, integral), 1e-9);
}

TEST(MinSnap, DurationGradientMatchesCentralDifferences) {
  std::mt19937 rng(5);
  for (int repeat = 0; repeat < 5; ++repeat) {
    const RandomCase rc = randomCase(rng, 7);
    MinSnapOptions options;
    options.yaw_weight = 2.0;
    const MinSnapProblem problem(rc.knots, options);
    std::vector<double> gradient(problem.pieceCount());
    problem.cost(rc.durations, gradient);
    for (std::size_t i = 0; i < gradient.size(); ++i) {
      std::vector<double> plus = rc.durations, minus = rc.durations;
      const double h = 1e-5 * rc.durations[i];
      plus[i] += h;
      minus[i] -= h;
      const double fd = (problem.cost(plus) - problem.cost(minus)) / (2.0 * h);
      EXPECT_NEAR(gradient[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "repeat " << repeat << " piece " << i;
    }
  }
}

TEST(MinSnap, PositionAndYawGradientsMatchCentralDifferences) {
  std::mt19937 rng(9);
  const RandomCase rc = randomCase(rng, 6);
  const MinSnapSolution s = solveMinSnap(rc.knots, rc.durations);
  for (std::size_t k = 0; k < rc.knots.size(); ++k) {
    for (int a = 0; a < 4; ++a) {
      if (a == 3 && !rc.knots[k].yaw_rad) continue;
      std::vector<Knot> plus = rc.knots, minus = rc.knots;
      const double h = 1e-5;
      if (a < 3) {
        plus[k].position_W(a) += h;
        minus[k].position_W(a) -= h;
      } else {
        *plus[k].yaw_rad += h;
        *minus[k].yaw_rad -= h;
      }
      const double fd = (MinSnapProblem(plus).cost(rc.durations) - MinSnapProblem(minus).cost(rc.durations)) / (2.0 * h);
      const double analytic = a < 3 ? s.cost_gradient_positions[k](a) : s.cost_gradient_yaws[k];
      EXPECT_NEAR(analytic, fd, 1e-6 * std::max(1.0, std::abs(fd))) << "knot " << k << " axis " << a;
    }
  }
}

TEST(MinSnap, StaysAccurateAcrossAThousandPiecesOfMixedDurations) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> pos(0.0, 10.0), dur(0.05, 8.0);  // neighbours up to 160x apart
  std::vector<Eigen::Vector3d> points;
  std::vector<double> durations;
  for (int k = 0; k <= 1000; ++k) points.emplace_back(pos(rng), pos(rng), pos(rng));
  for (int i = 0; i < 1000; ++i) durations.push_back(dur(rng));
  const MinSnapSolution s = solveMinSnap(knotsThrough(points), durations);
  // The natural conditions (C4..C6 at every knot) hold to rounding. They are checked
  // from the knot states through the Hermite weights, p^(d)(θT) = Σ γ_m T^(d_m - d) x_m,
  // against the sum of the magnitudes of those terms: converting to monomial coefficients
  // would add its own cancellation to what is measured.
  auto derivative = [&](std::size_t piece, int axis, double theta, int d, double* scale) {
    hermite::EndStates x;
    x.head<4>() = s.knot_states[piece].row(axis).transpose();
    x.tail<4>() = s.knot_states[piece + 1].row(axis).transpose();
    const hermite::Row8 w = hermite::sampleWeights(theta, d);
    double value = 0.0;
    for (int m = 0; m < 8; ++m) {
      const double term = w(m) * std::pow(durations[piece], hermite::orderOf(m) - d) * x(m);
      value += term;
      *scale += std::abs(term);
    }
    return value;
  };
  for (std::size_t j = 0; j + 1 < durations.size(); ++j) {
    for (int a = 0; a < 4; ++a) {
      for (int d = 4; d <= 6; ++d) {
        double scale = 0.0;
        const double left = derivative(j, a, 1.0, d, &scale), right = derivative(j + 1, a, 0.0, d, &scale);
        EXPECT_LT(std::abs(left - right), 1e-10 * std::max(scale, 1.0)) << "join " << j << " axis " << a << " order " << d;
      }
    }
  }
  EXPECT_TRUE(std::isfinite(s.cost));
}

// solve() builds its trajectory in the same pass as the cost: it must be the one
// buildTrajectory makes of the solution's knot states, hover pieces included (holds at the
// first, a middle and the last knot), with each moving piece where segment_of_piece says.
TEST(MinSnap, TheSolutionsTrajectoryIsTheOneItsKnotStatesBuild) {
  std::mt19937 rng(31);
  for (int repeat = 0; repeat < 5; ++repeat) {
    RandomCase rc = randomCase(rng, 6);
    rc.knots.front().hold_s = 0.4;
    rc.knots[3].hold_s = 0.9;
    rc.knots.back().hold_s = 1.1;
    const MinSnapProblem problem(rc.knots);
    const MinSnapSolution s = problem.solve(rc.durations);
    std::vector<std::size_t> segment_of_piece;
    const Trajectory built = problem.buildTrajectory(rc.durations, s.knot_states, &segment_of_piece);
    ASSERT_EQ(s.trajectory.segments().size(), built.segments().size());
    const auto holds = static_cast<std::size_t>(std::count_if(rc.knots.begin(), rc.knots.end(), [](const Knot& k) { return k.hold_s > 0.0; }));
    EXPECT_EQ(s.trajectory.segments().size(), rc.durations.size() + holds);
    EXPECT_EQ(s.segment_of_piece, segment_of_piece);
    for (std::size_t i = 0; i < built.segments().size(); ++i) EXPECT_EQ(s.trajectory.segments()[i], built.segments()[i]) << i;
    EXPECT_NEAR(s.trajectory.duration_s(), std::accumulate(rc.durations.begin(), rc.durations.end(), 0.0) + problem.holdDuration_s(), 1e-12);
    EXPECT_GE(problem.holdDuration_s(), 2.4);
  }
}

// What the solver's fast paths rest on, on random Hermite pieces (any end states, since
// every degree-7 piece is an extremal of ∫ (p⁽⁴⁾)²): the rows of Q the chain reads, the
// cost from the normalised coefficients, and dJ/dT with the end states held as the
// piece's Hamiltonian, -p⁽⁴⁾² + 2 p⁽³⁾ p⁽⁵⁾ - 2 p⁽²⁾ p⁽⁶⁾ + 2 p⁽¹⁾ p⁽⁷⁾ at t = 0.
TEST(MinSnapHermite, FastFormsEqualTheCostMatrixAndItsDerivative) {
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> value(-3.0, 3.0), duration(0.05, 40.0);
  for (int repeat = 0; repeat < 50; ++repeat) {
    const double t = duration(rng);
    hermite::EndStates x;
    for (int m = 0; m < 8; ++m) x(m) = value(rng);
    const hermite::Matrix8 q = hermite::costMatrix(t);
    hermite::Matrix8 rows1 = hermite::Matrix8::Zero(), rows0 = hermite::Matrix8::Zero();
    hermite::costMatrixRows<1>(t, rows1);
    hermite::costMatrixRows<0>(t, rows0);
    for (int m = 0; m < 8; ++m) {
      for (int n = 0; n < 8; ++n) {
        EXPECT_NEAR(rows0(m, n), q(m, n), 1e-14 * std::abs(q(m, n)));
        EXPECT_EQ(rows1(m, n), hermite::orderOf(m) == 0 ? 0.0 : rows0(m, n));
      }
    }
    const double cost = x.dot(q * x);
    Eigen::Matrix<double, 8, 1> y;
    for (int m = 0; m < 8; ++m) y(m) = x(m) * std::pow(t, hermite::orderOf(m));
    const Eigen::Vector4d high = hermite::highFromScaled() * y;
    EXPECT_NEAR(high.dot(hermite::snapGram() * high) / std::pow(t, 7), cost, 1e-9 * std::max(1.0, cost));
    const std::array<double, 8> c = hermite::coefficients(x, t);
    const double hamiltonian = -576.0 * c[4] * c[4] + 1440.0 * c[3] * c[5] - 2880.0 * c[2] * c[6] + 10080.0 * c[1] * c[7];
    const double derivative = x.dot(hermite::costMatrixDerivative(t) * x);
    EXPECT_NEAR(hamiltonian, derivative, 1e-8 * std::max(1.0, std::abs(derivative))) << "T " << t;
    // The position's costate, 2 p⁽⁷⁾: dJ/dp at the start, minus dJ/dp at the end.
    const Eigen::Matrix<double, 8, 1> gradient = 2.0 * q * x;
    EXPECT_NEAR(10080.0 * c[7], gradient(0), 1e-8 * std::max(1.0, std::abs(gradient(0))));
    EXPECT_NEAR(-10080.0 * c[7], gradient(4), 1e-8 * std::max(1.0, std::abs(gradient(4))));
  }
}

TEST(MinSnap, RejectsTooFewKnotsAndNonPositiveDurations) {
  EXPECT_THROW(MinSnapProblem(knotsThrough({{0, 0, 0}})), InputError);
  const std::vector<Knot> knots = knotsThrough({{0, 0, 0}, {1, 0, 0}});
  EXPECT_THROW(solveMinSnap(knots, {0.0}), InputError);
  EXPECT_THROW(solveMinSnap(knots, {1.0, 1.0}), InputError);
  std::vector<Knot> bad = knots;
  bad[1].hold_s = -1.0;
  EXPECT_THROW(MinSnapProblem{bad}, InputError);
}

}  // namespace
}  // namespace cfplan::solvers
