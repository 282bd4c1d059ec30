#include "solvers/mtsp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "solvers/tsp_model.hpp"

namespace cfplan::solvers {

double restToRestTime_s(double d, double v, double a) {
  if (d <= 0.0) return 0.0;
  if (d >= v * v / a) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

double MtspProblem::legCost(double d) const {
  return objective == MtspObjective::kMakespan ? restToRestTime_s(d, v_max_mps, a_max_mps2) : d;
}

std::string MtspProblem::validate() const {
  const std::size_t n = distances.size();
  if (drones.empty()) return "no drones";
  std::set<std::size_t> ends;
  for (std::size_t k = 0; k < drones.size(); ++k) {
    if (drones[k].start >= n) return "drone " + std::to_string(k) + ": start node out of range";
    ends.insert(drones[k].start);
    if (drones[k].end == RouteEnd::kFixedFinish) {
      if (drones[k].finish >= n) return "drone " + std::to_string(k) + ": finish node out of range";
      ends.insert(drones[k].finish);
    }
  }
  std::set<std::size_t> seen;
  for (std::size_t w : waypoints) {
    if (w >= n) return "waypoint node " + std::to_string(w) + " out of range";
    if (ends.count(w)) return "waypoint node " + std::to_string(w) + " is a drone's start or finish";
    if (!seen.insert(w).second) return "waypoint node " + std::to_string(w) + " listed twice";
  }
  if (!priorities.empty() && priorities.size() != waypoints.size()) return "priorities: one per waypoint expected";
  if (!holds_s.empty() && holds_s.size() != waypoints.size()) return "holds: one per waypoint expected";
  if (!pinned.empty() && pinned.size() != waypoints.size()) return "pinned: one per waypoint expected";
  for (int p : pinned) {
    if (p < -1 || p >= static_cast<int>(drones.size())) return "pinned: drone index out of range";
  }
  for (double h : holds_s) {
    if (!(h >= 0.0) || !std::isfinite(h)) return "holds: non-negative finite seconds expected";
  }
  if (objective == MtspObjective::kMakespan && !(v_max_mps > 0.0 && a_max_mps2 > 0.0)) return "v_max and a_max must be positive";
  return {};
}

std::string MtspOptions::validate() const {
  if (population < 0 || population == 1) return "population: 0 (automatic) or at least 2";
  if (max_generations < 0) return "max_generations: >= 0";
  if (stagnation_generations < 0) return "stagnation_generations: >= 0";
  if (lower_bound_iterations < 0) return "lower_bound_iterations: >= 0";
  return {};
}

const char* terminationName(MtspTermination t) {
  switch (t) {
    case MtspTermination::kTrivial: return "trivial";
    case MtspTermination::kStagnation: return "stagnation";
    case MtspTermination::kGenerationLimit: return "generation_limit";
    case MtspTermination::kTimeLimit: return "time_limit";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

// Internal nodes: waypoints 0..W-1, drone k's start W + k, drone k's end W + K + k (a node at
// cost 0 from everything for an open end).
struct Model {
  int w = 0, k = 0, m = 0;
  std::vector<double> c;       // m * m leg costs
  std::vector<double> len;     // m * m lengths (metres)
  std::vector<double> hold;    // per waypoint: hold cost (seconds for makespan, else 0)
  std::vector<double> hold_s;  // per waypoint: the hold in seconds (flight time)
  std::vector<int> prio;       // per waypoint
  std::vector<int> pin;        // per waypoint, -1 = free
  std::vector<std::vector<int>> near;  // per waypoint: other waypoints by ascending cost
  // Granular inter-route moves above kGranularFrom (60) waypoints: only next to one of the
  // kGranular nearest waypoints (close[u * w + v]).
  bool granular = false;
  std::vector<char> close;
  bool isNear(int a, int b) const {
    if (!granular || a >= w || b >= w) return true;
    return close[static_cast<std::size_t>(a) * static_cast<std::size_t>(w) + static_cast<std::size_t>(b)] != 0;
  }
  double eps = 1e-9;

  double C(int i, int j) const { return c[static_cast<std::size_t>(i) * static_cast<std::size_t>(m) + static_cast<std::size_t>(j)]; }
  double L(int i, int j) const { return len[static_cast<std::size_t>(i) * static_cast<std::size_t>(m) + static_cast<std::size_t>(j)]; }
  int startNode(int d) const { return w + d; }
  int endNode(int d) const { return w + k + d; }
  bool allowed(int v, int d) const { return pin[static_cast<std::size_t>(v)] < 0 || pin[static_cast<std::size_t>(v)] == d; }
  int P(int v) const { return prio[static_cast<std::size_t>(v)]; }
  double H(int v) const { return hold[static_cast<std::size_t>(v)]; }

  double routeCost(int d, const std::vector<int>& r) const {
    int prev = startNode(d);
    double s = 0.0;
    for (int v : r) {
      s += C(prev, v) + H(v);
      prev = v;
    }
    return s + C(prev, endNode(d));
  }
};

Model buildModel(const MtspProblem& p) {
  Model md;
  md.w = static_cast<int>(p.waypoints.size());
  md.k = static_cast<int>(p.drones.size());
  md.m = md.w + 2 * md.k;
  std::vector<std::size_t> node(static_cast<std::size_t>(md.m));
  std::vector<char> open(static_cast<std::size_t>(md.m), 0);
  for (int i = 0; i < md.w; ++i) node[static_cast<std::size_t>(i)] = p.waypoints[static_cast<std::size_t>(i)];
  for (int d = 0; d < md.k; ++d) {
    const MtspDrone& dr = p.drones[static_cast<std::size_t>(d)];
    node[static_cast<std::size_t>(md.startNode(d))] = dr.start;
    node[static_cast<std::size_t>(md.endNode(d))] = dr.end == RouteEnd::kFixedFinish ? dr.finish : dr.start;
    open[static_cast<std::size_t>(md.endNode(d))] = dr.end == RouteEnd::kOpen;
  }
  const std::size_t m = static_cast<std::size_t>(md.m);
  md.c.assign(m * m, 0.0);
  md.len.assign(m * m, 0.0);
  double scale = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      if (open[i] || open[j]) continue;
      const double d = p.distances(node[i], node[j]);
      md.len[i * m + j] = d;
      md.c[i * m + j] = p.legCost(d);
      scale = std::max(scale, md.c[i * m + j]);
    }
  }
  md.hold.assign(static_cast<std::size_t>(md.w), 0.0);
  md.hold_s.assign(static_cast<std::size_t>(md.w), 0.0);
  md.prio.assign(static_cast<std::size_t>(md.w), 1);
  md.pin.assign(static_cast<std::size_t>(md.w), -1);
  for (std::size_t i = 0; i < static_cast<std::size_t>(md.w); ++i) {
    if (!p.holds_s.empty()) md.hold_s[i] = p.holds_s[i];
    if (p.objective == MtspObjective::kMakespan) md.hold[i] = md.hold_s[i];
    if (!p.priorities.empty()) md.prio[i] = p.priorities[i];
    if (!p.pinned.empty()) md.pin[i] = p.pinned[i];
  }
  md.eps = 1e-10 * std::max(1.0, scale * md.w);
  md.near.resize(static_cast<std::size_t>(md.w));
  for (int i = 0; i < md.w; ++i) {
    auto& v = md.near[static_cast<std::size_t>(i)];
    for (int j = 0; j < md.w; ++j) {
      if (j != i) v.push_back(j);
    }
    std::stable_sort(v.begin(), v.end(), [&](int a, int b) { return md.C(i, a) < md.C(i, b); });
  }
  constexpr int kGranularFrom = 60, kGranular = 25;
  md.granular = md.w > kGranularFrom;
  if (md.granular) {
    md.close.assign(static_cast<std::size_t>(md.w) * static_cast<std::size_t>(md.w), 0);
    for (int i = 0; i < md.w; ++i) {
      for (int q = 0; q < kGranular; ++q) {
        const int j = md.near[static_cast<std::size_t>(i)][static_cast<std::size_t>(q)];
        md.close[static_cast<std::size_t>(i) * static_cast<std::size_t>(md.w) + static_cast<std::size_t>(j)] = 1;
        md.close[static_cast<std::size_t>(j) * static_cast<std::size_t>(md.w) + static_cast<std::size_t>(i)] = 1;
      }
    }
  }
  return md;
}

struct Solution {
  std::vector<std::vector<int>> routes;
  std::vector<double> cost;
  double maxc = 0.0, total = 0.0;

  void refresh(const Model& md) {
    cost.resize(routes.size());
    maxc = 0.0;
    total = 0.0;
    for (std::size_t d = 0; d < routes.size(); ++d) {
      cost[d] = md.routeCost(static_cast<int>(d), routes[d]);
      maxc = std::max(maxc, cost[d]);
      total += cost[d];
    }
  }
};

bool better(double max_a, double tot_a, double max_b, double tot_b, double eps) {
  if (max_a < max_b - eps) return true;
  return max_a <= max_b + eps && tot_a < tot_b - eps;
}

bool better(const Solution& a, const Solution& b, double eps) { return better(a.maxc, a.total, b.maxc, b.total, eps); }

class Solver {
 public:
  Solver(const Model& md, std::uint64_t seed) : md_(md), rng_(seed) {}

  detail::Rng& rng() { return rng_; }

  // ---- local search ----

  void localSearch(Solution& s) {
    for (int round = 0; round < 1000; ++round) {
      bool improved = false;
      for (int d = 0; d < md_.k; ++d) improved |= intraRoute(s, d);
      improved |= relocate(s);
      improved |= swap(s);
      improved |= twoOptStar(s);
      if (!improved) break;
    }
    s.refresh(md_);
  }

  // Inserts every node of `missing` (in the given order) at its min-max cheapest position.
  void insertAll(Solution& s, const std::vector<int>& missing) {
    s.refresh(md_);
    for (int v : missing) {
      double best_max = std::numeric_limits<double>::infinity(), best_delta = best_max;
      int best_d = -1;
      std::size_t best_pos = 0;
      for (int d = 0; d < md_.k; ++d) {
        if (!md_.allowed(v, d)) continue;
        const auto& r = s.routes[static_cast<std::size_t>(d)];
        double other = 0.0;
        for (int e = 0; e < md_.k; ++e) {
          if (e != d) other = std::max(other, s.cost[static_cast<std::size_t>(e)]);
        }
        for (std::size_t pos = 0; pos <= r.size(); ++pos) {
          if (pos > 0 && md_.P(r[pos - 1]) > md_.P(v)) break;      // past v's class
          if (pos < r.size() && md_.P(r[pos]) < md_.P(v)) continue;  // before it
          const int a = pos == 0 ? md_.startNode(d) : r[pos - 1];
          const int b = pos == r.size() ? md_.endNode(d) : r[pos];
          const double delta = md_.C(a, v) + md_.C(v, b) - md_.C(a, b) + md_.H(v);
          const double nm = std::max(other, s.cost[static_cast<std::size_t>(d)] + delta);
          if (nm < best_max - md_.eps || (nm <= best_max + md_.eps && delta < best_delta - md_.eps)) {
            best_max = nm;
            best_delta = delta;
            best_d = d;
            best_pos = pos;
          }
        }
      }
      auto& r = s.routes[static_cast<std::size_t>(best_d)];
      r.insert(r.begin() + static_cast<std::ptrdiff_t>(best_pos), v);
      s.cost[static_cast<std::size_t>(best_d)] += best_delta;
    }
    s.refresh(md_);
  }

  // Removes some waypoints (random, a spatial cluster or a string of one route) and puts them back.
  void ruinRecreate(Solution& s, int max_removed) {
    if (md_.w == 0) return;
    const int q = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(std::max(1, std::min(md_.w, max_removed)))));
    std::vector<char> gone(static_cast<std::size_t>(md_.w), 0);
    std::vector<int> removed;
    const std::uint64_t kind = rng_.below(3);
    if (kind == 0) {
      std::vector<int> all(static_cast<std::size_t>(md_.w));
      std::iota(all.begin(), all.end(), 0);
      rng_.shuffle(all);
      removed.assign(all.begin(), all.begin() + q);
    } else if (kind == 1) {
      const int seed = static_cast<int>(rng_.below(static_cast<std::uint64_t>(md_.w)));
      removed.push_back(seed);
      for (int v : md_.near[static_cast<std::size_t>(seed)]) {
        if (static_cast<int>(removed.size()) >= q) break;
        removed.push_back(v);
      }
    } else {
      // Strings around a seed in every route that passes near it (SISR-like).
      const int seed = static_cast<int>(rng_.below(static_cast<std::uint64_t>(md_.w)));
      std::vector<char> route_done(static_cast<std::size_t>(md_.k), 0);
      std::vector<int> where_d(static_cast<std::size_t>(md_.w)), where_p(static_cast<std::size_t>(md_.w));
      for (int d = 0; d < md_.k; ++d) {
        const auto& r = s.routes[static_cast<std::size_t>(d)];
        for (std::size_t p = 0; p < r.size(); ++p) {
          where_d[static_cast<std::size_t>(r[p])] = d;
          where_p[static_cast<std::size_t>(r[p])] = static_cast<int>(p);
        }
      }
      std::vector<int> order{seed};
      order.insert(order.end(), md_.near[static_cast<std::size_t>(seed)].begin(), md_.near[static_cast<std::size_t>(seed)].end());
      const int per = std::max(1, q / 2);
      for (int v : order) {
        if (static_cast<int>(removed.size()) >= q) break;
        const int d = where_d[static_cast<std::size_t>(v)];
        if (route_done[static_cast<std::size_t>(d)]) continue;
        route_done[static_cast<std::size_t>(d)] = 1;
        const auto& r = s.routes[static_cast<std::size_t>(d)];
        const int len = std::min(per, static_cast<int>(r.size()));
        int first = where_p[static_cast<std::size_t>(v)] - static_cast<int>(rng_.below(static_cast<std::uint64_t>(len)));
        first = std::max(0, std::min(first, static_cast<int>(r.size()) - len));
        for (int p = first; p < first + len; ++p) removed.push_back(r[static_cast<std::size_t>(p)]);
      }
    }
    for (int v : removed) gone[static_cast<std::size_t>(v)] = 1;
    for (auto& r : s.routes) r.erase(std::remove_if(r.begin(), r.end(), [&](int v) { return gone[static_cast<std::size_t>(v)] != 0; }), r.end());
    // Reinsert, farthest-from-everything first half of the time, random otherwise.
    if (rng_.below(2) == 0) {
      rng_.shuffle(removed);
    } else {
      std::vector<double> key(static_cast<std::size_t>(md_.w), 0.0);
      for (int v : removed) {
        double far = 0.0;
        for (int d = 0; d < md_.k; ++d) far = std::max(far, md_.C(md_.startNode(d), v));
        key[static_cast<std::size_t>(v)] = far;
      }
      std::stable_sort(removed.begin(), removed.end(), [&](int a, int b) { return key[static_cast<std::size_t>(a)] > key[static_cast<std::size_t>(b)]; });
    }
    insertAll(s, removed);
  }

