#include "cli/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "export/memory_plan.hpp"
#include "export/trajectory_io.hpp"
#include "geometry/clearance.hpp"
#include "geometry/mission_check.hpp"
#include "geometry/routes.hpp"
#include "geometry/world.hpp"
#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"
#include "solvers/time_refinement.hpp"
#include "solvers/tsp.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Routes keep this much more than vehicle radius + clearance from the obstacles.
constexpr double kRouteMargin_m = 0.05;
// Rounds of knot insertion where a curve comes too close to an obstacle.
constexpr std::size_t kMaxRepairRounds = 8;
// Longer flights are refused up front (exit 3): no battery lasts a day.
constexpr double kMaxFlight_s = 86400.0;
// Candidates by name: the segment-wise refined min-snap, and the floor that stops at
// every knot.
constexpr const char* kRefinedMinSnap = "min-snap with segment-wise time refinement";
constexpr const char* kStopAtEveryKnot = "stop at every knot";

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The peak-to-limit ratio of one check as the stretch search reads it; `stretchable`
// checks improve when the trajectory is played slower.
double checkRatio(const LimitCheck& c, bool continuity_stretchable) {
  double ratio = 0.0;
  if (c.name == "workspace" || (c.name == "continuity" && !continuity_stretchable)) {
    ratio = c.ok() ? 0.0 : 1e6;  // the path itself, not its timing: stretching cannot help
  } else if (c.lowerBound()) {
    ratio = c.peak > 0 ? c.limit / c.peak : 1e6;
  } else {
    ratio = c.limit > 0 ? c.peak / c.limit : 1e6;
  }
  if (c.verdict == Verdict::kSatisfied) return std::min(ratio, 1.0);
  return std::max(ratio, 1.0 + 1e-6);
}

// The certified checker as the stretch search's oracle: the worst peak-to-limit ratio,
// above 1 for anything not proven. Uses verdict-only checking (fast); peaks are refined
// once at the end.
solvers::FeasibilityOracle certifiedOracle(const Mission& m) {
  // Aim inside the limits by the margin (see TrajectorySettings::limit_margin).
  const double keep = 1.0 - m.solver.trajectory.limit_margin;
  Limits limits = m.limits;
  limits.velocity_mps *= keep;
  limits.acceleration_mps2 *= keep;
  limits.roll_pitch_rate_radps *= keep;
  limits.yaw_rate_radps *= keep;
  limits.tilt_rad *= keep;
  limits.motor_thrust_fraction *= keep;
  Vehicle vehicle = m.vehicle;
  vehicle.motor_thrust_min_N += (1.0 - keep) * (vehicle.hoverMotorThrust_N() - vehicle.motor_thrust_min_N);
  return [limits, vehicle, volume = m.flightVolume()](const Trajectory& t) {
    FeasibilityOptions o;
    o.refine_peaks = false;
    const FeasibilityReport r = checkFeasibility(t, vehicle, limits, volume, o);
    double worst = 0.0;
    for (const auto& c : r.checks) worst = std::max(worst, checkRatio(c, false));
    return worst;
  };
}

// The firmware tables the mission writes, decoded and certified against the mission's own
// limits. Rounding (float32, compressed millimetres and milliseconds) moves derivatives by
// amounts that grow as 1/T^k on short pieces, so slower playing helps, continuity included.
solvers::FeasibilityOracle firmwareOracle(const Mission& m) {
  return [&m, volume = m.flightVolume()](const Trajectory& t) {
    double worst = 0.0;
    for (OutputFormat f : m.output.formats) {
      if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
      Trajectory flown;
      try {
        flown = asFlown(t, f, m);
      } catch (const InputError&) {
        return 1e6;  // the format cannot hold it (range, piece length): the export will say why
      }
      FeasibilityOptions o;
      o.refine_peaks = false;
      for (const auto& c : checkFeasibility(flown, m.vehicle, m.limits, volume, o).checks) worst = std::max(worst, checkRatio(c, true));
    }
    return worst;
  };
}

