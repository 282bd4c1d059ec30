#include "solvers/nlp.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace cfplan::solvers {
namespace {

// Hock-Schittkowski problem 71, the classic Ipopt example:
// min x0 x3 (x0 + x1 + x2) + x2  s.t. x0 x1 x2 x3 >= 25, sum x_i^2 = 40, 1 <= x_i <= 5.
NlpProblem hs071() {
  NlpProblem p;
  p.variables = 4;
  p.constraints = 2;
  p.x_initial = {1, 5, 5, 1};
  p.x_lower.assign(4, 1.0);
  p.x_upper.assign(4, 5.0);
  p.g_lower = {25.0, 40.0};
  p.g_upper = {kNlpInfinity, 40.0};
  p.objective = [](const double* x, double* g) {
    if (g) {
      g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
      g[1] = x[0] * x[3];
      g[2] = x[0] * x[3] + 1;
      g[3] = x[0] * (x[0] + x[1] + x[2]);
    }
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  };
  p.constraint_values = [](const double* x, double* g) {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  };
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) p.jacobian_structure.emplace_back(r, c);
  p.jacobian_values = [](const double* x, double* v) {
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3];
    v[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) v[4 + i] = 2 * x[i];
  };
  return p;
}

constexpr double kHs071Optimum = 17.0140172891;

TEST(Ipopt, SolvesHockSchittkowski71ToItsKnownOptimum) {
  NlpResult r = solveWithIpopt(hs071(), {});
  EXPECT_EQ(r.termination, NlpTermination::kConverged) << r.message;
  EXPECT_NEAR(r.objective, kHs071Optimum, 1e-6);
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.x[1], 4.74299964, 1e-5);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
}

TEST(Nlopt, SolvesHockSchittkowski71WithAnAugmentedLagrangian) {
  NlpResult r = solveWithNlopt(hs071(), {});
  EXPECT_EQ(r.termination, NlpTermination::kConverged) << r.message << " after " << r.iterations << " evaluations, violation " << r.max_constraint_violation;
  EXPECT_NEAR(r.objective, kHs071Optimum, 1e-5);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 4.74299964, 1e-3);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
}

// min (a - 1)^2 + (b - 2)^2  s.t.  a + b <= 2, with a = x0 / 1000: the optimum a = 0.5,
// b = 1.5 lies on the constraint (multiplier 1). x_scale makes the two variables alike.
NlpProblem badlyScaled() {
  NlpProblem p;
  p.variables = 2;
  p.constraints = 1;
  p.x_initial = {3000.0, -1.0};
  p.x_lower.assign(2, -kNlpInfinity);
  p.x_upper.assign(2, kNlpInfinity);
  p.g_lower = {-kNlpInfinity};
  p.g_upper = {2.0};
  p.objective = [](const double* x, double* g) {
    const double a = x[0] / 1000.0 - 1.0, b = x[1] - 2.0;
    if (g) {
      g[0] = 2.0 * a / 1000.0;
      g[1] = 2.0 * b;
    }
    return a * a + b * b;
  };
  p.constraint_values = [](const double* x, double* g) { g[0] = x[0] / 1000.0 + x[1]; };
  p.jacobian_structure = {{0, 0}, {0, 1}};
  p.jacobian_values = [](const double*, double* v) {
    v[0] = 1e-3;
    v[1] = 1.0;
  };
  return p;
}

TEST(Nlopt, AugmentedLagrangianFindsAnActiveInequalityWithScaledVariables) {
  NlpProblem p = badlyScaled();
  p.x_scale = {1000.0, 1.0};
  const NlpResult r = solveWithNlopt(p, {});
  EXPECT_EQ(r.termination, NlpTermination::kConverged) << r.message;
  EXPECT_NEAR(r.x[0], 500.0, 1e-2);
  EXPECT_NEAR(r.x[1], 1.5, 1e-5);
  EXPECT_NEAR(r.objective, 0.5, 1e-6);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
  // Ipopt agrees.
  const NlpResult i = solveWithIpopt(p, {});
  EXPECT_NEAR(i.x[0], r.x[0], 1e-2);
  EXPECT_NEAR(i.x[1], r.x[1], 1e-5);
}

TEST(Nlp, RejectsANonPositiveScale) {
  NlpProblem p = badlyScaled();
  p.x_scale = {1000.0, 0.0};
  EXPECT_NE(p.problem().find("x_scale"), std::string::npos);
  EXPECT_EQ(solveWithNlopt(p, {}).termination, NlpTermination::kFailed);
}

TEST(Nlopt, MinimisesTheRosenbrockFunctionWithLbfgs) {
  NlpProblem p;
  p.variables = 2;
  p.x_initial = {-1.2, 1.0};
  p.x_lower.assign(2, -kNlpInfinity);
  p.x_upper.assign(2, kNlpInfinity);
  p.objective = [](const double* x, double* g) {
    const double a = 1 - x[0], b = x[1] - x[0] * x[0];
    if (g) {
      g[0] = -2 * a - 400 * x[0] * b;
      g[1] = 200 * b;
    }
    return a * a + 100 * b * b;
  };
  NlpOptions o;
  o.tolerance = 1e-12;
  NlpResult r = solveWithNlopt(p, o);
  EXPECT_EQ(r.termination, NlpTermination::kConverged) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
}

TEST(Nlp, RejectsAnInconsistentProblemWithoutCallingTheSolver) {
  NlpProblem p = hs071();
  p.x_initial.pop_back();
  EXPECT_FALSE(p.problem().empty());
  NlpResult r = solve(p, NlpBackend::kIpopt, {});
  EXPECT_EQ(r.termination, NlpTermination::kFailed);
  EXPECT_NE(r.message.find("x_initial"), std::string::npos);
}

}  // namespace
}  // namespace cfplan::solvers
