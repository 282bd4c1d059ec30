// Path-directed octree refinement (hierarchical approximate cell decomposition, Zhu and
// Latombe 1991) over the distance field of the collision world; see
// geometry/detail/passage_search.hpp for what the answers mean.
//
// Why not a uniform grid halved until the points connect: a 5 mm opening needs cells of
// about 1 mm, and a 4 x 4 x 3 m room at 1 mm is 5e10 cells. Splitting only the undecided
// cells on the cheapest candidate path reaches that size in the opening and nowhere else.
#include "geometry/detail/passage_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"

namespace cfplan::geometry::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kIndexBits = 19;  // per axis in a cell's key, with 6 bits of level
constexpr std::int64_t kMaxRoots = 16;

std::uint64_t key(int level, const std::array<std::int64_t, 3>& i) {
  return static_cast<std::uint64_t>(level) << (3 * kIndexBits) | static_cast<std::uint64_t>(i[0]) << (2 * kIndexBits) |
         static_cast<std::uint64_t>(i[1]) << kIndexBits | static_cast<std::uint64_t>(i[2]);
}

std::pair<std::uint32_t, std::uint32_t> ordered(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

}  // namespace

PassageSearch::PassageSearch(Clearance clearance, Certify certify, const Eigen::Vector3d& region_lo,
                             const Eigen::Vector3d& region_hi, const PassageOptions& options)
    : clearance_(std::move(clearance)), certify_(std::move(certify)), lo_(region_lo), o_(options) {
  const Eigen::Vector3d extent = region_hi - region_lo;
  if (!(extent.array() > 0).all() || !extent.allFinite()) throw LogicError("PassageSearch: the region must have a positive, finite extent");
  // Roughly cubic roots, at most 16 along the longest axis: 4096 distance queries to start.
  const double edge = extent.maxCoeff() / static_cast<double>(kMaxRoots);
  for (int a = 0; a < 3; ++a) {
    roots_[static_cast<std::size_t>(a)] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(extent[a] / edge - 1e-9)), 1, kMaxRoots);
    root_size_[a] = extent[a] / static_cast<double>(roots_[static_cast<std::size_t>(a)]);
  }
  // The deepest level whose cells are still at least the floor; the key holds 2^19 per axis.
  while (max_level_ < (kIndexBits - 5) && root_size_.maxCoeff() / std::ldexp(1.0, max_level_ + 1) >= o_.floor_m) ++max_level_;
  for (std::int64_t z = 0; z < roots_[2]; ++z) {
    for (std::int64_t y = 0; y < roots_[1]; ++y) {
      for (std::int64_t x = 0; x < roots_[0]; ++x) addCell(0, {x, y, z});
    }
  }
}

Eigen::Vector3d PassageSearch::size(int level) const { return root_size_ / std::ldexp(1.0, level); }

Eigen::Vector3d PassageSearch::lower(const Cell& c) const {
  // idx * size, then the power of two: exact scalings, so neighbours of different levels
  // agree on the coordinates of the face they share.
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a) p[a] = lo_[a] + static_cast<double>(c.index[static_cast<std::size_t>(a)]) * root_size_[a] / std::ldexp(1.0, c.level);
  return p;
}

std::uint32_t PassageSearch::addCell(int level, const std::array<std::int64_t, 3>& index) {
  Cell c;
  c.level = level;
  c.index = index;
  const double half_diagonal = 0.5 * size(level).norm();
  const double room = clearance_(centre(c), half_diagonal + o_.margin_m);
  c.room = static_cast<float>(room);
  // 1-Lipschitz: every point of the cell is within half_diagonal of the centre.
  if (room >= half_diagonal + o_.margin_m) {
    c.state = State::kFree;
  } else if (room < -half_diagonal) {
    c.state = State::kBlocked;
  } else {
    c.state = State::kMixed;
  }
  const auto id = static_cast<std::uint32_t>(cells_.size());
  cells_.push_back(c);
  by_key_.emplace(key(level, index), id);
  return id;
}

bool PassageSearch::splittable(const Cell& c) const { return c.state == State::kMixed && c.level < split_level_; }

void PassageSearch::split(std::uint32_t cell) {
  const Cell parent = cells_[cell];
  const auto first = static_cast<std::uint32_t>(cells_.size());
  for (std::int64_t b = 0; b < 8; ++b) {
    addCell(parent.level + 1, {2 * parent.index[0] + (b & 1), 2 * parent.index[1] + (b >> 1 & 1), 2 * parent.index[2] + (b >> 2 & 1)});
  }
  cells_[cell].first_child = first;
}

