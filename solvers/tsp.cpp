#include "solvers/tsp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "core/mission.hpp"
#include "solvers/tsp_model.hpp"
#include "solvers/tsp_search.hpp"

namespace cfplan::solvers {

using detail::ChildEdges;
using detail::Eax;
using detail::LocalSearch;
using detail::Rng;
using detail::Tour;
using detail::TspModel;

const char* routeEndName(RouteEnd end) {
  switch (end) {
    case RouteEnd::kReturnToStart: return "start";
    case RouteEnd::kOpen: return "last";
    case RouteEnd::kFixedFinish: return "fixed";
  }
  return "?";
}

const char* terminationName(TspTermination t) {
  switch (t) {
    case TspTermination::kTrivial: return "trivial";
    case TspTermination::kConverged: return "converged";
    case TspTermination::kStagnation: return "stagnation";
    case TspTermination::kGenerationLimit: return "generation_limit";
    case TspTermination::kTimeLimit: return "time_limit";
  }
  return "?";
}

TspProblem TspProblem::closedTour(DistanceMatrix distances) {
  return fromMatrix(std::move(distances), RouteEnd::kReturnToStart, {});
}

TspProblem TspProblem::fromMatrix(DistanceMatrix distances, RouteEnd end, std::vector<int> priorities) {
  TspProblem p;
  const std::size_t n = distances.size();
  p.distances = std::move(distances);
  p.start = 0;
  p.end = end;
  const std::size_t last = end == RouteEnd::kFixedFinish ? n - 1 : n;
  if (end == RouteEnd::kFixedFinish) p.finish = n - 1;
  for (std::size_t i = 1; i < last; ++i) p.waypoints.push_back(i);
  p.priorities = std::move(priorities);
  return p;
}

std::string TspProblem::validate() const {
  const std::size_t n = distances.size();
  std::ostringstream why;
  if (start >= n) {
    why << "start node " << start << " is outside the " << n << "-point distance matrix";
    return why.str();
  }
  if (end == RouteEnd::kFixedFinish && (finish >= n || finish == start)) {
    why << "finish node " << finish << " must be a matrix node other than the start";
    return why.str();
  }
  if (!priorities.empty() && priorities.size() != waypoints.size()) {
    why << priorities.size() << " priorities given for " << waypoints.size() << " waypoints";
    return why.str();
  }
  std::vector<char> used(n, 0);
  used[start] = 1;
  if (end == RouteEnd::kFixedFinish) used[finish] = 1;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const std::size_t w = waypoints[i];
    if (w >= n || used[w]) {
      why << "waypoints[" << i << "] = node " << w << " is outside the matrix or used twice";
      return why.str();
    }
    used[w] = 1;
    if (!priorities.empty() && priorities[i] < 1) {
      why << "priorities[" << i << "] = " << priorities[i] << " must be >= 1";
      return why.str();
    }
  }
  return {};
}

std::string TspOptions::validate() const {
  std::ostringstream why;
  if (!std::isfinite(time_limit_s)) why << "time_limit_s must be finite";
  else if (population < 0 || population == 1 || population > TspSettings::kMaxPopulation)
    why << "population = " << population << " must be 0 (auto) or in [2, " << TspSettings::kMaxPopulation << "]";
  else if (children < 1) why << "children = " << children << " must be >= 1";
  else if (max_generations < 0) why << "max_generations = " << max_generations << " must be >= 0";
  else if (stagnation_generations < 0) why << "stagnation_generations must be >= 0";
  else if (neighbours < 1) why << "neighbours = " << neighbours << " must be >= 1";
  else if (cross_class_neighbours < 1) why << "cross_class_neighbours must be >= 1";
  else if (lower_bound_iterations < 0) why << "lower_bound_iterations must be >= 0";
  return why.str();
}

std::string TspSummary::brief() const {
  std::ostringstream s;
  s.precision(6);
  s << "length " << length_m << " m, " << order.size() << " waypoints, " << generations
    << " generations, " << terminationName(termination);
  if (lower_bound_m) s << ", lower bound " << *lower_bound_m << " m";
  return s.str();
}

namespace {

int priorityOf(const TspProblem& p, std::size_t waypoint_index) {
  return p.priorities.empty() ? 1 : p.priorities[waypoint_index];
}

std::unordered_map<std::size_t, std::size_t> waypointIndex(const TspProblem& p) {
  std::unordered_map<std::size_t, std::size_t> idx;
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) idx[p.waypoints[i]] = i;
  return idx;
}

}  // namespace

