#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "solvers/tsp_search.hpp"

namespace cfplan::solvers::detail {
namespace {

}  // namespace

Eax::Eax(const TspModel& model)
    : m_(model),
      rem_a_(2 * static_cast<std::size_t>(model.n)),
      rem_b_(2 * static_cast<std::size_t>(model.n)),
      cnt_a_(static_cast<std::size_t>(model.n)),
      cnt_b_(static_cast<std::size_t>(model.n)),
      path_pos_(2 * static_cast<std::size_t>(model.n), -1),
      touch_stamp_(static_cast<std::size_t>(model.n), 0),
      link_(2 * static_cast<std::size_t>(model.n)),
      end_segment_(static_cast<std::size_t>(model.n)),
      end_stamp_(static_cast<std::size_t>(model.n), 0),
      in_u_stamp_(static_cast<std::size_t>(model.n), 0) {}

int Eax::prepare(const Tour& a, const Tour& b, Rng& rng) {
  a_ = &a;
  const int n = m_.n;
  cycle_nodes_.clear();
  cycle_start_.assign(1, 0);
  // Edges of A not in B and of B not in A, per node.
  std::vector<int> active;
  for (int v = 0; v < n; ++v) {
    const std::size_t s = static_cast<std::size_t>(v);
    const int ap = a.pred(v), as = a.succ(v), bp = b.pred(v), bs = b.succ(v);
    cnt_a_[s] = cnt_b_[s] = 0;
    for (int w : {ap, as})
      if (w != bp && w != bs) rem_a_[2 * s + static_cast<std::size_t>(cnt_a_[s]++)] = w;
    for (int w : {bp, bs})
      if (w != ap && w != as) rem_b_[2 * s + static_cast<std::size_t>(cnt_b_[s]++)] = w;
    if (cnt_a_[s] != cnt_b_[s]) throw LogicError("EAX: unbalanced AB graph");
    if (cnt_a_[s] > 0) active.push_back(v);
  }
  const auto take = [&](std::vector<int>& rem, std::vector<int>& cnt, int u, int w) {
    const std::size_t s = static_cast<std::size_t>(u);
    for (int k = 0; k < cnt[s]; ++k) {
      if (rem[2 * s + static_cast<std::size_t>(k)] == w) {
        rem[2 * s + static_cast<std::size_t>(k)] = rem[2 * s + static_cast<std::size_t>(cnt[s] - 1)];
        --cnt[s];
        return;
      }
    }
    throw LogicError("EAX: edge missing from the AB graph");
  };
  std::vector<int> path;
  while (!active.empty()) {
    const std::size_t pick = static_cast<std::size_t>(rng.below(active.size()));
    const int v0 = active[pick];
    if (cnt_a_[static_cast<std::size_t>(v0)] == 0) {
      active[pick] = active.back();
      active.pop_back();
      continue;
    }
    path.assign(1, v0);
    path_pos_[2 * static_cast<std::size_t>(v0)] = 0;
    while (!path.empty()) {
      const int k = static_cast<int>(path.size()) - 1;
      const int cur = path.back();
      const std::size_t sc = static_cast<std::size_t>(cur);
      const bool use_a = k % 2 == 0;
      auto& rem = use_a ? rem_a_ : rem_b_;
      auto& cnt = use_a ? cnt_a_ : cnt_b_;
      if (cnt[sc] == 0) {
        if (k != 0) throw LogicError("EAX: AB walk is stuck");
        path_pos_[2 * sc] = -1;
        path.clear();
        break;
      }
      const int w = rem[2 * sc + static_cast<std::size_t>(cnt[sc] == 1 ? 0 : rng.below(2))];
      take(rem, cnt, cur, w);
      take(rem, cnt, w, cur);
      path.push_back(w);
      const int kw = k + 1;
      const std::size_t slot = 2 * static_cast<std::size_t>(w) + static_cast<std::size_t>(kw % 2);
      const int j = path_pos_[slot];
      if (j < 0) {
        path_pos_[slot] = kw;
        continue;
      }
      // Closed an alternating cycle path[j .. kw]; store it with an A edge first.
      const int first = j % 2 == 0 ? j : j + 1;
      for (int i = first; i < first + (kw - j); ++i) {
        const int idx = j + ((i - j) % (kw - j));
        cycle_nodes_.push_back(path[static_cast<std::size_t>(idx)]);
      }
      cycle_start_.push_back(static_cast<int>(cycle_nodes_.size()));
      for (int i = j + 1; i < kw; ++i) {
        path_pos_[2 * static_cast<std::size_t>(path[static_cast<std::size_t>(i)]) + static_cast<std::size_t>(i % 2)] = -1;
      }
      path.resize(static_cast<std::size_t>(j) + 1);
    }
  }
  return static_cast<int>(cycle_start_.size()) - 1;
}

void Eax::touch(int v) {
  const std::size_t s = static_cast<std::size_t>(v);
  if (touch_stamp_[s] == stamp_) return;
  touch_stamp_[s] = stamp_;
  touched_.push_back(v);
  link_[2 * s] = a_->pred(v);
  link_[2 * s + 1] = a_->succ(v);
}

void Eax::removeEdge(int a, int b) {
  touch(a);
  touch(b);
  for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    int* l = &link_[2 * static_cast<std::size_t>(x)];
    if (l[0] == y) l[0] = -1;
    else if (l[1] == y) l[1] = -1;
    else throw LogicError("EAX: edge to remove is not in the child");
  }
  delta_ -= m_.c(a, b);
}

