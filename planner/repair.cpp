#include "planner/repair.hpp"

#include <algorithm>

#include "geometry/clearance.hpp"
#include "planner/candidates.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/knots.hpp"

namespace cfplan::planner {
namespace {

// Rounds of knot insertion where a curve comes too close to an obstacle.
constexpr std::size_t kMaxRepairRounds = 8;

// Every point is the start: the flight is a hover there (the holds, or one second).
Trajectory hoverAt(const solvers::Knot& knot, double default_yaw_rad) {
  Segment hover;
  hover.duration_s = knot.hold_s > 0.0 ? knot.hold_s : 1.0;
  for (int a = 0; a < 3; ++a) hover.axes[static_cast<std::size_t>(a)] = Polynomial::constant(knot.position_W[a]);
  hover.axes[3] = Polynomial::constant(knot.yaw_rad.value_or(default_yaw_rad));
  return Trajectory({hover});
}

// The moving pieces of `candidate` whose curve breaks the clearance; `clear` tells whether
// the whole trajectory (hover pieces included) keeps it.
struct Clearance {
  bool clear = false;
  std::vector<std::size_t> colliding_pieces;
};

Clearance clearanceOf(const solvers::MinSnapProblem& snap, const solvers::StretchResult& candidate,
                      const geometry::CollisionWorld& world, double required_m) {
  std::vector<std::size_t> segment_of_piece;
  snap.buildTrajectory(candidate.durations_s, candidate.knot_states, &segment_of_piece);
  const std::vector<LimitCheck> by_segment = geometry::certifyClearanceBySegment(candidate.trajectory, world, required_m);
  Clearance c;
  c.clear = true;
  for (const auto& check : by_segment) {
    if (check.ok()) continue;
    c.clear = false;
    const auto it = std::find(segment_of_piece.begin(), segment_of_piece.end(), check.segment);
    if (it != segment_of_piece.end()) c.colliding_pieces.push_back(static_cast<std::size_t>(it - segment_of_piece.begin()));
  }
  return c;
}

// Pulls the colliding pieces towards their straight (collision-free) route edges: each gets
// its chord's midpoint as a new knot.
void splitPieces(std::vector<solvers::Knot>& knots, std::vector<std::size_t> pieces) {
  std::sort(pieces.begin(), pieces.end());
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) {
    solvers::Knot mid;
    mid.position_W = 0.5 * (knots[*it].position_W + knots[*it + 1].position_W);
    knots.insert(knots.begin() + static_cast<std::ptrdiff_t>(*it) + 1, mid);
  }
}

// The firmware tables are what flies: where their rounding breaks a limit (short pieces),
// the chosen trajectory is played slower until the decoded tables certify too.
void slowForFirmwareTables(const Mission& mission, const solvers::MinSnapProblem& snap, const solvers::FeasibilityOracle& oracle,
                           solvers::StretchResult& chosen, std::string& optimiser, const ProgressFn& progress) {
  const solvers::FeasibilityOracle flown = firmwareOracle(mission);
  if (flown(chosen.trajectory) <= 1.0) return;
  if (progress) progress("stretching until the firmware tables certify");
  solvers::StretchOptions so;
  so.allow_shrink = false;
  const solvers::FeasibilityOracle both = [&](const Trajectory& t) { return std::max(oracle(t), flown(t)); };
  solvers::StretchResult slower = solvers::stretchUntilFeasible(snap, chosen.durations_s, chosen.knot_states, both, so);
  if (!slower.feasible) return;
  slower.scale *= chosen.scale;
  chosen = std::move(slower);
  optimiser += ", slowed for the firmware tables' rounding";
}

}  // namespace

// Why knots on the route rather than signed-distance constraints in the NLP or convex
// corridors: every route edge is certified free for a sphere of the required radius plus a
// margin, and a min-snap piece between two knots approaches its chord as the piece
// shortens, so inserting route points ends collision-free once the pieces are short
// compared with the margin (8 rounds at most here, then exit 3), without making the NLP
// non-convex in the positions; the time allocation stays a problem in durations and
// derivatives only, and uniform stretching (which the certification uses) never changes
// the path, so clearance is checked once per candidate. The cost is more knots than a
// corridor method needs on cluttered maps.
OptimisedTrajectory optimiseTrajectory(const Mission& mission, KnotPlan knots, const MissionWorld& world,
                                       const ProgressFn& progress) {
  OptimisedTrajectory out;
  out.knots = std::move(knots);
  std::vector<solvers::Knot>& k = out.knots.knots;
  if (k.size() == 1) {
    out.trajectory = hoverAt(k[0], mission.start.yaw_rad);
    out.optimiser = "hover: every point is the start";
    return out;
  }
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const double required = mission.requiredClearance_m();
  const solvers::FeasibilityOracle oracle = certifiedOracle(mission);
  const auto [region_pieces, whole_pieces] = tablePieceBudget(mission);
  solvers::StretchResult chosen;
  for (std::size_t round = 0; round <= kMaxRepairRounds; ++round) {
    // Hand-overs at rest where the flight needs several blobs (again after each repair
    // round: added knots move the pieces).
    out.knots.handover_stops += addHandOverStops(k, region_pieces, whole_pieces);
    const solvers::MinSnapProblem snap(k);
    out.warnings.clear();  // the last round's knots are the ones flown
    std::vector<Candidate> candidates = trajectoryCandidates(mission, snap, oracle, progress, out.warnings);
    if (candidates.empty()) {
      // Dynamically infeasible whatever the timing: the verification reports the best
      // effort's failures.
      const std::vector<double> initial = solvers::heuristicDurations(k, mission.limits.velocity_mps, mission.limits.acceleration_mps2,
                                                                      0.1, mission.limits.yaw_rate_radps);
      chosen = solvers::stretchUntilFeasible(snap, initial, snap.solve(initial).knot_states, oracle);
      out.optimiser = "none certified";
      break;
    }
    // Uniform stretching keeps the path, so clearance is a property of each candidate.
    bool found = false;
    std::vector<std::size_t> colliding_pieces;
    for (Candidate& candidate : candidates) {
      if (world.world) {
        // Stopping at every knot is collision-free by construction but slow: while repair
        // rounds remain, faster candidates that came too close get their knots first.
        if (candidate.name == kStopAtEveryKnot && !colliding_pieces.empty() && round < kMaxRepairRounds) continue;
        say("certifying clearance");
        const Clearance c = clearanceOf(snap, candidate.result, *world.world, required);
        if (!c.clear || !c.colliding_pieces.empty()) {
          if (colliding_pieces.empty()) colliding_pieces = c.colliding_pieces;  // repair from the fastest candidate
          continue;
        }
      }
      chosen = std::move(candidate.result);
      out.optimiser = candidate.name;
      found = true;
      break;
    }
    if (found) {
      slowForFirmwareTables(mission, snap, oracle, chosen, out.optimiser, progress);
      break;
    }
    if (colliding_pieces.empty() || round == kMaxRepairRounds) {
      chosen = std::move(candidates.front().result);
      out.optimiser = candidates.front().name;
      break;
    }
    splitPieces(k, colliding_pieces);
    ++out.repair_rounds;
    say("adding knots where the curve came too close (round " + std::to_string(out.repair_rounds) + ")");
  }
  out.time_scale = chosen.scale;
  out.trajectory = chosen.trajectory;
  return out;
}

}  // namespace cfplan::planner