  // Per drone the route of one parent or the other; duplicates dropped, the rest re-inserted.
  Solution crossover(const Solution& a, const Solution& b) {
    Solution child;
    child.routes.resize(static_cast<std::size_t>(md_.k));
    std::vector<char> used(static_cast<std::size_t>(md_.w), 0);
    std::vector<int> order(static_cast<std::size_t>(md_.k));
    std::iota(order.begin(), order.end(), 0);
    rng_.shuffle(order);
    for (int d : order) {
      const auto& src = rng_.below(2) ? a.routes[static_cast<std::size_t>(d)] : b.routes[static_cast<std::size_t>(d)];
      auto& r = child.routes[static_cast<std::size_t>(d)];
      for (int v : src) {
        if (!used[static_cast<std::size_t>(v)]) {
          used[static_cast<std::size_t>(v)] = 1;
          r.push_back(v);
        }
      }
    }
    std::vector<int> missing;
    for (int v = 0; v < md_.w; ++v) {
      if (!used[static_cast<std::size_t>(v)]) missing.push_back(v);
    }
    rng_.shuffle(missing);
    insertAll(child, missing);
    return child;
  }

  // Optimal min-max split of `tour` (free waypoints) into the drones in order; pinned ones
  // are then inserted into their drones.
  Solution split(const std::vector<int>& tour) {
    std::vector<int> free;
    std::vector<int> pinned;
    for (int v : tour) (md_.pin[static_cast<std::size_t>(v)] < 0 ? free : pinned).push_back(v);
    const std::size_t n = free.size();
    const double inf = std::numeric_limits<double>::infinity();
    // f[d][j]: the best (max, total) for free[0..j) over drones 0..d-1.
    std::vector<std::vector<std::pair<double, double>>> f(static_cast<std::size_t>(md_.k) + 1,
                                                          std::vector<std::pair<double, double>>(n + 1, {inf, inf}));
    std::vector<std::vector<std::size_t>> from(static_cast<std::size_t>(md_.k) + 1, std::vector<std::size_t>(n + 1, 0));
    f[0][0] = {0.0, 0.0};
    for (int d = 0; d < md_.k; ++d) {
      const auto& prev = f[static_cast<std::size_t>(d)];
      auto& cur = f[static_cast<std::size_t>(d) + 1];
      auto& fr = from[static_cast<std::size_t>(d) + 1];
      const int s = md_.startNode(d), e = md_.endNode(d);
      for (std::size_t i = 0; i <= n; ++i) {
        if (prev[i].first == inf) continue;
        double legs = 0.0;  // s -> free[i] -> ... -> free[j - 1]
        for (std::size_t j = i; j <= n; ++j) {
          if (j > i) {
            const int v = free[j - 1];
            legs += (j - 1 == i ? md_.C(s, v) : md_.C(free[j - 2], v)) + md_.H(v);
          }
          const double c = legs + (j == i ? md_.C(s, e) : md_.C(free[j - 1], e));
          const double mx = std::max(prev[i].first, c), tot = prev[i].second + c;
          if (better(mx, tot, cur[j].first, cur[j].second, md_.eps)) {
            cur[j] = {mx, tot};
            fr[j] = i;
          }
        }
      }
    }
    Solution s;
    s.routes.resize(static_cast<std::size_t>(md_.k));
    std::size_t j = n;
    for (int d = md_.k; d >= 1; --d) {
      const std::size_t i = from[static_cast<std::size_t>(d)][j];
      s.routes[static_cast<std::size_t>(d) - 1].assign(free.begin() + static_cast<std::ptrdiff_t>(i), free.begin() + static_cast<std::ptrdiff_t>(j));
      j = i;
    }
    insertAll(s, pinned);
    return s;
  }