void Eax::addEdge(int a, int b) {
  touch(a);
  touch(b);
  for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    int* l = &link_[2 * static_cast<std::size_t>(x)];
    if (l[0] == -1) l[0] = y;
    else if (l[1] == -1) l[1] = y;
    else throw LogicError("EAX: node already has two edges");
  }
  delta_ += m_.c(a, b);
}

void Eax::neighboursOf(int v, int out[2]) const {
  const std::size_t s = static_cast<std::size_t>(v);
  if (touch_stamp_[s] != stamp_) {
    out[0] = a_->pred(v);
    out[1] = a_->succ(v);
    return;
  }
  out[0] = link_[2 * s];
  out[1] = link_[2 * s + 1];
}

// Splits A's array at the removed edges and walks the segments through the added edges to
// label every segment with its subtour.
void Eax::rebuild() {
  const Tour& a = *a_;
  const int n = a.n();
  cuts_.clear();
  for (int v : touched_) {
    const int s = a.succ(v);
    const int* l = &link_[2 * static_cast<std::size_t>(v)];
    if (l[0] != s && l[1] != s) cuts_.push_back(a.pos[static_cast<std::size_t>(v)]);
  }
  std::sort(cuts_.begin(), cuts_.end());
  const int r = static_cast<int>(cuts_.size());
  seg_subtour_.assign(static_cast<std::size_t>(r), -1);
  subtour_size_.clear();
  if (r == 0) {
    subtour_size_.push_back(n);
    return;
  }
  const auto seg_first = [&](int s) { return a.order[static_cast<std::size_t>((cuts_[static_cast<std::size_t>(s)] + 1) % n)]; };
  const auto seg_last = [&](int s) { return a.order[static_cast<std::size_t>(cuts_[static_cast<std::size_t>((s + 1) % r)])]; };
  const auto seg_len = [&](int s) {
    return (cuts_[static_cast<std::size_t>((s + 1) % r)] - cuts_[static_cast<std::size_t>(s)] + n - 1) % n + 1;
  };
  ++end_gen_;
  for (int s = 0; s < r; ++s) {
    for (int x : {seg_first(s), seg_last(s)}) {
      end_stamp_[static_cast<std::size_t>(x)] = end_gen_;
      end_segment_[static_cast<std::size_t>(x)] = s;
    }
  }
  // The edge that leaves a segment at its end node `x`: the link that is not inside the segment.
  const auto leave = [&](int s, int x, int came_from) {
    const int* l = &link_[2 * static_cast<std::size_t>(x)];
    int inner = came_from;  // a one-node segment: the other link than the one we came by
    if (seg_first(s) != seg_last(s)) inner = x == seg_last(s) ? a.pred(x) : a.succ(x);
    return l[0] == inner ? l[1] : l[0];
  };
  for (int s0 = 0; s0 < r; ++s0) {
    if (seg_subtour_[static_cast<std::size_t>(s0)] >= 0) continue;
    const int id = static_cast<int>(subtour_size_.size());
    subtour_size_.push_back(0);
    int s = s0;
    int exit = seg_last(s0);
    int came_from = link_[2 * static_cast<std::size_t>(exit) + 1];
    for (int guard = 0; guard <= r; ++guard) {
      seg_subtour_[static_cast<std::size_t>(s)] = id;
      subtour_size_.back() += seg_len(s);
      const int y = leave(s, exit, came_from);
      // Added edges join segment ends, so y ends a segment.
      if (end_stamp_[static_cast<std::size_t>(y)] != end_gen_) throw LogicError("EAX: added edge misses a segment end");
      const int t = end_segment_[static_cast<std::size_t>(y)];
      if (t == s0) break;
      if (seg_subtour_[static_cast<std::size_t>(t)] >= 0) throw LogicError("EAX: segment walk revisits a segment");
      came_from = exit;
      exit = y == seg_first(t) ? seg_last(t) : seg_first(t);
      s = t;
    }
  }
}

void Eax::makeChild(int cycle, ChildEdges& child) { makeChild(std::vector<int>{cycle}, child); }

