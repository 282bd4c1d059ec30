#pragma once
// The priority travelling-salesman problem that orders a mission's waypoints, and the memetic
// genetic algorithm that solves it.
//
// The route starts at a fixed node, visits every waypoint once, all of priority class 1 before
// any of class 2 and so on, then ends as FinishMode says. The GA is an edge assembly crossover
// (EAX, single strategy with AB-cycles; Nagata & Kobayashi, INFORMS J. Computing 25(2), 2013)
// with entropy-preserving selection, on a population seeded by 2-opt + Or-opt local search.
// Priority classes are kept by construction: costs are Chisman's transformation restricted to
// the class order (see tsp_model.hpp), under which every improving step keeps classes contiguous
// and in order.
//
// Single-threaded and deterministic for a seed. Memory and set-up time grow as N^2 (the matrix,
// the penalised costs and the population's edge counts), which is fine up to a few thousand
// points. Measured quality: bench/bench_tsp.cpp.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solvers/distance_matrix.hpp"

namespace cfplan::solvers {

/// How the route ends after the last waypoint.
enum class RouteEnd {
  kReturnToStart,  ///< back to the start node (a closed tour)
  kOpen,           ///< at the last waypoint visited (no final leg)
  kFixedFinish,    ///< at a fixed finish node
};

const char* routeEndName(RouteEnd end);

/// One instance. Nodes are indices into `distances`; start, finish and the waypoints must be
/// distinct nodes, and every node of the matrix that is none of them is ignored.
struct TspProblem {
  DistanceMatrix distances;
  std::size_t start = 0;
  RouteEnd end = RouteEnd::kReturnToStart;
  std::size_t finish = 0;                ///< used only with kFixedFinish
  std::vector<std::size_t> waypoints;    ///< the nodes to visit
  std::vector<int> priorities;           ///< one per waypoint (class 1 first); empty = all 1

  /// The plain symmetric TSP (one class, closed tour through every node, node 0 as start).
  static TspProblem closedTour(DistanceMatrix distances);
  /// Start = node 0, waypoints = nodes 1..N-1 (or 1..N-2 with the last node as fixed finish).
  static TspProblem fromMatrix(DistanceMatrix distances, RouteEnd end, std::vector<int> priorities);

  /// Empty when usable, otherwise a message naming the first problem found.
  std::string validate() const;
};

/// Progress report, once per generation.
struct TspProgress {
  int generation = 0;
  double best_length_m = 0.0;
  double average_length_m = 0.0;
  std::optional<double> lower_bound_m;   ///< when TspOptions::lower_bound_iterations > 0
};

/// GA settings. Zero in a size field means "chosen from the problem size" as documented.
struct TspOptions {
  std::uint64_t seed = 1;                ///< same seed and options => same tour (see time_limit_s)
  /// Wall-clock budget in seconds; <= 0 means none. Hitting it is the only time-dependent
  /// decision: a run cut by the clock may differ from run to run. The generation and
  /// stagnation budgets are deterministic.
  double time_limit_s = 2.0;
  /// Tours in the population; 0 = 100 (GA-EAX's default). Fewer are used when the instance has
  /// fewer distinct 2-opt/Or-opt local optima than that.
  int population = 0;
  int children = 30;                     ///< offspring tried per crossover (Nch)
  int max_generations = 0;               ///< 0 = no limit
  /// Stop when the best length has not improved for this many generations; 0 = 1500 / children
  /// (Nagata's stage-I rule), at least 20.
  int stagnation_generations = 0;
  int neighbours = 10;                   ///< k nearest candidates inside a class
  int cross_class_neighbours = 5;        ///< candidates in each adjacent class (the open ends)
  /// Entropy-preserving selection (Nagata & Kobayashi 2013); false = greedy replacement.
  bool entropy_selection = true;
  /// Run 2-opt / Or-opt on every accepted child, starting from the nodes the crossover touched.
  /// Off by default: on TSPLIB it converges sooner but no closer (bench_tsp), as EAX children
  /// are already near 2-opt optimal.
  bool local_search_offspring = false;
  /// Subgradient iterations of the Held-Karp 1-tree lower bound; 0 = no bound.
  int lower_bound_iterations = 0;
  std::function<void(const TspProgress&)> progress;  ///< called once per generation if set

  /// Empty when usable, otherwise a message naming the first bad field.
  std::string validate() const;
};

enum class TspTermination {
  kTrivial,          ///< at most two waypoints: enumerated exactly
  kConverged,        ///< the whole population has one length
  kStagnation,       ///< no improvement for stagnation_generations
  kGenerationLimit,  ///< max_generations reached
  kTimeLimit,        ///< time_limit_s reached
};

const char* terminationName(TspTermination t);

/// Length of the legs that end at one class's waypoints (entry leg included).
struct TspClassSummary {
  int priority = 1;
  std::vector<std::size_t> order;        ///< nodes of this class in flight order
  double length_m = 0.0;
};

struct TspSummary {
  std::vector<std::size_t> order;        ///< waypoint nodes in flight order (no start/finish)
  double length_m = 0.0;                 ///< start -> order -> finish, recomputed from the matrix
  std::vector<TspClassSummary> classes;  ///< ascending priority
  double final_leg_m = 0.0;              ///< last waypoint -> finish (0 for kOpen)
  int generations = 0;
  TspTermination termination = TspTermination::kTrivial;
  std::optional<double> lower_bound_m;   ///< valid lower bound on length_m, when computed
  double seconds = 0.0;                  ///< wall time of the solve
  std::string message = "solveTsp was not called.";

  /// One line: length, generations, termination.
  std::string brief() const;
};

/// Length of start -> order -> end of the route, straight from the matrix.
double routeLength(const TspProblem& problem, const std::vector<std::size_t>& order);

/// True when `order` is a permutation of the waypoints with non-decreasing priority.
bool isFeasibleOrder(const TspProblem& problem, const std::vector<std::size_t>& order);

/// Fills the summary's lengths for a given order (used for `as_given` too).
TspSummary summarizeOrder(const TspProblem& problem, std::vector<std::size_t> order);

/// Solves the priority TSP. Throws cfplan::InputError when the problem or options are invalid.
TspSummary solveTsp(const TspProblem& problem, const TspOptions& options = {});

}  // namespace cfplan::solvers