 private:
  int prevNode(int d, const std::vector<int>& r, std::size_t pos) const { return pos == 0 ? md_.startNode(d) : r[pos - 1]; }
  int nextNode(int d, const std::vector<int>& r, std::size_t pos) const { return pos >= r.size() ? md_.endNode(d) : r[pos]; }

  // Largest cost over routes other than a and b (b may equal a).
  double otherMax(const Solution& s, int a, int b) const {
    double m = 0.0;
    for (int e = 0; e < md_.k; ++e) {
      if (e != a && e != b) m = std::max(m, s.cost[static_cast<std::size_t>(e)]);
    }
    return m;
  }

  bool accept(const Solution& s, int a, int b, double new_a, double new_b) const {
    const double m = std::max({otherMax(s, a, b), new_a, new_b});
    const double tot = s.total - s.cost[static_cast<std::size_t>(a)] - s.cost[static_cast<std::size_t>(b)] + new_a + new_b;
    return better(m, tot, s.maxc, s.total, md_.eps);
  }

  void setCost(Solution& s, int d, double c) {
    s.cost[static_cast<std::size_t>(d)] = c;
    s.maxc = *std::max_element(s.cost.begin(), s.cost.end());
    s.total = std::accumulate(s.cost.begin(), s.cost.end(), 0.0);
  }

