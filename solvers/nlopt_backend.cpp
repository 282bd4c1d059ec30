// The one file that includes NLopt.
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/nlp.hpp"

namespace cfplan::solvers {
namespace {

NlpTermination terminationOf(nlopt_result status) {
  switch (status) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:  // L-BFGS often ends here at the optimum; the caller judges by the result
      return NlpTermination::kConverged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return NlpTermination::kBudgetExhausted;
    default:
      return NlpTermination::kFailed;
  }
}

// One finite side of a constraint: h = sign (g - bound), h <= 0 (or h = 0 for an equality).
struct Side {
  int index;
  double sign;
  double bound;
  bool equality;
};

// The augmented Lagrangian of the problem in the scaled variables y = x / x_scale:
//   L(y) = f(x) + Σ_ineq (max(0, λ + μ h)² - λ²) / 2μ + Σ_eq (λ h + μ h² / 2).
class AugmentedLagrangian {
 public:
  explicit AugmentedLagrangian(const NlpProblem& p) : p_(p), n_(static_cast<std::size_t>(p.variables)) {
    scale_ = p.x_scale.empty() ? std::vector<double>(n_, 1.0) : p.x_scale;
    for (int j = 0; j < p.constraints; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const double lo = p.g_lower[ju], up = p.g_upper[ju];
      if (lo > -kNlpInfinity && up < kNlpInfinity && lo == up) {
        sides_.push_back({j, 1.0, up, true});
        continue;
      }
      if (up < kNlpInfinity) sides_.push_back({j, 1.0, up, false});
      if (lo > -kNlpInfinity) sides_.push_back({j, -1.0, lo, false});
    }
    lambda_.assign(sides_.size(), 0.0);
    g_.resize(static_cast<std::size_t>(p.constraints));
    jac_.resize(p.jacobian_structure.size());
    weight_.resize(static_cast<std::size_t>(p.constraints));
    x_.resize(n_);
    grad_x_.resize(n_);
  }

  std::size_t sides() const { return sides_.size(); }
  int evaluations() const { return evaluations_; }
  void setPenalty(double mu) { mu_ = mu; }
  double penalty() const { return mu_; }

  std::vector<double> toScaled(const std::vector<double>& x) const {
    std::vector<double> y(n_);
    for (std::size_t i = 0; i < n_; ++i) y[i] = x[i] / scale_[i];
    return y;
  }
  std::vector<double> fromScaled(const double* y) const {
    std::vector<double> x(n_);
    for (std::size_t i = 0; i < n_; ++i) x[i] = y[i] * scale_[i];
    return x;
  }

  double value(const double* y, double* grad_y) {
    ++evaluations_;
    for (std::size_t i = 0; i < n_; ++i) x_[i] = y[i] * scale_[i];
    double f = p_.objective(x_.data(), grad_y ? grad_x_.data() : nullptr);
    if (!sides_.empty()) {
      p_.constraint_values(x_.data(), g_.data());
      std::fill(weight_.begin(), weight_.end(), 0.0);
      for (std::size_t s = 0; s < sides_.size(); ++s) {
        const Side& side = sides_[s];
        const double h = residual(side);
        double w = 0.0;
        if (side.equality) {
          w = lambda_[s] + mu_ * h;
          f += lambda_[s] * h + 0.5 * mu_ * h * h;
        } else {
          w = std::max(0.0, lambda_[s] + mu_ * h);
          f += (w * w - lambda_[s] * lambda_[s]) / (2.0 * mu_);
        }
        weight_[static_cast<std::size_t>(side.index)] += side.sign * w;
      }
      if (grad_y && p_.jacobian_transpose_product) {
        p_.jacobian_transpose_product(x_.data(), weight_.data(), grad_x_.data());
      } else if (grad_y) {
        p_.jacobian_values(x_.data(), jac_.data());
        for (std::size_t k = 0; k < jac_.size(); ++k) {
          const auto [row, col] = p_.jacobian_structure[k];
          grad_x_[static_cast<std::size_t>(col)] += weight_[static_cast<std::size_t>(row)] * jac_[k];
        }
      }
    }
    if (grad_y) {
      for (std::size_t i = 0; i < n_; ++i) grad_y[i] = grad_x_[i] * scale_[i];
    }
    return f;
  }

