#pragma once
// Implementation detail of solveTsp: the priority TSP as a plain symmetric TSP on "internal"
// nodes, so that one tour representation, one local search and one crossover serve every
// finish mode.
//
// Internal node 0 is the start, then the waypoints grouped by class, then (kFixedFinish) the
// finish node or (kOpen) a dummy node at distance 0 from the start and from every last-class
// waypoint. Clusters {start}, C1, ..., CK[, {finish or dummy}] sit on a cycle. Edge costs are
// d inside a cluster, d + P between clusters that are neighbours on that cycle and BIG
// otherwise (Chisman 1975, restricted to an order). With P larger than any tour's length and
// BIG = (m + 1) P, every tour that keeps the classes contiguous and in order is cheaper than
// every tour that does not, so a search that only accepts improvements never leaves the
// feasible set once it starts inside it.
#include <cstdint>
#include <random>
#include <vector>

#include "solvers/tsp.hpp"

namespace cfplan::solvers::detail {

struct TspModel {
  int n = 0;                          ///< internal nodes
  int clusters = 0;                   ///< m
  std::vector<double> cost;           ///< n * n penalised costs
  std::vector<int> cluster;           ///< per internal node, 0 = the start
  std::vector<std::size_t> node;      ///< internal -> matrix node; kNoNode for the dummy
  std::vector<int> priority;          ///< per cluster (0 for start/finish/dummy)
  std::vector<std::vector<int>> neighbours;  ///< candidate lists, ascending cost
  double penalty = 0.0;               ///< P
  double eps = 0.0;                   ///< smallest gain that counts as an improvement

  static constexpr std::size_t kNoNode = static_cast<std::size_t>(-1);

  double c(int i, int j) const { return cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) +
                                              static_cast<std::size_t>(j)]; }
  /// The penalised cost of a feasible tour minus its true length: m * P.
  double penaltyOffset() const { return clusters > 2 ? clusters * penalty : 0.0; }
  /// Waypoint matrix nodes in flight order for a feasible internal tour (a cyclic order).
  std::vector<std::size_t> flightOrder(const std::vector<int>& tour) const;
  /// True when the cyclic internal tour keeps the clusters contiguous and on the cycle order.
  bool feasible(const std::vector<int>& tour) const;
};

TspModel buildModel(const TspProblem& problem, const TspOptions& options);

/// Deterministic across standard libraries (std::uniform_int_distribution is not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, n), n > 0.
  std::uint64_t below(std::uint64_t n);
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace cfplan::solvers::detail