  // 2-opt and Or-opt inside route d (classes kept: reversals and moves inside one class).
  bool intraRoute(Solution& s, int d) {
    auto& r = s.routes[static_cast<std::size_t>(d)];
    bool any = false;
    for (bool improved = true; improved;) {
      improved = false;
      const std::size_t n = r.size();
      for (std::size_t i = 0; i < n && !improved; ++i) {
        const int a = prevNode(d, r, i);
        for (std::size_t j = i + 1; j < n; ++j) {
          if (md_.P(r[j]) != md_.P(r[i])) break;
          const int b = nextNode(d, r, j + 1);
          const double delta = md_.C(a, r[j]) + md_.C(r[i], b) - md_.C(a, r[i]) - md_.C(r[j], b);
          if (delta < -md_.eps) {
            std::reverse(r.begin() + static_cast<std::ptrdiff_t>(i), r.begin() + static_cast<std::ptrdiff_t>(j) + 1);
            improved = true;
            break;
          }
        }
      }
      // Or-opt: a segment of 1..3 of one class elsewhere in the route, either way round.
      for (std::size_t len = 1; len <= 3 && !improved; ++len) {
        for (std::size_t i = 0; i + len <= n && !improved; ++i) {
          const int s0 = r[i], s1 = r[i + len - 1];
          if (md_.P(s0) != md_.P(s1)) continue;
          const int a = prevNode(d, r, i), b = nextNode(d, r, i + len);
          const double removal = md_.C(a, b) - md_.C(a, s0) - md_.C(s1, b);
          // Gaps between consecutive nodes of the route without the segment: (x, y).
          for (std::size_t g = 0; g <= n; ++g) {
            if (g >= i && g <= i + len) continue;  // the gaps at and inside the segment
            const int x = prevNode(d, r, g), y = nextNode(d, r, g);
            if (g > 0 && md_.P(r[g - 1]) > md_.P(s0)) continue;
            if (g < n && md_.P(r[g]) < md_.P(s0)) continue;
            const double fwd = md_.C(x, s0) + md_.C(s1, y) - md_.C(x, y);
            const double rev = md_.C(x, s1) + md_.C(s0, y) - md_.C(x, y);
            const bool reverse = rev < fwd;
            if (removal + std::min(fwd, rev) < -md_.eps) {
              std::vector<int> seg(r.begin() + static_cast<std::ptrdiff_t>(i), r.begin() + static_cast<std::ptrdiff_t>(i + len));
              if (reverse) std::reverse(seg.begin(), seg.end());
              std::vector<int> out;
              out.reserve(n);
              for (std::size_t q = 0; q <= n; ++q) {
                if (q == g) out.insert(out.end(), seg.begin(), seg.end());
                if (q < n && (q < i || q >= i + len)) out.push_back(r[q]);
              }
              r = std::move(out);
              improved = true;
              break;
            }
          }
        }
      }
      if (improved) any = true;
    }
    if (any) setCost(s, d, md_.routeCost(d, r));
    return any;
  }

