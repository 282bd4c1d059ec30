// The one file that includes Ipopt: built alone as the module libcfplan_ipopt.so (see
// core/module.hpp), whose entry point solveWithIpopt (nlp.cpp) calls. It uses nothing of
// cfplan but the types of solvers/nlp.hpp.
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/nlp.hpp"

namespace cfplan::solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(const NlpProblem& p, NlpResult& r) : p_(p), r_(r) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = p_.variables;
    m = p_.constraints;
    nnz_jac_g = static_cast<Index>(p_.jacobian_structure.size());
    nnz_h_lag = 0;  // limited-memory quasi-Newton Hessian
    style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = p_.x_lower[static_cast<std::size_t>(i)];
      x_u[i] = p_.x_upper[static_cast<std::size_t>(i)];
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = p_.g_lower[static_cast<std::size_t>(j)];
      g_u[j] = p_.g_upper[static_cast<std::size_t>(j)];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) std::copy(p_.x_initial.begin(), p_.x_initial.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = p_.objective(x, nullptr);
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    p_.objective(x, grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    if (m > 0) p_.constraint_values(x, g);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = p_.jacobian_structure[static_cast<std::size_t>(k)].first;
        cols[k] = p_.jacobian_structure[static_cast<std::size_t>(k)].second;
      }
    } else if (nele > 0) {
      p_.jacobian_values(x, values);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number* g, const Number*, Number obj, const Ipopt::IpoptData* data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    r_.x.assign(x, x + n);
    r_.objective = obj;
    double worst = 0.0;
    for (Index j = 0; j < m; ++j) {
      worst = std::max(worst, p_.g_lower[static_cast<std::size_t>(j)] - g[j]);
      worst = std::max(worst, g[j] - p_.g_upper[static_cast<std::size_t>(j)]);
    }
    r_.max_constraint_violation = worst;
    r_.iterations = data ? data->iter_count() : 0;
    switch (status) {
      case Ipopt::SUCCESS:
      case Ipopt::STOP_AT_ACCEPTABLE_POINT:
        r_.termination = NlpTermination::kConverged;
        break;
      case Ipopt::MAXITER_EXCEEDED:
      case Ipopt::CPUTIME_EXCEEDED:
        r_.termination = NlpTermination::kBudgetExhausted;
        break;
      case Ipopt::LOCAL_INFEASIBILITY:
        r_.termination = NlpTermination::kInfeasible;
        break;
      default:
        r_.termination = NlpTermination::kFailed;
    }
    r_.message = "Ipopt status " + std::to_string(static_cast<int>(status));
  }

 private:
  const NlpProblem& p_;
  NlpResult& r_;
};

void solveWithIpoptHere(const NlpProblem& problem, const NlpOptions& options, NlpResult& result) {
  result.backend = NlpBackend::kIpopt;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("max_cpu_time", options.time_limit_s);
  app->Options()->SetNumericValue("nlp_lower_bound_inf", -kNlpInfinity);
  app->Options()->SetNumericValue("nlp_upper_bound_inf", kNlpInfinity);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.message = "Ipopt could not be initialised";
    return;
  }
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new TnlpAdapter(problem, result);
  app->OptimizeTNLP(nlp);
}

}  // namespace
}  // namespace cfplan::solvers

// The module's entry point (C linkage: found by name). Exceptions stay inside.
extern "C" void cfplan_ipopt_solve(const cfplan::solvers::NlpProblem* problem, const cfplan::solvers::NlpOptions* options,
                                   cfplan::solvers::NlpResult* result) {
  try {
    cfplan::solvers::solveWithIpoptHere(*problem, *options, *result);
  } catch (const std::exception& e) {
    result->termination = cfplan::solvers::NlpTermination::kFailed;
    result->message = std::string("Ipopt failed: ") + e.what();
  }
}
