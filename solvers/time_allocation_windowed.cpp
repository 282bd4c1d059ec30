// Run-by-run stretching and the windowed fastest NLP (declared in time_allocation.hpp).
#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "solvers/time_allocation.hpp"

namespace cfplan::solvers {
namespace {

// A window's result is kept when its samples break the limits by no more than this (the
// certified stretch at the end absorbs it) or by less than before.
constexpr double kAcceptedViolation = 1e-3;

bool isRest(const MinSnapProblem& p, std::size_t k) {
  return k == 0 || k + 1 == p.knotCount() || p.knots()[k].stops();
}

template <typename T>
std::vector<T> slice(const std::vector<T>& v, std::size_t first, std::size_t end) {
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(first), v.begin() + static_cast<std::ptrdiff_t>(end));
}

double total(std::span<const double> d) { return std::accumulate(d.begin(), d.end(), 0.0); }

// Windows over the runs: a run that fits is one window; a longer one gets windows of
// `size` pieces starting every size / 2 pieces, the last one ending with the run, so that
// every inner knot of the run is inside some window.
std::vector<PieceRange> windowsOf(const std::vector<PieceRange>& runs, std::size_t size) {
  std::vector<PieceRange> out;
  size = std::max<std::size_t>(size, 2);
  for (const PieceRange& run : runs) {
    if (run.size() <= size) {
      out.push_back(run);
      continue;
    }
    for (std::size_t first = run.first;; first += size / 2) {
      const std::size_t end = std::min(first + size, run.end);
      out.push_back({end - size, end});
      if (end == run.end) break;
    }
  }
  return out;
}

// The fallback joins the flight at both ends of the run exactly.
bool sameRests(const StretchResult& fallback, const std::vector<KnotState>& states, PieceRange run) {
  if (fallback.knot_states.size() != states.size()) return false;
  return fallback.knot_states[run.first] == states[run.first] && fallback.knot_states[run.end] == states[run.end];
}

}  // namespace

std::vector<PieceRange> restDelimitedRuns(const MinSnapProblem& problem) {
  std::vector<PieceRange> runs;
  std::size_t first = 0;
  for (std::size_t k = 1; k < problem.knotCount(); ++k) {
    if (!isRest(problem, k)) continue;
    runs.push_back({first, k});
    first = k;
  }
  return runs;
}

MinSnapProblem windowProblem(const MinSnapProblem& problem, PieceRange range) {
  if (range.first >= range.end || range.end >= problem.knotCount()) throw LogicError("windowProblem: empty or out-of-range pieces");
  const std::vector<std::optional<double>> yaws = unwrappedYaws(problem.knots());
  std::vector<Knot> knots = slice(problem.knots(), range.first, range.end + 1);
  for (std::size_t k = 0; k < knots.size(); ++k) knots[k].yaw_rad = yaws[range.first + k];
  for (Knot* end : {&knots.front(), &knots.back()}) {
    end->rest = true;
    end->hold_s = 0.0;
  }
  MinSnapOptions options = problem.options();
  options.yaws_unwrapped = true;
  return MinSnapProblem(std::move(knots), options);
}

StretchResult stretchEachRunUntilFeasible(const MinSnapProblem& problem, std::span<const double> durations_s,
                                          const std::vector<KnotState>& knot_states, const FeasibilityOracle& oracle,
                                          const StretchOptions& options, const StretchResult* fallback) {
  const std::vector<double> input(durations_s.begin(), durations_s.end());
  StretchResult result;
  result.feasible = true;
  result.durations_s = input;
  result.knot_states = knot_states;
  for (const PieceRange& run : restDelimitedRuns(problem)) {
    const MinSnapProblem sub = windowProblem(problem, run);
    StretchResult s = stretchUntilFeasible(sub, slice(input, run.first, run.end),
                                           slice(knot_states, run.first, run.end + 1), oracle, options);
    if (!s.feasible && fallback && fallback->feasible && sameRests(*fallback, knot_states, run)) {
      s.feasible = true;
      s.worst_ratio = 1.0;
      s.durations_s = slice(fallback->durations_s, run.first, run.end);
      s.knot_states = slice(fallback->knot_states, run.first, run.end + 1);
    }
    result.feasible = result.feasible && s.feasible;
    result.worst_ratio = std::max(result.worst_ratio, s.worst_ratio);
    result.evaluations += s.evaluations;
    std::copy(s.durations_s.begin(), s.durations_s.end(), result.durations_s.begin() + static_cast<std::ptrdiff_t>(run.first));
    // The run's end states are rests: stretching left them as they were.
    std::copy(s.knot_states.begin() + 1, s.knot_states.end() - 1,
              result.knot_states.begin() + static_cast<std::ptrdiff_t>(run.first) + 1);
  }
  result.scale = total(result.durations_s) / total(input);
  result.trajectory = problem.buildTrajectory(result.durations_s, result.knot_states);
  return result;
}

TimeAllocationResult allocateTimeFastestWindowed(const MinSnapProblem& problem, std::span<const double> durations_s,
                                                 const std::vector<KnotState>& knot_states, const WindowedOptions& options) {
  if (durations_s.size() != problem.pieceCount() || knot_states.size() != problem.knotCount()) {
    throw LogicError("allocateTimeFastestWindowed: one duration per piece and one state per knot are needed");
  }
  std::vector<double> durations(durations_s.begin(), durations_s.end());
  std::vector<KnotState> states = knot_states;
  FastestOptions fo = options.fastest;
  fo.pin_end_states = true;
  const FeasibilityOracle sampled = sampledOracle(options.fastest.limits, options.fastest.samples_per_piece);
  TimeAllocationResult result;
  result.summary.backend = fo.backend;
  result.summary.termination = NlpTermination::kConverged;
  std::size_t kept = 0, windows = 0;
  for (const PieceRange& w : windowsOf(restDelimitedRuns(problem), options.window_pieces)) {
    ++windows;
    const MinSnapProblem sub = windowProblem(problem, w);
    const std::vector<double> before_d = slice(durations, w.first, w.end);
    const std::vector<KnotState> before_s = slice(states, w.first, w.end + 1);
    const TimeAllocationResult r = allocateTimeFastest(sub, before_d, fo, &before_s);
    if (r.summary.termination == NlpTermination::kFailed) continue;
    const double before = sampled(sub.buildTrajectory(before_d, before_s));
    const double after = 1.0 + r.summary.max_sampled_violation;
    const bool no_less_feasible = after <= std::max(before, 1.0 + kAcceptedViolation);
    if (!no_less_feasible || total(r.durations_s) >= total(before_d)) continue;
    if (r.summary.termination != NlpTermination::kConverged) result.summary.termination = r.summary.termination;
    std::copy(r.durations_s.begin(), r.durations_s.end(), durations.begin() + static_cast<std::ptrdiff_t>(w.first));
    std::copy(r.knot_states.begin() + 1, r.knot_states.end() - 1, states.begin() + static_cast<std::ptrdiff_t>(w.first) + 1);
    ++kept;
  }
  result.durations_s = std::move(durations);
  result.knot_states = std::move(states);
  result.trajectory = problem.buildTrajectory(result.durations_s, result.knot_states);
  result.summary.evaluations = static_cast<int>(windows);
  result.summary.message = std::to_string(kept) + " of " + std::to_string(windows) + " windows of at most " +
                           std::to_string(options.window_pieces) + " pieces kept";
  result.summary.total_duration_s = result.trajectory.duration_s();
  result.summary.max_sampled_violation = std::max(0.0, sampled(result.trajectory) - 1.0);
  return result;
}

}  // namespace cfplan::solvers
