#include "planner/legs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "export/memory_plan.hpp"
#include "geometry/clearance.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/knots.hpp"
#include "planner/order.hpp"
#include "planner/repair.hpp"
#include "planner/verify.hpp"
#include "planner/world.hpp"

namespace cfplan::planner {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kTwoPi = 2 * std::numbers::pi;
// The ramp takes the speed from 0 to the shape's with at most this share of the
// acceleration limit along the path (the smoothstep's peak is 35/16 of its mean).
constexpr double kRampAccelerationShare = 0.5;
constexpr double kMinRamp_s = 0.2, kMaxRamp_s = 5.0;
// A leg slower than this many times its given speed is refused: the limits are wrong.
constexpr double kMaxSlowdown = 50.0;
// Ramps tried for a leg whose firmware tables break a limit: each this much longer.
constexpr int kRampAttempts = 4;
constexpr double kRampGrowth = 1.6;
// Rounds of slowing the parts whose firmware tables break a limit at their joins.
constexpr int kTableRounds = 8;
constexpr double kTableStretch = 1.25;
constexpr double kJoinSlack_s = 0.02;

std::string legName(const Mission& m, std::size_t i) {
  return m.file + ": legs[" + std::to_string(i) + "] '" + m.legs[i].id + "' (" + legKindName(m.legs[i].shape) + ")";
}

double legRamp_s(const Mission& m, const Leg& leg) {
  const ShapeBounds b = shapeBounds(leg.shape);
  const double ramp = 35.0 / 16.0 * b.speed_mps / (kRampAccelerationShare * m.limits.acceleration_mps2);
  return std::clamp(ramp, kMinRamp_s, kMaxRamp_s);
}

// Everything but the workspace: slowing a leg cannot bring it back into the room.
bool feasibleApartFromWorkspace(const FeasibilityReport& r) {
  for (const auto& c : r.checks) {
    if (!c.ok() && c.name != "workspace") return false;
  }
  return true;
}

FeasibilityReport checkLeg(const Mission& m, const Trajectory& t, bool refine) {
  FeasibilityOptions o;
  o.refine_peaks = refine;
  return checkFeasibility(t, m.vehicle, m.limits, m.flightVolume(), o);
}

// The smallest stretch >= 1 (within 0.5 %) at which the leg keeps every limit; 0 when even
// kMaxSlowdown does not.
double slowdownToLimits(const Mission& m, const Trajectory& t) {
  if (feasibleApartFromWorkspace(checkLeg(m, t, false))) return 1.0;
  double lo = 1.0, hi = 1.25;
  while (!feasibleApartFromWorkspace(checkLeg(m, t.stretched(hi), false))) {
    if (hi >= kMaxSlowdown) return 0.0;
    lo = hi;
    hi = std::min(2 * hi, kMaxSlowdown);
  }
  while (hi / lo > 1.005) {
    const double mid = std::sqrt(lo * hi);
    (feasibleApartFromWorkspace(checkLeg(m, t.stretched(mid), false)) ? hi : lo) = mid;
  }
  return hi;
}

double pathLength_m(const Trajectory& t) {
  constexpr int kSamplesPerPiece = 64;
  double length = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Segment& s = t.segment(i);
    Eigen::Vector3d prev = s.position(0.0);
    for (int k = 1; k <= kSamplesPerPiece; ++k) {
      const Eigen::Vector3d p = s.position(s.duration_s * k / kSamplesPerPiece);
      length += (p - prev).norm();
      prev = p;
    }
  }
  return length;
}

PlannedLeg fitOneLeg(const Mission& m, std::size_t i, bool reversed, double ramp_s, double time_scale) {
  const Leg& leg = m.legs[i];
  PlannedLeg p;
  p.leg = i;
  p.reversed = reversed;
  p.ramp_s = ramp_s;
  ShapeFit fit;
  try {
    fit = fitLeg(leg.shape, {p.ramp_s, reversed}, {});
  } catch (const InputError& e) {
    throw InputError(legName(m, i) + ": " + e.what());
  }
  p.deviation_bound_m = fit.deviation_bound_m;
  p.yaw_deviation_bound_rad = fit.yaw_deviation_bound_rad;
  p.time_scale = time_scale;
  p.trajectory = time_scale == 1.0 ? fit.fit.trajectory : fit.fit.trajectory.stretched(time_scale);
  p.length_m = pathLength_m(p.trajectory);
  return p;
}

