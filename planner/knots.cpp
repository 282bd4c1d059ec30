#include "planner/knots.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include <Eigen/Geometry>

#include "export/memory_plan.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::planner {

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
// optimiser pieces to accelerate, cruise and brake in. While the flight still fits one
// poly4d table in the trajectory memory (more pieces would cost the user a blob sequence),
// the longest piece is split, one knot at a time, until none is longer than the distance
// flown at the speed limit in kLegSeconds.
constexpr double kLegSeconds = 0.7;
std::vector<solvers::Knot> splitLongLegs(const std::vector<solvers::Knot>& knots, const Mission& m, std::size_t other_pieces) {
  if (knots.size() < 2) return knots;
  const double longest_m = std::max(0.25, m.limits.velocity_mps * kLegSeconds);
  std::size_t pieces = knots.size() - 1 + other_pieces;
  for (const auto& k : knots) pieces += k.hold_s > 0.0 ? 1 : 0;
  const std::size_t capacity = firmware::poly4dPiecesPerBlob(m.output.memory_bytes);
  std::size_t spare = capacity > pieces ? capacity - pieces : 0;
  const std::size_t legs = knots.size() - 1;
  auto length = [&](std::size_t leg) { return (knots[leg + 1].position_W - knots[leg].position_W).norm(); };
  std::vector<std::size_t> extra(legs, 0);
  // (piece length, leg): the longest piece first, the earlier leg among equals.
  using Piece = std::pair<double, std::size_t>;
  auto shorter = [](const Piece& a, const Piece& b) { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  std::priority_queue<Piece, std::vector<Piece>, decltype(shorter)> longest(shorter);
  for (std::size_t leg = 0; leg < legs; ++leg) longest.emplace(length(leg), leg);
  while (spare > 0 && !longest.empty() && longest.top().first > longest_m) {
    const std::size_t leg = longest.top().second;
    longest.pop();
    ++extra[leg];
    --spare;
    longest.emplace(length(leg) / static_cast<double>(extra[leg] + 1), leg);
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

// The speed a point mass under the limits could carry through each knot, as the price of
// a stop there (stopping from v and starting again costs about v / a seconds): each corner
// rounded on the largest arc its shorter half-leg allows (v = sqrt(a r)), never faster
// than it can brake to a rest ahead or have gathered from one behind. Rests, holds, the
// ends and turns on the spot are at 0.
std::vector<double> throughSpeeds_mps(const std::vector<solvers::Knot>& knots, const Limits& limits) {
  const double v_max = limits.velocity_mps, a = limits.acceleration_mps2;
  const std::size_t n = knots.size();
  std::vector<double> leg_m(n > 0 ? n - 1 : 0), v(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) leg_m[k] = (knots[k + 1].position_W - knots[k].position_W).norm();
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double in = leg_m[k - 1], out = leg_m[k];
    if (knots[k].stops() || in < 1e-9 || out < 1e-9) continue;
    const Eigen::Vector3d d_in = (knots[k].position_W - knots[k - 1].position_W) / in;
    const Eigen::Vector3d d_out = (knots[k + 1].position_W - knots[k].position_W) / out;
    // tan of half the turn: |sin| / (1 + cos); a reversal (1 + cos = 0) is a stop.
    const double sine = d_in.cross(d_out).norm(), one_plus_cosine = 1.0 + d_in.dot(d_out);
    if (one_plus_cosine <= 1e-12) continue;
    const double radius_m = 0.5 * std::min(in, out) * one_plus_cosine / sine;  // +inf when straight
    v[k] = std::min(v_max, std::sqrt(a * radius_m));
  }
  for (std::size_t k = 1; k < n; ++k) v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2.0 * a * leg_m[k - 1]));
  for (std::size_t k = n - 1; k-- > 0;) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2.0 * a * leg_m[k]));
  return v;
}

