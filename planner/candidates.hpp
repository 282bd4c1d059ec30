#pragma once
// Stage 4: trajectory candidates through fixed knots, each certified by stretching.
#include <vector>

#include "core/mission.hpp"
#include "planner/plan.hpp"
#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"

namespace cfplan::planner {

/// The certified checker as the stretch search's oracle: the worst peak-to-limit ratio
/// (above 1 for anything not proven), aiming inside the limits by solver.trajectory's
/// limit_margin. Verdicts only; peaks are refined once, in the verification.
solvers::FeasibilityOracle certifiedOracle(const Mission& mission);

/// The options of the fastest NLP for a mission: its limits, the workspace shrunk by the
/// vehicle's radius and clearance, the backend and the iteration budget.
solvers::FastestOptions fastestOptions(const Mission& mission);

/// The windowed NLP's options for a flight of `knots` knots: fastestOptions in windows of
/// 40 pieces (each converges within its budget in well under a second); above
/// nlp_max_knots, with pieces of at least half a second when the mission writes compressed
/// tables (whose millimetre rounding breaks shorter pieces).
solvers::WindowedOptions windowedOptions(const Mission& mission, std::size_t knots);

/// Every candidate the mission's objective allows, each stretched until `oracle` accepts
/// it, shortest flight first; empty when none certifies. Fallbacks (an optimiser that was
/// skipped or stopped early) are added to `warnings`.
std::vector<Candidate> trajectoryCandidates(const Mission& mission, const solvers::MinSnapProblem& snap,
                                            const solvers::FeasibilityOracle& oracle, const ProgressFn& progress,
                                            std::vector<std::string>& warnings);

/// Candidate names the repair stage treats specially.
inline constexpr const char* kRefinedMinSnap = "min-snap with segment-wise time refinement";
inline constexpr const char* kStopAtEveryKnot = "stop at every knot";
/// Appended to a candidate's name when its long runs were stretched part by part.
inline constexpr const char* kStretchedInParts = ", stretched in parts";

}  // namespace cfplan::planner