  // A segment of 1..3 waypoints from one route into another (either way round when it is one class).
  bool relocate(Solution& s) {
    bool any = false;
    for (int da = 0; da < md_.k; ++da) {
      for (std::size_t len = 1; len <= 3; ++len) {
        for (std::size_t i = 0; i + len <= s.routes[static_cast<std::size_t>(da)].size(); ++i) {
          const auto& ra = s.routes[static_cast<std::size_t>(da)];
          bool movable = true;
          for (std::size_t q = i; q < i + len; ++q) movable &= md_.pin[static_cast<std::size_t>(ra[q])] < 0;
          if (!movable) continue;
          const int s0 = ra[i], s1 = ra[i + len - 1];
          double inner = 0.0;
          for (std::size_t q = i; q < i + len; ++q) inner += md_.H(ra[q]) + (q > i ? md_.C(ra[q - 1], ra[q]) : 0.0);
          const int a = prevNode(da, ra, i), b = nextNode(da, ra, i + len);
          const double new_a = s.cost[static_cast<std::size_t>(da)] + md_.C(a, b) - md_.C(a, s0) - md_.C(s1, b) - inner;
          const bool one_class = md_.P(s0) == md_.P(s1);
          int best_d = -1;
          std::size_t best_g = 0;
          bool best_rev = false;
          double best_max = s.maxc, best_tot = s.total;
          for (int db = 0; db < md_.k; ++db) {
            if (db == da) continue;
            const auto& rb = s.routes[static_cast<std::size_t>(db)];
            for (std::size_t g = 0; g <= rb.size(); ++g) {
              if (g > 0 && md_.P(rb[g - 1]) > md_.P(s0)) break;
              if (g < rb.size() && md_.P(rb[g]) < md_.P(s1)) continue;
              const int x = prevNode(db, rb, g), y = nextNode(db, rb, g);
              if (!md_.isNear(x, s0) && !md_.isNear(y, s1) && !md_.isNear(x, s1) && !md_.isNear(y, s0)) continue;
              for (bool rev : {false, true}) {
                if (rev && !one_class) continue;
                const double ins = rev ? md_.C(x, s1) + md_.C(s0, y) : md_.C(x, s0) + md_.C(s1, y);
                const double new_b = s.cost[static_cast<std::size_t>(db)] + ins - md_.C(x, y) + inner;
                const double m = std::max({otherMax(s, da, db), new_a, new_b});
                const double tot = s.total - s.cost[static_cast<std::size_t>(da)] - s.cost[static_cast<std::size_t>(db)] + new_a + new_b;
                if (better(m, tot, best_max, best_tot, md_.eps)) {
                  best_max = m;
                  best_tot = tot;
                  best_d = db;
                  best_g = g;
                  best_rev = rev;
                }
              }
            }
          }
          if (best_d >= 0) {
            auto& rA = s.routes[static_cast<std::size_t>(da)];
            std::vector<int> seg(rA.begin() + static_cast<std::ptrdiff_t>(i), rA.begin() + static_cast<std::ptrdiff_t>(i + len));
            if (best_rev) std::reverse(seg.begin(), seg.end());
            rA.erase(rA.begin() + static_cast<std::ptrdiff_t>(i), rA.begin() + static_cast<std::ptrdiff_t>(i + len));
            auto& rB = s.routes[static_cast<std::size_t>(best_d)];
            rB.insert(rB.begin() + static_cast<std::ptrdiff_t>(best_g), seg.begin(), seg.end());
            s.cost[static_cast<std::size_t>(da)] = md_.routeCost(da, rA);
            setCost(s, best_d, md_.routeCost(best_d, rB));
            any = true;
          }
        }
      }
    }
    return any;
  }

