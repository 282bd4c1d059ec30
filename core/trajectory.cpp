#include "core/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace cfplan {

Trajectory::Trajectory(std::vector<Segment> segments) : segments_(std::move(segments)) {
  start_times_s_.reserve(segments_.size() + 1);
  start_times_s_.push_back(0.0);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!std::isfinite(s.duration_s) || s.duration_s <= 0.0) {
      throw InputError("segment " + std::to_string(i) + ": duration must be finite and positive, got " +
                       std::to_string(s.duration_s));
    }
    if (!s.isFinite()) {
      throw InputError("segment " + std::to_string(i) + ": coefficients must be finite numbers");
    }
    start_times_s_.push_back(start_times_s_.back() + s.duration_s);
  }
}

std::size_t Trajectory::segmentIndexAt(double t) const {
  if (segments_.empty()) throw LogicError("segmentIndexAt on an empty trajectory");
  // First start time strictly >= t, so that a join belongs to the earlier segment.
  auto it = std::lower_bound(start_times_s_.begin() + 1, start_times_s_.end(), t);
  if (it == start_times_s_.end()) return segments_.size() - 1;
  return static_cast<std::size_t>(it - (start_times_s_.begin() + 1));
}

FlatState Trajectory::state(double t) const {
  if (segments_.empty()) throw LogicError("state() on an empty trajectory");
  if (t <= 0.0) {
    FlatState s = segments_.front().state(0.0);
    if (t < 0.0) {
      FlatState held;
      held.position_W = s.position_W;
      held.yaw_rad = s.yaw_rad;
      return held;
    }
    return s;
  }
  if (t > duration_s()) {
    FlatState end = segments_.back().state(segments_.back().duration_s);
    FlatState held;
    held.position_W = end.position_W;
    held.yaw_rad = end.yaw_rad;
    return held;
  }
  std::size_t i = segmentIndexAt(t);
  return segments_[i].state(t - start_times_s_[i]);
}

std::vector<JoinContinuity> Trajectory::continuity() const {
  std::vector<JoinContinuity> joins;
  for (std::size_t i = 0; i + 1 < segments_.size(); ++i) {
    JoinContinuity j;
    j.join = i;
    const Segment& left = segments_[i];
    const Segment& right = segments_[i + 1];
    for (int order = 0; order <= 4; ++order) {
      double worst = 0.0;
      for (int a = 0; a < kAxisCount; ++a) {
        double l = left.axes[static_cast<std::size_t>(a)].evaluate(left.duration_s, order);
        double r = right.axes[static_cast<std::size_t>(a)].evaluate(0.0, order);
        worst = std::max(worst, std::abs(l - r));
      }
      j.jump[static_cast<std::size_t>(order)] = worst;
    }
    joins.push_back(j);
  }
  return joins;
}

double Trajectory::maxContinuityError(int order) const {
  if (order < 0 || order > 4) throw LogicError("maxContinuityError: order must be 0..4");
  double worst = 0.0;
  for (const auto& j : continuity()) worst = std::max(worst, j.jump[static_cast<std::size_t>(order)]);
  return worst;
}

Trajectory Trajectory::withPiecesAtMost(double max_piece_s) const {
  if (!(max_piece_s > 0.0)) throw InputError("withPiecesAtMost: the longest piece must be positive");
  std::vector<Segment> out;
  out.reserve(segments_.size());
  for (const auto& s : segments_) {
    if (s.duration_s <= max_piece_s) {
      out.push_back(s);
      continue;
    }
    const double parts = std::ceil(s.duration_s / max_piece_s);
    const double h = s.duration_s / parts;
    for (int k = 0; k < static_cast<int>(parts); ++k) out.push_back(s.part(k * h, h));
  }
  return Trajectory(std::move(out));
}

Trajectory Trajectory::stretched(double scale) const {
  std::vector<Segment> out;
  out.reserve(segments_.size());
  for (const auto& s : segments_) out.push_back(s.stretched(scale));
  return Trajectory(std::move(out));
}

Trajectory Trajectory::translated(const Eigen::Vector3d& offset_W) const {
  std::vector<Segment> out = segments_;
  for (auto& s : out) {
    for (int k = 0; k < 3; ++k) s.axes[static_cast<std::size_t>(k)].c[0] += offset_W[k];
  }
  return Trajectory(std::move(out));
}

}  // namespace cfplan
