// The roadmap: nodes at the mission points, along the edges of every obstacle's inflated
// bounding box (where shortest routes bend and where gaps between obstacles are) and at
// quasi-random free points; each node joined to its nearest neighbours where the segment is
// certified free. A segment is free when balls around points on it, each free of obstacles
// (the distance is 1-Lipschitz), cover it: node clearances are computed once, so most short
// edges need no query at all, and only stretches near obstacles are bisected.
#include "geometry/routes.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "geometry/detail/passage_search.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace cfplan::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Counters {
  std::size_t segment_checks = 0;
  std::size_t distance_queries = 0;
};

/// Clearance beyond the inflation radius, capped (bigger balls than the cap are not needed).
double clearance(const CollisionWorld& world, const Eigen::Vector3d& p, double inflation, double cap, Counters& c) {
  ++c.distance_queries;
  return world.pointDistance(p, inflation + cap) - inflation;
}

/// The ball cover of a segment whose end clearances are known.
bool coverSegment(const CollisionWorld& world, const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b, double rb,
                  double inflation, double resolution, Counters& c) {
  ++c.segment_checks;
  struct Piece {
    Eigen::Vector3d a, b;
    double ra, rb;
  };
  thread_local std::vector<Piece> stack;
  stack.clear();
  stack.push_back({a, b, ra, rb});
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    if (p.ra <= 0 || p.rb <= 0) return false;
    const double len = (p.b - p.a).norm();
    if (p.ra + p.rb >= len) continue;
    if (len < resolution) return false;
    const Eigen::Vector3d m = 0.5 * (p.a + p.b);
    const double rm = clearance(world, m, inflation, 0.5 * len, c);
    stack.push_back({m, p.b, rm, p.rb});
    stack.push_back({p.a, m, p.ra, rm});
  }
  return true;
}

/// The same for two points whose clearances are not known yet.
bool coverPoints(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double inflation, double resolution,
                 Counters& c) {
  const double cap = 0.5 * (b - a).norm() + resolution;
  return coverSegment(world, a, clearance(world, a, inflation, cap, c), b, clearance(world, b, inflation, cap, c), inflation, resolution, c);
}

double radicalInverse(std::uint64_t i, std::uint64_t base) {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= static_cast<double>(base);
    r += f * static_cast<double>(i % base);
    i /= base;
  }
  return r;
}

/// Point k of the 3-D Halton sequence (bases 2, 3, 5), offset by the seed.
Eigen::Vector3d halton(std::uint64_t seed, std::uint64_t k) {
  const std::uint64_t i = 1 + (seed % 1000003) * 104729 + k;
  return {radicalInverse(i, 2), radicalInverse(i, 3), radicalInverse(i, 5)};
}

/// Greedy line-of-sight shortcut of a sequence 0..last whose consecutive items see each
/// other: from each kept item, the farthest later item it sees, searched by doubling then
/// bisection (O(log n) checks per kept item instead of O(n) on long paths). Visibility along
/// a path is not monotone, so this may keep an item more than needed; every kept leg is
/// checked by `sees`.
template <class Sees>
std::vector<std::size_t> farthestVisible(std::size_t last, Sees sees) {
  std::vector<std::size_t> kept{0};
  std::size_t cur = 0;
  while (cur < last) {
    std::size_t seen = cur + 1;
    std::size_t step = 2, blocked = last + 1;
    while (true) {
      const std::size_t t = std::min(cur + step, last);
      if (t <= seen) break;
      if (sees(cur, t)) {
        seen = t;
        if (t == last) break;
        step *= 2;
      } else {
        blocked = t;
        break;
      }
    }
    while (blocked <= last && blocked - seen > 1) {
      const std::size_t mid = seen + (blocked - seen) / 2;
      if (sees(cur, mid)) {
        seen = mid;
      } else {
        blocked = mid;
      }
    }
    kept.push_back(seen);
    cur = seen;
  }
  return kept;
}

class Roadmap {
 public:
  Roadmap(const CollisionWorld& world, double inflation, std::optional<Workspace> workspace, const RouteOptions& o)
      : world_(world), inflation_(inflation), workspace_(std::move(workspace)), o_(o) {}

  /// Mission points always become nodes (unusable ones simply get no edges).
  void addPoint(const Eigen::Vector3d& p) { addNode(p, true); }