double routeLength(const TspProblem& problem, const std::vector<std::size_t>& order) {
  const auto& d = problem.distances;
  double len = 0.0;
  std::size_t at = problem.start;
  for (std::size_t v : order) {
    len += d(at, v);
    at = v;
  }
  if (problem.end == RouteEnd::kReturnToStart) len += d(at, problem.start);
  else if (problem.end == RouteEnd::kFixedFinish) len += d(at, problem.finish);
  return len;
}

bool isFeasibleOrder(const TspProblem& problem, const std::vector<std::size_t>& order) {
  if (order.size() != problem.waypoints.size()) return false;
  const auto idx = waypointIndex(problem);
  std::vector<char> seen(problem.waypoints.size(), 0);
  int last = std::numeric_limits<int>::min();
  for (std::size_t v : order) {
    const auto it = idx.find(v);
    if (it == idx.end() || seen[it->second]) return false;
    seen[it->second] = 1;
    const int pr = priorityOf(problem, it->second);
    if (pr < last) return false;
    last = pr;
  }
  return true;
}

TspSummary summarizeOrder(const TspProblem& problem, std::vector<std::size_t> order) {
  TspSummary s;
  const auto idx = waypointIndex(problem);
  const auto& d = problem.distances;
  std::size_t at = problem.start;
  for (std::size_t v : order) {
    const int pr = priorityOf(problem, idx.at(v));
    if (s.classes.empty() || s.classes.back().priority != pr) {
      s.classes.push_back({});
      s.classes.back().priority = pr;
    }
    s.classes.back().order.push_back(v);
    s.classes.back().length_m += d(at, v);
    at = v;
  }
  if (problem.end == RouteEnd::kReturnToStart) s.final_leg_m = d(at, problem.start);
  else if (problem.end == RouteEnd::kFixedFinish) s.final_leg_m = d(at, problem.finish);
  s.length_m = routeLength(problem, order);
  s.order = std::move(order);
  s.message = "order as given";
  return s;
}

namespace {

using Clock = std::chrono::steady_clock;

// Trivial instances: at most two waypoints, so at most two feasible orders.
TspSummary solveTrivial(const TspProblem& problem) {
  std::vector<std::size_t> order = problem.waypoints;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto idx = waypointIndex(problem);
    return priorityOf(problem, idx.at(a)) < priorityOf(problem, idx.at(b));
  });
  if (order.size() == 2) {
    std::vector<std::size_t> swapped{order[1], order[0]};
    if (isFeasibleOrder(problem, swapped) && routeLength(problem, swapped) < routeLength(problem, order)) order = swapped;
  }
  TspSummary s = summarizeOrder(problem, std::move(order));
  s.termination = TspTermination::kTrivial;
  s.message = "at most two waypoints: solved by enumeration";
  return s;
}

// A random tour that respects the classes: each cluster's nodes in random order, clusters in
// cycle order.
Tour randomFeasibleTour(const TspModel& m, Rng& rng) {
  std::vector<std::vector<int>> members(static_cast<std::size_t>(m.clusters));
  for (int v = 0; v < m.n; ++v) members[static_cast<std::size_t>(m.cluster[static_cast<std::size_t>(v)])].push_back(v);
  Tour t;
  for (auto& c : members) {
    rng.shuffle(c);
    t.order.insert(t.order.end(), c.begin(), c.end());
  }
  t.refresh(m);
  return t;
}

