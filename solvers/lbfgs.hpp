#pragma once
// Limited-memory BFGS for smooth unconstrained problems (Nocedal & Wright, "Numerical
// Optimization", 2nd ed., algorithms 7.4 and 7.5), with a weak-Wolfe line search by
// bracketing and bisection (Lewis & Overton, "Nonsmooth optimization via quasi-Newton
// methods", 2013), the pairing GCOPTER uses for its time allocation. It allocates nothing
// per iteration: the weighted time allocation calls it on 10 to 1000 variables, where
// NLopt's set-up and bookkeeping were 40 % of the time at 10.
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace cfplan::solvers {

struct LbfgsOptions {
  int memory = 16;            ///< correction pairs kept
  int max_evaluations = 1000; ///< objective and gradient evaluations, line searches included
  /// Converged when an iteration lowers f by at most this fraction of |f|, or moves no
  /// variable by more than this fraction of its magnitude (NLopt's ftol_rel and xtol_rel).
  double relative_tolerance = 1e-7;
  double time_limit_s = 10.0;         ///< wall time, checked once per iteration
  double sufficient_decrease = 1e-4;  ///< Armijo constant c1
  double curvature = 0.9;             ///< weak Wolfe constant c2
};

enum class LbfgsStop {
  kConverged,  ///< the relative change fell below the tolerance, or the gradient is zero
  kBudget,     ///< the evaluation budget or the time limit ran out
  kFailed,     ///< no step lowered f enough, or f or its gradient is not finite
};

struct LbfgsResult {
  std::vector<double> x;  ///< the best point found
  double value = 0.0;
  int evaluations = 0;
  LbfgsStop stop = LbfgsStop::kFailed;
  bool converged() const { return stop == LbfgsStop::kConverged; }
  std::string message;
};

/// f(x) and its gradient into `gradient`. A non-finite value (e.g. outside the domain)
/// makes the line search step back.
using LbfgsObjective = std::function<double(std::span<const double> x, std::span<double> gradient)>;

LbfgsResult minimizeLbfgs(const LbfgsObjective& objective, std::vector<double> x, const LbfgsOptions& options = {});

}  // namespace cfplan::solvers
