#pragma once
// The min-max multiple travelling-salesman problem with priorities that splits a fleet
// mission's waypoints among its drones, and the memetic algorithm that solves it.
//
// Each drone flies from its own start through its own waypoints to its own end (back to its
// start, open at its last waypoint, or a fixed finish). Priority rule, per drone: every drone
// visits its own priority-1 waypoints before its own priority-2 waypoints, and so on; there is
// no order between the classes of different drones. Pinned waypoints stay with their drone.
//
// Objective, lexicographic: the largest route cost, then the sum of the route costs. A route's
// cost is the sum of its legs' costs plus the holds at its waypoints. A leg costs its length
// (kLongestRoute, mTSPLib's min-max objective) or its flight time (kMakespan): the leg flown
// from rest to rest along a trapezoidal speed profile at v_max / a_max,
// t(d) = d / v + v / a for d >= v^2 / a, else 2 sqrt(d / a). t is concave with t(0) = 0, so
// times keep the triangle inequality of the distances.
//
// Algorithm (memetic, in the spirit of the hybrid GAs for min-max mTSP: giant tour, split,
// local search, inter-route moves):
//   * first solution: the single-drone priority TSP (solveTsp) as a giant tour, cut by an
//     optimal min-max split (dynamic programme over the drones in order) and repaired with
//     the pinned waypoints;
//   * population: ruin-and-recreate copies of it and random greedy insertions, rebuilt
//     around the best one when the search stagnates (restarts);
//   * offspring: per drone the route of one parent or the other, duplicates dropped, missing
//     waypoints re-inserted by the min-max cheapest insertion; then a ruin-and-recreate
//     mutation (a random or spatial cluster of waypoints);
//   * local search on every offspring: 2-opt and Or-opt inside a route and inside a priority
//     class, relocate, swap and 2-opt* (tail exchange) between routes, all moves only
//     accepted when they lower (longest, total).
// Single-threaded and deterministic for a seed; the time limit is a safety net only.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "solvers/distance_matrix.hpp"
#include "solvers/tsp.hpp"

namespace cfplan::solvers {

enum class MtspObjective {
  kMakespan,      ///< flight time: trapezoid per leg at v_max / a_max, plus holds
  kLongestRoute,  ///< route length in metres (holds ignored)
};

/// One drone: matrix nodes of its start and (kFixedFinish) finish.
struct MtspDrone {
  std::size_t start = 0;
  RouteEnd end = RouteEnd::kReturnToStart;
  std::size_t finish = 0;  ///< used only with kFixedFinish
};

/// One instance. Nodes are indices into `distances`. Drones may share start and finish nodes
/// (a depot); waypoints must be distinct nodes and no drone's start or finish.
struct MtspProblem {
  DistanceMatrix distances;
  std::vector<MtspDrone> drones;
  std::vector<std::size_t> waypoints;   ///< nodes to visit
  std::vector<int> priorities;          ///< per waypoint; empty = all 1
  std::vector<double> holds_s;          ///< per waypoint; empty = none (kMakespan only)
  std::vector<int> pinned;              ///< per waypoint: drone index, or -1; empty = none pinned
  MtspObjective objective = MtspObjective::kLongestRoute;
  double v_max_mps = 1.0;               ///< kMakespan
  double a_max_mps2 = 2.0;              ///< kMakespan

  /// Empty when usable, otherwise a message naming the first problem found.
  std::string validate() const;
  /// The cost of a leg of length d (metres or seconds, as the objective says).
  double legCost(double distance_m) const;
};

/// Seconds to fly `distance_m` from rest to rest at the limits (trapezoid or triangle).
double restToRestTime_s(double distance_m, double v_max_mps, double a_max_mps2);

struct MtspOptions {
  std::uint64_t seed = 1;
  double time_limit_s = 10.0;           ///< safety net; <= 0 = none (a cut run may differ)
  int population = 0;                   ///< 0 = 12
  int max_generations = 0;              ///< 0 = automatic: 2.5e6 / waypoints, from 2500 to 50000
  /// Stop after this many offspring without a new best; 0 = chosen from the size
  /// (max(1000, 40 N), at most 5000). The population is rebuilt around the best after every
  /// fifth of it without improvement.
  int stagnation_generations = 0;
  /// Subgradient iterations of the Held-Karp bound used for the "one route / K" bound.
  int lower_bound_iterations = 60;

  std::string validate() const;
};

enum class MtspTermination { kTrivial, kStagnation, kGenerationLimit, kTimeLimit };
const char* terminationName(MtspTermination t);

/// One drone's route in the result.
struct MtspRoute {
  std::vector<std::size_t> order;       ///< waypoint nodes in flight order
  double length_m = 0.0;                ///< start -> order -> end, from the matrix
  double cost = 0.0;                    ///< the objective's cost (metres or seconds)
  double flight_time_s = 0.0;           ///< estimate: trapezoid legs plus holds
};

struct MtspSummary {
  std::vector<MtspRoute> routes;        ///< one per drone, in the problem's order
  double longest_route_m = 0.0;
  double makespan_s = 0.0;              ///< largest flight_time_s
  double total_length_m = 0.0;
  double objective = 0.0;               ///< largest route cost
  /// A valid lower bound on `objective` and what it is.
  double lower_bound = 0.0;
  std::string lower_bound_name;
  int generations = 0;
  MtspTermination termination = MtspTermination::kTrivial;
  double seconds = 0.0;
};

/// Route costs recomputed from the matrix for given per-drone orders.
MtspSummary summarizeRoutes(const MtspProblem& problem, const std::vector<std::vector<std::size_t>>& orders);

/// True when every waypoint is visited once, pins are kept and each route's priorities do not
/// decrease.
bool isFeasibleAllocation(const MtspProblem& problem, const std::vector<std::vector<std::size_t>>& orders);

/// Solves the instance. Throws cfplan::InputError when the problem or options are invalid.
MtspSummary solveMtsp(const MtspProblem& problem, const MtspOptions& options = {});

}  // namespace cfplan::solvers
