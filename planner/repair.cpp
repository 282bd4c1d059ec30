#include "planner/repair.hpp"

#include <algorithm>
#include <cmath>
#include "core/error.hpp"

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

// The chosen flight is polished run by run: each run between rests (holds, blob
// hand-overs) is a small NLP of its own with a budget of its own, which the whole NLP's
// budget may not have reached, aiming at the certified margin rather than the NLP's
// sampling margin (inventory: 128.6 -> 127.5 s, figure8: 6.018 -> 6.001 s). The
// polished flight is kept only when it certifies, keeps its clearance and is shorter; a
// run that does not certify keeps the chosen one's.
// Returns whether it changed the flight.
bool polishRuns(const Mission& mission, const solvers::MinSnapProblem& snap, const solvers::FeasibilityOracle& oracle,
                const MissionWorld& world, solvers::StretchResult& chosen, std::string& optimiser, const ProgressFn& progress) {
  const TrajectorySettings& ts = mission.solver.trajectory;
  if (ts.objective != TrajectoryObjective::kFastest || ts.nlp_max_knots == 0) return false;
  if (progress) progress("polishing the runs between rests");
  solvers::WindowedOptions wo = windowedOptions(mission, snap.knotCount());
  // The chosen flight is certified at the mission's margin, which is looser than the NLP's
  // own sampling margin: the runs aim at the certified one, or none would be faster.
  wo.fastest.limit_margin = 1.0 - ts.limit_margin;
  const solvers::TimeAllocationResult polished = solvers::allocateTimeFastestWindowed(snap, chosen.durations_s, chosen.knot_states, wo);
  // Long runs part by part too: a run whose path then comes too close is taken from the
  // chosen flight below.
  solvers::StretchOptions in_parts;
  in_parts.in_parts = true;
  solvers::StretchResult s = solvers::stretchEachRunUntilFeasible(snap, polished.durations_s, polished.knot_states, oracle, in_parts, &chosen);
  if (!s.feasible) return false;
  if (world.world) {
    // A run that came too close keeps the chosen flight's (the rests join them exactly).
    const Clearance c = clearanceOf(snap, s, *world.world, mission.requiredClearance_m());
    for (const solvers::PieceRange& run : solvers::restDelimitedRuns(snap)) {
      const bool hit = std::any_of(c.colliding_pieces.begin(), c.colliding_pieces.end(),
                                   [&](std::size_t piece) { return piece >= run.first && piece < run.end; });
      if (!hit) continue;
      std::copy(chosen.durations_s.begin() + static_cast<std::ptrdiff_t>(run.first),
                chosen.durations_s.begin() + static_cast<std::ptrdiff_t>(run.end),
                s.durations_s.begin() + static_cast<std::ptrdiff_t>(run.first));
      std::copy(chosen.knot_states.begin() + static_cast<std::ptrdiff_t>(run.first),
                chosen.knot_states.begin() + static_cast<std::ptrdiff_t>(run.end) + 1,
                s.knot_states.begin() + static_cast<std::ptrdiff_t>(run.first));
    }
    s.trajectory = snap.buildTrajectory(s.durations_s, s.knot_states);
    const Clearance again = clearanceOf(snap, s, *world.world, mission.requiredClearance_m());
    if (!again.clear || !again.colliding_pieces.empty()) return false;
  }
  if (s.trajectory.duration_s() >= chosen.trajectory.duration_s() - 1e-9 || oracle(s.trajectory) > 1.0) return false;
  s.scale *= chosen.scale;
  chosen = std::move(s);
  optimiser += ", polished run by run (" + polished.summary.message + ")";
  return true;
}

// The runs between rests (solvers::restDelimitedRuns) that hold one of `times`, by the
// flight time their pieces span; a time on a join between runs names both.
std::vector<std::size_t> runsAt(const std::vector<double>& times, const std::vector<solvers::PieceRange>& runs,
                                const Trajectory& trajectory, const std::vector<std::size_t>& segment_of_piece) {
  std::vector<std::size_t> hit;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const double t0 = trajectory.startTime(segment_of_piece[runs[r].first]);
    const double t1 = trajectory.startTime(segment_of_piece[runs[r].end - 1] + 1);
    if (std::any_of(times.begin(), times.end(), [&](double t) { return t >= t0 - 1e-9 && t <= t1 + 1e-9; })) hit.push_back(r);
  }
  return hit;
}