  // Exchange one waypoint of a route with one of another, each in the other's place.
  bool swap(Solution& s) {
    bool any = false;
    for (int da = 0; da < md_.k; ++da) {
      for (int db = da + 1; db < md_.k; ++db) {
        auto& ra = s.routes[static_cast<std::size_t>(da)];
        auto& rb = s.routes[static_cast<std::size_t>(db)];
        for (std::size_t i = 0; i < ra.size(); ++i) {
          const int u = ra[i];
          if (md_.pin[static_cast<std::size_t>(u)] >= 0) continue;
          const int a0 = prevNode(da, ra, i), a1 = nextNode(da, ra, i + 1);
          for (std::size_t j = 0; j < rb.size(); ++j) {
            const int v = rb[j];
            if (md_.pin[static_cast<std::size_t>(v)] >= 0 || !md_.isNear(u, v)) continue;
            // Priorities: v must fit between u's neighbours and u between v's.
            if (i > 0 && md_.P(ra[i - 1]) > md_.P(v)) continue;
            if (i + 1 < ra.size() && md_.P(ra[i + 1]) < md_.P(v)) continue;
            if (j > 0 && md_.P(rb[j - 1]) > md_.P(u)) continue;
            if (j + 1 < rb.size() && md_.P(rb[j + 1]) < md_.P(u)) continue;
            const int b0 = prevNode(db, rb, j), b1 = nextNode(db, rb, j + 1);
            const double new_a = s.cost[static_cast<std::size_t>(da)] - md_.C(a0, u) - md_.C(u, a1) - md_.H(u) + md_.C(a0, v) + md_.C(v, a1) + md_.H(v);
            const double new_b = s.cost[static_cast<std::size_t>(db)] - md_.C(b0, v) - md_.C(v, b1) - md_.H(v) + md_.C(b0, u) + md_.C(u, b1) + md_.H(u);
            if (accept(s, da, db, new_a, new_b)) {
              std::swap(ra[i], rb[j]);
              s.cost[static_cast<std::size_t>(da)] = new_a;
              setCost(s, db, new_b);
              any = true;
              break;
            }
          }
        }
      }
    }
    return any;
  }

  // 2-opt*: route a keeps a[0..i) and takes b[j..), route b keeps b[0..j) and takes a[i..).
  bool twoOptStar(Solution& s) {
    bool any = false;
    for (int da = 0; da < md_.k; ++da) {
      for (int db = da + 1; db < md_.k; ++db) {
        const auto& ra = s.routes[static_cast<std::size_t>(da)];
        const auto& rb = s.routes[static_cast<std::size_t>(db)];
        const auto pre = [&](int d, const std::vector<int>& r) {
          std::vector<double> p(r.size() + 1, 0.0);
          for (std::size_t q = 0; q < r.size(); ++q) p[q + 1] = p[q] + md_.C(prevNode(d, r, q), r[q]) + md_.H(r[q]);
          return p;
        };
        const auto tail = [&](const std::vector<int>& r) {  // legs and holds inside r[q..)
          std::vector<double> t(r.size() + 1, 0.0);
          for (std::size_t q = r.size(); q-- > 0;) t[q] = t[q + 1] + md_.H(r[q]) + (q + 1 < r.size() ? md_.C(r[q], r[q + 1]) : 0.0);
          return t;
        };
        const auto freeFrom = [&](const std::vector<int>& r) {  // smallest q with no pin in r[q..)
          std::size_t q = r.size();
          while (q > 0 && md_.pin[static_cast<std::size_t>(r[q - 1])] < 0) --q;
          return q;
        };
        const std::vector<double> pa = pre(da, ra), pb = pre(db, rb), ta = tail(ra), tb = tail(rb);
        const std::size_t fa = freeFrom(ra), fb = freeFrom(rb);
        const int ea = md_.endNode(da), eb = md_.endNode(db);
        bool done = false;
        for (std::size_t i = fa; i <= ra.size() && !done; ++i) {
          const int xa = prevNode(da, ra, i);
          for (std::size_t j = fb; j <= rb.size(); ++j) {
            if (i == ra.size() && j == rb.size()) continue;
            if (i == 0 && j == 0) continue;
            if (!(j == rb.size() || j == 0 || (i > 0 && md_.isNear(ra[i - 1], rb[j])) ||
                  (j > 0 && i < ra.size() && md_.isNear(rb[j - 1], ra[i])))) {
              continue;
            }
            // Priorities at the two new junctions.
            if (i > 0 && j < rb.size() && md_.P(ra[i - 1]) > md_.P(rb[j])) continue;
            if (j > 0 && i < ra.size() && md_.P(rb[j - 1]) > md_.P(ra[i])) continue;
            const int xb = prevNode(db, rb, j);
            const double new_a = pa[i] + (j < rb.size() ? md_.C(xa, rb[j]) + tb[j] + md_.C(rb.back(), ea) : md_.C(xa, ea));
            const double new_b = pb[j] + (i < ra.size() ? md_.C(xb, ra[i]) + ta[i] + md_.C(ra.back(), eb) : md_.C(xb, eb));
            if (accept(s, da, db, new_a, new_b)) {
              std::vector<int> na(ra.begin(), ra.begin() + static_cast<std::ptrdiff_t>(i));
              na.insert(na.end(), rb.begin() + static_cast<std::ptrdiff_t>(j), rb.end());
              std::vector<int> nb(rb.begin(), rb.begin() + static_cast<std::ptrdiff_t>(j));
              nb.insert(nb.end(), ra.begin() + static_cast<std::ptrdiff_t>(i), ra.end());
              s.routes[static_cast<std::size_t>(da)] = std::move(na);
              s.routes[static_cast<std::size_t>(db)] = std::move(nb);
              s.cost[static_cast<std::size_t>(da)] = md_.routeCost(da, s.routes[static_cast<std::size_t>(da)]);
              setCost(s, db, md_.routeCost(db, s.routes[static_cast<std::size_t>(db)]));
              any = done = true;
              break;
            }
          }
        }
      }
    }
    return any;
  }

