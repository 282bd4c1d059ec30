#include "solvers/tsp_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace cfplan::solvers::detail {

std::uint64_t Rng::below(std::uint64_t n) {
  // Rejection sampling keeps the draw unbiased and identical on every platform.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % n;
}

TspModel buildModel(const TspProblem& problem, const TspOptions& options) {
  TspModel m;
  const auto& d = problem.distances;
  const std::size_t nw = problem.waypoints.size();

  // Waypoints grouped by class, stable in the given order.
  std::vector<std::size_t> idx(nw);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  auto prio = [&](std::size_t i) { return problem.priorities.empty() ? 1 : problem.priorities[i]; };
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return prio(a) < prio(b); });

  m.node.push_back(problem.start);
  m.cluster.push_back(0);
  m.priority.push_back(0);
  int last_priority = 0;
  for (std::size_t i : idx) {
    if (prio(i) != last_priority) {
      last_priority = prio(i);
      m.priority.push_back(last_priority);
    }
    m.node.push_back(problem.waypoints[i]);
    m.cluster.push_back(static_cast<int>(m.priority.size()) - 1);
  }
  const bool extra = problem.end != RouteEnd::kReturnToStart;
  if (extra) {
    m.node.push_back(problem.end == RouteEnd::kFixedFinish ? problem.finish : TspModel::kNoNode);
    m.priority.push_back(0);
    m.cluster.push_back(static_cast<int>(m.priority.size()) - 1);
  }
  m.n = static_cast<int>(m.node.size());
  m.clusters = static_cast<int>(m.priority.size());
  const int n = m.n;
  const int mc = m.clusters;
  const int last = n - 1;

  // True distance between internal nodes; the closing edge finish/dummy -> start is free.
  auto dist = [&](int i, int j) -> double {
    if (i == j) return 0.0;
    if (extra && (i == last || j == last)) {
      const int other = i == last ? j : i;
      if (other == 0 || problem.end == RouteEnd::kOpen) return 0.0;
    }
    return d(m.node[static_cast<std::size_t>(i)], m.node[static_cast<std::size_t>(j)]);
  };

  double max_d = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) max_d = std::max(max_d, dist(i, j));
  // With two clusters every Hamiltonian cycle is feasible, so no penalty is needed and the
  // plain TSP keeps exact integer costs.
  m.penalty = mc > 2 ? static_cast<double>(n) * max_d + std::max(1.0, max_d) : 0.0;
  const double big = (mc + 1) * m.penalty;
  if (!std::isfinite(big)) throw InputError("TSP: distances too large to order (the class penalty overflows)");
  m.eps = 1e-9 * std::max(1.0, max_d);

  m.cost.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = m.cluster[static_cast<std::size_t>(i)];
      const int b = m.cluster[static_cast<std::size_t>(j)];
      const int gap = std::abs(a - b);
      double pen = 0.0;
      if (gap == 1 || gap == mc - 1) pen = m.penalty;
      else if (gap != 0) pen = big;
      m.cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)] =
          i == j ? 0.0 : dist(i, j) + pen;
    }
  }

  // Candidate lists: the k nearest in the node's own cluster plus a few in each adjacent
  // cluster, so moves can also choose which nodes open and close a class.
  std::vector<std::vector<int>> members(static_cast<std::size_t>(mc));
  for (int i = 0; i < n; ++i) members[static_cast<std::size_t>(m.cluster[static_cast<std::size_t>(i)])].push_back(i);
  m.neighbours.assign(static_cast<std::size_t>(n), {});
  std::vector<int> pool;
  for (int i = 0; i < n; ++i) {
    auto& list = m.neighbours[static_cast<std::size_t>(i)];
    const int a = m.cluster[static_cast<std::size_t>(i)];
    auto take = [&](int cl, int k) {
      pool.clear();
      for (int j : members[static_cast<std::size_t>(cl)])
        if (j != i) pool.push_back(j);
      auto closer = [&](int x, int y) { return m.c(i, x) < m.c(i, y) || (m.c(i, x) == m.c(i, y) && x < y); };
      const auto kk = std::min<std::size_t>(pool.size(), static_cast<std::size_t>(std::max(0, k)));
      std::partial_sort(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(kk), pool.end(), closer);
      list.insert(list.end(), pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(kk));
    };
    take(a, options.neighbours);
    if (mc > 1) {
      take((a + 1) % mc, options.cross_class_neighbours);
      if (mc > 2) take((a + mc - 1) % mc, options.cross_class_neighbours);
    }
    std::stable_sort(list.begin(), list.end(), [&](int x, int y) { return m.c(i, x) < m.c(i, y); });
  }
  return m;
}

bool TspModel::feasible(const std::vector<int>& tour) const {
  if (static_cast<int>(tour.size()) != n) return false;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (int v : tour) {
    if (v < 0 || v >= n || seen[static_cast<std::size_t>(v)]) return false;
    seen[static_cast<std::size_t>(v)] = 1;
  }
  // Count cluster changes around the cycle; each must step to a neighbouring cluster and
  // there must be exactly one block per cluster.
  int changes = 0;
  for (int i = 0; i < n; ++i) {
    const int a = cluster[static_cast<std::size_t>(tour[static_cast<std::size_t>(i)])];
    const int b = cluster[static_cast<std::size_t>(tour[static_cast<std::size_t>((i + 1) % n)])];
    if (a == b) continue;
    const int gap = std::abs(a - b);
    if (gap != 1 && gap != clusters - 1) return false;
    ++changes;
  }
  return changes == (clusters > 1 ? clusters : 0) || (clusters == 2 && changes == 2);
}

std::vector<std::size_t> TspModel::flightOrder(const std::vector<int>& tour) const {
  const auto at = [&](int i) { return tour[static_cast<std::size_t>(((i % n) + n) % n)]; };
  int p0 = 0;
  while (tour[static_cast<std::size_t>(p0)] != 0) ++p0;
  // Leave the start towards class 1 (with one class and a return both ways are class 1).
  const int step = (n > 1 && cluster[static_cast<std::size_t>(at(p0 + 1))] == 1) ? 1 : -1;
  std::vector<std::size_t> order;
  for (int k = 1; k < n; ++k) {
    const int v = at(p0 + step * k);
    const auto c = cluster[static_cast<std::size_t>(v)];
    if (priority[static_cast<std::size_t>(c)] == 0) continue;  // finish or dummy
    order.push_back(node[static_cast<std::size_t>(v)]);
  }
  return order;
}

}  // namespace cfplan::solvers::detail
