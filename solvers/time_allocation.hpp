#pragma once
// Segment durations for min-snap trajectories: a heuristic start, a weighted snap + time
// optimum (L-BFGS), the fastest trajectory within dynamic limits (Ipopt), and uniform
// stretching until a feasibility oracle (the certified checker) accepts the result.
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/limits.hpp"
#include "core/trajectory.hpp"
#include "core/vehicle.hpp"
#include "solvers/minsnap.hpp"
#include "solvers/nlp.hpp"

namespace cfplan::solvers {

/// Per-piece durations from a rest-to-rest trapezoidal velocity profile over the straight
/// distance (triangular when the piece is too short to reach `speed_mps`), at least
/// `min_duration_s`. Yaw-only pieces get the time to turn at `yaw_rate_radps`.
std::vector<double> heuristicDurations(const std::vector<Knot>& knots, double speed_mps, double acceleration_mps2,
                                       double min_duration_s = 0.1, double yaw_rate_radps = 1.0);

/// What every time allocation returns: the trajectory and the data that defines it.
struct TimeAllocationSummary {
  NlpTermination termination = NlpTermination::kFailed;
  std::string message;
  /// The fastest modes' NLP backend; none for the weighted mode, which runs cfplan's own
  /// L-BFGS (solvers/lbfgs.hpp).
  std::optional<NlpBackend> backend;
  int evaluations = 0;               ///< objective evaluations (NLopt, L-BFGS) or iterations (Ipopt)
  double initial_objective = 0.0;
  double final_objective = 0.0;
  double snap_cost = 0.0;            ///< J_snap of the result (MinSnapOptions weights)
  double total_duration_s = 0.0;     ///< holds included
  double max_sampled_violation = 0.0;  ///< fastest mode: worst constraint excess at the samples

  /// One line: termination, objective change, duration.
  std::string brief() const;
};

struct TimeAllocationResult {
  std::vector<double> durations_s;   ///< moving pieces
  std::vector<KnotState> knot_states;
  Trajectory trajectory;             ///< hover pieces included
  TimeAllocationSummary summary;
};

struct WeightedTimeOptions {
  /// J = J_snap + time_weight * T_total, in J_snap's units per second (500 as in
  /// mav_trajectory_generation and GCOPTER's benchmarks).
  double time_weight = 500.0;
  int max_evaluations = 1000;
  /// Relative change of J (and of log-durations) at which L-BFGS stops.
  double relative_tolerance = 1e-7;
  double time_limit_s = 10.0;
};

/// Minimises J_snap(T) + time_weight * ΣT over the durations by L-BFGS, in the
/// variables τ = ln T so that durations stay positive without bounds; the gradient is
/// dJ/dτ_i = T_i (dJ_snap/dT_i + time_weight), O(M) per evaluation (envelope theorem).
TimeAllocationResult allocateTimeWeighted(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                          const WeightedTimeOptions& options = {});

/// Limits as the fastest mode enforces them on samples. Infinite = not enforced.
struct DynamicLimits {
  double speed_mps = std::numeric_limits<double>::infinity();
  double acceleration_mps2 = std::numeric_limits<double>::infinity();
  /// Collective thrust per mass, |a + g e3|, m/s^2.
  double thrust_min_mps2 = 0.0;
  double thrust_max_mps2 = std::numeric_limits<double>::infinity();
  double tilt_rad = std::numeric_limits<double>::infinity();  ///< angle of a + g e3 from e3
  /// Roll/pitch rate through the bound ω_xy <= |j| / |a + g e3| (conservative: the exact
  /// rate uses only the part of j normal to the thrust axis).
  double roll_pitch_rate_radps = std::numeric_limits<double>::infinity();
  /// The exact body yaw rate in `heading`'s attitude (the certified check's quantity).
  double yaw_rate_radps = std::numeric_limits<double>::infinity();
  HeadingConvention heading = HeadingConvention::kFirmware;
  /// The box the position must stay in (the mission's workspace); infinite = none. The
  /// fastest NLP keeps its samples a little inside it; stretching cannot change the path, so
  /// sampledOracle does not look at it.
  Eigen::Vector3d workspace_min_W = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d workspace_max_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());