  const Model& md_;
  detail::Rng rng_;
};

std::vector<std::vector<std::size_t>> toNodes(const MtspProblem& p, const Solution& s) {
  std::vector<std::vector<std::size_t>> out(s.routes.size());
  for (std::size_t d = 0; d < s.routes.size(); ++d) {
    for (int v : s.routes[d]) out[d].push_back(p.waypoints[static_cast<std::size_t>(v)]);
  }
  return out;
}

// The lower bound: the largest single-waypoint trip from a drone's start through the
// waypoint to its end (at the limits), or a drone's own start-to-finish flight; with one
// shared depot also the Held-Karp bound of one closed tour through everything, over K.
void lowerBound(const MtspProblem& p, const Model& md, const MtspOptions& o, MtspSummary& out) {
  double trip = 0.0;
  for (int v = 0; v < md.w; ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (int d = 0; d < md.k; ++d) {
      if (md.allowed(v, d)) best = std::min(best, md.C(md.startNode(d), v) + md.H(v) + md.C(v, md.endNode(d)));
    }
    trip = std::max(trip, best);
  }
  double pads = 0.0;
  for (int d = 0; d < md.k; ++d) pads = std::max(pads, md.C(md.startNode(d), md.endNode(d)));
  out.lower_bound = std::max(trip, pads);
  out.lower_bound_name = trip >= pads ? "farthest waypoint round trip" : "a drone's own start-to-finish flight";
  bool depot = o.lower_bound_iterations > 0 && md.w >= 3;
  for (const MtspDrone& d : p.drones) depot &= d.start == p.drones.front().start && d.end == RouteEnd::kReturnToStart;
  if (!depot) return;
  // K closed routes from one depot joined there are one closed walk through everything, no
  // shorter than the best tour (leg costs keep the triangle inequality): sum >= tour, so
  // the longest >= (tour + holds) / K. Priorities are relaxed.
  DistanceMatrix costs(static_cast<std::size_t>(md.w) + 1);
  const int dep = md.startNode(0);
  const auto idx = [&](std::size_t i) { return i == 0 ? dep : static_cast<int>(i) - 1; };
  for (std::size_t i = 0; i <= static_cast<std::size_t>(md.w); ++i) {
    for (std::size_t j = i + 1; j <= static_cast<std::size_t>(md.w); ++j) costs.set(i, j, md.C(idx(i), idx(j)));
  }
  TspOptions to;
  to.seed = o.seed;
  to.max_generations = 1;
  to.time_limit_s = 0.0;
  to.lower_bound_iterations = o.lower_bound_iterations;
  const TspSummary tour = solveTsp(TspProblem::closedTour(std::move(costs)), to);
  if (!tour.lower_bound_m) return;
  double holds = 0.0;
  for (int v = 0; v < md.w; ++v) holds += md.H(v);
  const double hk = (*tour.lower_bound_m + holds) / md.k;
  if (hk > out.lower_bound) {
    out.lower_bound = hk;
    out.lower_bound_name = "one route / K (Held-Karp bound of one tour, plus holds, over K)";
  }
}

}  // namespace

MtspSummary summarizeRoutes(const MtspProblem& p, const std::vector<std::vector<std::size_t>>& orders) {
  MtspSummary s;
  for (std::size_t d = 0; d < orders.size() && d < p.drones.size(); ++d) {
    const MtspDrone& dr = p.drones[d];
    MtspRoute r;
    r.order = orders[d];
    std::size_t prev = dr.start;
    const auto leg = [&](std::size_t a, std::size_t b) {
      const double len = p.distances(a, b);
      r.length_m += len;
      r.cost += p.legCost(len);
      r.flight_time_s += restToRestTime_s(len, p.v_max_mps, p.a_max_mps2);
    };
    for (std::size_t v : r.order) {
      leg(prev, v);
      const auto it = std::find(p.waypoints.begin(), p.waypoints.end(), v);
      const std::size_t i = static_cast<std::size_t>(it - p.waypoints.begin());
      if (it != p.waypoints.end() && !p.holds_s.empty()) {
        r.flight_time_s += p.holds_s[i];
        if (p.objective == MtspObjective::kMakespan) r.cost += p.holds_s[i];
      }
      prev = v;
    }
    if (dr.end == RouteEnd::kReturnToStart) leg(prev, dr.start);
    else if (dr.end == RouteEnd::kFixedFinish) leg(prev, dr.finish);
    s.longest_route_m = std::max(s.longest_route_m, r.length_m);
    s.makespan_s = std::max(s.makespan_s, r.flight_time_s);
    s.total_length_m += r.length_m;
    s.objective = std::max(s.objective, r.cost);
    s.routes.push_back(std::move(r));
  }
  return s;
}

bool isFeasibleAllocation(const MtspProblem& p, const std::vector<std::vector<std::size_t>>& orders) {
  if (orders.size() != p.drones.size()) return false;
  std::vector<int> count(p.waypoints.size(), 0);
  for (std::size_t d = 0; d < orders.size(); ++d) {
    int last = 0;
    for (std::size_t v : orders[d]) {
      const auto it = std::find(p.waypoints.begin(), p.waypoints.end(), v);
      if (it == p.waypoints.end()) return false;
      const std::size_t i = static_cast<std::size_t>(it - p.waypoints.begin());
      ++count[i];
      const int pr = p.priorities.empty() ? 1 : p.priorities[i];
      if (pr < last) return false;
      last = pr;
      if (!p.pinned.empty() && p.pinned[i] >= 0 && static_cast<std::size_t>(p.pinned[i]) != d) return false;
    }
  }
  return std::all_of(count.begin(), count.end(), [](int c) { return c == 1; });
}

