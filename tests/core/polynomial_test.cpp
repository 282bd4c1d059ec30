#include "core/polynomial.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace cfplan {
namespace {

TEST(Polynomial, EvaluatesValueAndDerivativesOfAKnownCubic) {
  // p = 1 + 2t - 3t^2 + 0.5t^3
  Polynomial p = Polynomial::fromCoefficients({1, 2, -3, 0.5});
  const double t = 1.7;
  EXPECT_DOUBLE_EQ(p.evaluate(t), 1 + 2 * t - 3 * t * t + 0.5 * t * t * t);
  EXPECT_DOUBLE_EQ(p.evaluate(t, 1), 2 - 6 * t + 1.5 * t * t);
  EXPECT_DOUBLE_EQ(p.evaluate(t, 2), -6 + 3 * t);
  EXPECT_DOUBLE_EQ(p.evaluate(t, 3), 3.0);
  EXPECT_DOUBLE_EQ(p.evaluate(t, 4), 0.0);
  EXPECT_EQ(p.degree(), 3);
}

TEST(Polynomial, DerivativePolynomialMatchesPointwiseDerivative) {
  Polynomial p = Polynomial::fromCoefficients({0.3, -1, 2, 0.7, -0.2, 0.05, 0.01, -0.003});
  for (int order = 0; order <= 7; ++order) {
    Polynomial d = p.derivative(order);
    for (double t : {0.0, 0.4, 1.3, 2.9}) {
      EXPECT_NEAR(d.evaluate(t), p.evaluate(t, order), 1e-12 * (1 + std::abs(p.evaluate(t, order))));
    }
  }
}

TEST(Polynomial, DerivativeAgreesWithFiniteDifferences) {
  Polynomial p = Polynomial::fromCoefficients({0.3, -1, 2, 0.7, -0.2, 0.05, 0.01, -0.003});
  const double h = 1e-5;
  for (int order = 0; order < 6; ++order) {
    const double t = 0.8;
    double fd = (p.evaluate(t + h, order) - p.evaluate(t - h, order)) / (2 * h);
    EXPECT_NEAR(fd, p.evaluate(t, order + 1), 1e-6);
  }
}

TEST(Polynomial, StretchedCurvePassesThroughTheSamePointsAtScaledTimes) {
  Polynomial p = Polynomial::fromCoefficients({0.3, -1, 2, 0.7, -0.2, 0.05, 0.01, -0.003});
  Polynomial s = p.stretched(2.0);
  EXPECT_NEAR(s.evaluate(3.0), p.evaluate(1.5), 1e-12);
  EXPECT_NEAR(s.evaluate(3.0, 1), p.evaluate(1.5, 1) / 2.0, 1e-12);
}

TEST(Polynomial, DetectsNonFiniteCoefficients) {
  Polynomial p;
  EXPECT_TRUE(p.isFinite());
  p.c[5] = std::nan("");
  EXPECT_FALSE(p.isFinite());
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {inf, -inf}) {
    for (std::size_t k = 0; k < p.c.size(); ++k) {
      Polynomial q;
      q.c = {1e308, -1e308, 1e-308, 5e-324, 0.0, -0.0, 1.0, -1.0};  // finite extremes
      EXPECT_TRUE(q.isFinite());
      q.c[k] = bad;
      EXPECT_FALSE(q.isFinite()) << k;
    }
  }
}

}  // namespace
}  // namespace cfplan
