#pragma once
// A smooth nonlinear program in cfplan's own types, solved by Ipopt or NLopt.
//   minimise f(x)  subject to  x_lower <= x <= x_upper,  g_lower <= g(x) <= g_upper.
// The backends live in ipopt_backend.cpp and nlopt_backend.cpp; nothing else sees them.
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace cfplan::solvers {

inline constexpr double kNlpInfinity = 1e20;  ///< a bound at or beyond this is no bound

struct NlpProblem {
  int variables = 0;
  int constraints = 0;
  std::vector<double> x_initial;
  std::vector<double> x_lower, x_upper;  ///< size `variables`; use +-kNlpInfinity for none
  /// Typical magnitude of each variable (empty: all 1). The augmented Lagrangian works in
  /// x / x_scale, so that L-BFGS sees variables of similar size.
  std::vector<double> x_scale;
  std::vector<double> g_lower, g_upper;  ///< size `constraints`
  /// Objective value; writes its gradient into `gradient` (size `variables`) when non-null.
  std::function<double(const double* x, double* gradient)> objective;
  /// Writes the constraint values g(x) (size `constraints`).
  std::function<void(const double* x, double* g)> constraint_values;
  /// Sparsity of the constraint Jacobian as (row, column) pairs, and its values in that order.
  std::vector<std::pair<int, int>> jacobian_structure;
  std::function<void(const double* x, double* values)> jacobian_values;
  /// Optional: adds Jᵀ w to `out` (size `variables`) for weights w (size `constraints`). The
  /// augmented Lagrangian uses it when given, so a formulation can skip inactive rows.
  std::function<void(const double* x, const double* weights, double* out)> jacobian_transpose_product;

  /// Empty when consistent; otherwise what is wrong (sizes, missing callbacks).
  std::string problem() const;
};

enum class NlpBackend { kIpopt, kNlopt };

enum class NlpTermination {
  kConverged,        ///< optimality tolerance met
  kBudgetExhausted,  ///< iteration or time limit; x is the best point found
  kInfeasible,       ///< the solver concluded the constraints cannot be met
  kFailed,           ///< numerical failure
};
const char* terminationName(NlpTermination t);

struct NlpOptions {
  int max_iterations = 500;  ///< Ipopt iterations; NLopt objective evaluations (all rounds)
  double tolerance = 1e-8;
  /// Largest constraint violation the augmented Lagrangian accepts as converged, in the
  /// constraint's own units.
  double constraint_tolerance = 1e-6;
  double time_limit_s = 10.0;
  bool verbose = false;
};

struct NlpResult {
  std::vector<double> x;
  double objective = 0.0;
  double max_constraint_violation = 0.0;
  NlpTermination termination = NlpTermination::kFailed;
  int iterations = 0;
  std::string message = "solve was not called";
  NlpBackend backend = NlpBackend::kIpopt;
};

/// Ipopt (interior point, limited-memory Hessian): constrained problems with exact Jacobians.
NlpResult solveWithIpopt(const NlpProblem& problem, const NlpOptions& options);
/// NLopt: L-BFGS for unconstrained problems; with constraints, an augmented Lagrangian
/// (Powell-Hestenes-Rockafellar, as in ALGENCAN) whose bound-constrained subproblems NLopt's
/// L-BFGS solves. The Jacobian stays sparse, so an evaluation costs what the callbacks
/// cost; NLopt's own SLSQP and AUGLAG fill a dense m x n Jacobian at every evaluation.
NlpResult solveWithNlopt(const NlpProblem& problem, const NlpOptions& options);
NlpResult solve(const NlpProblem& problem, NlpBackend backend, const NlpOptions& options);

}  // namespace cfplan::solvers