  // The largest violation, and ALGENCAN's progress measure max(|h_eq|, |max(h, -λ/μ)|).
  std::pair<double, double> violation(const std::vector<double>& x) {
    p_.constraint_values(x.data(), g_.data());
    double worst = 0.0, progress = 0.0;
    for (std::size_t s = 0; s < sides_.size(); ++s) {
      const Side& side = sides_[s];
      const double h = residual(side);
      worst = std::max(worst, side.equality ? std::abs(h) : h);
      progress = std::max(progress, side.equality ? std::abs(h) : std::abs(std::max(h, -lambda_[s] / mu_)));
    }
    return {worst, progress};
  }

  // Sum of squared violations, for the first penalty.
  double squaredViolation(const std::vector<double>& x) {
    p_.constraint_values(x.data(), g_.data());
    double sum = 0.0;
    for (const Side& side : sides_) {
      const double h = residual(side);
      sum += side.equality ? h * h : std::pow(std::max(0.0, h), 2);
    }
    return sum;
  }

  void updateMultipliers(const std::vector<double>& x) {
    p_.constraint_values(x.data(), g_.data());
    for (std::size_t s = 0; s < sides_.size(); ++s) {
      const Side& side = sides_[s];
      const double h = residual(side);
      lambda_[s] = side.equality ? lambda_[s] + mu_ * h : std::max(0.0, lambda_[s] + mu_ * h);
    }
  }

 private:
  // h of one side at the constraint values last written to g_.
  double residual(const Side& side) const { return side.sign * (g_[static_cast<std::size_t>(side.index)] - side.bound); }

  const NlpProblem& p_;
  std::size_t n_;
  std::vector<double> scale_;
  std::vector<Side> sides_;
  std::vector<double> lambda_;
  double mu_ = 1.0;
  int evaluations_ = 0;
  std::vector<double> g_, jac_, weight_, x_, grad_x_;
};

constexpr unsigned kLbfgsMemory = 16;

double alThunk(unsigned, const double* y, double* grad, void* data) {
  return static_cast<AugmentedLagrangian*>(data)->value(y, grad);
}

}  // namespace

