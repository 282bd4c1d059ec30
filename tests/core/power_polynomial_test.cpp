#include "core/power_polynomial.hpp"

#include <random>

#include <gtest/gtest.h>

namespace cfplan {
namespace {

TEST(BernsteinRange, EnclosesDenseSamplesAndIsExactAtTheEnds) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    PowerPolynomial p;
    const int degree = 1 + trial % 20;
    for (int k = 0; k <= degree; ++k) p.c.push_back(u(rng));
    const double t0 = u(rng), t1 = t0 + 0.1 + std::abs(u(rng));
    Interval r = bernsteinRange(p, t0, t1);
    for (int i = 0; i <= 1000; ++i) {
      const double v = p.evaluate(t0 + (t1 - t0) * i / 1000.0);
      EXPECT_LE(v, r.hi + 1e-9 * (1 + std::abs(v)));
      EXPECT_GE(v, r.lo - 1e-9 * (1 + std::abs(v)));
    }
  }
}

TEST(BernsteinRange, IsTightForAMonotonePolynomial) {
  PowerPolynomial p({0.0, 1.0, 0.0, 1.0});  // t + t^3, increasing
  Interval r = bernsteinRange(p, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(r.lo, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 2.0);
}

TEST(BernsteinRange, OverestimationShrinksQuadraticallyUnderSubdivision) {
  PowerPolynomial p({0.0, 0.0, -1.0});  // -t^2, peak 0 at t = 0
  const double e1 = bernsteinRange(p, -0.1, 0.1).hi;
  const double e2 = bernsteinRange(p, -0.05, 0.05).hi;
  EXPECT_GT(e1, 0.0);
  EXPECT_NEAR(e1 / e2, 4.0, 1e-9);
}

// Every size, those the checker's sizes take their own path for among them: with positive
// coefficients and t0 > 0 the shifted polynomial's coefficients are positive, so its
// Bernstein coefficients rise from p(t0) to p(t1), which is then the range exactly.
TEST(BernsteinRange, OfAPolynomialRisingOnTheIntervalIsItsEndValues) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (int size = 2; size <= 23; ++size) {
    PowerPolynomial p;
    for (int k = 0; k < size; ++k) p.c.push_back(u(rng) / (1 << (k / 2)));
    const double t0 = u(rng), t1 = t0 + u(rng);
    const Interval r = bernsteinRange(p, t0, t1);
    EXPECT_NEAR(r.lo, p.evaluate(t0), 1e-12 * p.evaluate(t0)) << "size " << size;
    EXPECT_NEAR(r.hi, p.evaluate(t1), 1e-12 * p.evaluate(t1)) << "size " << size;
  }
}

// The quotient's range at the checker's sizes (tilt: 11 and 11; roll/pitch rate: 19 over 21)
// and at others: it encloses dense samples and is exact where both are constant.
TEST(RationalBernsteinRange, EnclosesDenseSamplesOfTheQuotient) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [num_size, den_size] : {std::pair{11, 11}, std::pair{19, 21}, std::pair{7, 9}, std::pair{15, 15}}) {
    for (int trial = 0; trial < 20; ++trial) {
      PowerPolynomial num, den;
      for (int k = 0; k < num_size; ++k) num.c.push_back(u(rng) / (1 << k));
      for (int k = 0; k < den_size; ++k) den.c.push_back((k == 0 ? 4.0 : u(rng)) / (1 << k));  // positive on [0, 1]
      const double t0 = 0.5 * (1 + u(rng)), t1 = std::min(1.0, t0 + 0.5 * std::abs(u(rng)) + 1e-3);
      const auto r = rationalBernsteinRange(num, den, t0, t1);
      ASSERT_TRUE(r.has_value()) << num_size << "/" << den_size;
      for (int i = 0; i <= 400; ++i) {
        const double t = t0 + (t1 - t0) * i / 400.0, v = num.evaluate(t) / den.evaluate(t);
        EXPECT_LE(v, r->hi + 1e-12 * (1 + std::abs(v)));
        EXPECT_GE(v, r->lo - 1e-12 * (1 + std::abs(v)));
      }
    }
  }
  PowerPolynomial two, four;
  two.c.assign(11, 0.0);
  four.c.assign(21, 0.0);
  two.c[0] = 2.0;
  four.c[0] = 4.0;
  const auto half = rationalBernsteinRange(two, four, 0.3, 0.9);
  ASSERT_TRUE(half.has_value());
  EXPECT_EQ(half->lo, 0.5);
  EXPECT_EQ(half->hi, 0.5);
}

// The checker's derivative ranges (orders 2..5, 2..4, 0..3 and 0..2, written for their
// sizes) against the general path (orders from 1 or to 4 of the same polynomial) and
// against samples.
TEST(BernsteinRange, DerivativeRangesOfEveryPathAgreeAndEncloseTheDerivatives) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    Polynomial p;
    for (double& c : p.c) c = u(rng);
    const double t0 = 2.0 + u(rng), t1 = t0 + std::pow(10.0, -3.0 * std::abs(u(rng)) / 2.0);  // widths 1e-3 .. 1
    for (const auto [lo_fixed, hi_fixed, lo_general, hi_general] :
         {std::array{2, 5, 1, 5}, std::array{0, 3, 0, 4}, std::array{2, 4, 1, 4}, std::array{0, 2, 0, 4}}) {
      std::array<Interval, 8> fixed{}, general{};
      bernsteinDerivativeRanges(p, t0, t1, hi_fixed, fixed.data(), lo_fixed);
      bernsteinDerivativeRanges(p, t0, t1, hi_general, general.data(), lo_general);
      for (int d = lo_fixed; d <= hi_fixed; ++d) {
        const auto k = static_cast<std::size_t>(d);
        const double scale = 1e-12 * (1.0 + std::max(std::abs(general[k].lo), std::abs(general[k].hi)));
        EXPECT_NEAR(fixed[k].lo, general[k].lo, scale) << "order " << d;
        EXPECT_NEAR(fixed[k].hi, general[k].hi, scale) << "order " << d;
        for (int i = 0; i <= 50; ++i) {
          const double v = p.evaluate(t0 + (t1 - t0) * i / 50.0, d);
          EXPECT_LE(v, fixed[k].hi + 1e-9 * (1 + std::abs(v)));
          EXPECT_GE(v, fixed[k].lo - 1e-9 * (1 + std::abs(v)));
        }
      }
    }
  }
}

TEST(PowerPolynomial, MultipliesAndAddsLikeFunctions) {
  PowerPolynomial a({1, 2}), b({-1, 0, 3});
  for (double t : {-1.0, 0.3, 2.0}) {
    EXPECT_NEAR((a * b).evaluate(t), a.evaluate(t) * b.evaluate(t), 1e-12);
    EXPECT_NEAR((a - b).evaluate(t), a.evaluate(t) - b.evaluate(t), 1e-12);
  }
}

TEST(Interval, CosineEnclosesTheTrueRange) {
  for (double lo = -7; lo < 7; lo += 0.37) {
    for (double w : {0.1, 1.0, 3.0, 6.0}) {
      Interval c = cos(Interval(lo, lo + w));
      for (int i = 0; i <= 200; ++i) {
        const double v = std::cos(lo + w * i / 200.0);
        EXPECT_LE(v, c.hi + 1e-15);
        EXPECT_GE(v, c.lo - 1e-15);
      }
    }
  }
}

}  // namespace
}  // namespace cfplan
