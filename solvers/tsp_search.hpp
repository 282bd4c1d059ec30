#pragma once
// Implementation detail of solveTsp: the tour type, the 2-opt + Or-opt local search and the
// edge assembly crossover, all on a TspModel.
#include <cstdint>
#include <utility>
#include <vector>

#include "solvers/tsp_model.hpp"

namespace cfplan::solvers::detail {

/// A cyclic tour as an array with the inverse permutation.
struct Tour {
  std::vector<int> order;
  std::vector<int> pos;
  double cost = 0.0;         ///< penalised cost under the model
  std::uint64_t hash = 0;    ///< order-independent hash of the edge set

  int n() const { return static_cast<int>(order.size()); }
  int succ(int v) const { return order[static_cast<std::size_t>((pos[static_cast<std::size_t>(v)] + 1) % n())]; }
  int pred(int v) const { return order[static_cast<std::size_t>((pos[static_cast<std::size_t>(v)] + n() - 1) % n())]; }
  /// Recomputes pos, cost and hash from order.
  void refresh(const TspModel& m);
};

/// Hash of one undirected edge; a tour's hash is the sum over its edges.
std::uint64_t edgeHash(int a, int b);

/// 2-opt and Or-opt (segments of 1 to 3 nodes, both orientations) over the candidate lists,
/// with a queue of "dirty" nodes (don't-look bits). Only strictly improving moves are made.
class LocalSearch {
 public:
  explicit LocalSearch(const TspModel& model);
  /// Improves `tour` until no move from the candidate lists helps. `start` lists the nodes to
  /// look at first (all nodes when empty); cost and hash are kept up to date.
  void run(Tour& tour, const std::vector<int>& start, Rng& rng);

 private:
  bool improve2opt(int t1);
  bool improveOrOpt(int t1);
  void reversePath(int a, int b);
  void move2opt(int a, int b, int c, int d);
  void push(int v);
  int succ(int v) const { return t_->succ(v); }
  int pred(int v) const { return t_->pred(v); }

  const TspModel& m_;
  Tour* t_ = nullptr;
  std::vector<int> queue_;
  std::size_t head_ = 0;
  std::vector<char> queued_;
};

/// An offspring as a difference to parent A: edges of A removed and edges added.
struct ChildEdges {
  std::vector<std::pair<int, int>> removed;
  std::vector<std::pair<int, int>> added;
  double delta = 0.0;      ///< cost(child) - cost(A)
};

/// EAX, single strategy: AB-cycles of parents A and B, one AB-cycle per child, subtours merged
/// by the cheapest 2-exchange found from the smallest subtour's candidate lists.
class Eax {
 public:
  explicit Eax(const TspModel& model);
  /// Builds the AB-cycles of A and B by random alternating walks; returns how many.
  int prepare(const Tour& a, const Tour& b, Rng& rng);
  /// The child of A that takes AB-cycle `cycle` and merges its subtours.
  void makeChild(int cycle, ChildEdges& child);
  /// The child of A that takes several AB-cycles at once (an E-set of more than one).
  void makeChild(const std::vector<int>& cycles, ChildEdges& child);
  /// Turns A into the child.
  void apply(Tour& a, const ChildEdges& child) const;

 private:
  // The working child: A minus removed plus added, seen as segments of A's array.
  void rebuild();
  void neighboursOf(int v, int out[2]) const;
  void removeEdge(int a, int b);
  void addEdge(int a, int b);
  void touch(int v);
  bool isAEdge(int a, int b) const { return a_->succ(a) == b || a_->pred(a) == b; }

  const TspModel& m_;
  const Tour* a_ = nullptr;
  // AB-cycles, flattened: cycle i is cycle_nodes_[cycle_start_[i] .. cycle_start_[i + 1]).
  std::vector<int> cycle_nodes_;
  std::vector<int> cycle_start_;
  // Walk state.
  std::vector<int> rem_a_, rem_b_;          // 2 per node
  std::vector<int> cnt_a_, cnt_b_;
  std::vector<int> path_pos_;               // 2 per node (parity), -1 = not on path
  // Child state: adjacency of the nodes touched so far (the rest keep A's links).
  double delta_ = 0.0;
  std::vector<int> touched_;
  std::vector<int> touch_stamp_;
  int stamp_ = 0;
  std::vector<int> link_;                   // 2 per node, valid when touched
  std::vector<int> cuts_;                   // positions p of removed A edges (p, p + 1), sorted
  std::vector<int> seg_subtour_;
  std::vector<int> subtour_size_;
  std::vector<int> end_segment_;            // per node: segment it ends, valid when end_stamp_ matches
  std::vector<int> end_stamp_;
  int end_gen_ = 0;
  std::vector<int> in_u_stamp_;             // per node: in the subtour being merged
  int in_u_gen_ = 0;
};

}  // namespace cfplan::solvers::detail