NlpResult solveWithNlopt(const NlpProblem& problem, const NlpOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  NlpResult result;
  result.backend = NlpBackend::kNlopt;
  if (std::string why = problem.problem(); !why.empty()) {
    result.message = "invalid problem: " + why;
    return result;
  }
  const auto n = static_cast<unsigned>(problem.variables);
  AugmentedLagrangian al(problem);
  const bool constrained = al.sides() > 0;
  const int budget = std::max(1, options.max_iterations);

  std::vector<double> x = problem.x_initial;
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], problem.x_lower[i], problem.x_upper[i]);
  const std::vector<double> lower = al.toScaled(problem.x_lower), upper = al.toScaled(problem.x_upper);
  // Bounds at "infinity" stay unscaled-infinite for NLopt.
  auto bound = [](const std::vector<double>& scaled, const std::vector<double>& raw) {
    std::vector<double> b = scaled;
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (std::abs(raw[i]) >= kNlpInfinity) b[i] = raw[i] > 0 ? HUGE_VAL : -HUGE_VAL;
    }
    return b;
  };
  const std::vector<double> y_lower = bound(lower, problem.x_lower), y_upper = bound(upper, problem.x_upper);

  // One bound-constrained L-BFGS solve of the current augmented Lagrangian from x.
  nlopt_result status = NLOPT_FAILURE;
  auto inner = [&](std::vector<double>& xk, double ftol, nlopt_algorithm algorithm = NLOPT_LD_LBFGS) {
    nlopt_opt opt = nlopt_create(algorithm, n);
    nlopt_set_min_objective(opt, alThunk, &al);
    // NLopt's default L-BFGS memory grows as 1 MB / n (thousands of pairs for small
    // problems), which made each iteration cost far more than an evaluation.
    nlopt_set_vector_storage(opt, kLbfgsMemory);
    nlopt_set_lower_bounds(opt, y_lower.data());
    nlopt_set_upper_bounds(opt, y_upper.data());
    nlopt_set_ftol_rel(opt, ftol);
    nlopt_set_xtol_rel(opt, ftol);
    nlopt_set_maxeval(opt, std::max(1, budget - al.evaluations()));
    const double left = options.time_limit_s - std::chrono::duration<double>(Clock::now() - t0).count();
    nlopt_set_maxtime(opt, std::max(1e-3, left));
    std::vector<double> y = al.toScaled(xk);
    double value = 0.0;
    status = nlopt_optimize(opt, y.data(), &value);
    nlopt_destroy(opt);
    // NLopt leaves the best point it found in y, also when its line search gives up.
    if (std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) xk = al.fromScaled(y.data());
    for (unsigned i = 0; i < n; ++i) xk[i] = std::clamp(xk[i], problem.x_lower[i], problem.x_upper[i]);
  };

  if (!constrained) {
    inner(x, options.tolerance);
    result.termination = terminationOf(status);
  } else {
    // ALGENCAN's rules: a first penalty that balances the objective against the violation,
    // multipliers updated after every subproblem, the penalty raised tenfold whenever the
    // violation did not fall to half.
    const double f0 = std::abs(problem.objective(x.data(), nullptr));
    const double v0 = 0.5 * al.squaredViolation(x);
    al.setPenalty(std::clamp(10.0 * std::max(1.0, f0) / std::max(1.0, v0), 1e-6, 1e6));
    double previous = std::numeric_limits<double>::infinity();
    double f_previous = std::numeric_limits<double>::infinity();
    result.termination = NlpTermination::kBudgetExhausted;
    constexpr int kMaxRounds = 40;
    int failures = 0;
    constexpr double kMaxPenalty = 1e12;
    for (int round = 0; round < kMaxRounds; ++round) {
      // Loose subproblems first, tighter as the multipliers settle.
      const double ftol = std::max(options.tolerance, 1e-3 * std::pow(0.1, round));
      inner(x, ftol);
      // L-BFGS's line search sometimes gives up at once on a subproblem whose penalty just
      // grew (measured on the 157-piece stress mission: every later round failed within 12
      // evaluations); MMA, globally convergent with its own step control, goes on from there.
      if (status == NLOPT_FAILURE) inner(x, ftol, NLOPT_LD_MMA);
      // A subproblem whose line search failed still moved towards the optimum; only
      // repeated failures end the search (x is then the last point reached).
      failures = (status < 0 && status != NLOPT_ROUNDOFF_LIMITED && status != NLOPT_MAXTIME_REACHED) ? failures + 1 : 0;
      if (failures >= 3) break;
      const auto [worst, progress] = al.violation(x);
      const double f = problem.objective(x.data(), nullptr);
      const bool still = std::abs(f - f_previous) <= 10.0 * options.tolerance * std::max(1.0, std::abs(f));
      if (ftol <= options.tolerance && worst <= options.constraint_tolerance && progress <= options.constraint_tolerance && still) {
        result.termination = NlpTermination::kConverged;
        break;
      }
      if (al.evaluations() >= budget || status == NLOPT_MAXTIME_REACHED) break;
      al.updateMultipliers(x);
      if (progress > 0.5 * previous) al.setPenalty(std::min(kMaxPenalty, 10.0 * al.penalty()));
      previous = progress;
      f_previous = f;
    }
  }
  result.x = x;
  result.objective = problem.objective(x.data(), nullptr);
  result.iterations = al.evaluations();
  if (problem.constraints > 0) {
    std::vector<double> g(static_cast<std::size_t>(problem.constraints));
    problem.constraint_values(result.x.data(), g.data());
    double worst = 0.0;
    for (std::size_t j = 0; j < g.size(); ++j) worst = std::max({worst, problem.g_lower[j] - g[j], g[j] - problem.g_upper[j]});
    result.max_constraint_violation = worst;
  }
  result.message = constrained ? "NLopt L-BFGS in an augmented Lagrangian, last status " + std::to_string(static_cast<int>(status))
                               : "NLopt status " + std::to_string(static_cast<int>(status));
  return result;
}

}  // namespace cfplan::solvers