// A leg longer than a blob region is flown in parts of equal shape time, each from rest to
// rest (blobs change at rest only): the fewest parts that each fit a region.
constexpr std::size_t kMaxLegParts = 64;
void splitIntoParts(const Mission& m, PlannedLeg& leg, std::size_t region_pieces) {
  const Shape& shape = m.legs[leg.leg].shape;
  const double whole = shapeDuration_s(shape);
  for (std::size_t k = 2; k <= kMaxLegParts; ++k) {
    std::vector<Segment> segments;
    double bound = 0.0, yaw_bound = 0.0;
    bool fits = true;
    for (std::size_t j = 0; j < k && fits; ++j) {
      const std::size_t part = leg.reversed ? k - 1 - j : j;  // reversed: from the shape's end
      LegTiming timing{leg.ramp_s, leg.reversed, whole * static_cast<double>(part) / static_cast<double>(k),
                       part + 1 == k ? -1.0 : whole * static_cast<double>(part + 1) / static_cast<double>(k)};
      ShapeFit f;
      try {
        f = fitLeg(shape, timing, {});
      } catch (const InputError& e) {
        throw InputError(legName(m, leg.leg) + ": " + e.what());
      }
      fits = f.fit.trajectory.size() <= region_pieces;
      bound = std::max(bound, f.deviation_bound_m);
      yaw_bound = std::max(yaw_bound, f.yaw_deviation_bound_rad);
      for (const Segment& s : f.fit.trajectory.segments()) segments.push_back(s);  // one curve: its yaw continues
    }
    if (!fits) continue;
    const Trajectory t(std::move(segments));
    leg.trajectory = leg.time_scale == 1.0 ? t : t.stretched(leg.time_scale);
    leg.deviation_bound_m = bound;
    leg.yaw_deviation_bound_rad = yaw_bound;
    leg.parts = k;
    return;
  }
  throw PlanningError(legName(m, leg.leg) + ": the flight needs a blob sequence, and even in " + std::to_string(kMaxLegParts) +
                      " parts the leg does not fit the " + std::to_string(region_pieces) +
                      " pieces of a blob: shorten the leg, or give output.memory_bytes more room");
}

// Entry and exit of a planned leg: position and yaw where it starts and ends.
Pose legEnd(const PlannedLeg& p, bool exit) {
  const FlatState s = p.trajectory.state(exit ? p.trajectory.duration_s() : 0.0);
  Pose pose;
  pose.position_W = s.position_W;
  pose.yaw_rad = s.yaw_rad;
  return pose;
}

// One transition: from a pose through waypoints (in order) to a pose, or to the mission's
// own finish for the last one.
struct Section {
  Pose from;
  std::vector<std::size_t> waypoints;
  std::optional<Pose> to;  // none: the mission's finish
};

Mission sectionMission(const Mission& m, const Section& s) {
  Mission sub = m;
  sub.legs.clear();
  sub.fleet.reset();
  sub.waypoints.clear();
  for (std::size_t w : s.waypoints) sub.waypoints.push_back(m.waypoints[w]);
  sub.start.position_W = s.from.position_W;
  sub.start.yaw_rad = s.from.yaw_rad;
  sub.solver.order = OrderMode::kAsGiven;
  if (s.to) {
    sub.finish.mode = FinishMode::kFixed;
    sub.finish.pose.position_W = s.to->position_W;
    sub.finish.pose.yaw_rad = s.to->yaw_rad;
  } else if (m.finish.mode == FinishMode::kStart) {
    sub.finish.mode = FinishMode::kFixed;  // back to the mission's start, wherever this section begins
    sub.finish.pose = m.start;
  }
  return sub;
}

// Nothing to fly: no waypoint, and the end is where it begins (a closed leg's exit, or a
// flight that ends with a leg).
bool emptySection(const Mission& m, const Section& s) {
  if (!s.waypoints.empty()) return false;
  if (!s.to && m.finish.mode == FinishMode::kLast) return true;
  const Pose to = s.to ? *s.to : m.finish.mode == FinishMode::kStart ? m.start : m.finish.pose;
  return (to.position_W - s.from.position_W).norm() < 1e-6 && std::abs(std::remainder(to.yaw_rad - s.from.yaw_rad, kTwoPi)) < 1e-9;
}

