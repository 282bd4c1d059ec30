#include <algorithm>

#include "solvers/tsp_search.hpp"

namespace cfplan::solvers::detail {

std::uint64_t edgeHash(int a, int b) {
  // splitmix64 of the ordered pair: order-independent once summed over a tour.
  std::uint64_t x = (static_cast<std::uint64_t>(std::min(a, b)) << 32) ^ static_cast<std::uint64_t>(std::max(a, b));
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void Tour::refresh(const TspModel& m) {
  const int nn = n();
  pos.assign(order.size(), 0);
  cost = 0.0;
  hash = 0;
  for (int i = 0; i < nn; ++i) {
    const int a = order[static_cast<std::size_t>(i)];
    const int b = order[static_cast<std::size_t>((i + 1) % nn)];
    pos[static_cast<std::size_t>(a)] = i;
    cost += m.c(a, b);
    hash += edgeHash(a, b);
  }
}

LocalSearch::LocalSearch(const TspModel& model)
    : m_(model), queued_(static_cast<std::size_t>(model.n), 0) {}

void LocalSearch::push(int v) {
  if (queued_[static_cast<std::size_t>(v)]) return;
  queued_[static_cast<std::size_t>(v)] = 1;
  queue_.push_back(v);
}

void LocalSearch::run(Tour& tour, const std::vector<int>& start, Rng& rng) {
  t_ = &tour;
  if (tour.n() < 5) return;  // every tour of four nodes or fewer is a 2-opt optimum
  queue_.clear();
  head_ = 0;
  std::fill(queued_.begin(), queued_.end(), 0);
  if (start.empty()) {
    std::vector<int> all(tour.order);
    rng.shuffle(all);
    for (int v : all) push(v);
  } else {
    for (int v : start) push(v);
  }
  while (head_ < queue_.size()) {
    const int v = queue_[head_++];
    queued_[static_cast<std::size_t>(v)] = 0;
    if (improve2opt(v) || improveOrOpt(v)) push(v);
    // Compact the queue now and then so it does not grow without bound.
    if (head_ > 4096 && head_ * 2 > queue_.size()) {
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
  }
}

void LocalSearch::reversePath(int a, int b) {
  auto& order = t_->order;
  auto& pos = t_->pos;
  const int n = t_->n();
  int pa = pos[static_cast<std::size_t>(a)];
  int pb = pos[static_cast<std::size_t>(b)];
  int len = (pb - pa + n) % n + 1;
  if (2 * len > n) {
    // Reversing the complement gives the same cycle and moves fewer entries.
    const int na = (pb + 1) % n;
    const int nb = (pa + n - 1) % n;
    pa = na;
    pb = nb;
    len = n - len;
  }
  for (int k = 0; k < len / 2; ++k) {
    const int i = (pa + k) % n;
    const int j = (pb - k + n) % n;
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    pos[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
    pos[static_cast<std::size_t>(order[static_cast<std::size_t>(j)])] = j;
  }
}

// Precondition b = succ(a), d = succ(c): removes (a, b), (c, d) and adds (a, c), (b, d).
void LocalSearch::move2opt(int a, int b, int c, int d) {
  t_->hash += edgeHash(a, c) + edgeHash(b, d) - edgeHash(a, b) - edgeHash(c, d);
  reversePath(b, c);
}

bool LocalSearch::improve2opt(int t1) {
  double best = m_.eps;
  int bt2 = -1, bt3 = -1, bt4 = -1;
  bool forward = true;
  for (int dir = 0; dir < 2; ++dir) {
    const int t2 = dir == 0 ? succ(t1) : pred(t1);
    const double d12 = m_.c(t1, t2);
    for (int t3 : m_.neighbours[static_cast<std::size_t>(t2)]) {
      const double g1 = d12 - m_.c(t2, t3);
      if (g1 <= m_.eps) break;
      if (t3 == t1) continue;
      const int t4 = dir == 0 ? pred(t3) : succ(t3);
      if (t4 == t2) continue;
      const double gain = g1 + m_.c(t3, t4) - m_.c(t4, t1);
      if (gain > best) {
        best = gain;
        bt2 = t2;
        bt3 = t3;
        bt4 = t4;
        forward = dir == 0;
      }
    }
  }
  if (bt2 < 0) return false;
  // New edges (t2, t3) and (t1, t4).
  if (forward) move2opt(t1, bt2, bt4, bt3);  // t1 -> t2 ... t4 -> t3
  else move2opt(bt2, t1, bt3, bt4);          // t2 -> t1 ... t3 -> t4
  t_->cost -= best;
  push(t1);
  push(bt2);
  push(bt3);
  push(bt4);
  return true;
}

bool LocalSearch::improveOrOpt(int t1) {
  const int n = t_->n();
  double best = m_.eps;
  int b_s1 = -1, b_s2 = -1, b_x = -1, b_y = -1;
  bool b_x_to_s1 = false;
  for (int len = 1; len <= 3 && len + 3 <= n; ++len) {
    for (int side = 0; side < 2; ++side) {
      // The segment s1 .. s2 in succ direction, starting or ending at t1.
      int s1 = t1, s2 = t1;
      for (int k = 1; k < len; ++k) {
        if (side == 0) s2 = succ(s2);
        else s1 = pred(s1);
      }
      if (len == 1 && side == 1) continue;
      const int p = pred(s1);
      const int nx = succ(s2);
      const double removal = m_.c(p, s1) + m_.c(s2, nx) - m_.c(p, nx);
      if (removal <= m_.eps) continue;
      const auto inside = [&](int v) {
        if (v == p || v == nx) return true;
        int w = s1;
        for (int k = 0; k < len; ++k, w = succ(w))
          if (w == v) return true;
        return false;
      };
      for (int end = 0; end < 2; ++end) {
        const int e = end == 0 ? s1 : s2;
        const int other = end == 0 ? s2 : s1;
        for (int c : m_.neighbours[static_cast<std::size_t>(e)]) {
          const double dce = m_.c(c, e);
          if (dce >= removal) break;
          if (inside(c)) continue;
          for (int k = 0; k < 2; ++k) {
            const int d = k == 0 ? succ(c) : pred(c);
            if (inside(d)) continue;
            const double gain = removal - (dce + m_.c(other, d) - m_.c(c, d));
            if (gain > best) {
              best = gain;
              b_s1 = s1;
              b_s2 = s2;
              // Normalise the insertion edge to (x, y) with y = succ(x).
              b_x = k == 0 ? c : d;
              b_y = k == 0 ? d : c;
              const int at_x = k == 0 ? e : other;
              b_x_to_s1 = at_x == s1;
            }
          }
        }
      }
    }
  }
  if (b_s1 < 0) return false;
  const int s1 = b_s1, s2 = b_s2, x = b_x, y = b_y;
  const int p = pred(s1), nx = succ(s2);
  // Three reversals: p s1..s2 nx .. x y  ->  p nx .. x s2..s1 y  (-> x s1..s2 y).
  move2opt(p, s1, x, y);
  if (succ(p) == x) move2opt(p, x, nx, s2);
  else move2opt(s2, nx, x, p);
  if (b_x_to_s1) {
    if (succ(x) == s2) move2opt(x, s2, s1, y);
    else move2opt(y, s1, s2, x);
  }
  t_->cost -= best;
  for (int v : {p, nx, s1, s2, x, y}) push(v);
  return true;
}

}  // namespace cfplan::solvers::detail
