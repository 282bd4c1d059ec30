#pragma once
// cfplan's error channels and the process exit codes they map to (interface.md section 2).
#include <stdexcept>
#include <string>

namespace cfplan {

/// Exit codes of the `cfplan` command; part of the user-facing contract.
enum class ExitCode : int {
  kSuccess = 0,         ///< success (and, for check/solve, feasible)
  kInfeasible = 1,      ///< a trajectory violates a limit or could not be certified
  kInvalidInput = 2,    ///< invalid input or usage
  kPlanningFailed = 3,  ///< no feasible, collision-free trajectory within the budget
  kOutputFailed = 4,    ///< an output could not be written
};

/// Base of every error cfplan reports to a user; carries the exit code it maps to.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad input: a file, a field or a flag that cannot be used as given.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kInvalidInput, message) {}
};

/// The planner could not produce a feasible trajectory within its budget.
class PlanningError : public Error {
 public:
  explicit PlanningError(const std::string& message) : Error(ExitCode::kPlanningFailed, message) {}
};

/// An output file could not be written.
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error(ExitCode::kOutputFailed, message) {}
};

/// A broken internal invariant (a bug in cfplan, not in the user's input).
class LogicError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace cfplan
