#include "solvers/lbfgs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace cfplan::solvers {
namespace {

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

LbfgsResult minimizeLbfgs(const LbfgsObjective& objective, std::vector<double> x, const LbfgsOptions& options) {
  const std::size_t n = x.size();
  const auto memory = static_cast<std::size_t>(std::max(1, options.memory));
  LbfgsResult result;
  std::vector<double> g(n), d(n), x_new(n), g_new(n), alpha(memory);
  std::vector<std::vector<double>> s(memory, std::vector<double>(n)), y(memory, std::vector<double>(n));
  std::vector<double> rho(memory);
  std::size_t stored = 0, newest = 0;  // the correction pairs form a ring

  double f = objective(x, g);
  result.evaluations = 1;
  if (!std::isfinite(f)) {
    result.x = x;
    result.value = f;
    result.message = "the objective is not finite at the start";
    return result;  // stop stays kFailed
  }
  double gamma = 1.0;  // initial inverse-Hessian scale, sᵀy / yᵀy of the newest pair
  const auto start = std::chrono::steady_clock::now();
  while (result.evaluations < options.max_evaluations) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > options.time_limit_s) {
      result.stop = LbfgsStop::kBudget;
      result.message = "time limit reached";
      break;
    }
    // d = -H g by the two-loop recursion.
    for (std::size_t i = 0; i < n; ++i) d[i] = -g[i];
    for (std::size_t j = 0; j < stored; ++j) {
      const std::size_t k = (newest + memory - j) % memory;
      alpha[k] = rho[k] * dot(s[k], d);
      for (std::size_t i = 0; i < n; ++i) d[i] -= alpha[k] * y[k][i];
    }
    for (std::size_t i = 0; i < n; ++i) d[i] *= gamma;
    for (std::size_t j = stored; j-- > 0;) {
      const std::size_t k = (newest + memory - j) % memory;
      const double beta = rho[k] * dot(y[k], d);
      for (std::size_t i = 0; i < n; ++i) d[i] += (alpha[k] - beta) * s[k][i];
    }
    double slope = dot(g, d);
    if (!std::isfinite(slope)) {
      result.message = "the gradient is not finite";
      break;
    }
    if (!(slope < 0.0)) {  // not a descent direction (rounding): restart from steepest descent
      stored = 0;
      for (std::size_t i = 0; i < n; ++i) d[i] = -g[i];
      slope = dot(g, d);
      if (!(slope < 0.0)) {
        result.stop = LbfgsStop::kConverged;
        result.message = "zero gradient";
        break;
      }
    }
    // Weak Wolfe: bisect a bracket [low, high] of steps, doubling while no upper end is known.
    // The first step of a steepest-descent direction is scaled to unit length.
    double t = stored == 0 ? std::min(1.0, 1.0 / std::sqrt(-slope)) : 1.0;
    double low = 0.0, high = std::numeric_limits<double>::infinity();
    double f_new = f;
    bool accepted = false;
    for (int tries = 0; tries < 60 && result.evaluations < options.max_evaluations; ++tries) {
      for (std::size_t i = 0; i < n; ++i) x_new[i] = x[i] + t * d[i];
      f_new = objective(x_new, g_new);
      ++result.evaluations;
      if (!(f_new <= f + options.sufficient_decrease * t * slope)) {
        high = t;
      } else if (dot(g_new, d) < options.curvature * slope) {
        low = t;
      } else {
        accepted = true;
        break;
      }
      t = std::isfinite(high) ? 0.5 * (low + high) : 2.0 * low;
    }
    if (!accepted) {
      if (result.evaluations >= options.max_evaluations) break;  // the budget, mid-search
      result.message = "the line search found no step";
      break;
    }
    // The correction pair; weak Wolfe makes sᵀy > 0.
    newest = (newest + 1) % memory;
    double largest_move = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s[newest][i] = x_new[i] - x[i];
      y[newest][i] = g_new[i] - g[i];
      largest_move = std::max(largest_move, std::abs(s[newest][i]) / std::max(std::abs(x_new[i]), 1e-300));
    }
    const double sy = dot(s[newest], y[newest]), yy = dot(y[newest], y[newest]);
    if (sy > 0.0 && yy > 0.0) {
      rho[newest] = 1.0 / sy;
      gamma = sy / yy;
      stored = std::min(stored + 1, memory);
    } else {
      newest = (newest + memory - 1) % memory;  // drop the pair
    }
    const double decrease = f - f_new;
    x.swap(x_new);
    g.swap(g_new);
    f = f_new;
    if (decrease <= options.relative_tolerance * std::abs(f) || largest_move <= options.relative_tolerance) {
      result.stop = LbfgsStop::kConverged;
      result.message = "relative change below the tolerance";
      break;
    }
  }
  if (result.message.empty()) {
    result.stop = LbfgsStop::kBudget;
    result.message = "evaluation budget exhausted";
  }
  result.x = std::move(x);
  result.value = f;
  return result;
}

}  // namespace cfplan::solvers