// Consecutive knots at the same place (a waypoint on the start, twins in the list) would
// make zero-length pieces that any timing flies "feasibly", down to microseconds that no
// firmware format holds. They become one knot: holds add up, a rest stays a rest, and a
// yaw given later wins over a free one. Knots that differ only in yaw stay apart: a turn on
// the spot is a real piece, timed by the yaw-rate limit.
std::vector<solvers::Knot> mergeCoincident(const std::vector<solvers::Knot>& knots) {
  constexpr double kSamePlace_m = 1e-6;
  constexpr double kSameYaw_rad = 1e-9;
  std::vector<solvers::Knot> out;
  for (const solvers::Knot& k : knots) {
    if (!out.empty() && (out.back().position_W - k.position_W).norm() < kSamePlace_m) {
      solvers::Knot& prev = out.back();
      const bool yaw_agrees = !k.yaw_rad || !prev.yaw_rad || std::abs(*k.yaw_rad - *prev.yaw_rad) < kSameYaw_rad;
      if (yaw_agrees) {
        if (k.yaw_rad) prev.yaw_rad = k.yaw_rad;
        prev.hold_s += k.hold_s;
        prev.rest = prev.rest || k.rest;
        prev.mission_point = prev.mission_point || k.mission_point;
        continue;
      }
    }
    out.push_back(k);
  }
  return out;
}

// One degree-7 piece from rest to rest has a peak speed 35/16 of its mean, so a long
// straight leg between two stops (a turn-around, the way to a hold) flies at under half the
// speed limit. Pass-through knots on the chord (collision-free: it is a route edge) give the
// optimiser pieces to accelerate, cruise and brake in. Legs longer than the distance flown
// at the speed limit in kLegSeconds are split evenly, the longest first, as long as the
// flight still fits one poly4d table in the trajectory memory (more pieces would cost the
// user a blob sequence).
constexpr double kLegSeconds = 2.0;
std::vector<solvers::Knot> splitLongLegs(const std::vector<solvers::Knot>& knots, const Mission& m) {
  if (knots.size() < 2) return knots;
  const double longest_m = std::max(0.25, m.limits.velocity_mps * kLegSeconds);
  std::size_t pieces = knots.size() - 1;
  for (const auto& k : knots) pieces += k.hold_s > 0.0 ? 1 : 0;
  const std::size_t capacity = firmware::poly4dPiecesPerBlob(m.output.memory_bytes);
  std::size_t spare = capacity > pieces ? capacity - pieces : 0;
  std::vector<std::size_t> legs(knots.size() - 1);
  for (std::size_t i = 0; i < legs.size(); ++i) legs[i] = i;
  auto length = [&](std::size_t leg) { return (knots[leg + 1].position_W - knots[leg].position_W).norm(); };
  std::stable_sort(legs.begin(), legs.end(), [&](std::size_t a, std::size_t b) { return length(a) > length(b); });
  std::vector<std::size_t> extra(legs.size(), 0);
  for (std::size_t leg : legs) {
    const auto wanted = static_cast<std::size_t>(std::ceil(length(leg) / longest_m));
    if (wanted < 2 || spare == 0) continue;
    extra[leg] = std::min(wanted - 1, spare);
    spare -= extra[leg];
  }
  std::vector<solvers::Knot> out{knots.front()};
  for (std::size_t leg = 0; leg < extra.size(); ++leg) {
    const Eigen::Vector3d a = knots[leg].position_W, b = knots[leg + 1].position_W;
    for (std::size_t k = 1; k <= extra[leg]; ++k) {
      solvers::Knot mid;
      mid.position_W = a + (b - a) * (static_cast<double>(k) / static_cast<double>(extra[leg] + 1));
      out.push_back(mid);
    }
    out.push_back(knots[leg + 1]);
  }
  return out;
}