// Held-Karp: subgradient ascent on 1-trees (special node 0). A valid lower bound on every
// tour's penalised cost, hence (minus m P) on every feasible route's length.
double heldKarpBound(const TspModel& m, int iterations, double upper) {
  const int n = m.n;
  std::vector<double> pi(static_cast<std::size_t>(n), 0.0), key(static_cast<std::size_t>(n));
  std::vector<int> parent(static_cast<std::size_t>(n)), degree(static_cast<std::size_t>(n));
  std::vector<char> in_tree(static_cast<std::size_t>(n));
  std::vector<int> last_degree(static_cast<std::size_t>(n), 2);
  double best = -std::numeric_limits<double>::infinity();
  double step_scale = 2.0;
  int since_improved = 0;
  for (int it = 0; it < iterations; ++it) {
    const auto cost = [&](int i, int j) { return m.c(i, j) + pi[static_cast<std::size_t>(i)] + pi[static_cast<std::size_t>(j)]; };
    // Prim's MST over nodes 1..n-1.
    std::fill(in_tree.begin(), in_tree.end(), 0);
    std::fill(degree.begin(), degree.end(), 0);
    std::fill(key.begin(), key.end(), std::numeric_limits<double>::infinity());
    double w = 0.0;
    key[1] = 0.0;
    parent[1] = -1;
    for (int k = 1; k < n; ++k) {
      int u = -1;
      for (int v = 1; v < n; ++v)
        if (!in_tree[static_cast<std::size_t>(v)] && (u < 0 || key[static_cast<std::size_t>(v)] < key[static_cast<std::size_t>(u)])) u = v;
      in_tree[static_cast<std::size_t>(u)] = 1;
      w += key[static_cast<std::size_t>(u)];
      if (parent[static_cast<std::size_t>(u)] >= 0) {
        ++degree[static_cast<std::size_t>(u)];
        ++degree[static_cast<std::size_t>(parent[static_cast<std::size_t>(u)])];
      }
      for (int v = 1; v < n; ++v) {
        if (in_tree[static_cast<std::size_t>(v)]) continue;
        const double c = cost(u, v);
        if (c < key[static_cast<std::size_t>(v)]) {
          key[static_cast<std::size_t>(v)] = c;
          parent[static_cast<std::size_t>(v)] = u;
        }
      }
    }
    // The two cheapest edges at node 0.
    int a = -1, b = -1;
    for (int v = 1; v < n; ++v) {
      if (a < 0 || cost(0, v) < cost(0, a)) {
        b = a;
        a = v;
      } else if (b < 0 || cost(0, v) < cost(0, b)) {
        b = v;
      }
    }
    w += cost(0, a) + cost(0, b);
    degree[0] = 2;
    ++degree[static_cast<std::size_t>(a)];
    ++degree[static_cast<std::size_t>(b)];
    double sum_pi = 0.0, norm = 0.0;
    for (int v = 0; v < n; ++v) {
      sum_pi += pi[static_cast<std::size_t>(v)];
      const double g = degree[static_cast<std::size_t>(v)] - 2;
      norm += g * g;
    }
    const double bound = w - 2.0 * sum_pi;
    if (it == 0 || bound > best + 1e-12 * std::abs(best)) {
      best = bound;
      since_improved = 0;
    } else if (++since_improved >= 5) {
      step_scale *= 0.5;
      since_improved = 0;
    }
    if (norm == 0.0) break;  // the 1-tree is a tour: the bound is exact
    const double step = step_scale * std::max(0.0, upper - bound) / norm;
    for (int v = 0; v < n; ++v) {
      // Polyak step with a touch of momentum from the previous degrees.
      const double g = 0.7 * (degree[static_cast<std::size_t>(v)] - 2) + 0.3 * (last_degree[static_cast<std::size_t>(v)] - 2);
      pi[static_cast<std::size_t>(v)] += step * g;
      last_degree[static_cast<std::size_t>(v)] = degree[static_cast<std::size_t>(v)];
    }
  }
  return best;
}

// Distinct local optima of random feasible tours; gives up on duplicates after 3 * target
// tries (small instances have few local optima) and stops early, with at least two, when
// the clock runs out.
template <class OutOfTime>
std::vector<Tour> initialPopulation(const TspModel& m, int target, LocalSearch& ls, Rng& rng,
                                    std::unordered_map<std::uint64_t, int>& hash_count, const OutOfTime& out_of_time,
                                    bool& stopped_by_time) {
  std::vector<Tour> pop;
  for (int attempt = 0; static_cast<int>(pop.size()) < target && attempt < 3 * target; ++attempt) {
    Tour t = randomFeasibleTour(m, rng);
    ls.run(t, {}, rng);
    t.refresh(m);  // drop rounding drift from the incremental gains
    if (!m.feasible(t.order)) throw LogicError("TSP: local search left the feasible set");
    if (hash_count.count(t.hash)) continue;
    hash_count[t.hash] = 1;
    pop.push_back(std::move(t));
    if (pop.size() >= 2 && out_of_time()) {
      stopped_by_time = true;
      break;
    }
  }
  return pop;
}

