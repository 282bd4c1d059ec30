#include "geometry/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/power_polynomial.hpp"

namespace cfplan::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// What a search is after: a verdict against the requirement only (the optimiser's repair
// loop, per segment), or the minimum itself to a tolerance, with the verdict (reports).
enum class Goal { kVerdict, kMinimum };

struct Search {
  Goal goal = Goal::kMinimum;
  double required_m = 0.0;
  double verdict_tolerance_m = 1e-6;
  double minimum_tolerance_m = 1e-4;
  std::size_t max_queries = 200000;
};

struct Found {
  Verdict verdict = Verdict::kSatisfied;
  double lower_bound_m = kInf;  // certified: no point of the curve is nearer
  double distance_m = kInf;     // the smallest distance evaluated, a value on the curve
  std::size_t segment = 0;
  double local_time_s = 0.0;
  std::size_t obstacle = 0;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  bool converged = false;       // distance_m - lower_bound_m <= minimum_tolerance_m
};

// Branch and bound over time on segments [first, last): the distance d(t) to the nearest
// obstacle is 1-Lipschitz in position (a signed distance, or a minimum of them), so over
// [t0, t1] it is at least d(mid) - v_max (t1 - t0) / 2 with v_max a certified speed bound
// (Bernstein range of |v|^2). The interval with the lowest bound is split first, so the
// search goes on past the first violation to the deepest point, and the bound it reports
// is below every point of the curve, not a sample.
Found searchClearance(const Trajectory& trajectory, std::size_t first, std::size_t last, const CollisionWorld& world,
                      const Search& o, std::size_t& queries) {
  struct Open {
    double lower;
    std::size_t segment;
    double t0, t1;
    bool operator>(const Open& b) const { return lower > b.lower; }
  };
  Found f;
  std::vector<SpeedBound> speeds;
  speeds.reserve(last - first);
  for (std::size_t i = first; i < last; ++i) speeds.emplace_back(trajectory.segment(i));
  auto evaluate = [&](std::size_t seg, double t) {
    ++queries;
    const Eigen::Vector3d p = trajectory.segment(seg).position(t);
    const Sample s = distanceAt(world, p);
    if (s.distance_m < f.distance_m) {
      f.distance_m = s.distance_m;
      f.segment = seg;
      f.local_time_s = t;
      f.obstacle = s.obstacle;
      f.position_W = p;
    }
    return s.distance_m;
  };
  std::priority_queue<Open, std::vector<Open>, std::greater<>> open;
  double pruned = kInf;  // the lowest bound of the intervals set aside
  auto prune_level = [&] {
    return o.goal == Goal::kVerdict ? o.required_m - o.verdict_tolerance_m : f.distance_m - o.minimum_tolerance_m;
  };
  auto push = [&](std::size_t seg, double t0, double t1) {
    const double d = evaluate(seg, 0.5 * (t0 + t1));
    const double lower = d - speeds[seg - first].over(t0, t1) * 0.5 * (t1 - t0) - kDistanceErrorBound_m;
    if (lower >= prune_level()) pruned = std::min(pruned, lower);
    else open.push({lower, seg, t0, t1});
  };
  for (std::size_t i = first; i < last; ++i) {
    evaluate(i, 0.0);
    evaluate(i, trajectory.segment(i).duration_s);
  }
  for (std::size_t i = first; i < last; ++i) push(i, 0.0, trajectory.segment(i).duration_s);
  auto certified = [&] {
    return std::min({open.empty() ? kInf : open.top().lower, pruned, f.distance_m - kDistanceErrorBound_m});
  };
  auto violated = [&] { return f.distance_m < o.required_m - o.verdict_tolerance_m; };
  auto satisfied = [&] { return certified() >= o.required_m - o.verdict_tolerance_m; };
  auto converged = [&] { return certified() >= f.distance_m - o.minimum_tolerance_m; };
  while (true) {
    if (o.goal == Goal::kVerdict) {
      if (violated() || satisfied()) break;
    } else if (converged() && (violated() || satisfied())) {
      break;
    }
    if (open.empty()) break;
    if (queries >= o.max_queries) break;  // indeterminate unless decided already
    const Open top = open.top();
    open.pop();
    if (top.lower >= prune_level()) {  // the minimum found since it was pushed beats it
      pruned = std::min(pruned, top.lower);
      continue;
    }
    const double mid = 0.5 * (top.t0 + top.t1);
    if (!(mid > top.t0 && mid < top.t1)) {  // cannot split further in floating point
      pruned = std::min(pruned, top.lower);
      continue;
    }
    push(top.segment, top.t0, mid);
    push(top.segment, mid, top.t1);
  }
  f.lower_bound_m = certified();
  f.converged = converged();
  if (violated()) f.verdict = Verdict::kViolated;
  else if (satisfied()) f.verdict = Verdict::kSatisfied;
  else f.verdict = Verdict::kIndeterminate;
  return f;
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

LimitCheck toCheck(const Trajectory& trajectory, const Found& f, double required) {
  LimitCheck c = makeCheck(required);
  c.verdict = f.verdict;
  c.peak = f.lower_bound_m;
  c.attained = f.distance_m;
  c.segment = f.segment;
  c.time_s = trajectory.startTime(f.segment) + f.local_time_s;
  return c;
}

}  // namespace

std::vector<LimitCheck> certifyClearanceBySegment(const Trajectory& trajectory, const CollisionWorld& world,
                                                  double required_clearance_m, const ClearanceOptions& options) {
  std::vector<LimitCheck> out;
  std::size_t queries = 0;
  Search search;
  search.goal = Goal::kVerdict;
  search.required_m = required_clearance_m;
  search.verdict_tolerance_m = options.tolerance_m;
  search.max_queries = options.max_queries;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    LimitCheck c = makeCheck(required_clearance_m);
    c.segment = i;
    c.time_s = trajectory.startTime(i);
    if (!world.empty()) c = toCheck(trajectory, searchClearance(trajectory, i, i + 1, world, search, queries), required_clearance_m);
    out.push_back(c);
  }
  return out;
}

LimitCheck certifyClearance(const Trajectory& trajectory, const CollisionWorld& world, double required_clearance_m,
                            const ClearanceOptions& options) {
  if (world.empty() || trajectory.empty()) return makeCheck(required_clearance_m);
  std::size_t queries = 0;
  Search search;
  search.required_m = required_clearance_m;
  search.verdict_tolerance_m = options.tolerance_m;
  search.minimum_tolerance_m = options.minimum_tolerance_m;
  search.max_queries = options.max_queries;
  return toCheck(trajectory, searchClearance(trajectory, 0, trajectory.size(), world, search, queries), required_clearance_m);
}

std::optional<ClearanceMinimum> minimumClearance(const Trajectory& trajectory, const CollisionWorld& world,
                                                 double tolerance_m, std::size_t max_queries) {
  if (world.empty() || trajectory.empty()) return std::nullopt;
  std::size_t queries = 0;
  Search search;
  search.required_m = -kInf;  // no requirement: the minimum alone
  search.minimum_tolerance_m = tolerance_m;
  search.max_queries = max_queries;
  const Found f = searchClearance(trajectory, 0, trajectory.size(), world, search, queries);
  ClearanceMinimum m;
  m.distance_m = f.distance_m;
  m.lower_bound_m = f.lower_bound_m;
  m.time_s = trajectory.startTime(f.segment) + f.local_time_s;
  m.segment = f.segment;
  m.obstacle = f.obstacle;
  m.position_W = f.position_W;
  m.converged = f.converged;
  return m;
}

}  // namespace cfplan::geometry