// Flights longer than one table are flown blob by blob (export/memory_plan), and every
// hand-over must be at rest, so that a start late by radio latency adds a hover, never a
// jump. The cuts are chosen together (dynamic programming over the knots) to cost the least
// flight time: a rest or hold already there is free, any other knot costs its through-speed
// over a (about what stopping there costs). Blobs hold at most `region_pieces` pieces and,
// but for the last, at least half as many, so that each flies long enough for the next
// upload. Among cuts of equal cost, fewer blobs win. Nothing changes when the flight fits
// `whole_pieces`.
std::size_t addHandOverStops(std::vector<solvers::Knot>& knots, std::size_t region_pieces, std::size_t whole_pieces,
                             const Limits& limits) {
  // at[k]: where a cut at knot k starts the next blob (the piece leaving k; after a hold's
  // hover piece, which comes first).
  std::vector<std::size_t> at(knots.size(), 0);
  std::size_t pieces = 0;
  for (std::size_t k = 0; k < knots.size(); ++k) {
    at[k] = pieces + (knots[k].hold_s > 0.0 ? 1 : 0);
    if (k + 1 < knots.size()) pieces += 1 + (knots[k].hold_s > 0.0 ? 1 : 0);
  }
  if (pieces <= whole_pieces || region_pieces == 0 || knots.size() < 3) return 0;
  const std::vector<double> speed_mps = throughSpeeds_mps(knots, limits);
  constexpr double kPerBlob_s = 1e-6;  // breaks ties toward fewer blobs
  const std::size_t fewest = std::max<std::size_t>(1, region_pieces / 2);
  // cost[k]: the cheapest cuts that end a blob at knot k (k = 0: the take-off, free).
  std::vector<double> cost(knots.size(), INFINITY);
  std::vector<std::size_t> previous(knots.size(), 0);
  cost[0] = 0.0;
  at[0] = 0;
  double best = INFINITY;
  std::size_t last = 0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    if (!std::isfinite(cost[k])) continue;
    if (pieces - at[k] <= region_pieces && cost[k] < best) {
      best = cost[k];  // the rest of the flight is the last blob
      last = k;
    }
    for (std::size_t j = k + 1; j + 1 < knots.size() && at[j] <= at[k] + region_pieces; ++j) {
      if (at[j] < at[k] + fewest) continue;
      const double c = cost[k] + kPerBlob_s + (knots[j].stops() ? 0.0 : speed_mps[j] / limits.acceleration_mps2);
      if (c < cost[j]) {
        cost[j] = c;
        previous[j] = k;
      }
    }
  }
  if (!std::isfinite(best)) return 0;  // no cut fits (a one-piece region and holds): the export says why
  std::size_t added = 0;
  for (std::size_t k = last; k != 0; k = previous[k]) {
    if (!knots[k].stops()) {
      knots[k].rest = true;
      ++added;
    }
  }
  return added;
}

// Pieces per region and in the whole memory for the firmware tables the mission writes
// (poly4d when it writes poly4d or a header, which also serves compressed; compressed alone
// at its largest piece, 59 bytes, or 45 with a constant yaw); zeros when it writes neither.
std::pair<std::size_t, std::size_t> tablePieceBudget(const Mission& m) {
  const auto wants = [&](OutputFormat f) { return m.output.writes(f); };
  const std::size_t memory = m.output.memory_bytes;
  if (wants(OutputFormat::kPoly4d) || wants(OutputFormat::kHeader)) {
    return {firmware::poly4dPiecesPerRegion(memory), firmware::poly4dPiecesPerBlob(memory)};
  }
  if (wants(OutputFormat::kCompressed)) {
    // A yaw that no waypoint sets and that ends where it starts stays constant, and the
    // compressed format stores a constant axis in no bytes: 45-byte pieces, not 59 (90
    // pieces fit the 4096-byte memory instead of 69).
    bool constant_yaw = m.finish.mode != FinishMode::kFixed || m.finish.pose.yaw_rad == m.start.yaw_rad;
    for (const Waypoint& w : m.waypoints) constant_yaw = constant_yaw && !w.yaw_rad;
    const std::size_t kLargestPiece = firmware::kCompressedPieceHeaderBytes + (constant_yaw ? 3 : 4) * 7 * 2;
    constexpr std::size_t kOverhead = firmware::kCompressedStartBytes + firmware::kCompressedTerminatorBytes;
    auto fit = [&](std::size_t bytes) { return bytes > kOverhead ? (bytes - kOverhead) / kLargestPiece : 0; };
    return {fit((memory / 2) / 4 * 4), fit(memory)};
  }
  return {0, 0};
}

// Knots through the mission points in flight order; with obstacles, the interior vertices
// of each leg's collision-free route become pass-through knots.
std::vector<solvers::Knot> flightKnots(const Mission& m, const std::vector<std::size_t>& order, const geometry::RouteMap* routes,
                                       std::size_t other_pieces) {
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
  return splitLongLegs(mergeCoincident(knots), m, other_pieces);
}

KnotPlan planKnots(const Mission& mission, const Ordering& ordering, const MissionWorld& world) {
  KnotPlan plan;
  plan.knots = flightKnots(mission, ordering.order, world.routes ? &*world.routes : nullptr);
  const auto [region_pieces, whole_pieces] = tablePieceBudget(mission);
  plan.handover_stops = addHandOverStops(plan.knots, region_pieces, whole_pieces, mission.limits);
  return plan;
}

}  // namespace cfplan::planner