  /// A sampled node, kept only where the inflated sphere fits and inside the workspace.
  void addSample(const Eigen::Vector3d& p) { addNode(p, false); }

  /// Nodes along the edges of every obstacle's inflated bounds, clipped to the region the
  /// routes may use (`region_lo` .. `region_hi`).
  ///
  /// Bounded work: one mesh vertex at -32769 m made an edge 32 km long, 82 000 nodes at
  /// 0.4 m spacing and a roadmap that did not finish in a minute (connecting is quadratic in
  /// the nodes). Clipping to the region (the workspace when given) drops what no route can
  /// use, and at most kMaxNodesPerEdge nodes per edge keep a huge obstacle (or a region
  /// spanned by it when there is no workspace) from outweighing the rest: the spacing grows
  /// beyond bounds_spacing_m only on edges longer than 12.8 m, far beyond a room's
  /// furniture, where the free samples and repair rounds still fill in.
  void addBoundsNodes(const Eigen::Vector3d& region_lo, const Eigen::Vector3d& region_hi) {
    constexpr int kMaxNodesPerEdge = 32;
    const double grow = inflation_ + o_.bounds_margin_m;
    for (std::size_t i = 0; i < world_.size(); ++i) {
      const ObstacleInfo& info = world_.info(i);
      const Eigen::Vector3d lo = (info.bounds_min_W - Eigen::Vector3d::Constant(grow)).cwiseMax(region_lo);
      const Eigen::Vector3d hi = (info.bounds_max_W + Eigen::Vector3d::Constant(grow)).cwiseMin(region_hi);
      if (!(lo.array() <= hi.array()).all() || !lo.allFinite() || !hi.allFinite()) continue;  // outside the region
      for (int axis = 0; axis < 3; ++axis) {
        const double steps = std::ceil((hi[axis] - lo[axis]) / o_.bounds_spacing_m);
        const int n = std::clamp(static_cast<int>(std::min(steps, 1e6)), 1, kMaxNodesPerEdge);
        for (int corner = 0; corner < 4; ++corner) {  // the four box edges along `axis`
          Eigen::Vector3d p;
          const int a = (axis + 1) % 3, b = (axis + 2) % 3;
          p[a] = (corner & 1) ? hi[a] : lo[a];
          p[b] = (corner & 2) ? hi[b] : lo[b];
          // Corners belong to the x edges only, so that each is added once.
          for (int k = (axis == 0 ? 0 : 1); k <= (axis == 0 ? n : n - 1); ++k) {
            p[axis] = lo[axis] + (hi[axis] - lo[axis]) * k / n;
            addSample(clampToWorkspace(p));
          }
        }
      }
    }
  }

