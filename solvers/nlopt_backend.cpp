// The one file that includes NLopt.
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solvers/nlp.hpp"

namespace cfplan::solvers {
namespace {

struct Context {
  const NlpProblem* problem;
  std::vector<double> g;         // constraint values
  std::vector<double> jac;       // sparse values
  int evaluations = 0;
};

double objectiveThunk(unsigned, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  return ctx->problem->objective(x, grad);
}

// NLopt wants c(x) <= 0; each finite bound of g becomes one such row.
struct Row {
  int index;
  bool upper;  // g - g_upper <= 0 when true, g_lower - g <= 0 otherwise
};

struct ConstraintContext {
  Context* ctx;
  std::vector<Row> rows;
};

void constraintsThunk(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* cc = static_cast<ConstraintContext*>(data);
  const NlpProblem& p = *cc->ctx->problem;
  cc->ctx->g.resize(static_cast<std::size_t>(p.constraints));
  p.constraint_values(x, cc->ctx->g.data());
  for (unsigned r = 0; r < m; ++r) {
    const Row& row = cc->rows[r];
    const double g = cc->ctx->g[static_cast<std::size_t>(row.index)];
    result[r] = row.upper ? g - p.g_upper[static_cast<std::size_t>(row.index)] : p.g_lower[static_cast<std::size_t>(row.index)] - g;
  }
  if (grad) {
    std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
    cc->ctx->jac.resize(p.jacobian_structure.size());
    p.jacobian_values(x, cc->ctx->jac.data());
    // Map constraint index -> rows that use it (at most two).
    std::vector<std::vector<unsigned>> uses(static_cast<std::size_t>(p.constraints));
    for (unsigned r = 0; r < m; ++r) uses[static_cast<std::size_t>(cc->rows[r].index)].push_back(r);
    for (std::size_t k = 0; k < p.jacobian_structure.size(); ++k) {
      const auto [ci, vj] = p.jacobian_structure[k];
      for (unsigned r : uses[static_cast<std::size_t>(ci)]) {
        grad[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(vj)] += (cc->rows[r].upper ? 1.0 : -1.0) * cc->ctx->jac[k];
      }
    }
  }
}

}  // namespace

NlpResult solveWithNlopt(const NlpProblem& problem, const NlpOptions& options) {
  NlpResult result;
  result.backend = NlpBackend::kNlopt;
  if (std::string why = problem.problem(); !why.empty()) {
    result.message = "invalid problem: " + why;
    return result;
  }
  const auto n = static_cast<unsigned>(problem.variables);
  ConstraintContext cc;
  Context ctx{&problem, {}, {}, 0};
  cc.ctx = &ctx;
  for (int j = 0; j < problem.constraints; ++j) {
    if (problem.g_upper[static_cast<std::size_t>(j)] < kNlpInfinity) cc.rows.push_back({j, true});
    if (problem.g_lower[static_cast<std::size_t>(j)] > -kNlpInfinity) cc.rows.push_back({j, false});
  }
  const bool constrained = !cc.rows.empty();
  nlopt_opt opt = nlopt_create(constrained ? NLOPT_LD_SLSQP : NLOPT_LD_LBFGS, n);
  nlopt_set_min_objective(opt, objectiveThunk, &ctx);
  nlopt_set_lower_bounds(opt, problem.x_lower.data());
  nlopt_set_upper_bounds(opt, problem.x_upper.data());
  std::vector<double> tolerances(cc.rows.size(), 1e-9);
  if (constrained) {
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(cc.rows.size()), constraintsThunk, &cc, tolerances.data());
  }
  nlopt_set_ftol_rel(opt, options.tolerance);
  nlopt_set_xtol_rel(opt, options.tolerance);
  nlopt_set_maxeval(opt, std::max(1, options.max_iterations));
  nlopt_set_maxtime(opt, options.time_limit_s);
  result.x = problem.x_initial;
  for (unsigned i = 0; i < n; ++i) result.x[i] = std::clamp(result.x[i], problem.x_lower[i], problem.x_upper[i]);
  double value = 0.0;
  const nlopt_result status = nlopt_optimize(opt, result.x.data(), &value);
  nlopt_destroy(opt);
  result.objective = value;
  result.iterations = ctx.evaluations;
  if (problem.constraints > 0) {
    std::vector<double> g(static_cast<std::size_t>(problem.constraints));
    problem.constraint_values(result.x.data(), g.data());
    double worst = 0.0;
    for (std::size_t j = 0; j < g.size(); ++j) worst = std::max({worst, problem.g_lower[j] - g[j], g[j] - problem.g_upper[j]});
    result.max_constraint_violation = worst;
  }
  switch (status) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      result.termination = NlpTermination::kConverged;
      break;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      result.termination = NlpTermination::kBudgetExhausted;
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      // L-BFGS often ends here at the optimum; the caller judges by the result.
      result.termination = NlpTermination::kConverged;
      break;
    default:
      result.termination = NlpTermination::kFailed;
  }
  result.message = "NLopt status " + std::to_string(static_cast<int>(status));
  return result;
}

}  // namespace cfplan::solvers
