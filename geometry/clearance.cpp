#include "geometry/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/power_polynomial.hpp"

namespace cfplan::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Room (m) below which the advancement probes ahead for a crossing.
constexpr double kProbeRoom_m = 1e-4;

/// |v|^2 of one segment in local time, for certified speed bounds over subintervals.
class SpeedBound {
 public:
  explicit SpeedBound(const Segment& s) {
    for (Axis a : {Axis::kX, Axis::kY, Axis::kZ}) {
      const PowerPolynomial v(s[a].derivative(1));
      speed2_ = speed2_.c.empty() ? v * v : speed2_ + v * v;
    }
  }
  /// An upper bound of the speed over [t0, t1].
  double over(double t0, double t1) const { return std::sqrt(std::max(0.0, bernsteinRange(speed2_, t0, t1).hi)); }

 private:
  PowerPolynomial speed2_;
};

struct Sample {
  double distance_m = kInf;
  std::size_t obstacle = 0;
};

Sample distanceAt(const CollisionWorld& world, const Eigen::Vector3d& p) {
  auto d = world.nearest(p, 0.0);
  return d ? Sample{d->distance_m, d->obstacle} : Sample{};
}

enum class Outcome { kSafe, kViolated, kBudget };

struct SegmentResult {
  Outcome outcome = Outcome::kSafe;
  double min_distance_m = kInf;
  double min_time_s = 0.0;  // local
};

/// Conservative advancement over one segment, spending from `queries`.
SegmentResult advance(const Segment& seg, const CollisionWorld& world, double required, const ClearanceOptions& o,
                      std::size_t& queries) {
  SegmentResult r;
  const SpeedBound speed(seg);
  const double T = seg.duration_s;
  double t = 0.0;
  while (true) {
    if (queries >= o.max_queries) {
      r.outcome = Outcome::kBudget;
      return r;
    }
    ++queries;
    const Sample s = distanceAt(world, seg.position(t));
    if (s.distance_m < r.min_distance_m) {
      r.min_distance_m = s.distance_m;
      r.min_time_s = t;
    }
    if (s.distance_m < required - o.tolerance_m) {
      r.outcome = Outcome::kViolated;
      return r;
    }
    if (t >= T) return r;
    const double room = s.distance_m - required + o.tolerance_m;  // > 0 here
    // The whole rest at once if the speed bound allows, else the step the bound over the
    // rest gives, then once more with the (smaller) bound over that step.
    double v = speed.over(t, T);
    if (v * (T - t) <= room) return r;
    double h = room / v;
    // Steps shrink geometrically as the curve runs into the requirement and never cross it
    // (Zeno); near it, probes at doubling distances ahead find the crossing as a witness.
    if (room < kProbeRoom_m) {
      for (double ahead = std::max(h, 1e-4 * T); t + ahead <= T && queries < o.max_queries; ahead *= 2) {
        ++queries;
        const Sample probe = distanceAt(world, seg.position(t + ahead));
        if (probe.distance_m < required - o.tolerance_m) {
          r.outcome = Outcome::kViolated;
          r.min_distance_m = probe.distance_m;
          r.min_time_s = t + ahead;
          return r;
        }
      }
    }
    const double h2 = room / speed.over(t, t + h);
    if (h2 > h && t + h2 <= T && speed.over(t, t + h2) * h2 <= room) h = h2;
    t = std::min(T, t + h);
  }
}

LimitCheck makeCheck(double required) {
  // Copies of named strings: assigning the literals trips GCC 12's false -Wrestrict.
  static const std::string kName = "clearance", kUnit = "m";
  LimitCheck c;
  c.name = kName;
  c.unit = kUnit;
  c.limit = required;
  c.peak = c.attained = kInf;
  return c;
}

}  // namespace