  void addFreeSamples(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int count, std::uint64_t stream) {
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d u = halton(o_.seed + stream, static_cast<std::uint64_t>(k));
      addSample(lo + u.cwiseProduct(hi - lo));
    }
  }

  /// Joins every node from `first` on to its nearest neighbours (older nodes get the new
  /// nodes as neighbours through the same symmetric edges).
  void connect(std::size_t first, std::size_t mission_points) {
    std::vector<std::pair<std::size_t, std::size_t>> candidates;
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t i = first; i < nodes_.size(); ++i) {
      if (clearance_[i] <= 0) continue;
      near.clear();
      for (std::size_t j = 0; j < nodes_.size(); ++j) {
        if (j != i && clearance_[j] > 0) near.emplace_back((nodes_[j] - nodes_[i]).squaredNorm(), j);
      }
      const std::size_t k = std::min(near.size(), static_cast<std::size_t>(o_.neighbours) * (i < mission_points ? 2 : 1));
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
      for (std::size_t n = 0; n < k; ++n) candidates.emplace_back(std::min(i, near[n].second), std::max(i, near[n].second));
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (const auto& [i, j] : candidates) addEdge(i, j);
  }

  /// An edge i-j where the segment is shown free (true also when it is already there).
  bool addEdge(std::size_t i, std::size_t j) {
    if (std::find_if(edges_[i].begin(), edges_[i].end(), [&](const auto& e) { return e.first == j; }) != edges_[i].end()) return true;
    if (clearance_[i] <= 0 || clearance_[j] <= 0 || !free(i, j, counters_)) return false;
    const double w = (nodes_[i] - nodes_[j]).norm();
    edges_[i].emplace_back(j, w);
    edges_[j].emplace_back(i, w);
    ++edge_count_;
    return true;
  }

  /// Joins the roadmap components that hold mission points to the one of the first usable
  /// point through the passage search, which succeeds wherever the sampling missed a narrow
  /// opening and otherwise shows (or, below its floor, fails to find) that none exists. Each
  /// route found is shortcut and added as a chain of nodes whose edges pass the same test
  /// as every other edge, so the certificate is the roadmap's.
  void connectPassages(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::size_t mission_points, RouteStats& stats) {
    if (o_.passage_max_cells == 0 || !((hi - lo).array() > 0).all() || !(hi - lo).allFinite()) return;
    std::size_t anchor = 0;
    while (anchor < mission_points && clearance_[anchor] <= 0) ++anchor;
    if (anchor >= mission_points) return;
    std::vector<std::size_t> comp = components();
    std::optional<detail::PassageSearch> search;
    // One search per component (its points are all alike); components are renumbered as
    // chains join them, so they are remembered by a point.
    std::vector<std::size_t> tried;
    for (std::size_t j = anchor + 1; j < mission_points; ++j) {
      if (clearance_[j] <= 0 || comp[j] == comp[anchor]) continue;
      if (std::any_of(tried.begin(), tried.end(), [&](std::size_t k) { return comp[k] == comp[j]; })) continue;
      tried.push_back(j);
      if (!search) {
        detail::PassageOptions po;
        po.floor_m = o_.passage_floor_m;
        po.margin_m = 0.6 * o_.resolution_m;
        po.max_cells = o_.passage_max_cells;
        po.seal_edge_m = 0.7 * inflation_;
        search.emplace([this](const Eigen::Vector3d& p, double cap) { return clearance(world_, p, inflation_, cap, counters_); },
                       [this](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return coverPoints(world_, a, b, inflation_, o_.resolution_m, counters_); }, lo, hi, po);
      }
      ++stats.passage_searches;
      const detail::PassageResult found = search->connect(nodes_[j], nodes_[anchor]);
      if (found.outcome == detail::PassageOutcome::kNoPassage) ++stats.passages_disproven;
      if (found.outcome != detail::PassageOutcome::kFound) continue;
      if (addChain(smooth(found.line), j, anchor)) {
        ++stats.passages_found;
        comp = components();
      }
    }
    if (search) stats.passage_cells = search->cellCount();
  }

  bool free(std::size_t i, std::size_t j, Counters& c) const {
    return coverSegment(world_, nodes_[i], clearance_[i], nodes_[j], clearance_[j], inflation_, o_.resolution_m, c);
  }

  /// Connected component of every node.
  std::vector<std::size_t> components() const {
    std::vector<std::size_t> comp(nodes_.size(), kNone);
    std::size_t next = 0;
    for (std::size_t s = 0; s < nodes_.size(); ++s) {
      if (comp[s] != kNone) continue;
      std::vector<std::size_t> stack{s};
      comp[s] = next;
      while (!stack.empty()) {
        const std::size_t u = stack.back();
        stack.pop_back();
        for (const auto& [v, w] : edges_[u]) {
          if (comp[v] == kNone) {
            comp[v] = next;
            stack.push_back(v);
          }
        }
      }
      ++next;
    }
    return comp;
  }

  /// Shortest-path predecessors from `source` (kNone where unreachable).
  std::vector<std::size_t> dijkstra(std::size_t source) const {
    std::vector<double> dist(nodes_.size(), kInf);
    std::vector<std::size_t> prev(nodes_.size(), kNone);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[source] = 0;
    open.emplace(0.0, source);
    while (!open.empty()) {
      const auto [d, u] = open.top();
      open.pop();
      if (d > dist[u]) continue;
      for (const auto& [v, w] : edges_[u]) {
        // Ties broken by the node index keep the result independent of edge order.
        // (Only through positive-length edges: a zero-length edge between coincident
        // points, e.g. a fixed finish on the start, would let two ties point at each other.)
        if (d + w < dist[v] || (w > 0.0 && d + w == dist[v] && u < prev[v])) {
          if (d + w < dist[v]) open.emplace(d + w, v);
          dist[v] = d + w;
          prev[v] = u;
        }
      }
    }
    return prev;
  }

  /// Greedy line-of-sight shortcut of a node path (relax() pulls the rest taut).
  /// `seen` remembers the node pairs shown free or not: the all-pairs matrix asks about the
  /// same few bends (the nodes round an obstacle's corners) for many pairs.
  std::vector<Eigen::Vector3d> shortcut(const std::vector<std::size_t>& path, Counters& c,
                                        std::unordered_map<std::uint64_t, bool>& seen) const {
    auto sees = [&](std::size_t a, std::size_t b) {
      const std::uint64_t lo = std::min(path[a], path[b]), hi = std::max(path[a], path[b]);
      const auto [it, added] = seen.try_emplace(lo << 32 | hi, false);
      if (added) it->second = free(path[a], path[b], c);
      return it->second;
    };
    std::vector<Eigen::Vector3d> out;
    for (std::size_t k : farthestVisible(path.size() - 1, sees)) {
      out.push_back(nodes_[path[k]]);
    }
    return out;
  }

  /// Pulls the polyline taut: each inner vertex moves towards the chord of its neighbours
  /// as far as both legs stay free (halving the move until they do), then vertices whose
  /// neighbours see each other are dropped. Roadmap routes bend at sampled nodes; this
  /// brings the bends onto the inflated obstacles.
  std::vector<Eigen::Vector3d> relax(std::vector<Eigen::Vector3d> line, Counters& c) const {
    if (line.size() < 3) return line;
    // Moved vertices keep this much room beyond the inflation: legs that graze the inflated
    // obstacles would need many small balls to be shown free.
    std::vector<double> room(line.size());
    for (std::size_t k = 0; k < line.size(); ++k) room[k] = clearance(world_, line[k], inflation_, kBallCap_m, c);
    for (int pass = 0; pass < o_.relax_passes; ++pass) {
      bool moved = false;
      for (std::size_t k = 1; k + 1 < line.size(); ++k) {
        const Eigen::Vector3d a = line[k - 1], b = line[k + 1];
        const Eigen::Vector3d ab = b - a;
        const double s = std::clamp(ab.squaredNorm() > 0 ? (line[k] - a).dot(ab) / ab.squaredNorm() : 0.0, 0.0, 1.0);
        const Eigen::Vector3d target = a + s * ab;
        for (double f = 1.0; f >= 1.0 / 64; f *= 0.25) {
          const Eigen::Vector3d p = line[k] + f * (target - line[k]);
          if ((p - line[k]).norm() < 5 * o_.resolution_m) break;
          if (workspace_ && !workspace_->contains(p)) continue;
          const double rp = clearance(world_, p, inflation_, kBallCap_m, c);
          if (rp <= o_.relax_margin_m) continue;
          const double m = o_.relax_margin_m;
          if (coverSegment(world_, a, room[k - 1] - m, p, rp - m, inflation_ + m, o_.resolution_m, c) &&
              coverSegment(world_, p, rp - m, b, room[k + 1] - m, inflation_ + m, o_.resolution_m, c)) {
            line[k] = p;
            room[k] = rp;
            moved = true;
            break;
          }
        }
      }
      for (std::size_t k = 1; k + 1 < line.size();) {
        if (coverSegment(world_, line[k - 1], room[k - 1] - o_.relax_margin_m, line[k + 1], room[k + 1] - o_.relax_margin_m,
                         inflation_ + o_.relax_margin_m, o_.resolution_m, c)) {
          line.erase(line.begin() + static_cast<std::ptrdiff_t>(k));
          room.erase(room.begin() + static_cast<std::ptrdiff_t>(k));
        } else {
          ++k;
        }
      }
      if (!moved) break;
    }
    return line;
  }

  /// The passage search's polyline (staircase-like: cell centres and face patches) cut
  /// short wherever a straight leg is certified free.
  std::vector<Eigen::Vector3d> smooth(const std::vector<Eigen::Vector3d>& line) {
    std::vector<double> room(line.size());
    for (std::size_t k = 0; k < line.size(); ++k) room[k] = clearance(world_, line[k], inflation_, kBallCap_m, counters_);
    std::vector<Eigen::Vector3d> out;
    for (std::size_t k : farthestVisible(line.size() - 1, [&](std::size_t a, std::size_t b) {
           return coverSegment(world_, line[a], room[a], line[b], room[b], inflation_, o_.resolution_m, counters_);
         })) {
      out.push_back(line[k]);
    }
    return out;
  }

  /// The inner vertices of `line` (which runs from node `from` to node `to`) as new nodes,
  /// each leg an edge once shown free, then joined to their neighbours like any node.
  bool addChain(const std::vector<Eigen::Vector3d>& line, std::size_t from, std::size_t to) {
    const std::size_t first = nodes_.size();
    for (std::size_t k = 1; k + 1 < line.size(); ++k) {
      nodes_.push_back(line[k]);
      clearance_.push_back(clearance(world_, line[k], inflation_, kBallCap_m, counters_));
      edges_.emplace_back();
    }
    bool joined = true;
    std::size_t prev = from;
    for (std::size_t k = 1; k < line.size(); ++k) {
      const std::size_t next = k + 1 < line.size() ? first + k - 1 : to;
      joined = addEdge(prev, next) && joined;
      prev = next;
    }
    connect(first, 0);
    return joined;
  }

  const Eigen::Vector3d& node(std::size_t i) const { return nodes_[i]; }
  std::size_t nodeCount() const { return nodes_.size(); }
  std::size_t edgeCount() const { return edge_count_; }
  const Counters& counters() const { return counters_; }
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

 private:
  void addNode(const Eigen::Vector3d& p, bool always) {
    const bool in_workspace = !workspace_ || workspace_->contains(p);
    if (!always && !in_workspace) return;
    const double c = clearance(world_, p, inflation_, kBallCap_m, counters_);
    if (!always && c <= o_.resolution_m) return;
    nodes_.push_back(p);
    clearance_.push_back(always && !in_workspace ? 0.0 : c);
    edges_.emplace_back();
  }

  Eigen::Vector3d clampToWorkspace(const Eigen::Vector3d& p) const {
    if (!workspace_) return p;
    return p.cwiseMax(workspace_->min_W).cwiseMin(workspace_->max_W);
  }

  static constexpr double kBallCap_m = 2.0;
  const CollisionWorld& world_;
  double inflation_;
  std::optional<Workspace> workspace_;
  RouteOptions o_;
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<double> clearance_;
  std::vector<std::vector<std::pair<std::size_t, double>>> edges_;
  std::size_t edge_count_ = 0;
  Counters counters_;
};