// The firmware tables are what flies: where their rounding breaks a limit (short pieces:
// compressed millimetres move derivatives by amounts that grow as 1/T^k), the runs that
// hold a failure are played slower, each on its own, until the decoded tables certify;
// a uniform stretch of the whole flight is the fallback. Returns whether the decoded tables
// certify (true also when a format cannot hold the flight: the export says why).
bool slowForFirmwareTables(const Mission& mission, const solvers::MinSnapProblem& snap, const solvers::FeasibilityOracle& oracle,
                           solvers::StretchResult& chosen, std::string& optimiser, const ProgressFn& progress) {
  constexpr int kRounds = 60;
  constexpr double kStep = 1.03;
  std::vector<double> failures;
  try {
    failures = firmwareFailureTimes(chosen.trajectory, mission);
  } catch (const InputError&) {
    return true;  // a format cannot hold it (range, piece length): the export will say why
  }
  if (failures.empty()) return true;
  if (progress) progress("slowing where the firmware tables' rounding breaks a limit");
  const std::vector<solvers::PieceRange> runs = solvers::restDelimitedRuns(snap);
  std::vector<double> scale(runs.size(), 1.0);
  std::vector<double> durations = chosen.durations_s;
  std::vector<solvers::KnotState> states = chosen.knot_states;
  std::vector<std::size_t> segment_of_piece;
  Trajectory t = snap.buildTrajectory(durations, states, &segment_of_piece);
  for (int round = 0; round < kRounds && !failures.empty(); ++round) {
    for (std::size_t r : runsAt(failures, runs, t, segment_of_piece)) {
      scale[r] *= kStep;
      for (std::size_t i = runs[r].first; i < runs[r].end; ++i) durations[i] = scale[r] * chosen.durations_s[i];
      for (std::size_t k = runs[r].first + 1; k < runs[r].end; ++k) {
        for (int d = 0; d < 4; ++d) states[k].col(d) = chosen.knot_states[k].col(d) / std::pow(scale[r], d);
      }
    }
    t = snap.buildTrajectory(durations, states, &segment_of_piece);
    failures = firmwareFailureTimes(t, mission);
  }
  solvers::StretchResult by_runs;
  if (failures.empty() && oracle(t) <= 1.0) {
    by_runs.feasible = true;
    by_runs.durations_s = std::move(durations);
    by_runs.knot_states = std::move(states);
    by_runs.trajectory = std::move(t);
    by_runs.scale = chosen.scale * (by_runs.trajectory.duration_s() - snap.holdDuration_s()) /
                    (chosen.trajectory.duration_s() - snap.holdDuration_s());
  }
  // The uniform stretch finds its scale by bisection, so on a short flight with one run it
  // is the tighter of the two: the shorter flight wins.
  const solvers::FeasibilityOracle flown = firmwareOracle(mission);
  solvers::StretchOptions so;
  so.allow_shrink = false;
  const solvers::FeasibilityOracle both = [&](const Trajectory& x) { return std::max(oracle(x), flown(x)); };
  solvers::StretchResult uniform = solvers::stretchUntilFeasible(snap, chosen.durations_s, chosen.knot_states, both, so);
  uniform.scale *= chosen.scale;
  if (by_runs.feasible && (!uniform.feasible || by_runs.trajectory.duration_s() < uniform.trajectory.duration_s())) {
    chosen = std::move(by_runs);
    optimiser += ", slowed where the firmware tables' rounding needed it";
    return true;
  }
  if (uniform.feasible) {
    chosen = std::move(uniform);
    optimiser += ", slowed for the firmware tables' rounding";
    return true;
  }
  return false;
}

bool writesCompressedAndOthers(const Mission& m) { return m.output.formats.size() > 1 && m.output.writes(OutputFormat::kCompressed); }

// Whether the compressed table of `t` breaks a limit (`compressed` writes compressed alone);
// a table the format cannot hold is the export's to explain.
bool compressedTableFails(const Trajectory& t, const Mission& compressed) {
  try {
    return !firmwareFailureTimes(t, compressed).empty();
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

// Why knots on the route rather than signed-distance constraints in the NLP or convex
// corridors: every route edge is certified free for a sphere of the required radius plus a
// margin, and a min-snap piece between two knots approaches its chord as the piece
// shortens, so inserting route points ends collision-free once the pieces are short
// compared with the margin (8 rounds at most here, then exit 3), without making the NLP
// non-convex in the positions; the time allocation stays a problem in durations and
// derivatives only, and uniform stretching (which the certification uses) never changes
// the path, so clearance is checked once per candidate (a candidate stretched in parts
// changes it near the parts' joins, and is a candidate of its own). The cost is more knots
// than a corridor method needs on cluttered maps.
OptimisedTrajectory optimiseTrajectory(const Mission& mission, KnotPlan knots, const MissionWorld& world,
                                       const ProgressFn& progress, TableFlights tables) {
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
    out.knots.handover_stops += addHandOverStops(k, region_pieces, whole_pieces, mission.limits);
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
        if (candidate.name.starts_with(kStopAtEveryKnot) && !colliding_pieces.empty() && round < kMaxRepairRounds) continue;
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
      // Polishing moves the pieces, and the firmware tables' rounding may then cost more
      // than it gained: the shorter flight after the slowing wins.
      solvers::StretchResult polished = chosen;
      std::string polished_name = out.optimiser;
      const bool changed = polishRuns(mission, snap, oracle, world, polished, polished_name, progress);
      // A polished flight whose tables no slowing certifies (a rounding that moves the path
      // out of the workspace) never replaces the chosen one.
      auto flying = [&](const Mission& tables_of, std::string& name) {
        solvers::StretchResult c = chosen, p = polished;
        std::string c_name = out.optimiser, p_name = polished_name;
        const bool chosen_flies = slowForFirmwareTables(tables_of, snap, oracle, c, c_name, progress);
        if (changed && slowForFirmwareTables(tables_of, snap, oracle, p, p_name, progress) &&
            (!chosen_flies || p.trajectory.duration_s() < c.trajectory.duration_s())) {
          name = std::move(p_name);
          return p;
        }
        name = std::move(c_name);
        return c;
      };
      if (tables == TableFlights::kCompressedOfItsOwn && writesCompressedAndOthers(mission)) {
        // The compressed table's millimetres cost short pieces far more than poly4d's
        // floats (the forest: a join's jerk needed the whole flight 18 % slower): only the
        // compressed file pays for them.
        Mission others = mission, compressed = mission;
        std::erase(others.output.formats, OutputFormat::kCompressed);
        compressed.output.formats = {OutputFormat::kCompressed};
        std::string shared_name;
        solvers::StretchResult shared = flying(others, shared_name);
        if (compressedTableFails(shared.trajectory, compressed)) {
          std::string compressed_name;
          const solvers::StretchResult own = flying(compressed, compressed_name);
          out.compressed = SlowedFlight{own.trajectory, own.scale, compressed_name};
        }
        chosen = std::move(shared);
        out.optimiser = std::move(shared_name);
      } else {
        chosen = flying(mission, out.optimiser);
      }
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