std::size_t piecesOf(const std::vector<solvers::Knot>& knots) {
  std::size_t pieces = knots.empty() ? 0 : knots.size() - 1;
  for (const auto& k : knots) pieces += k.hold_s > 0.0 ? 1 : 0;
  return pieces;
}

// Appends `part` to `segments`, its yaw moved by whole turns to continue the yaw so far.
void appendContinuingYaw(std::vector<Segment>& segments, const Trajectory& part) {
  double shift = 0.0;
  if (!segments.empty() && !part.empty()) {
    const Segment& last = segments.back();
    const double end_yaw = last.axes[3].evaluate(last.duration_s);
    const double start_yaw = part.segment(0).axes[3].evaluate(0.0);
    shift = kTwoPi * std::round((end_yaw - start_yaw) / kTwoPi);
  }
  for (Segment s : part.segments()) {
    s.axes[3].c[0] += shift;
    segments.push_back(s);
  }
}

// Turns each reversible open leg the way whose joins to its neighbours in the order are
// shorter (straight-line distances; two passes, so that a leg sees its neighbours' choice).
void orientLegs(const Mission& m, const std::vector<std::size_t>& order, std::vector<PlannedLeg>& legs) {
  const std::size_t n = m.waypoints.size();
  auto endOf = [&](std::size_t node, bool exit) -> Eigen::Vector3d {
    if (node < n) return m.waypoints[node].position_W;
    return legEnd(legs[node - n], exit).position_W;
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (order[k] < n) continue;
      PlannedLeg& leg = legs[order[k] - n];
      if (m.legs[leg.leg].direction == LegDirection::kFixed) continue;
      const Eigen::Vector3d a = legEnd(leg, false).position_W, b = legEnd(leg, true).position_W;
      if ((a - b).norm() < 1e-6) continue;  // closed: either way joins the same
      const Eigen::Vector3d before = k == 0 ? m.start.position_W : endOf(order[k - 1], true);
      std::optional<Eigen::Vector3d> after;
      if (k + 1 < order.size()) after = endOf(order[k + 1], false);
      else if (m.finish.mode == FinishMode::kStart) after = m.start.position_W;
      else if (m.finish.mode == FinishMode::kFixed) after = m.finish.pose.position_W;
      const double keep = (before - a).norm() + (after ? (b - *after).norm() : 0.0);
      const double turn = (before - b).norm() + (after ? (a - *after).norm() : 0.0);
      if (turn < keep - 1e-9) leg = fitOneLeg(m, leg.leg, !leg.reversed, leg.ramp_s, leg.time_scale);
    }
  }
}

}  // namespace

Mission orderingMission(const Mission& mission) {
  Mission m = mission;
  m.legs.clear();
  for (const Leg& leg : mission.legs) {
    Waypoint w;
    w.id = leg.id;
    w.priority = leg.priority;
    w.drone = leg.drone;
    w.where = leg.where;
    const LegTiming timing{legRamp_s(mission, leg), false};
    w.position_W = legState(leg.shape, timing, legDuration_s(leg.shape, timing) / 2).position_W;
    w.hold_s = legDuration_s(leg.shape, timing);
    m.waypoints.push_back(w);
  }
  return m;
}

DroneLegMission droneLegMission(const Mission& mission, const Allocation& allocation, std::size_t drone) {
  DroneLegMission out;
  out.mission = droneMission(orderingMission(mission), allocation, drone);
  Mission& m = out.mission;
  m.waypoints.clear();
  m.legs.clear();
  const std::size_t n = mission.waypoints.size();
  const std::vector<std::size_t>& nodes = allocation.drones.at(drone).order;
  for (std::size_t node : nodes) {
    if (node >= n) continue;
    Waypoint w = mission.waypoints[node];
    w.drone.clear();
    m.waypoints.push_back(w);
  }
  std::size_t next_waypoint = 0;
  for (std::size_t node : nodes) {
    if (node < n) {
      out.order.push_back(next_waypoint++);
    } else {
      out.order.push_back(m.waypoints.size() + m.legs.size());
      m.legs.push_back(mission.legs.at(node - n));
    }
  }
  return out;
}

