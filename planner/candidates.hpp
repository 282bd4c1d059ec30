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

/// Pieces per NLP when the flight is longer than solver.trajectory.nlp_max_knots, and when
/// a chosen flight is polished run by run: small enough that each window converges within
/// its budget in well under a second.
inline constexpr std::size_t kWindowPieces = 40;

/// The shortest piece the windowed NLP may make: `floor_s`, or half a second when the
/// mission writes compressed tables (whose millimetre rounding breaks shorter pieces).
double windowedPieceFloor_s(const Mission& mission, double floor_s);

/// Every candidate the mission's objective allows, each stretched until `oracle` accepts
/// it, shortest flight first; empty when none certifies. Fallbacks (an optimiser that was
/// skipped or stopped early) are added to `warnings`.
std::vector<Candidate> trajectoryCandidates(const Mission& mission, const solvers::MinSnapProblem& snap,
                                            const solvers::FeasibilityOracle& oracle, const ProgressFn& progress,
                                            std::vector<std::string>& warnings);

/// Candidate names the repair stage treats specially.
inline constexpr const char* kRefinedMinSnap = "min-snap with segment-wise time refinement";
inline constexpr const char* kStopAtEveryKnot = "stop at every knot";

}  // namespace cfplan::planner
