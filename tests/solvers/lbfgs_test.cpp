#include "solvers/lbfgs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cfplan::solvers {
namespace {

// Rosenbrock's valley, least (0) at (1, 1).
double rosenbrock(std::span<const double> x, std::span<double> g) {
  const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
  if (!g.empty()) {
    g[0] = -2.0 * a - 400.0 * x[0] * b;
    g[1] = 200.0 * b;
  }
  return a * a + 100.0 * b * b;
}

TEST(Lbfgs, FindsTheMinimumOfRosenbrocksValley) {
  LbfgsOptions options;
  options.relative_tolerance = 1e-14;
  const LbfgsResult r = minimizeLbfgs(rosenbrock, {-1.2, 1.0}, options);
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
  EXPECT_LT(r.value, 1e-10);
  EXPECT_LT(r.evaluations, 200);
}

// An ill-conditioned quadratic (eigenvalues 1 to 1e4) in 200 variables: the exact
// minimiser is known, x* = A⁻¹ b with A diagonal.
TEST(Lbfgs, SolvesAnIllConditionedQuadratic) {
  const std::size_t n = 200;
  std::vector<double> a(n), b(n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = std::pow(1e4, static_cast<double>(i) / (n - 1));
    b[i] = u(rng);
  }
  auto quadratic = [&](std::span<const double> x, std::span<double> g) {
    double f = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      f += 0.5 * a[i] * x[i] * x[i] - b[i] * x[i];
      if (!g.empty()) g[i] = a[i] * x[i] - b[i];
    }
    return f;
  };
  LbfgsOptions options;
  options.relative_tolerance = 1e-15;
  options.max_evaluations = 5000;
  const LbfgsResult r = minimizeLbfgs(quadratic, std::vector<double>(n, 0.0), options);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(r.x[i], b[i] / a[i], 1e-6 / a[i] + 1e-9) << i;
}

// Outside the domain the value is +inf: the line search steps back instead of failing.
TEST(Lbfgs, StaysInsideADomainWhoseOutsideIsInfinite) {
  auto f = [](std::span<const double> x, std::span<double> g) {
    if (x[0] <= 0.0) return std::numeric_limits<double>::infinity();
    if (!g.empty()) g[0] = 1.0 - 1.0 / x[0];  // f = x - ln x, least at 1
    return x[0] - std::log(x[0]);
  };
  const LbfgsResult r = minimizeLbfgs(f, {20.0});
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
}

TEST(Lbfgs, ANonFiniteGradientIsNotConvergence) {
  auto f = [](std::span<const double> x, std::span<double> g) {
    if (!g.empty()) g[0] = std::numeric_limits<double>::quiet_NaN();
    return x[0] * x[0];
  };
  const LbfgsResult r = minimizeLbfgs(f, {3.0});
  EXPECT_EQ(r.stop, LbfgsStop::kFailed);
  EXPECT_EQ(r.message, "the gradient is not finite");
  EXPECT_EQ(r.x[0], 3.0);
}

// A gradient of the wrong sign: no step along its descent direction lowers f.
TEST(Lbfgs, AWrongGradientFailsTheLineSearchAndKeepsTheStart) {
  auto f = [](std::span<const double> x, std::span<double> g) {
    if (!g.empty()) g[0] = -2.0 * x[0];
    return x[0] * x[0];
  };
  const LbfgsResult r = minimizeLbfgs(f, {3.0});
  EXPECT_EQ(r.stop, LbfgsStop::kFailed);
  EXPECT_EQ(r.message, "the line search found no step");
  EXPECT_EQ(r.x[0], 3.0);
  EXPECT_EQ(r.value, 9.0);
}

TEST(Lbfgs, StopsAtTheEvaluationBudgetWithTheBestPoint) {
  LbfgsOptions options;
  options.max_evaluations = 5;
  const LbfgsResult r = minimizeLbfgs(rosenbrock, {-1.2, 1.0}, options);
  EXPECT_EQ(r.stop, LbfgsStop::kBudget) << r.message;
  EXPECT_LE(r.evaluations, 5);
  EXPECT_LT(r.value, 24.2);  // f(-1.2, 1) = 24.2
  std::vector<double> g(2);
  EXPECT_DOUBLE_EQ(rosenbrock(r.x, g), r.value);
}

}  // namespace
}  // namespace cfplan::solvers