const std::string& nodeId(const Mission& mission, std::size_t node) {
  return node < mission.waypoints.size() ? mission.waypoints[node].id : mission.legs.at(node - mission.waypoints.size()).id;
}

std::vector<PlannedLeg> fitMissionLegs(const Mission& m, std::vector<std::string>& warnings) {
  std::vector<PlannedLeg> out;
  std::optional<geometry::CollisionWorld> world;
  if (!m.obstacles.empty()) world = geometry::CollisionWorld::fromMission(m, nullptr);
  const solvers::FeasibilityOracle tables = firmwareOracle(m);
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    double ramp_s = legRamp_s(m, m.legs[i]);
    PlannedLeg p;
    std::optional<FeasibilityReport> at_speed;
    // The firmware tables round each piece on its own (compressed: millimetre control
    // points), so the short pieces of a quick ramp can break the continuity of the table;
    // a longer ramp gives longer pieces.
    for (int attempt = 0; attempt < kRampAttempts; ++attempt, ramp_s *= kRampGrowth) {
      p = fitOneLeg(m, i, false, ramp_s, 1.0);
      at_speed = checkLeg(m, p.trajectory, true);
      for (const auto& c : at_speed->checks) {
        if (c.name == "workspace" && !c.ok()) {
          std::ostringstream s;
          s << legName(m, i) << ": leaves the workspace's interior (radius + clearance from its faces) at t = " << c.time_s
            << " s of the leg, by " << -c.attained << " m: move or shrink the leg";
          throw InputError(s.str());
        }
      }
      if (world) {
        const LimitCheck clear = geometry::certifyClearance(p.trajectory, *world, m.requiredClearance_m());
        if (!clear.ok()) {
          std::ostringstream s;
          s << legName(m, i) << ": passes " << clear.attained + m.vehicle.radius_m - m.requiredClearance_m()
            << " m from an obstacle (surface to surface) at t = " << clear.time_s << " s of the leg, closer than the clearance of "
            << m.clearance_m << " m: move the leg or the obstacle";
          throw InputError(s.str());
        }
      }
      const double scale = slowdownToLimits(m, p.trajectory);
      if (scale == 0.0) {
        throw PlanningError(legName(m, i) + ": even " + std::to_string(static_cast<int>(kMaxSlowdown)) +
                            " times slower the leg breaks a limit: " + failedChecks(checkLeg(m, p.trajectory.stretched(kMaxSlowdown), false)));
      }
      if (scale > 1.0) p = fitOneLeg(m, i, false, ramp_s, scale);
      if (tables(p.trajectory) <= 1.0) break;
    }
    if (p.time_scale > 1.0) {
      std::ostringstream s;
      s.precision(4);
      s << legName(m, i) << ": flown " << p.time_scale << " times slower than given (peak speed " << shapeBounds(m.legs[i].shape).speed_mps
        << " -> " << shapeBounds(m.legs[i].shape).speed_mps / p.time_scale << " m/s): at the given speed " << failedChecks(*at_speed);
      warnings.push_back(s.str());
    }
    out.push_back(std::move(p));
  }
  return out;
}