// Edge counts of the population and the entropy H = -sum_e (F_e / Np) log(F_e / Np) of
// Nagata & Kobayashi's selection rule.
class EdgeEntropy {
 public:
  EdgeEntropy(int nodes, const std::vector<Tour>& population)
      : n_(static_cast<std::size_t>(nodes)), count_(n_ * n_, 0), h_(population.size() + 2, 0.0) {
    const double np = static_cast<double>(population.size());
    for (std::size_t f = 1; f < h_.size(); ++f) h_[f] = -(static_cast<double>(f) / np) * std::log(static_cast<double>(f) / np);
    for (const auto& t : population) add(t, +1);
  }
  /// Counts (sign +1) or uncounts (-1) the edges of a tour.
  void add(const Tour& t, int sign) {
    for (int i = 0; i < t.n(); ++i) {
      auto& f = count_[index(t.order[static_cast<std::size_t>(i)], t.order[static_cast<std::size_t>((i + 1) % t.n())])];
      f = static_cast<std::uint16_t>(f + sign);
    }
  }
  /// H(population with A replaced by the child) - H(population).
  double change(const ChildEdges& child) const {
    double dh = 0.0;
    for (const auto& [u, w] : child.removed) {
      const auto f = count_[index(u, w)];  // >= 1: the edge is in A
      dh += h_[f - 1u] - h_[f];
    }
    for (const auto& [u, w] : child.added) {
      const auto f = count_[index(u, w)];
      dh += h_[f + 1u] - h_[f];
    }
    return dh;
  }

 private:
  std::size_t index(int a, int b) const {
    return static_cast<std::size_t>(std::min(a, b)) * n_ + static_cast<std::size_t>(std::max(a, b));
  }
  std::size_t n_;
  std::vector<std::uint16_t> count_;  // the population size is capped at 10000 in validate()
  std::vector<double> h_;
};

}  // namespace