std::uint32_t PassageSearch::locate(const Eigen::Vector3d& p) const {
  std::array<std::int64_t, 3> i{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double u = std::floor((p[static_cast<Eigen::Index>(a)] - lo_[static_cast<Eigen::Index>(a)]) / root_size_[static_cast<Eigen::Index>(a)]);
    i[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::clamp(u, -1.0, 1e6)), 0, roots_[a] - 1);
  }
  std::uint32_t c = static_cast<std::uint32_t>(i[0] + roots_[0] * (i[1] + roots_[1] * i[2]));
  while (cells_[c].first_child != 0) {
    const Eigen::Vector3d mid = centre(cells_[c]);
    c = cells_[c].first_child + static_cast<std::uint32_t>((p.x() >= mid.x()) | (p.y() >= mid.y()) << 1 | (p.z() >= mid.z()) << 2);
  }
  return c;
}

void PassageSearch::collectFace(std::uint32_t cell, int axis, int bit, std::vector<std::uint32_t>& out) const {
  const std::uint32_t first = cells_[cell].first_child;
  if (first == 0) {
    out.push_back(cell);
    return;
  }
  for (std::uint32_t b = 0; b < 8; ++b) {
    if (static_cast<int>(b >> axis & 1) == bit) collectFace(first + b, axis, bit, out);
  }
}

void PassageSearch::faceNeighbours(const Cell& c, int axis, int side, std::vector<std::uint32_t>& out) const {
  const auto a = static_cast<std::size_t>(axis);
  std::array<std::int64_t, 3> i = c.index;
  i[a] += side;
  if (i[a] < 0 || i[a] >= (roots_[a] << c.level)) return;
  // The same-level cell across the face, or the leaf ancestor that holds its place.
  for (int level = c.level; level >= 0; --level) {
    const int up = c.level - level;
    const auto it = by_key_.find(key(level, {i[0] >> up, i[1] >> up, i[2] >> up}));
    if (it == by_key_.end()) continue;
    if (level == c.level) {
      collectFace(it->second, axis, side > 0 ? 0 : 1, out);  // its leaves on the face towards c
    } else {
      out.push_back(it->second);
    }
    return;
  }
}

Eigen::Vector3d PassageSearch::patchCentre(const Cell& a, const Cell& b) const {
  const Eigen::Vector3d lo = lower(a).cwiseMax(lower(b));
  const Eigen::Vector3d hi = (lower(a) + size(a.level)).cwiseMin(lower(b) + size(b.level));
  return 0.5 * (lo + hi);
}

void PassageSearch::seal() {
  sealed_ = true;
  split_level_ = max_level_;
  for (std::size_t c = 0; c < cells_.size(); ++c) {  // children are appended, so this reaches them too
    if (cells_[c].first_child == 0 && splittable(cells_[c]) && size(cells_[c].level).maxCoeff() > o_.seal_edge_m) {
      if (cells_.size() + 8 > o_.max_cells / 2) return;  // leave half the budget to the openings
      split(static_cast<std::uint32_t>(c));
    }
  }
}