Plan planMissionWithLegs(const Mission& mission, const PlanOptions& options) {
  const auto t_total = Clock::now();
  Plan plan;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  const std::uint64_t seed = options.seed.value_or(mission.solver.seed);

  auto t0 = Clock::now();
  say("fitting the legs");
  plan.legs = fitMissionLegs(mission, plan.warnings);

  say("building the collision world and routes");
  const Mission nodes = orderingMission(mission);
  const MissionWorld world = prepareWorld(nodes, seed);
  plan.warnings.insert(plan.warnings.end(), world.warnings.begin(), world.warnings.end());
  plan.times.routes_s = since(t0);
  say("ordering waypoints and legs");
  if (options.order) {
    if (options.order->size() != nodes.waypoints.size()) throw LogicError("planMissionWithLegs: the given order does not visit every node once");
    plan.ordering.order = *options.order;  // a fleet's allocation
  } else {
    plan.ordering = orderWaypoints(nodes, world, options.seed);
  }
  plan.warnings.insert(plan.warnings.end(), plan.ordering.warnings.begin(), plan.ordering.warnings.end());
  orientLegs(mission, plan.ordering.order, plan.legs);
  plan.times.order_s = since(t0);

  // The transitions between the legs.
  const std::size_t n = mission.waypoints.size();
  std::vector<Section> sections(1);
  sections.front().from = mission.start;
  std::vector<std::size_t> leg_after;  // leg_after[k]: the leg flown after section k
  for (std::size_t node : plan.ordering.order) {
    if (node < n) {
      sections.back().waypoints.push_back(node);
      continue;
    }
    const PlannedLeg& leg = plan.legs[node - n];
    sections.back().to = legEnd(leg, false);
    leg_after.push_back(node - n);
    sections.push_back({legEnd(leg, true), {}, std::nullopt});
  }

  t0 = Clock::now();
  struct Planned {
    Mission mission;
    MissionWorld world;
    Ordering ordering;
    KnotPlan knots;
    bool empty = false;
  };
  std::vector<Planned> parts;
  double length_m = 0.0;
  for (const PlannedLeg& leg : plan.legs) length_m += leg.length_m;
  std::vector<std::size_t> unsplit;
  for (const Section& s : sections) {
    Planned p;
    p.empty = emptySection(mission, s);
    p.mission = sectionMission(mission, s);
    if (!p.empty) {
      p.world = prepareWorld(p.mission, seed);
      p.ordering = orderWaypoints(p.mission, p.world, seed);
      length_m += p.ordering.length_m;
      unsplit.push_back(piecesOf(flightKnots(p.mission, p.ordering.order, p.world.routes ? &*p.world.routes : nullptr,
                                             std::numeric_limits<std::size_t>::max() / 4)));
    } else {
      unsplit.push_back(0);
    }
    parts.push_back(std::move(p));
  }
  plan.ordering.length_m = length_m;
  refuseImpossibleFlight(mission, plan.ordering);

  // Knots: long legs split while the whole flight still fits one table, then hand-over
  // stops when it does not (every section ends at rest, so blobs may also end there).
  std::size_t leg_pieces = 0;
  for (const PlannedLeg& leg : plan.legs) leg_pieces += leg.trajectory.size();
  std::size_t settled = 0;  // pieces of the sections planned so far, after their splits
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty) continue;
    std::size_t others = leg_pieces + settled;
    for (std::size_t j = k + 1; j < parts.size(); ++j) others += unsplit[j];
    parts[k].knots.knots = flightKnots(parts[k].mission, parts[k].ordering.order, parts[k].world.routes ? &*parts[k].world.routes : nullptr, others);
    settled += piecesOf(parts[k].knots.knots);
  }
  const auto [region_pieces, whole_pieces] = tablePieceBudget(mission);
  if (settled + leg_pieces > whole_pieces && region_pieces > 0) {
    for (PlannedLeg& leg : plan.legs) {
      if (leg.trajectory.size() > region_pieces) splitIntoParts(mission, leg, region_pieces);
    }
    for (Planned& p : parts) {
      if (!p.empty) p.knots.handover_stops = addHandOverStops(p.knots.knots, region_pieces, 0, mission.limits);
    }
  }

  // Each transition on its own, then the flight: transition, leg, transition, ...
  struct Part {
    Trajectory trajectory;
    std::optional<std::size_t> leg;  // index into plan.legs
    double time_scale = 1.0;         // applied after planning (the tables' joins)
  };
  std::vector<Part> flight;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    Planned& p = parts[k];
    if (!p.empty) {
      if (parts.size() > 1) say("planning transition " + std::to_string(k + 1) + " of " + std::to_string(parts.size()));
      OptimisedTrajectory o = optimiseTrajectory(p.mission, p.knots, p.world, options.progress);
      const Certificate own = certifyPlan(p.mission, o.trajectory, p.world);
      if (!own.report.feasible()) {
        throw PlanningError(mission.file + ": no certified feasible" + std::string(p.world.world ? ", collision-free" : "") +
                            " transition " + std::to_string(k + 1) + " (to " + (k < leg_after.size() ? "leg '" + mission.legs[leg_after[k]].id + "'" : "the finish") +
                            ") was found within the budget: " + failedChecks(own.report));
      }
      flight.push_back({o.trajectory, std::nullopt});
      names.push_back(o.optimiser);
      plan.optimised.repair_rounds += o.repair_rounds;
      plan.optimised.knots.handover_stops += o.knots.handover_stops;
      plan.optimised.knots.knots.insert(plan.optimised.knots.knots.end(), o.knots.knots.begin(), o.knots.knots.end());
      plan.warnings.insert(plan.warnings.end(), o.warnings.begin(), o.warnings.end());
      plan.optimised.time_scale = std::max(plan.optimised.time_scale, o.time_scale);
    }
    if (k < leg_after.size()) {
      const PlannedLeg& leg = plan.legs[leg_after[k]];
      flight.push_back({leg.trajectory, leg_after[k]});
      for (bool exit : {false, true}) {
        solvers::Knot knot;
        knot.position_W = legEnd(leg, exit).position_W;
        knot.rest = true;
        knot.mission_point = true;  // a rest the mission requires
        plan.optimised.knots.knots.push_back(knot);
      }
    }
  }
  auto assemble = [&] {
    std::vector<Segment> segments;
    double t = 0.0;
    for (const Part& part : flight) {
      const Trajectory piece = part.time_scale == 1.0 ? part.trajectory : part.trajectory.stretched(part.time_scale);
      if (part.leg) plan.legs[*part.leg].start_time_s = t;
      appendContinuingYaw(segments, piece);
      t += piece.duration_s();
    }
    return Trajectory(std::move(segments));
  };
  // The parts were certified alone, where their first and last joins are no joins: the
  // tables round a short end piece (a quick turn on the spot, a ramp) so that its end is no
  // longer at rest, which breaks the continuity of the whole. Every part begins and ends at
  // rest, so a part may be slowed alone: the part holding each failure is, until the
  // tables certify (or the rounds run out: the certificate below then says why).
  plan.optimised.trajectory = assemble();
  for (int round = 0; round < kTableRounds; ++round) {
    std::vector<double> failures;
    try {
      failures = firmwareFailureTimes(plan.optimised.trajectory, mission);
    } catch (const InputError&) {
      break;  // a format cannot hold the flight: the export says why
    }
    if (failures.empty()) break;
    double t = 0.0;
    for (Part& part : flight) {
      const double d = part.trajectory.duration_s() * part.time_scale;
      // Failure times are the tables' (compressed durations are whole milliseconds): a
      // failure that near a join may be either part's.
      const bool holds = std::any_of(failures.begin(), failures.end(), [&](double f) { return f >= t - kJoinSlack_s && f <= t + d + kJoinSlack_s; });
      if (holds) part.time_scale *= kTableStretch;
      t += d;
    }
    plan.optimised.trajectory = assemble();
  }
  for (const Part& part : flight) {
    if (!part.leg || part.time_scale == 1.0) continue;
    PlannedLeg& leg = plan.legs[*part.leg];
    leg.time_scale *= part.time_scale;
    leg.trajectory = leg.trajectory.stretched(part.time_scale);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::string optimiser;
  for (const auto& name : names) optimiser += (optimiser.empty() ? "" : "; ") + name;
  plan.optimised.optimiser = (optimiser.empty() ? std::string("legs only") : optimiser) + " (transitions between " +
                             std::to_string(plan.legs.size()) + " leg" + (plan.legs.size() == 1 ? "" : "s") + ")";
  plan.times.trajectory_s = since(t0);

  t0 = Clock::now();
  say("verifying");
  plan.certificate = certifyPlan(mission, plan.optimised.trajectory, world);
  plan.times.verify_s = since(t0);
  plan.times.total_s = since(t_total);
  if (!plan.certificate.report.feasible()) {
    throw PlanningError(mission.file + ": no certified feasible" + std::string(world.world ? ", collision-free" : "") +
                        " trajectory was found within the budget: " + failedChecks(plan.certificate.report) +
                        ". Raise the limits (e.g. limits.velocity, limits.motor_thrust_fraction), move the waypoints, legs or obstacles");
  }
  return plan;
}

}  // namespace cfplan::planner