void Eax::makeChild(const std::vector<int>& cycles, ChildEdges& child) {
  ++stamp_;
  touched_.clear();
  delta_ = 0.0;
  // AB-cycles are edge-disjoint, so all A edges can go before any B edge comes in.
  for (int pass = 0; pass < 2; ++pass) {
    for (int cycle : cycles) {
      const int b = cycle_start_[static_cast<std::size_t>(cycle)];
      const int len = cycle_start_[static_cast<std::size_t>(cycle) + 1] - b;
      for (int i = pass; i < len; i += 2) {
        const int u = cycle_nodes_[static_cast<std::size_t>(b + i)];
        const int w = cycle_nodes_[static_cast<std::size_t>(b + (i + 1) % len)];
        if (pass == 0) removeEdge(u, w);
        else addEdge(u, w);
      }
    }
  }
  const Tour& a = *a_;
  const int n = a.n();
  for (;;) {
    rebuild();
    const int count = static_cast<int>(subtour_size_.size());
    if (count <= 1) break;
    const int u_id = static_cast<int>(std::min_element(subtour_size_.begin(), subtour_size_.end()) - subtour_size_.begin());
    const int r = static_cast<int>(cuts_.size());
    ++in_u_gen_;
    for (int s = 0; s < r; ++s) {
      if (seg_subtour_[static_cast<std::size_t>(s)] != u_id) continue;
      const int p0 = cuts_[static_cast<std::size_t>(s)] + 1;
      const int slen = (cuts_[static_cast<std::size_t>((s + 1) % r)] - p0 + 2 * n) % n + 1;
      for (int k = 0; k < slen; ++k) in_u_stamp_[static_cast<std::size_t>(a.order[static_cast<std::size_t>((p0 + k) % n)])] = in_u_gen_;
    }
    const auto outside = [&](int v) { return in_u_stamp_[static_cast<std::size_t>(v)] != in_u_gen_; };
    double best = std::numeric_limits<double>::infinity();
    int bu = -1, buu = -1, bv = -1, bvv = -1;
    const auto consider = [&](int u, const int nu[2], int v) {
      int nv[2];
      neighboursOf(v, nv);
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          const double d = m_.c(u, v) + m_.c(nu[i], nv[j]) - m_.c(u, nu[i]) - m_.c(v, nv[j]);
          if (d < best) {
            best = d;
            bu = u;
            buu = nu[i];
            bv = v;
            bvv = nv[j];
          }
        }
      }
    };
    // Nodes of the smallest subtour: its segments, as runs of A's array.
    for (int pass = 0; pass < 2 && bu < 0; ++pass) {
      for (int s = 0; s < r; ++s) {
        if (seg_subtour_[static_cast<std::size_t>(s)] != u_id) continue;
        const int p0 = cuts_[static_cast<std::size_t>(s)] + 1;
        const int p1 = cuts_[static_cast<std::size_t>((s + 1) % r)];
        const int slen = (p1 - p0 + 2 * n) % n + 1;
        for (int k = 0; k < slen; ++k) {
          const int u = a.order[static_cast<std::size_t>((p0 + k) % n)];
          int nu[2];
          neighboursOf(u, nu);
          if (pass == 0) {
            for (int v : m_.neighbours[static_cast<std::size_t>(u)])
              if (outside(v)) consider(u, nu, v);
          } else {
            // No candidate left the subtour: fall back to every node outside it.
            for (int v = 0; v < n; ++v)
              if (outside(v)) consider(u, nu, v);
          }
        }
      }
    }
    if (bu < 0) throw LogicError("EAX: no merge found for a subtour");
    removeEdge(bu, buu);
    removeEdge(bv, bvv);
    addEdge(bu, bv);
    addEdge(buu, bvv);
  }
  // The child as a difference to A.
  child.removed.clear();
  child.added.clear();
  child.delta = delta_;
  for (int v : touched_) {
    const int* l = &link_[2 * static_cast<std::size_t>(v)];
    for (int w : {a.pred(v), a.succ(v)})
      if (v < w && l[0] != w && l[1] != w) child.removed.emplace_back(v, w);
    for (int k = 0; k < 2; ++k)
      if (v < l[k] && !isAEdge(v, l[k])) child.added.emplace_back(v, l[k]);
  }
}

void Eax::apply(Tour& a, const ChildEdges& child) const {
  const int n = a.n();
  std::vector<int> link(2 * static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) {
    link[2 * static_cast<std::size_t>(v)] = a.pred(v);
    link[2 * static_cast<std::size_t>(v) + 1] = a.succ(v);
  }
  const auto replace = [&](int v, int from, int to) {
    auto* l = &link[2 * static_cast<std::size_t>(v)];
    if (l[0] == from) l[0] = to;
    else if (l[1] == from) l[1] = to;
    else throw LogicError("EAX: link to replace is missing");
  };
  for (const auto& [u, w] : child.removed) {
    replace(u, w, -1);
    replace(w, u, -1);
  }
  for (const auto& [u, w] : child.added) {
    replace(u, -1, w);
    replace(w, -1, u);
  }
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  int prev = -1, cur = 0;
  for (int k = 0; k < n; ++k) {
    order.push_back(cur);
    const int* l = &link[2 * static_cast<std::size_t>(cur)];
    const int next = l[0] != prev ? l[0] : l[1];
    prev = cur;
    cur = next;
  }
  if (cur != 0) throw LogicError("EAX: child is not a Hamiltonian cycle");
  a.order = std::move(order);
}

}  // namespace cfplan::solvers::detail
