#include "solvers/nlp.hpp"

#include <algorithm>
#include <cmath>

#include "core/module.hpp"

namespace cfplan::solvers {

std::string NlpProblem::problem() const {
  const auto n = static_cast<std::size_t>(variables);
  const auto m = static_cast<std::size_t>(constraints);
  if (variables <= 0) return "the problem has no variables";
  if (constraints < 0) return "negative constraint count";
  if (x_initial.size() != n) return "x_initial has " + std::to_string(x_initial.size()) + " entries, expected " + std::to_string(n);
  if (x_lower.size() != n || x_upper.size() != n) return "variable bounds must have one entry per variable";
  if (g_lower.size() != m || g_upper.size() != m) return "constraint bounds must have one entry per constraint";
  if (!x_scale.empty()) {
    if (x_scale.size() != n) return "x_scale must be empty or have one entry per variable";
    for (double v : x_scale) {
      if (!(v > 0.0) || !std::isfinite(v)) return "x_scale entries must be positive and finite";
    }
  }
  if (!objective) return "no objective";
  if (m > 0 && (!constraint_values || !jacobian_values)) return "constraints need values and a Jacobian";
  for (const auto& [r, c] : jacobian_structure) {
    if (r < 0 || r >= constraints || c < 0 || c >= variables) return "Jacobian entry outside the problem";
  }
  return {};
}

const char* terminationName(NlpTermination t) {
  switch (t) {
    case NlpTermination::kConverged: return "converged";
    case NlpTermination::kBudgetExhausted: return "budget exhausted";
    case NlpTermination::kInfeasible: return "infeasible";
    case NlpTermination::kFailed: return "failed";
  }
  return "?";
}

NlpResult solveWithIpopt(const NlpProblem& problem, const NlpOptions& options) {
  NlpResult result;
  result.backend = NlpBackend::kIpopt;
  if (std::string why = problem.problem(); !why.empty()) {
    result.message = "invalid problem: " + why;
    return result;
  }
  // Ipopt and its linear algebra are loaded only when a problem is solved with them.
  using Entry = void (*)(const NlpProblem*, const NlpOptions*, NlpResult*);
  static const auto entry = reinterpret_cast<Entry>(moduleSymbol("ipopt", "cfplan_ipopt_solve"));
  entry(&problem, &options, &result);
  return result;
}

NlpResult solve(const NlpProblem& problem, NlpBackend backend, const NlpOptions& options) {
  return backend == NlpBackend::kIpopt ? solveWithIpopt(problem, options) : solveWithNlopt(problem, options);
}

}  // namespace cfplan::solvers
