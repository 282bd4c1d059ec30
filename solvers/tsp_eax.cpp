#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "solvers/tsp_search.hpp"

namespace cfplan::solvers::detail {
namespace {

bool sameEdge(const std::pair<int, int>& e, int a, int b) {
  return (e.first == a && e.second == b) || (e.first == b && e.second == a);
}

void dropEdge(std::vector<std::pair<int, int>>& edges, int a, int b) {
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (sameEdge(edges[i], a, b)) {
      edges[i] = edges.back();
      edges.pop_back();
      return;
    }
  }
  throw LogicError("EAX: edge to drop is not in the list");
}

bool hasEdge(const std::vector<std::pair<int, int>>& edges, int a, int b) {
  return std::any_of(edges.begin(), edges.end(), [&](const auto& e) { return sameEdge(e, a, b); });
}

}  // namespace

Eax::Eax(const TspModel& model)
    : m_(model),
      rem_a_(2 * static_cast<std::size_t>(model.n)),
      rem_b_(2 * static_cast<std::size_t>(model.n)),
      cnt_a_(static_cast<std::size_t>(model.n)),
      cnt_b_(static_cast<std::size_t>(model.n)),
      path_pos_(2 * static_cast<std::size_t>(model.n), -1),
      mark_stamp_(static_cast<std::size_t>(model.n), 0),
      added_stamp_(static_cast<std::size_t>(model.n), 0),
      added_partner_(2 * static_cast<std::size_t>(model.n)),
      added_count_(static_cast<std::size_t>(model.n)) {}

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

void Eax::mark(int v) { mark_stamp_[static_cast<std::size_t>(v)] = stamp_; }

void Eax::removeEdge(int a, int b) {
  if (hasEdge(child_->added, a, b)) dropEdge(child_->added, a, b);
  else child_->removed.emplace_back(a, b);
  child_->delta -= m_.c(a, b);
  mark(a);
  mark(b);
}

void Eax::addEdge(int a, int b) {
  if (hasEdge(child_->removed, a, b)) dropEdge(child_->removed, a, b);
  else child_->added.emplace_back(a, b);
  child_->delta += m_.c(a, b);
  mark(a);
  mark(b);
}

int Eax::segmentOf(int position) const {
  const auto it = std::lower_bound(cuts_.begin(), cuts_.end(), position);
  const int s = static_cast<int>(it - cuts_.begin()) - 1;
  return s < 0 ? static_cast<int>(cuts_.size()) - 1 : s;
}

void Eax::neighboursOf(int v, int out[2]) const {
  const Tour& a = *a_;
  if (mark_stamp_[static_cast<std::size_t>(v)] != stamp_) {
    out[0] = a.pred(v);
    out[1] = a.succ(v);
    return;
  }
  int k = 0;
  for (int w : {a.pred(v), a.succ(v)})
    if (!hasEdge(child_->removed, v, w)) out[k++] = w;
  for (const auto& e : child_->added) {
    if (e.first == v) out[k++] = e.second;
    else if (e.second == v) out[k++] = e.first;
  }
  if (k != 2) throw LogicError("EAX: child is not 2-regular");
}

