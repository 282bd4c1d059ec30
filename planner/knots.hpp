#pragma once
// Stage 3: the knots a flight passes through, from the order and the routes.
#include <cstddef>
#include <utility>
#include <vector>

#include "core/mission.hpp"
#include "geometry/routes.hpp"
#include "planner/plan.hpp"
#include "solvers/minsnap.hpp"

namespace cfplan::planner {

/// Knots through the mission points in flight order: take-off and landing along a pad's
/// normal, the interior vertices of each leg's collision-free route (with `routes`), holds
/// as rests, coincident knots merged and long legs split. `other_pieces`: pieces of the
/// flight outside these knots (its other parts, with legs), counted against the table.
std::vector<solvers::Knot> flightKnots(const Mission& mission, const std::vector<std::size_t>& order,
                                       const geometry::RouteMap* routes, std::size_t other_pieces = 0);

/// Consecutive knots at the same place become one (holds add up, a rest stays a rest).
std::vector<solvers::Knot> mergeCoincident(const std::vector<solvers::Knot>& knots);

/// Pass-through knots on the chords of legs longer than 2 s at the speed limit, the
/// longest first, while the flight (with `other_pieces` elsewhere) still fits one poly4d table.
std::vector<solvers::Knot> splitLongLegs(const std::vector<solvers::Knot>& knots, const Mission& mission,
                                         std::size_t other_pieces = 0);

/// Makes knots rests so that a flight longer than `whole_pieces` can be cut into blobs of
/// at most `region_pieces` pieces at rest, where stopping costs the least time under
/// `limits` (existing rests are free). Returns how many knots it made rests.
std::size_t addHandOverStops(std::vector<solvers::Knot>& knots, std::size_t region_pieces, std::size_t whole_pieces,
                             const Limits& limits);

/// The speed a point mass under `limits` could carry through each knot: corners rounded on
/// the largest arc their legs allow, 0 at rests, holds and the ends.
std::vector<double> throughSpeeds_mps(const std::vector<solvers::Knot>& knots, const Limits& limits);

/// Pieces per region and in the whole memory for the firmware tables the mission writes;
/// zeros when it writes none.
std::pair<std::size_t, std::size_t> tablePieceBudget(const Mission& mission);

/// The knot stage: flightKnots plus the hand-over stops.
KnotPlan planKnots(const Mission& mission, const Ordering& ordering, const MissionWorld& world);

}  // namespace cfplan::planner