TspSummary solveTsp(const TspProblem& problem, const TspOptions& options) {
  const auto t0 = Clock::now();
  if (auto why = problem.validate(); !why.empty()) throw InputError("TSP problem: " + why);
  if (auto why = options.validate(); !why.empty()) throw InputError("TSP options: " + why);
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  if (problem.waypoints.size() <= 2) {
    TspSummary s = solveTrivial(problem);
    s.seconds = elapsed();
    return s;
  }

  const TspModel m = detail::buildModel(problem, options);
  Rng rng(options.seed);
  const bool timed = options.time_limit_s > 0.0;
  const auto out_of_time = [&] { return timed && elapsed() >= options.time_limit_s; };

  LocalSearch ls(m);
  std::unordered_map<std::uint64_t, int> hash_count;  // edge-set hashes of the population
  bool stopped_by_time = false;
  std::vector<Tour> pop = initialPopulation(m, options.population > 0 ? options.population : 100, ls, rng,
                                            hash_count, out_of_time, stopped_by_time);
  const int np = static_cast<int>(pop.size());

  EdgeEntropy entropy(m.n, pop);

  const auto best_of = [&] {
    return static_cast<int>(std::min_element(pop.begin(), pop.end(), [](const Tour& a, const Tour& b) {
                              return a.cost < b.cost;
                            }) - pop.begin());
  };
  const int stagnation_limit = options.stagnation_generations > 0
                                   ? options.stagnation_generations
                                   : std::max(20, 1500 / options.children);
  const double offset = m.penaltyOffset();
  double best_cost = pop[static_cast<std::size_t>(best_of())].cost;
  int since_improved = 0;
  int generation = 0;
  TspTermination why = TspTermination::kConverged;
  Eax eax(m);
  ChildEdges child, best_child;
  std::vector<int> perm(static_cast<std::size_t>(np)), picks, touched;

  std::optional<double> lower_bound;
  if (options.lower_bound_iterations > 0) {
    lower_bound = heldKarpBound(m, options.lower_bound_iterations, best_cost) - offset;
  }

  while (np >= 2 && !stopped_by_time) {
    if (options.max_generations > 0 && generation >= options.max_generations) {
      why = TspTermination::kGenerationLimit;
      break;
    }
    for (int i = 0; i < np; ++i) perm[static_cast<std::size_t>(i)] = i;
    rng.shuffle(perm);
    bool any_cycle = false;
    for (int i = 0; i < np && !stopped_by_time; ++i) {
      Tour& a = pop[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])];
      const Tour& b = pop[static_cast<std::size_t>(perm[static_cast<std::size_t>((i + 1) % np)])];
      const int cycles = eax.prepare(a, b, rng);
      if (cycles == 0) continue;
      any_cycle = true;
      // Nch distinct AB-cycles, chosen at random (all of them if there are fewer).
      picks.resize(static_cast<std::size_t>(cycles));
      for (int k = 0; k < cycles; ++k) picks[static_cast<std::size_t>(k)] = k;
      const int tries = std::min(cycles, options.children);
      for (int k = 0; k < tries; ++k) {
        const auto j = static_cast<std::size_t>(k) + static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(cycles - k)));
        std::swap(picks[static_cast<std::size_t>(k)], picks[j]);
      }
      double best_eval = 0.0;
      bool have = false;
      for (int k = 0; k < tries; ++k) {
        eax.makeChild(picks[static_cast<std::size_t>(k)], child);
        if (child.delta >= -m.eps) continue;  // only strictly shorter children replace A
        std::uint64_t hash = a.hash;
        for (const auto& [u, w] : child.removed) hash -= detail::edgeHash(u, w);
        for (const auto& [u, w] : child.added) hash += detail::edgeHash(u, w);
        if (hash_count.count(hash)) continue;  // a copy of another individual
        double eval = -child.delta;
        if (options.entropy_selection) {
          // Shortening per unit of entropy lost; children that keep the entropy come first.
          const double dh = entropy.change(child);
          eval = dh < 0.0 ? child.delta / dh : -child.delta / 1e-12;
        }
        if (eval > best_eval) {
          best_eval = eval;
          best_child = child;
          have = true;
        }
      }
      if (have) {
        if (--hash_count[a.hash] == 0) hash_count.erase(a.hash);
        entropy.add(a, -1);
        eax.apply(a, best_child);
        a.refresh(m);
        if (options.local_search_offspring) {
          // Memetic step: 2-opt / Or-opt around the edges the crossover changed.
          touched.clear();
          for (const auto& [u, w] : best_child.removed) touched.insert(touched.end(), {u, w});
          for (const auto& [u, w] : best_child.added) touched.insert(touched.end(), {u, w});
          ls.run(a, touched, rng);
          a.refresh(m);
        }
        entropy.add(a, +1);
        ++hash_count[a.hash];
      }
      if (out_of_time()) stopped_by_time = true;
    }
    ++generation;
    double total = 0.0;
    for (const auto& t : pop) total += t.cost;
    const double gen_best = pop[static_cast<std::size_t>(best_of())].cost;
    if (gen_best < best_cost - m.eps) {
      best_cost = gen_best;
      since_improved = 0;
    } else {
      ++since_improved;
    }
    if (options.progress) {
      TspProgress p;
      p.generation = generation;
      p.best_length_m = best_cost - offset;
      p.average_length_m = total / np - offset;
      p.lower_bound_m = lower_bound;
      options.progress(p);
    }
    if (stopped_by_time) break;
    if (!any_cycle || total / np - best_cost <= m.eps * np) {
      why = TspTermination::kConverged;
      break;
    }
    if (since_improved >= stagnation_limit) {
      why = TspTermination::kStagnation;
      break;
    }
  }
  if (stopped_by_time) why = TspTermination::kTimeLimit;

  const Tour& best = pop[static_cast<std::size_t>(best_of())];
  if (!m.feasible(best.order)) throw LogicError("TSP: best tour breaks the priority classes");
  TspSummary s = summarizeOrder(problem, m.flightOrder(best.order));
  if (!isFeasibleOrder(problem, s.order)) throw LogicError("TSP: flight order is not feasible");
  s.generations = generation;
  s.termination = why;
  s.lower_bound_m = lower_bound;
  if (lower_bound) s.lower_bound_m = std::min(*lower_bound, s.length_m);
  s.seconds = elapsed();
  std::ostringstream msg;
  msg << "memetic GA (EAX): population " << np << ", " << generation << " generations, stopped by "
      << terminationName(why);
  s.message = msg.str();
  return s;
}

}  // namespace cfplan::solvers