// Flights longer than one table are flown blob by blob (export/memory_plan), and every
// hand-over must be at rest, so that a start late by radio latency adds a hover, never a
// jump. Walking along the flight, each blob ends at the furthest stop within one region:
// an existing rest or hold in the region's second half if there is one (free), else the
// furthest waypoint (a turn, where the flight is slow anyway), else the furthest knot.
// Regions hold `region_pieces` pieces; nothing changes when all of them fit `whole_pieces`.
std::size_t addHandOverStops(std::vector<solvers::Knot>& knots, std::size_t region_pieces, std::size_t whole_pieces) {
  // first[k]: the index of the piece that leaves knot k (a hold's hover piece comes first).
  std::vector<std::size_t> first(knots.size(), 0);
  std::size_t pieces = 0;
  for (std::size_t k = 0; k < knots.size(); ++k) {
    first[k] = pieces;
    if (k + 1 < knots.size()) pieces += 1 + (knots[k].hold_s > 0.0 ? 1 : 0);
  }
  if (pieces <= whole_pieces || region_pieces == 0) return 0;
  std::size_t added = 0, blob_start = 0;
  while (pieces - blob_start > region_pieces) {
    // A cut at knot k ends the blob before the piece leaving k (after its hover, if any).
    auto cutAt = [&](std::size_t k) { return first[k] + (knots[k].hold_s > 0.0 ? 1 : 0); };
    std::size_t best_stop = 0, best_waypoint = 0, best_any = 0;
    for (std::size_t k = 1; k + 1 < knots.size(); ++k) {
      const std::size_t at = knots[k].hold_s > 0.0 ? cutAt(k) : first[k];
      if (first[k] <= blob_start || at - blob_start > region_pieces) continue;
      if (knots[k].stops() && 2 * (at - blob_start) >= region_pieces) best_stop = k;
      if (knots[k].mission_point) best_waypoint = k;
      best_any = k;
    }
    const std::size_t k = best_stop ? best_stop : best_waypoint ? best_waypoint : best_any;
    if (k == 0) break;  // cannot happen: every piece ends at a knot
    if (!knots[k].stops()) {
      knots[k].rest = true;
      ++added;
    }
    blob_start = knots[k].hold_s > 0.0 ? cutAt(k) : first[k];
  }
  return added;
}

// Pieces per region and in the whole memory for the firmware tables the mission writes
// (poly4d when it writes poly4d or a header, which also serves compressed; compressed alone
// at its largest piece, 59 bytes); zeros when it writes neither.
std::pair<std::size_t, std::size_t> tablePieceBudget(const Mission& m) {
  const auto wants = [&](OutputFormat f) {
    return std::find(m.output.formats.begin(), m.output.formats.end(), f) != m.output.formats.end();
  };
  const std::size_t memory = m.output.memory_bytes;
  if (wants(OutputFormat::kPoly4d) || wants(OutputFormat::kHeader)) {
    return {firmware::poly4dPiecesPerRegion(memory), firmware::poly4dPiecesPerBlob(memory)};
  }
  if (wants(OutputFormat::kCompressed)) {
    constexpr std::size_t kLargestPiece = firmware::kCompressedPieceHeaderBytes + 4 * 7 * 2;
    constexpr std::size_t kOverhead = firmware::kCompressedStartBytes + firmware::kCompressedTerminatorBytes;
    auto fit = [&](std::size_t bytes) { return bytes > kOverhead ? (bytes - kOverhead) / kLargestPiece : 0; };
    return {fit((memory / 2) / 4 * 4), fit(memory)};
  }
  return {0, 0};
}

