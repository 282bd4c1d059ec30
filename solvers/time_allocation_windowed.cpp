// Run-by-run stretching and the windowed fastest NLP (declared in time_allocation.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "core/error.hpp"
#include "core/parallel.hpp"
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

// With StretchOptions::in_parts, a run longer than this many pieces is also stretched in
// parts of at most this many, each with a scale of its own: without rests (a CSV flight, no
// holds) one run is the whole flight, and one hard corner slowed all of it (a
// 1000-waypoint warehouse by 1.4).
constexpr std::size_t kStretchPartPieces = 4;

// The scale search of one part: lo the largest scale seen infeasible, hi the smallest seen
// feasible (0 = none yet), `scale` the one tried next.
struct PartSearch {
  double lo = 0.0, hi = 0.0, scale = 1.0, ratio = 0.0;
  bool settled = false;
  // The scales its trajectory was last checked at: its own and its end knots'.
  std::array<double, 3> checked_at{0.0, 0.0, 0.0};
};

// The run `sub` played with a scale per part, each the smallest its part certifies at (the
// same search as stretchUntilFeasible's, every part's in step): a part's pieces and inner
// knots take its scale, a knot between two parts the larger of theirs. The slower part is
// then a plain time stretch; the faster one's path changes near that knot, so each part is
// certified as it is built, and a part its neighbour's change breaks searches again.
// Not feasible when a part needs more than options.max_scale or the rounds run out.
StretchResult stretchRunInParts(const MinSnapProblem& sub, const std::vector<double>& durations_s,
                                const std::vector<KnotState>& knot_states, const FeasibilityOracle& oracle,
                                const StretchOptions& options) {
  std::vector<PieceRange> parts;
  const std::size_t pieces = durations_s.size();
  const std::size_t count = (pieces + kStretchPartPieces - 1) / kStretchPartPieces;
  for (std::size_t p = 0; p < count; ++p) parts.push_back({p * pieces / count, (p + 1) * pieces / count});
  std::vector<PartSearch> search(parts.size());
  std::vector<double> knot_scale(knot_states.size(), 1.0), durations(pieces);
  std::vector<KnotState> states(knot_states.size());
  std::vector<std::size_t> segment_of_piece;
  StretchResult out;
  // The searches, then (if they have not all settled) rounds that only grow the parts still
  // infeasible: parts are coupled through their shared knots, and searches in step can
  // keep unsettling each other.
  const int search_rounds = std::max(options.max_evaluations, 1);
  for (int round = 0; round < 2 * search_rounds; ++round) {
    const bool growing_only = round >= search_rounds;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      for (std::size_t i = parts[p].first; i < parts[p].end; ++i) durations[i] = durations_s[i] * search[p].scale;
      for (std::size_t k = parts[p].first; k <= parts[p].end; ++k) {
        const bool shared_before = k == parts[p].first && p > 0;
        knot_scale[k] = shared_before ? std::max(knot_scale[k], search[p].scale) : search[p].scale;
      }
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
      for (int d = 0; d < 4; ++d) states[k].col(d) = knot_states[k].col(d) / std::pow(knot_scale[k], d);
    }
    const Trajectory t = sub.buildTrajectory(durations, states, &segment_of_piece);
    bool all_feasible = true, all_settled = true;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      PartSearch& ps = search[p];
      const std::array<double, 3> at{ps.scale, knot_scale[parts[p].first], knot_scale[parts[p].end]};
      if (at != ps.checked_at) {  // else the same pieces as last round: the same ratio
        const std::size_t first = segment_of_piece[parts[p].first], last = segment_of_piece[parts[p].end - 1];
        ps.ratio = oracle(Trajectory(std::vector<Segment>(t.segments().begin() + static_cast<std::ptrdiff_t>(first),
                                                          t.segments().begin() + static_cast<std::ptrdiff_t>(last) + 1)));
        if (std::isnan(ps.ratio)) ps.ratio = std::numeric_limits<double>::infinity();  // grows, never settles
        ps.checked_at = at;
        ++out.evaluations;
      }
      const bool feasible = ps.ratio <= 1.0;
      all_feasible = all_feasible && feasible;
      if (growing_only) {
        if (!feasible) ps.scale *= std::clamp(ps.ratio, 1.001, 4.0);
        if (ps.scale > options.max_scale) return out;
        continue;
      }
      if (ps.settled && feasible) continue;
      ps.settled = false;
      if (feasible) {
        ps.hi = ps.scale;
      } else {
        ps.lo = ps.scale;
        if (ps.hi <= ps.scale) ps.hi = 0.0;  // what was feasible is no longer
      }
      if (ps.hi == 0.0) {
        ps.scale = ps.lo * std::clamp(ps.ratio, 1.001, 4.0);
        if (ps.scale > options.max_scale) return out;
      } else if (ps.lo == 0.0 && options.allow_shrink && ps.scale > 1.0 / options.max_scale) {
        ps.scale = ps.hi * std::clamp(ps.ratio, 0.25, 0.9);
      } else if (ps.lo > 0.0 && ps.hi / ps.lo - 1.0 > options.scale_tolerance) {
        ps.scale = std::sqrt(ps.lo * ps.hi);
      } else {
        ps.scale = ps.hi;
        ps.settled = true;
      }
      all_settled = all_settled && ps.settled;
    }
    if (all_feasible && (all_settled || growing_only)) {
      out.feasible = true;
      out.durations_s = durations;
      out.knot_states = states;
      out.trajectory = t;
      for (const PartSearch& ps : search) out.worst_ratio = std::max(out.worst_ratio, ps.ratio);
      out.scale = total(durations) / total(durations_s);
      return out;
    }
  }
  return out;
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
    const std::vector<double> run_durations = slice(input, run.first, run.end);
    const std::vector<KnotState> run_states = slice(knot_states, run.first, run.end + 1);
    // In parts, and as a whole: the whole may shrink further where no part can alone.
    StretchResult s = stretchUntilFeasible(sub, run_durations, run_states, oracle, options);
    if (options.in_parts && run.size() > kStretchPartPieces) {
      StretchResult parts = stretchRunInParts(sub, run_durations, run_states, oracle, options);
      if (parts.feasible && (!s.feasible || total(parts.durations_s) < total(s.durations_s))) s = std::move(parts);
    }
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
  // Runs between rests are independent (their end knots are rests, which no window
  // moves): each run's windows are solved in order, one run per thread at a time, each
  // writing only its own pieces and inner knots. The flight is the same on any number of
  // threads.
  const std::vector<PieceRange> runs = restDelimitedRuns(problem);
  struct RunOutcome {
    std::size_t windows = 0, kept = 0;
    std::optional<NlpTermination> unconverged;  // of its last kept window that did not converge
  };
  std::vector<RunOutcome> outcomes(runs.size());
  auto solveRun = [&](std::size_t run) {
    RunOutcome& out = outcomes[run];
    for (const PieceRange& w : windowsOf({runs[run]}, options.window_pieces)) {
      ++out.windows;
      const MinSnapProblem sub = windowProblem(problem, w);
      const std::vector<double> before_d = slice(durations, w.first, w.end);
      const std::vector<KnotState> before_s = slice(states, w.first, w.end + 1);
      const TimeAllocationResult r = allocateTimeFastest(sub, before_d, fo, &before_s);
      if (r.summary.termination == NlpTermination::kFailed) continue;
      const double before = sampled(sub.buildTrajectory(before_d, before_s));
      const double after = 1.0 + r.summary.max_sampled_violation;
      const bool no_less_feasible = after <= std::max(before, 1.0 + kAcceptedViolation);
      if (!no_less_feasible || total(r.durations_s) >= total(before_d)) continue;
      if (r.summary.termination != NlpTermination::kConverged) out.unconverged = r.summary.termination;
      std::copy(r.durations_s.begin(), r.durations_s.end(), durations.begin() + static_cast<std::ptrdiff_t>(w.first));
      std::copy(r.knot_states.begin() + 1, r.knot_states.end() - 1, states.begin() + static_cast<std::ptrdiff_t>(w.first) + 1);
      ++out.kept;
    }
  };
  // Ipopt's linear solver (MUMPS) is not known to be thread-safe: its runs go one at a time.
  const unsigned threads = fo.backend == NlpBackend::kIpopt ? 1 : options.threads;
  forEachIndex(runs.size(), threads, solveRun);
  std::size_t kept = 0, windows = 0;
  for (const RunOutcome& o : outcomes) {
    kept += o.kept;
    windows += o.windows;
    if (o.unconverged) result.summary.termination = *o.unconverged;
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