  /// Speed, acceleration, tilt and roll/pitch rate from the mission's limits; thrust from
  /// the vehicle's per-motor range (4 motors, the fraction of the maximum allowed).
  static DynamicLimits from(const Limits& limits, const Vehicle& vehicle);
};

struct FastestOptions {
  DynamicLimits limits;
  /// Each limit is enforced at this fraction of its value on the samples, leaving room for
  /// peaks between samples before the certified check.
  double limit_margin = 0.97;
  int samples_per_piece = 10;
  /// The snap term's share of the objective at the start point: small, for smoothness.
  double snap_share = 1e-3;
  double min_duration_s = 0.02;
  NlpBackend backend = NlpBackend::kIpopt;
  int max_iterations = 300;         ///< Ipopt iterations, or NLopt evaluations (augmented Lagrangian)
  double tolerance = 1e-6;          ///< Ipopt's tol; NLopt's relative tolerance of the subproblems
  double time_limit_s = 10.0;
  /// Hold the first and the last knot state of the initial states entirely (the ends of a
  /// window of a longer flight, see allocateTimeFastestWindowed); the start is not stretched.
  bool pin_end_states = false;
};

/// The fastest trajectory through the knots within `limits`, plus a small snap term:
///   minimise ΣT + w J_snap(T, z)  over durations T and the free knot derivatives z of
///   x, y, z and yaw, subject to the limits at samples θ = j / K of every piece.
/// Choice (documented for the issue): the knot derivatives are variables instead of being
/// tied to the min-snap optimum. Every sampled constraint then depends only on its own
/// piece (T_i and the 2 x 12 end derivatives), so the Jacobian is exact, sparse and
/// O(M K) to evaluate, where differentiating through the banded solve would make it dense
/// (every sample depends on every duration); it also gives the optimiser more freedom than
/// the min-snap time split, which is poor for minimum time. Yaw is an axis like the others
/// (its free knot values and derivatives are variables, |dψ/dt| is limited at the samples,
/// its snap is weighted by MinSnapOptions::yaw_weight).
/// Starts from the initial durations stretched until the samples are feasible.
/// `initial_states` (optional) replace the min-snap knot derivatives of the start, e.g. a
/// certified candidate, so that a start far from feasible (min-snap bulging out of the
/// workspace between very unequal pieces) does not have to be repaired by the NLP.
TimeAllocationResult allocateTimeFastest(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                         const FastestOptions& options = {},
                                         const std::vector<KnotState>* initial_states = nullptr);

/// Knot states that stop at every knot: x, y, z velocity, acceleration and jerk zero, so
/// that every piece runs along its chord (inside a convex workspace, on a collision-free
/// route edge); yaw is min-snap for `durations_s`. A slow but always-safe start.
std::vector<KnotState> stopAtEveryKnot(const MinSnapProblem& problem, std::span<const double> durations_s);

/// The NLP allocateTimeFastest solves, from the given start, with the given snap weight
/// (for gradient checks and experiments). x = [durations, then the free x/y/z knot
/// derivatives ordered by knot, axis (x, y, z, yaw), order]; constraints are grouped by
/// piece, then sample.
NlpProblem fastestTimeNlp(const MinSnapProblem& problem, std::span<const double> durations_s,
                          const std::vector<KnotState>& knot_states, const FastestOptions& options, double snap_weight);

/// Worst ratio of a peak to its limit over a trajectory (<= 1 is feasible, an
/// undecided verdict should count as > 1). The lead's certified checker plugs in here.
using FeasibilityOracle = std::function<double(const Trajectory&)>;
/// A yes/no checker as an oracle (1 when feasible, 2 otherwise).
FeasibilityOracle oracleFromPredicate(std::function<bool(const Trajectory&)> feasible);
/// The limits of `limits` checked at `samples_per_piece` samples of every piece.
FeasibilityOracle sampledOracle(const DynamicLimits& limits, int samples_per_piece = 50);