std::vector<std::uint32_t> PassageSearch::cheapestPath(std::uint32_t start, std::uint32_t goal, const Eigen::Vector3d& target,
                                                       bool* floor_left_out) {
  // Undecided cells cost more than free ones, so that the path crosses them only where it
  // must (at the openings still to decide) rather than along every wall it passes, and
  // those whose centre is free less than those whose centre is not: an opening wider than
  // the sphere is tried before one narrower.
  constexpr double kOpenCost = 2.0, kClosedCost = 6.0;
  if (cost_.size() < cells_.size()) {
    cost_.resize(cells_.size());
    prev_.resize(cells_.size());
    stamp_.resize(cells_.size(), 0);
  }
  const std::uint32_t stamp = ++current_stamp_;
  auto costOf = [&](std::uint32_t i) { return stamp_[i] == stamp ? cost_[i] : kInf; };
  using Item = std::pair<double, std::uint32_t>;  // (cost + estimate, cell): ties by cell, deterministic
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  stamp_[start] = stamp;
  cost_[start] = 0;
  prev_[start] = kNone;
  open.emplace((centre(cells_[start]) - target).norm(), start);
  std::vector<std::uint32_t> near;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == goal) break;
    const Eigen::Vector3d cu = centre(cells_[u]);
    if (f > cost_[u] + (cu - target).norm() + 1e-12) continue;  // a stale entry
    if (++expansions_ > o_.max_expansions) return {};
    near.clear();
    for (int axis = 0; axis < 3; ++axis) {
      faceNeighbours(cells_[u], axis, -1, near);
      faceNeighbours(cells_[u], axis, +1, near);
    }
    for (std::uint32_t v : near) {
      const Cell& c = cells_[v];
      if (v != goal && (c.state == State::kBlocked || (!splittable(c) && c.room <= 0))) {
        if (c.state == State::kMixed) *floor_left_out = true;
        continue;
      }
      if (std::binary_search(dead_.begin(), dead_.end(), ordered(u, v))) {
        *floor_left_out = true;
        continue;
      }
      const Eigen::Vector3d cv = centre(c);
      const double factor = c.state == State::kFree ? 1.0 : c.room > 0 ? kOpenCost : kClosedCost;
      const double cost = cost_[u] + (cu - cv).norm() * factor;
      if (cost < costOf(v)) {
        stamp_[v] = stamp;
        cost_[v] = cost;
        prev_[v] = u;
        open.emplace(cost + (cv - target).norm(), v);
      }
    }
  }
  if (!(costOf(goal) < kInf)) return {};
  std::vector<std::uint32_t> path;
  for (std::uint32_t v = goal; v != kNone; v = prev_[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

void PassageSearch::legs(const std::vector<std::uint32_t>& path, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                         std::vector<Eigen::Vector3d>& line, std::vector<std::uint32_t>& owner) const {
  line.assign(1, from);
  owner.assign(1, path.front());
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Cell &a = cells_[path[k - 1]], &b = cells_[path[k]];
    if (a.state == State::kFree && b.state == State::kFree) {  // through the shared patch: inside the two cells
      line.push_back(patchCentre(a, b));
      owner.push_back(path[k]);
    }
    line.push_back(k + 1 < path.size() ? centre(b) : to);
    owner.push_back(path[k]);
  }
}

PassageResult PassageSearch::connect(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  ++searches_;
  if (!sealed_) seal();
  // Stages of growing resolution: in each, cells are split down to one level finer than in
  // the last, and undecided cells at that level whose centre is not free count as blocked.
  // A stage without a path and without such cells is a proof that there is none; otherwise
  // the next stage looks closer. So an opening too narrow by millimetres is given up at the
  // level that shows it, before the budget is spent on it.
  int level = 0;
  while (level < max_level_ && size(level).maxCoeff() > o_.seal_edge_m) ++level;
  std::vector<std::uint32_t> to_split, near, owner;
  std::vector<Eigen::Vector3d> line;
  for (; level <= max_level_; ++level) {
    split_level_ = level;
    dead_.clear();
    while (true) {
      ++iterations_;
      const std::uint32_t start = locate(from), goal = locate(to);
      bool floor_left_out = false;
      const std::vector<std::uint32_t> path = cheapestPath(start, goal, to, &floor_left_out);
      if (expansions_ > o_.max_expansions) return {PassageOutcome::kBudget, {}};
      if (path.empty()) {
        if (!floor_left_out) return {PassageOutcome::kNoPassage, {}};
        if (level == max_level_) return {PassageOutcome::kBelowFloor, {}};
        break;  // the next stage
      }
      // Undecided cells whose centre is not free, and the cells at the ends of legs that
      // fail, are split (with the cells of their size beside them, to decide an opening
      // in fewer rounds); legs between cells that cannot be split are not tried again.
      to_split.clear();
      for (std::uint32_t c : path) {
        if (splittable(cells_[c]) && cells_[c].room <= 0) to_split.push_back(c);
      }
      if (to_split.empty()) {
        legs(path, from, to, line, owner);
        bool certified = true;
        for (std::size_t k = 1; k < line.size(); ++k) {
          if (certify_(line[k - 1], line[k])) continue;
          certified = false;
          const std::uint32_t a = owner[k - 1], b = owner[k];
          if (splittable(cells_[a])) to_split.push_back(a);
          if (splittable(cells_[b])) to_split.push_back(b);
          if (!splittable(cells_[a]) && !splittable(cells_[b]) && a != b) {
            dead_.insert(std::upper_bound(dead_.begin(), dead_.end(), ordered(a, b)), ordered(a, b));
          }
        }
        if (certified) return {PassageOutcome::kFound, line};
        if (to_split.empty()) continue;  // only legs that cannot improve: search without them
      }
      const std::size_t direct = to_split.size();
      for (std::size_t k = 0; k < direct; ++k) {
        near.clear();
        for (int axis = 0; axis < 3; ++axis) {
          faceNeighbours(cells_[to_split[k]], axis, -1, near);
          faceNeighbours(cells_[to_split[k]], axis, +1, near);
        }
        for (std::uint32_t v : near) {
          if (splittable(cells_[v]) && cells_[v].level == cells_[to_split[k]].level) to_split.push_back(v);
        }
      }
      std::sort(to_split.begin(), to_split.end());
      to_split.erase(std::unique(to_split.begin(), to_split.end()), to_split.end());
      if (cells_.size() + 8 * to_split.size() > o_.max_cells) return {PassageOutcome::kBudget, {}};
      for (std::uint32_t c : to_split) split(c);
    }
  }
  return {PassageOutcome::kBelowFloor, {}};
}

}  // namespace cfplan::geometry::detail