// Knots through the mission points in flight order; with obstacles, the interior vertices
// of each leg's collision-free route become pass-through knots.
std::vector<solvers::Knot> knotsFor(const Mission& m, const std::vector<std::size_t>& order, const geometry::RouteMap* routes) {
  std::vector<solvers::Knot> knots;
  solvers::Knot start;
  start.position_W = m.start.position_W;
  start.yaw_rad = m.start.yaw_rad;
  start.rest = true;
  start.mission_point = true;
  knots.push_back(start);
  // A start in the workspace's margin (a pad on the floor) is left along the face's
  // normal: a rest at the first point with room makes that piece a straight line (rest to
  // rest, so on its chord whatever the timing). Coincident when the start has room.
  start.position_W = m.padExit(m.start.position_W);
  knots.push_back(start);
  std::size_t previous_node = 0;  // route nodes: 0 start, 1..N waypoints, N + 1 fixed finish
  auto via = [&](std::size_t node) {
    if (!routes) return;
    const std::vector<Eigen::Vector3d> path = routes->path(previous_node, node);
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
      solvers::Knot v;
      v.position_W = path[k];
      knots.push_back(v);
    }
    previous_node = node;
  };
  for (std::size_t w : order) {
    via(w + 1);
    const Waypoint& wp = m.waypoints[w];
    solvers::Knot k;
    k.position_W = wp.position_W;
    k.yaw_rad = wp.yaw_rad;
    k.hold_s = wp.hold_s;
    k.mission_point = true;
    knots.push_back(k);
  }
  if (m.finish.mode != FinishMode::kLast || order.empty()) {
    const bool fixed = m.finish.mode == FinishMode::kFixed;
    via(fixed ? m.waypoints.size() + 1 : 0);
    const Pose end = fixed ? m.finish.pose : m.start;
    solvers::Knot k;
    k.position_W = m.padExit(end.position_W);  // the landing, along the face's normal
    k.yaw_rad = end.yaw_rad;
    k.rest = true;
    k.mission_point = true;
    knots.push_back(k);
    k.position_W = end.position_W;
    knots.push_back(k);
  } else if (knots.back().hold_s > 0.0) {
    // Ends with a hold at the last waypoint: the hover piece is the end of the flight.
    knots.back().rest = true;
  }
  return splitLongLegs(mergeCoincident(knots), m);
}

std::string failedChecks(const FeasibilityReport& r) {
  std::ostringstream s;
  const char* sep = "";
  for (const auto& c : r.checks) {
    if (c.ok()) continue;
    s << sep << c.name << " " << verdictName(c.verdict) << " (" << (c.verdict == Verdict::kViolated ? c.attained : c.peak)
      << " " << c.unit << " against " << c.limit << " " << c.unit << " at t = " << c.time_s << " s)";
    sep = "; ";
  }
  return s.str();
}

}  // namespace

Trajectory asFlown(const Trajectory& trajectory, OutputFormat format, const Mission& mission) {
  // Blob by blob, as written: each compressed blob has its own start point and grid.
  firmware::MemoryPlanOptions memory;
  memory.memory_bytes = mission.output.memory_bytes;
  memory.source = mission.file;
  const firmware::MemoryPlan plan = firmware::planMemory(trajectory, format, memory);
  std::vector<Segment> flown;
  for (const firmware::Blob& b : plan.blobs) {
    const std::string bytes(b.bytes.begin(), b.bytes.end());
    const Trajectory part = firmware::parseTrajectory(bytes, format, formatName(format)).trajectory;
    flown.insert(flown.end(), part.segments().begin(), part.segments().end());
  }
  return Trajectory(std::move(flown));
}

MissionWorld prepareWorld(const Mission& mission, std::uint64_t seed) {
  MissionWorld mw;
  if (mission.obstacles.empty()) return mw;
  const double required = mission.vehicle.radius_m + mission.clearance_m;
  mw.world = geometry::CollisionWorld::fromMission(mission, &mw.warnings);
  const Diagnostics points = geometry::checkMissionPoints(mission, *mw.world);
  std::string errors;
  for (const auto& d : points.items()) {
    if (d.severity == Severity::kWarning) mw.warnings.push_back(d.format());
    else errors.append(errors.empty() ? "" : "\n").append(d.format());
  }
  if (!errors.empty()) throw InputError(errors);
  // Routes keep a little more than the required clearance, so that the smooth curve around
  // them has room before it touches the requirement; the margin shrinks when a mission point
  // is closer than that (it still meets the requirement, or the check above refused it).
  // Routes run between the points where the flight has room: a start or finish on a pad
  // is joined to its pad exit by the straight take-off or landing (knotsFor).
  std::vector<Eigen::Vector3d> route_points = solvers::missionPoints(mission);
  route_points.front() = mission.padExit(route_points.front());
  if (mission.finish.mode == FinishMode::kFixed) route_points.back() = mission.padExit(route_points.back());
  std::optional<Workspace> interior;
  if (mission.workspace) interior = mission.workspace->shrunk(required);
  double margin = kRouteMargin_m;
  for (const auto& p : route_points) {
    if (auto d = mw.world->nearest(p, 0.0)) margin = std::min(margin, 0.9 * (d->distance_m - required));
  }
  geometry::RouteOptions ro;
  ro.seed = seed;
  mw.routes = geometry::buildRoutes(*mw.world, route_points, required + std::max(0.0, margin), interior, ro);
  const std::vector<std::size_t> lost = mw.routes->unreachableFrom(0);
  if (!lost.empty()) {
    std::string names;
    for (std::size_t node : lost) {
      const std::string name = node <= mission.waypoints.size() ? "waypoint '" + mission.waypoints[node - 1].id + "'" : "the finish";
      names.append(names.empty() ? "" : ", ").append(name);
    }
    std::ostringstream m;
    m << mission.file << ": no collision-free route reaches " << names << " from the start (vehicle radius "
      << mission.vehicle.radius_m << " m + clearance " << mission.clearance_m << " m)";
    throw PlanningError(m.str());
  }
  return mw;
}