struct StretchOptions {
  bool allow_shrink = true;          ///< also search below 1 when the start is feasible
  double scale_tolerance = 1e-3;     ///< the bracket's relative width when the search stops
  double max_scale = 1e3;
  int max_evaluations = 60;          ///< oracle calls
  /// stretchEachRunUntilFeasible only: a run of more than 4 pieces is also stretched in
  /// parts of up to 4, each at its own scale, and the shorter result kept. The path then
  /// changes near the parts' joins (a plain stretch keeps it): check clearance again.
  bool in_parts = false;
};

struct StretchResult {
  bool feasible = false;
  double scale = 1.0;                ///< moving duration over the input's (a plain stretch: every piece's factor)
  double worst_ratio = 0.0;          ///< the oracle's value at `scale`
  int evaluations = 0;
  std::vector<double> durations_s;
  std::vector<KnotState> knot_states;
  Trajectory trajectory;
};

/// Plays the moving pieces `scale` times slower (T -> sT, derivative d -> /s^d: the same
/// path, hover pieces unchanged) for the smallest scale the oracle accepts, by geometric
/// growth (or shrinking) to a bracket and bisection. For a min-snap trajectory this is the
/// min-snap trajectory of the stretched durations.
StretchResult stretchUntilFeasible(const MinSnapProblem& problem, std::span<const double> durations_s,
                                   const std::vector<KnotState>& knot_states, const FeasibilityOracle& oracle,
                                   const StretchOptions& options = {});

/// Moving pieces [first, end), between knots [first, end].
struct PieceRange {
  std::size_t first = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - first; }
};

/// The flight cut at its rests: maximal runs of pieces whose inner knots are not rests.
/// At a rest every derivative of every axis is fixed at zero, so each run can be played
/// slower or re-optimised on its own without touching its neighbours (only yaw's value
/// couples them, and it is kept).
std::vector<PieceRange> restDelimitedRuns(const MinSnapProblem& problem);

/// The knots of `range` as a problem of their own, resting at both ends: given yaws keep
/// their unwrapped values, a hold at an end belongs to the whole flight and is dropped.
/// Its first and last knot states are those of the flight (pin them).
MinSnapProblem windowProblem(const MinSnapProblem& problem, PieceRange range);

/// stretchUntilFeasible run by run (restDelimitedRuns): each run is played at the smallest
/// scale the oracle accepts for it, so that one hard corner slows its own run and not the
/// whole flight (and with options.in_parts each part of a long run its own). `scale` of
/// the result is the moving duration's ratio to the input's.
/// With `fallback` (a feasible result through the same knots with the same states at the
/// rests, e.g. the start of a windowed NLP), a run that no scale makes feasible is taken
/// from it instead.
StretchResult stretchEachRunUntilFeasible(const MinSnapProblem& problem, std::span<const double> durations_s,
                                          const std::vector<KnotState>& knot_states, const FeasibilityOracle& oracle,
                                          const StretchOptions& options = {}, const StretchResult* fallback = nullptr);

struct WindowedOptions {
  FastestOptions fastest;
  /// Pieces per NLP. Runs between rests that fit are solved whole; longer ones in windows
  /// of this many pieces overlapping by half, one after the other.
  std::size_t window_pieces = 40;
  /// Runs between rests are solved at once on this many threads (0: one per core; always
  /// one with Ipopt). The result does not depend on it.
  unsigned threads = 0;
};

/// The fastest NLP of allocateTimeFastest for a flight of any length: a sequence of small
/// NLPs over windows of pieces with pinned end states, each started from the current
/// flight (which should be feasible on the samples: a certified candidate) and kept only
/// where it is faster and no less feasible on the samples. O(pieces) work and memory;
/// where a run fits one window its result is that window's optimum. The summary counts
/// the windows (`evaluations`) and says how many were kept.
TimeAllocationResult allocateTimeFastestWindowed(const MinSnapProblem& problem, std::span<const double> durations_s,
                                                 const std::vector<KnotState>& knot_states, const WindowedOptions& options);

}  // namespace cfplan::solvers