double polylineLength(const std::vector<Eigen::Vector3d>& line) {
  double l = 0;
  for (std::size_t k = 1; k < line.size(); ++k) l += (line[k] - line[k - 1]).norm();
  return l;
}

}  // namespace

std::vector<Eigen::Vector3d> RouteMap::path(std::size_t i, std::size_t j) const {
  const std::size_t n = size();
  if (i >= n || j >= n) return {};
  if (i == j) return {points_[i]};
  if (i < j) return paths_[i * n + j];
  std::vector<Eigen::Vector3d> p = paths_[j * n + i];
  std::reverse(p.begin(), p.end());
  return p;
}

bool RouteMap::reachable(std::size_t i, std::size_t j) const { return std::isfinite(distance(i, j)); }

std::vector<std::size_t> RouteMap::unreachableFrom(std::size_t origin) const {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < size(); ++j) {
    if (j != origin && !reachable(origin, j)) out.push_back(j);
  }
  return out;
}

RouteMap buildRoutes(const CollisionWorld& world, std::vector<Eigen::Vector3d> points, double inflation_m,
                     std::optional<Workspace> workspace, const RouteOptions& options) {
  const std::size_t n = points.size();
  Roadmap map(world, inflation_m, workspace, options);
  for (const auto& p : points) map.addPoint(p);

  Eigen::Vector3d lo, hi;
  if (workspace) {
    lo = workspace->min_W;
    hi = workspace->max_W;
  } else {
    Eigen::Vector3d plo = Eigen::Vector3d::Constant(kInf), phi = Eigen::Vector3d::Constant(-kInf);
    for (const auto& p : points) {
      plo = plo.cwiseMin(p);
      phi = phi.cwiseMax(p);
    }
    lo = world.boundsMin().cwiseMin(plo);
    hi = world.boundsMax().cwiseMax(phi);
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(inflation_m + 0.5);
    lo -= pad;
    hi += pad;
    if (!points.empty()) {
      // No route detours further than this from the mission's points: a far-off obstacle
      // (a stray vertex at -32769 m) must not spread the samples over kilometres.
      const double reach = std::max(10.0, (phi - plo).maxCoeff());
      lo = lo.cwiseMax(plo - Eigen::Vector3d::Constant(reach));
      hi = hi.cwiseMin(phi + Eigen::Vector3d::Constant(reach));
    }
  }
  if (!world.empty()) {
    map.addBoundsNodes(lo, hi);
    map.addFreeSamples(lo, hi, options.free_samples, 0);
  }
  map.connect(0, n);

  // Points cut off from the first by the sampling rather than by the obstacles get denser
  // nodes around them, in growing cubes.
  for (int round = 0; round < options.repair_rounds && !world.empty() && n > 1; ++round) {
    const auto comp = map.components();
    std::vector<std::size_t> cut_off;
    for (std::size_t j = 1; j < n; ++j) {
      if (comp[j] != comp[0]) cut_off.push_back(j);
    }
    if (cut_off.empty()) break;
    if (cut_off.size() * 2 > n) cut_off.push_back(0);  // perhaps the first one is the stranded one
    const std::size_t first_new = map.nodeCount();
    const double half = 0.5 * std::pow(2.0, round);
    for (std::size_t j : cut_off) {
      Eigen::Vector3d a = points[j] - Eigen::Vector3d::Constant(half), b = points[j] + Eigen::Vector3d::Constant(half);
      if (workspace) {
        a = a.cwiseMax(workspace->min_W);
        b = b.cwiseMin(workspace->max_W);
      }
      map.addFreeSamples(a, b, options.repair_samples, 1 + static_cast<std::uint64_t>(round) * 7919 + j);
    }
    map.connect(first_new, n);
  }

  RouteMap out;
  if (!world.empty() && n > 1) map.connectPassages(lo, hi, n, out.stats_);
  out.points_ = points;
  out.distances_ = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n), kInf);
  out.paths_.assign(n * n, {});
  const auto comp = map.components();
  // Rows on the shared pool; each worker keeps its own counters and cache of segment tests.
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : 0u;
  const unsigned workers = workerCount(n, threads);
  std::vector<Counters> counters(workers);
  std::vector<std::unordered_map<std::uint64_t, bool>> seen(workers);
  forEachIndexOnWorkers(n, threads, [&](std::size_t i, unsigned worker) {
    out.distances_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 0.0;
    bool any = false;
    for (std::size_t j = i + 1; j < n; ++j) any = any || comp[j] == comp[i];
    if (!any) return;
    const auto prev = map.dijkstra(i);
    for (std::size_t j = i + 1; j < n; ++j) {
      if (comp[j] != comp[i]) continue;
      std::vector<std::size_t> nodes;
      for (std::size_t v = j; v != Roadmap::kNone && nodes.size() <= prev.size(); v = prev[v]) nodes.push_back(v);
      if (nodes.size() > prev.size()) throw LogicError("buildRoutes: the shortest-path tree has a cycle");
      std::reverse(nodes.begin(), nodes.end());
      auto line = map.relax(map.shortcut(nodes, counters[worker], seen[worker]), counters[worker]);
      const double length = polylineLength(line);
      out.distances_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = length;
      out.distances_(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = length;
      out.paths_[i * n + j] = std::move(line);
    }
  });
  out.stats_.nodes = map.nodeCount();
  out.stats_.edges = map.edgeCount();
  out.stats_.roadmap_queries = map.counters().distance_queries;
  out.stats_.segment_checks = map.counters().segment_checks;
  out.stats_.distance_queries = map.counters().distance_queries;
  for (const auto& c : counters) {
    out.stats_.segment_checks += c.segment_checks;
    out.stats_.distance_queries += c.distance_queries;
  }
  return out;
}

bool segmentFree(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double inflation_m,
                 double resolution_m) {
  Counters c;
  return coverPoints(world, a, b, inflation_m, resolution_m, c);
}

}  // namespace cfplan::geometry