std::vector<LimitCheck> certifyClearanceBySegment(const Trajectory& trajectory, const CollisionWorld& world,
                                                  double required_clearance_m, const ClearanceOptions& options) {
  std::vector<LimitCheck> out;
  std::size_t queries = 0;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    LimitCheck c = makeCheck(required_clearance_m);
    c.segment = i;
    c.time_s = trajectory.startTime(i);
    if (!world.empty()) {
      const SegmentResult r = advance(trajectory.segment(i), world, required_clearance_m, options, queries);
      c.peak = c.attained = r.min_distance_m;
      c.time_s = trajectory.startTime(i) + r.min_time_s;
      c.verdict = r.outcome == Outcome::kSafe ? Verdict::kSatisfied
                  : r.outcome == Outcome::kViolated ? Verdict::kViolated
                                                    : Verdict::kIndeterminate;
    }
    out.push_back(c);
  }
  return out;
}

LimitCheck certifyClearance(const Trajectory& trajectory, const CollisionWorld& world, double required_clearance_m,
                            const ClearanceOptions& options) {
  LimitCheck worst = makeCheck(required_clearance_m);
  if (world.empty()) return worst;
  std::size_t queries = 0;
  bool indeterminate = false;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const SegmentResult r = advance(trajectory.segment(i), world, required_clearance_m, options, queries);
    if (r.min_distance_m < worst.peak) {
      worst.peak = worst.attained = r.min_distance_m;
      worst.time_s = trajectory.startTime(i) + r.min_time_s;
      worst.segment = i;
    }
    if (r.outcome == Outcome::kViolated) {
      worst.peak = worst.attained = r.min_distance_m;
      worst.time_s = trajectory.startTime(i) + r.min_time_s;
      worst.segment = i;
      worst.verdict = Verdict::kViolated;
      return worst;
    }
    if (r.outcome == Outcome::kBudget) {
      indeterminate = true;
      break;
    }
  }
  if (indeterminate) worst.verdict = Verdict::kIndeterminate;
  return worst;
}

std::optional<ClearanceMinimum> minimumClearance(const Trajectory& trajectory, const CollisionWorld& world,
                                                 double tolerance_m, std::size_t max_queries) {
  if (world.empty() || trajectory.empty()) return std::nullopt;
  struct Piece {
    double lower_bound = 0.0;
    std::size_t segment = 0;
    double t0 = 0.0, t1 = 0.0;
    double mid_distance = 0.0;
    bool operator>(const Piece& o) const { return lower_bound > o.lower_bound; }
  };
  std::vector<SpeedBound> speeds;
  speeds.reserve(trajectory.size());
  for (const auto& s : trajectory.segments()) speeds.emplace_back(s);
  ClearanceMinimum best;
  best.distance_m = kInf;
  std::size_t queries = 0;
  auto evaluate = [&](std::size_t seg, double t) {
    ++queries;
    const Eigen::Vector3d p = trajectory.segment(seg).position(t);
    const Sample s = distanceAt(world, p);
    if (s.distance_m < best.distance_m) {
      best.distance_m = s.distance_m;
      best.time_s = trajectory.startTime(seg) + t;
      best.segment = seg;
      best.obstacle = s.obstacle;
      best.position_W = p;
    }
    return s.distance_m;
  };
  std::priority_queue<Piece, std::vector<Piece>, std::greater<>> open;
  auto push = [&](std::size_t seg, double t0, double t1) {
    const double mid = 0.5 * (t0 + t1);
    const double d = evaluate(seg, mid);
    open.push({d - speeds[seg].over(t0, t1) * 0.5 * (t1 - t0), seg, t0, t1, d});
  };
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    evaluate(i, 0.0);
    push(i, 0.0, trajectory.segment(i).duration_s);
  }
  evaluate(trajectory.size() - 1, trajectory.segments().back().duration_s);
  while (!open.empty()) {
    const Piece top = open.top();
    if (top.lower_bound >= best.distance_m - tolerance_m || queries >= max_queries) break;
    open.pop();
    const double mid = 0.5 * (top.t0 + top.t1);
    push(top.segment, top.t0, mid);
    push(top.segment, mid, top.t1);
  }
  best.lower_bound_m = open.empty() ? best.distance_m : std::min(best.distance_m, open.top().lower_bound);
  best.converged = best.distance_m - best.lower_bound_m <= tolerance_m;
  return best;
}

}  // namespace cfplan::geometry