solvers::TspProblem orderingProblem(const Mission& mission, const MissionWorld& mw) {
  if (!mw.routes) return solvers::missionProblem(mission);
  const geometry::RouteMap& routes = *mw.routes;
  return solvers::missionProblem(
      mission, solvers::DistanceMatrix::fromFunction(routes.size(), [&](std::size_t i, std::size_t j) { return routes.distance(i, j); }));
}

Plan planMission(const Mission& mission, const PlanOptions& options) {
  const auto t_total = Clock::now();
  Plan plan;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };

  // 0. obstacles: the collision world, the mission points against it, the routes
  auto t0 = Clock::now();
  say("building the collision world and routes");
  MissionWorld mw = prepareWorld(mission, options.seed.value_or(mission.solver.seed));
  plan.warnings = mw.warnings;
  const std::optional<geometry::CollisionWorld>& world = mw.world;
  const std::optional<geometry::RouteMap>& routes = mw.routes;
  const double required = mission.vehicle.radius_m + mission.clearance_m;
  plan.times.routes_s = since(t0);

  // 1. order
  say("ordering waypoints");
  const solvers::TspProblem problem = orderingProblem(mission, mw);
  solvers::TspSummary tour;
  if (mission.solver.order == OrderMode::kAsGiven) {
    tour = solvers::summarizeOrder(problem, problem.waypoints);
  } else {
    solvers::TspOptions tsp = solvers::missionOptions(mission);
    if (options.seed) tsp.seed = *options.seed;
    tour = solvers::solveTsp(problem, tsp);
  }
  for (std::size_t node : tour.order) plan.order.push_back(node - 1);
  plan.length_m = tour.length_m;
  plan.times.order_s = since(t0);

  // Hovering must be possible at all, or no timing can help.
  {
    const double f_hover = mission.vehicle.hoverMotorThrust_N();
    const double f_max = mission.limits.motor_thrust_fraction * mission.vehicle.motor_thrust_max_N;
    if (f_hover >= f_max || f_hover <= mission.vehicle.motor_thrust_min_N) {
      std::ostringstream m;
      m << mission.file << ": motor_thrust_max: hovering needs " << f_hover << " N per motor, but the limits allow "
        << mission.vehicle.motor_thrust_min_N << " .. " << f_max << " N (motor_thrust_fraction " << mission.limits.motor_thrust_fraction
        << " x motor_thrust_max " << mission.vehicle.motor_thrust_max_N << " N): no trajectory can be feasible";
      throw PlanningError(m.str());
    }
  }

  // A flight that cannot take less than a day is a mistake in the limits (or units), and
  // planning it only runs for minutes before failing in the tables' number formats.
  {
    double holds_s = 0.0;
    for (const Waypoint& w : mission.waypoints) holds_s += w.hold_s;
    const double lower_bound_s = plan.length_m / mission.limits.velocity_mps + holds_s;
    if (lower_bound_s > kMaxFlight_s) {
      std::ostringstream m;
      m << std::setprecision(6) << mission.file << ": limits.velocity: the route of " << plan.length_m << " m at "
        << mission.limits.velocity_mps << " m/s plus " << holds_s << " s of holds takes at least " << lower_bound_s / 3600.0
        << " h, more than the " << kMaxFlight_s / 3600.0 << " h cfplan plans (a battery lasts minutes)";
      throw PlanningError(m.str());
    }
  }

  // 2. trajectory: min-snap through the knots, time allocation, the smallest stretch the
  //    certified checker accepts; where a curve comes too close to an obstacle, the leg's
  //    straight (collision-free) route edge gets its midpoint as a new knot, and again.
  //
  //    Why knots on the route rather than signed-distance constraints in the NLP or convex
  //    corridors: every route edge is certified free for a sphere of the required radius
  //    plus a margin, and a min-snap piece between two knots approaches its chord as the
  //    piece shortens, so inserting route points ends collision-free once the pieces are
  //    short compared with the margin (8 rounds at most here, then exit 3), without making
  //    the NLP non-convex in the positions; the time allocation stays a problem in
  //    durations and derivatives only, and uniform stretching (which the
  //    certification uses) never changes the path, so clearance is checked once per
  //    candidate. The cost is more knots than a corridor method needs on cluttered maps.
  t0 = Clock::now();
  std::vector<solvers::Knot> knots = knotsFor(mission, plan.order, routes ? &*routes : nullptr);
  if (knots.size() == 1) {
    // Every point is the start: the flight is a hover there (the holds, or one second).
    Segment hover;
    hover.duration_s = knots[0].hold_s > 0.0 ? knots[0].hold_s : 1.0;
    for (int a = 0; a < 3; ++a) hover.axes[static_cast<std::size_t>(a)] = Polynomial::constant(knots[0].position_W[a]);
    hover.axes[3] = Polynomial::constant(knots[0].yaw_rad.value_or(mission.start.yaw_rad));
    plan.trajectory = Trajectory({hover});
    plan.optimiser = "hover: every point is the start";
  }
  const Limits& L = mission.limits;
  const TrajectorySettings& ts = mission.solver.trajectory;
  const solvers::FeasibilityOracle oracle = certifiedOracle(mission);
  solvers::StretchResult chosen;
  bool found = !plan.trajectory.empty();  // the hover needs no optimisation
  const auto [region_pieces, whole_pieces] = tablePieceBudget(mission);
  for (std::size_t round = 0; round <= kMaxRepairRounds && !found; ++round) {
    // Hand-overs at rest where the flight needs several blobs (again after each repair
    // round: added knots move the pieces).
    plan.handover_stops += addHandOverStops(knots, region_pieces, whole_pieces);
    const solvers::MinSnapProblem snap(knots);
    const std::vector<double> initial =
        solvers::heuristicDurations(knots, L.velocity_mps, L.acceleration_mps2, 0.1, L.yaw_rate_radps);
    // Candidates, each stretched until the certified checker accepts it; the shortest wins.
    std::vector<std::pair<std::string, solvers::StretchResult>> candidates;
    auto certify = [&](const std::string& name, const std::vector<double>& durations, const std::vector<solvers::KnotState>& states) {
      say("certifying " + name);
      solvers::StretchResult s = solvers::stretchUntilFeasible(snap, durations, states, oracle);
      if (s.feasible) candidates.emplace_back(name, std::move(s));
    };
    if (ts.objective == TrajectoryObjective::kFastest) {
      // Segment-wise refinement of min-snap times: milliseconds, a good start for the NLP.
      say("refining segment times");
      const solvers::RefineResult refined = solvers::refineTimesPerSegment(snap, initial, L, mission.vehicle);
      certify(kRefinedMinSnap, refined.durations_s, refined.solution.knot_states);
      // The floor: stop at every knot, each piece on its chord. Slow, but inside the
      // workspace and on the routes' collision-free edges whatever min-snap does between
      // very unequal pieces.
      certify(kStopAtEveryKnot, initial, solvers::stopAtEveryKnot(snap, initial));
      if (knots.size() <= static_cast<std::size_t>(ts.nlp_max_knots)) {
        // The constrained NLP (limits at collocation points, exact Jacobians), started from
        // the shortest certified candidate so far (the refined min-snap, unless that left
        // the workspace).
        solvers::FastestOptions fo;
        fo.limits = solvers::DynamicLimits::from(L, mission.vehicle);
        if (mission.workspace) {
          // The faces are surfaces: the centre keeps radius + clearance from them. Take-off
          // and landing pieces (an end outside) are on their chords and get no rows.
          const Workspace interior = mission.workspace->shrunk(required);
          fo.limits.workspace_min_W = interior.min_W;
          fo.limits.workspace_max_W = interior.max_W;
        }
        fo.backend = ts.backend == TrajectoryBackend::kIpopt ? solvers::NlpBackend::kIpopt : solvers::NlpBackend::kNlopt;
        fo.max_iterations = ts.maxIterations();
        // The iteration count bounds the NLP, so that the same mission gives the same bytes
        // on any machine; the time limit is only a safety net (a run cut by it may differ).
        fo.time_limit_s = ts.time_limit_s;
        say(std::string("optimising times and derivatives (") + (ts.backend == TrajectoryBackend::kIpopt ? "Ipopt" : "NLopt") + ")");
        // From two starts, the refined min-snap (certified and stretched, or as it is) and
        // stopping at every knot (when certified): the NLP is local and each start wins on
        // some missions (the first where min-snap is good, the second where it bulges out
        // of the workspace between very unequal pieces).
        std::vector<std::pair<std::string, solvers::StretchResult>> starts;
        for (const auto& c : candidates) starts.push_back(c);
        if (starts.empty() || starts.front().first != kRefinedMinSnap) {
          solvers::StretchResult r;
          r.durations_s = refined.durations_s;
          r.knot_states = refined.solution.knot_states;
          starts.insert(starts.begin(), {kRefinedMinSnap, std::move(r)});
        }
        for (const auto& [start_name, start] : starts) {
          const solvers::TimeAllocationResult nlp = solvers::allocateTimeFastest(snap, start.durations_s, fo, &start.knot_states);
          certify(std::string("fastest NLP, ") + (ts.backend == TrajectoryBackend::kIpopt ? "Ipopt" : "NLopt") + " (" +
                      solvers::terminationName(nlp.summary.termination) + ") from " + start_name,
                  nlp.durations_s, nlp.knot_states);
        }
      }
    } else {
      solvers::WeightedTimeOptions wo;
      wo.time_weight = ts.time_weight;
      wo.time_limit_s = ts.time_limit_s;
      const solvers::TimeAllocationResult weighted = solvers::allocateTimeWeighted(snap, initial, wo);
      certify("weighted snap + time (L-BFGS)", weighted.durations_s, weighted.knot_states);
    }
    if (candidates.empty()) certify("min-snap with heuristic times", initial, snap.solve(initial).knot_states);
    if (candidates.empty()) {
      // Dynamically infeasible whatever the timing: report the best effort's failures.
      chosen = solvers::stretchUntilFeasible(snap, initial, snap.solve(initial).knot_states, oracle);
      plan.optimiser = "none certified";
      break;
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.second.trajectory.duration_s() < b.second.trajectory.duration_s();
    });
    // Uniform stretching keeps the path, so clearance is a property of each candidate.
    std::vector<std::size_t> colliding_pieces;
    for (auto& [name, candidate] : candidates) {
      if (!world) {
        chosen = std::move(candidate);
        plan.optimiser = name;
        found = true;
        break;
      }
      // Stopping at every knot is collision-free by construction but slow: while repair
      // rounds remain, faster candidates that came too close get their knots first.
      if (name == kStopAtEveryKnot && !colliding_pieces.empty() && round < kMaxRepairRounds) continue;
      say("certifying clearance");
      std::vector<std::size_t> segment_of_piece;
      snap.buildTrajectory(candidate.durations_s, candidate.knot_states, &segment_of_piece);
      const std::vector<LimitCheck> by_segment = geometry::certifyClearanceBySegment(candidate.trajectory, *world, required);
      std::vector<std::size_t> bad;
      for (const auto& c : by_segment) {
        if (c.ok()) continue;
        const auto it = std::find(segment_of_piece.begin(), segment_of_piece.end(), c.segment);
        if (it != segment_of_piece.end()) bad.push_back(static_cast<std::size_t>(it - segment_of_piece.begin()));
      }
      if (bad.empty() && std::all_of(by_segment.begin(), by_segment.end(), [](const LimitCheck& c) { return c.ok(); })) {
        chosen = std::move(candidate);
        plan.optimiser = name;
        found = true;
        break;
      }
      if (colliding_pieces.empty()) colliding_pieces = bad;  // repair from the fastest candidate
    }
    if (found) {
      // The firmware tables are what flies: where their rounding breaks a limit (short
      // pieces), play the chosen trajectory slower until the decoded tables certify too.
      const solvers::FeasibilityOracle flown = firmwareOracle(mission);
      if (flown(chosen.trajectory) > 1.0) {
        say("stretching until the firmware tables certify");
        solvers::StretchOptions so;
        so.allow_shrink = false;
        const solvers::FeasibilityOracle both = [&](const Trajectory& t) { return std::max(oracle(t), flown(t)); };
        solvers::StretchResult slower = solvers::stretchUntilFeasible(snap, chosen.durations_s, chosen.knot_states, both, so);
        if (slower.feasible) {
          slower.scale *= chosen.scale;
          chosen = std::move(slower);
          plan.optimiser += ", slowed for the firmware tables' rounding";
        }
      }
      break;
    }
    if (colliding_pieces.empty() || round == kMaxRepairRounds) {
      chosen = std::move(candidates.front().second);
      plan.optimiser = candidates.front().first;
      break;
    }
    // Pull the colliding pieces towards their straight route edges.
    std::sort(colliding_pieces.begin(), colliding_pieces.end());
    colliding_pieces.erase(std::unique(colliding_pieces.begin(), colliding_pieces.end()), colliding_pieces.end());
    for (auto it = colliding_pieces.rbegin(); it != colliding_pieces.rend(); ++it) {
      solvers::Knot mid;
      mid.position_W = 0.5 * (knots[*it].position_W + knots[*it + 1].position_W);
      knots.insert(knots.begin() + static_cast<std::ptrdiff_t>(*it) + 1, mid);
    }
    ++plan.repair_rounds;
    say("adding knots where the curve came too close (round " + std::to_string(plan.repair_rounds) + ")");
  }
  plan.knots = knots.size();
  for (const solvers::Knot& k : knots) plan.route_W.push_back(k.position_W);
  if (!chosen.trajectory.empty()) {
    plan.time_scale = chosen.scale;
    plan.trajectory = chosen.trajectory;
  }
  plan.times.trajectory_s = since(t0);

  // 3. verify with refined peaks, and clearance over the whole curve
  t0 = Clock::now();
  say("verifying");
  plan.report = checkFeasibility(plan.trajectory, mission.vehicle, mission.limits, mission.flightVolume());
  if (world) {
    const LimitCheck clearance = geometry::certifyClearance(plan.trajectory, *world, required);
    plan.report.checks.push_back(clearance);
    if (auto m = geometry::minimumClearance(plan.trajectory, *world)) {
      plan.min_clearance_m = m->distance_m - mission.vehicle.radius_m;
      plan.min_clearance_time_s = m->time_s;
      plan.min_clearance_obstacle = world->id(m->obstacle);
    }
  }
  plan.times.verify_s = since(t0);
  plan.times.total_s = since(t_total);
  if (!plan.report.feasible()) {
    throw PlanningError(mission.file + ": no certified feasible" + std::string(world ? ", collision-free" : "") +
                        " trajectory was found within the budget: " + failedChecks(plan.report) +
                        ". Raise the limits (e.g. limits.velocity, limits.motor_thrust_fraction), move the waypoints or obstacles");
  }
  return plan;
}

}  // namespace cfplan::cli