MtspSummary solveMtsp(const MtspProblem& problem, const MtspOptions& options) {
  if (const std::string e = problem.validate(); !e.empty()) throw InputError("multiple TSP: " + e);
  if (const std::string e = options.validate(); !e.empty()) throw InputError("multiple TSP options: " + e);
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const Model md = buildModel(problem);
  Solver solver(md, options.seed);

  // The giant tour: the single-drone priority TSP from the first drone's start.
  std::vector<int> giant;
  if (md.w > 0) {
    DistanceMatrix costs(static_cast<std::size_t>(md.w) + 1);
    const int s0 = md.startNode(0);
    const auto idx = [&](std::size_t i) { return i == 0 ? s0 : static_cast<int>(i) - 1; };
    for (std::size_t i = 0; i <= static_cast<std::size_t>(md.w); ++i) {
      for (std::size_t j = i + 1; j <= static_cast<std::size_t>(md.w); ++j) costs.set(i, j, md.C(idx(i), idx(j)));
    }
    TspOptions to;
    to.seed = options.seed;
    to.time_limit_s = 0.0;
    std::vector<int> prios(md.prio.begin(), md.prio.end());
    const TspSummary tour = solveTsp(TspProblem::fromMatrix(std::move(costs), RouteEnd::kReturnToStart, prios), to);
    for (std::size_t v : tour.order) giant.push_back(static_cast<int>(v) - 1);
  }

  Solution best = solver.split(giant);
  solver.localSearch(best);
  MtspSummary out;
  int generations = 0;
  MtspTermination why = MtspTermination::kTrivial;
  if (md.w > 1 && md.k > 1) {
    const int pop_size = options.population > 0 ? options.population : 12;
    const int stagnation = options.stagnation_generations > 0 ? options.stagnation_generations : std::min(5000, std::max(1000, 40 * md.w));
    const int ruin = std::max(2, std::min(md.w / 4, 30));
    // The population: the best so far, heavily ruined copies of it and random insertions.
    std::vector<Solution> pop;
    const auto populate = [&] {
      pop.assign(1, best);
      for (int i = 1; i < pop_size; ++i) {
        Solution s = best;
        if (i % 2 == 1) {
          for (int r = 0; r < 3; ++r) solver.ruinRecreate(s, std::max(2, md.w / 2));
        } else {
          std::vector<int> all(static_cast<std::size_t>(md.w));
          std::iota(all.begin(), all.end(), 0);
          solver.rng().shuffle(all);
          s.routes.assign(static_cast<std::size_t>(md.k), {});
          solver.insertAll(s, all);
        }
        solver.localSearch(s);
        pop.push_back(std::move(s));
        if (better(pop.back(), best, md.eps)) best = pop.back();
      }
    };
    populate();
    // A converged population is rebuilt around the best (restarts) a few times before the end.
    const int restart_every = std::max(100, stagnation / 5);
    // A work budget that shrinks with the instance (a generation's local search costs about
    // w): large fleets keep improving by crumbs until the clock cuts them, which made the
    // result depend on the machine. The budget ends them the same way on every machine
    // (10 drones, 500 waypoints: 5000 generations, about 40 s here); small instances end
    // by stagnation long before it.
    const int budget = options.max_generations > 0 ? options.max_generations : std::clamp(2'500'000 / std::max(1, md.w), 2500, 50000);
    int since = 0;
    why = MtspTermination::kStagnation;
    while (true) {
      if (generations >= budget) {
        why = MtspTermination::kGenerationLimit;
        break;
      }
      if (since >= stagnation) break;
      if (options.time_limit_s > 0.0 && elapsed() > options.time_limit_s) {
        why = MtspTermination::kTimeLimit;
        break;
      }
      ++generations;
      const auto pick = [&] {
        const std::size_t a = solver.rng().below(pop.size()), b = solver.rng().below(pop.size());
        return better(pop[a], pop[b], md.eps) ? a : b;
      };
      const std::size_t pa = pick(), pb = pick();
      Solution child = generations % 3 == 0 ? best : solver.crossover(pop[pa], pop[pb]);
      solver.ruinRecreate(child, ruin);
      solver.localSearch(child);
      if (better(child, best, md.eps)) {
        best = child;
        since = 0;
      } else if (++since % restart_every == 0 && since < stagnation) {
        populate();
        continue;
      }
      // Replace the worst unless the child's objective is already in the population.
      bool dup = false;
      std::size_t worst = 0;
      for (std::size_t i = 0; i < pop.size(); ++i) {
        dup |= std::abs(pop[i].maxc - child.maxc) <= md.eps && std::abs(pop[i].total - child.total) <= md.eps;
        if (better(pop[worst], pop[i], md.eps)) worst = i;
      }
      if (!dup && better(child, pop[worst], md.eps)) pop[worst] = std::move(child);
    }
  }
  out = summarizeRoutes(problem, toNodes(problem, best));
  out.generations = generations;
  out.termination = why;
  lowerBound(problem, md, options, out);
  out.seconds = elapsed();
  return out;
}

}  // namespace cfplan::solvers