// Splits A's array at the removed edges and walks the segments through the added edges to
// label every segment with its subtour.
void Eax::rebuild() {
  const Tour& a = *a_;
  const int n = a.n();
  cuts_.clear();
  for (const auto& [u, w] : child_->removed) {
    const int pu = a.pos[static_cast<std::size_t>(u)];
    const int pw = a.pos[static_cast<std::size_t>(w)];
    cuts_.push_back((pu + 1) % n == pw ? pu : pw);
  }
  std::sort(cuts_.begin(), cuts_.end());
  ++added_gen_;
  for (const auto& [u, w] : child_->added) {
    for (int x : {u, w}) {
      const std::size_t s = static_cast<std::size_t>(x);
      if (added_stamp_[s] != added_gen_) {
        added_stamp_[s] = added_gen_;
        added_count_[s] = 0;
      }
    }
    added_partner_[2 * static_cast<std::size_t>(u) + static_cast<std::size_t>(added_count_[static_cast<std::size_t>(u)]++)] = w;
    added_partner_[2 * static_cast<std::size_t>(w) + static_cast<std::size_t>(added_count_[static_cast<std::size_t>(w)]++)] = u;
  }
  const int r = static_cast<int>(cuts_.size());
  seg_subtour_.assign(static_cast<std::size_t>(r), -1);
  subtour_size_.clear();
  const auto seg_first = [&](int s) { return a.order[static_cast<std::size_t>((cuts_[static_cast<std::size_t>(s)] + 1) % n)]; };
  const auto seg_last = [&](int s) { return a.order[static_cast<std::size_t>(cuts_[static_cast<std::size_t>((s + 1) % r)])]; };
  const auto seg_len = [&](int s) {
    return (cuts_[static_cast<std::size_t>((s + 1) % r)] - cuts_[static_cast<std::size_t>(s)] + n - 1) % n + 1;
  };
  for (int s0 = 0; s0 < r; ++s0) {
    if (seg_subtour_[static_cast<std::size_t>(s0)] >= 0) continue;
    const int id = static_cast<int>(subtour_size_.size());
    subtour_size_.push_back(0);
    int s = s0;
    int exit = seg_last(s0);
    // For a one-node segment the walk leaves by its first added edge and returns by the second.
    int came_from = added_partner_[2 * static_cast<std::size_t>(exit) + 1];
    if (seg_first(s0) != exit) came_from = -1;
    for (int guard = 0; guard <= r; ++guard) {
      seg_subtour_[static_cast<std::size_t>(s)] = id;
      subtour_size_.back() += seg_len(s);
      const std::size_t se = static_cast<std::size_t>(exit);
      int y = added_partner_[2 * se];
      if (seg_first(s) == seg_last(s) && y == came_from) y = added_partner_[2 * se + 1];
      const int t = segmentOf(a.pos[static_cast<std::size_t>(y)]);
      if (t == s0) break;
      if (seg_subtour_[static_cast<std::size_t>(t)] >= 0) throw LogicError("EAX: segment walk revisits a segment");
      came_from = exit;
      exit = y == seg_first(t) ? seg_last(t) : seg_first(t);
      s = t;
    }
  }
}

void Eax::makeChild(int cycle, ChildEdges& child) {
  child.removed.clear();
  child.added.clear();
  child.delta = 0.0;
  child_ = &child;
  ++stamp_;
  const int b = cycle_start_[static_cast<std::size_t>(cycle)];
  const int e = cycle_start_[static_cast<std::size_t>(cycle) + 1];
  const int len = e - b;
  for (int i = 0; i < len; ++i) {
    const int u = cycle_nodes_[static_cast<std::size_t>(b + i)];
    const int w = cycle_nodes_[static_cast<std::size_t>(b + (i + 1) % len)];
    if (i % 2 == 0) removeEdge(u, w);
    else addEdge(u, w);
  }
  const Tour& a = *a_;
  const int n = a.n();
  for (;;) {
    rebuild();
    const int count = static_cast<int>(subtour_size_.size());
    if (count <= 1) break;
    const int u_id = static_cast<int>(std::min_element(subtour_size_.begin(), subtour_size_.end()) - subtour_size_.begin());
    const auto subtourOf = [&](int v) {
      return seg_subtour_[static_cast<std::size_t>(segmentOf(a.pos[static_cast<std::size_t>(v)]))];
    };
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
    const int r = static_cast<int>(cuts_.size());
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
              if (subtourOf(v) != u_id) consider(u, nu, v);
          } else {
            // No candidate left the subtour: fall back to every node outside it.
            for (int v = 0; v < n; ++v)
              if (subtourOf(v) != u_id) consider(u, nu, v);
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
  child_ = nullptr;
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
