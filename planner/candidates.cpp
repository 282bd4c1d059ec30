#include "planner/candidates.hpp"

#include <algorithm>

#include "core/feasibility.hpp"
#include "core/parallel.hpp"
#include "planner/detail/check_ratio.hpp"
#include "solvers/time_refinement.hpp"

namespace cfplan::planner {
namespace {

const char* backendName(TrajectoryBackend b) { return b == TrajectoryBackend::kIpopt ? "Ipopt" : "NLopt"; }

// The compressed table stores control points in millimetres, so a piece of T seconds has
// its jerk rounded by about 0.2 m / T^3 per millimetre: below half a second that breaks
// the certificate's 5 m/s^3 join tolerance, and slowing the runs afterwards costs more
// than never making such pieces (warehouse of 500 points: 1.89 against 1.47 x route / v).
// The whole-flight NLP has the floor when compressed is the only firmware table (on the
// bundled missions and the forest, compressed flights 0 to 7 % shorter; demo 38.26 ->
// 35.46 s); with poly4d tables too, the shared flight keeps short pieces (the floor made
// two of five flights longer) and the compressed table gets a flight of its own.
constexpr double kCompressedPieceFloor_s = 0.5;

bool compressedIsTheOnlyTable(const Mission& m) {
  const OutputSettings& o = m.output;
  return o.writes(OutputFormat::kCompressed) && !o.writes(OutputFormat::kPoly4d) && !o.writes(OutputFormat::kHeader);
}

}  // namespace

solvers::FastestOptions fastestOptions(const Mission& mission) {
  const TrajectorySettings& ts = mission.solver.trajectory;
  solvers::FastestOptions fo;
  fo.limits = solvers::DynamicLimits::from(mission.limits, mission.vehicle);
  if (mission.workspace) {
    // The faces are surfaces: the centre keeps radius + clearance from them. Take-off and
    // landing pieces (an end outside) are on their chords and get no rows.
    const Workspace interior = mission.workspace->shrunk(mission.requiredClearance_m());
    fo.limits.workspace_min_W = interior.min_W;
    fo.limits.workspace_max_W = interior.max_W;
  }
  fo.backend = ts.backend == TrajectoryBackend::kIpopt ? solvers::NlpBackend::kIpopt : solvers::NlpBackend::kNlopt;
  fo.max_iterations = ts.maxIterations();
  // The iteration count bounds the NLP, so that the same mission gives the same bytes on
  // any machine; the time limit is only a safety net (a run cut by it may differ).
  fo.time_limit_s = ts.time_limit_s;
  if (compressedIsTheOnlyTable(mission)) fo.min_duration_s = std::max(fo.min_duration_s, kCompressedPieceFloor_s);
  return fo;
}

namespace {

constexpr std::size_t kWindowPieces = 40;

}  // namespace

solvers::WindowedOptions windowedOptions(const Mission& mission, std::size_t knots) {
  solvers::WindowedOptions wo;
  wo.fastest = fastestOptions(mission);
  wo.window_pieces = kWindowPieces;
  if (knots > static_cast<std::size_t>(mission.solver.trajectory.nlp_max_knots) && mission.output.writes(OutputFormat::kCompressed)) {
    wo.fastest.min_duration_s = std::max(wo.fastest.min_duration_s, kCompressedPieceFloor_s);
  }
  return wo;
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
    for (const auto& c : r.checks) worst = std::max(worst, detail::checkRatio(c, false));
    return worst;
  };
}

std::vector<Candidate> trajectoryCandidates(const Mission& mission, const solvers::MinSnapProblem& snap,
                                            const solvers::FeasibilityOracle& oracle, const ProgressFn& progress,
                                            std::vector<std::string>& warnings) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const Limits& L = mission.limits;
  const TrajectorySettings& ts = mission.solver.trajectory;
  const std::vector<double> initial =
      solvers::heuristicDurations(snap.knots(), L.velocity_mps, L.acceleration_mps2, 0.1, L.yaw_rate_radps);
  std::vector<Candidate> candidates;
  // Whole flights are stretched as a whole; above nlp_max_knots run by run, so that one
  // hard corner slows the stretch between its rests and not the flight, and a run of the
  // windowed NLP that leaves the workspace between its samples is taken from its start.
  const bool windowed = snap.knotCount() > static_cast<std::size_t>(ts.nlp_max_knots);
  auto certify = [&](const std::string& name, const std::vector<double>& durations, const std::vector<solvers::KnotState>& states,
                     const solvers::StretchResult* fallback = nullptr) {
    say("certifying " + name);
    solvers::StretchResult s = windowed ? solvers::stretchEachRunUntilFeasible(snap, durations, states, oracle, {}, fallback)
                                        : solvers::stretchUntilFeasible(snap, durations, states, oracle);
    if (windowed) {
      // Long runs in parts of their own scales too (a flight without rests is one run). The
      // path then changes near the parts' joins: a candidate of its own, whose clearance is
      // certified like the others', with the plain stretch behind it.
      solvers::StretchOptions in_parts;
      in_parts.in_parts = true;
      solvers::StretchResult p = solvers::stretchEachRunUntilFeasible(snap, durations, states, oracle, in_parts, fallback);
      if (p.feasible && (!s.feasible || p.trajectory.duration_s() < s.trajectory.duration_s())) {
        candidates.push_back({name + kStretchedInParts, std::move(p), true});
      }
    }
    if (s.feasible) candidates.push_back({name, std::move(s), false});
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
    if (snap.knotCount() <= static_cast<std::size_t>(ts.nlp_max_knots)) {
      // The constrained NLP (limits at collocation points, exact Jacobians) from two
      // starts, the refined min-snap (certified and stretched, or as it is) and stopping at
      // every knot (when certified): the NLP is local and each start wins on some missions
      // (the first where min-snap is good, the second where it bulges out of the workspace
      // between very unequal pieces).
      const solvers::FastestOptions fo = fastestOptions(mission);
      say(std::string("optimising times and derivatives (") + backendName(ts.backend) + ")");
      std::vector<Candidate> starts = candidates;
      if (starts.empty() || starts.front().name != kRefinedMinSnap) {
        solvers::StretchResult r;
        r.durations_s = refined.durations_s;
        r.knot_states = refined.solution.knot_states;
        starts.insert(starts.begin(), {kRefinedMinSnap, std::move(r), false});
      }
      // The starts are independent: solved at once, each on its own copy of the problem
      // (its solves reuse buffers inside it), then certified in order. Ipopt's linear
      // solver is not known to be thread-safe: one at a time.
      std::vector<solvers::TimeAllocationResult> nlps(starts.size());
      forEachIndex(starts.size(), fo.backend == solvers::NlpBackend::kIpopt ? 1 : 0, [&](std::size_t i) {
        const solvers::MinSnapProblem own = snap;
        nlps[i] = solvers::allocateTimeFastest(own, starts[i].result.durations_s, fo, &starts[i].result.knot_states);
      });
      for (std::size_t i = 0; i < starts.size(); ++i) {
        certify(std::string("fastest NLP, ") + backendName(ts.backend) + " (" + solvers::terminationName(nlps[i].summary.termination) +
                    ") from " + starts[i].name,
                nlps[i].durations_s, nlps[i].knot_states);
      }
    } else if (ts.nlp_max_knots > 0 && !candidates.empty()) {
      // Too large for one NLP: windows of pieces with pinned ends, from the shortest
      // certified candidate (every window starts feasible and is kept only if faster).
      const solvers::WindowedOptions wo = windowedOptions(mission, snap.knotCount());
      const Candidate start = *std::min_element(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        return a.result.trajectory.duration_s() < b.result.trajectory.duration_s();
      });
      say(std::string("optimising times and derivatives in windows of ") + std::to_string(kWindowPieces) + " pieces (" +
          backendName(ts.backend) + ")");
      const solvers::TimeAllocationResult nlp =
          solvers::allocateTimeFastestWindowed(snap, start.result.durations_s, start.result.knot_states, wo);
      certify(std::string("fastest NLP in windows, ") + backendName(ts.backend) + " (" + nlp.summary.message + ") from " + start.name,
              nlp.durations_s, nlp.knot_states, &start.result);
    } else if (ts.nlp_max_knots == 0) {
      warnings.push_back(mission.file + ": solver.trajectory.nlp_max_knots is 0: the time-optimal NLP was skipped");
    }
  } else {
    solvers::WeightedTimeOptions wo;
    wo.time_weight = ts.time_weight;
    wo.time_limit_s = ts.time_limit_s;
    const solvers::TimeAllocationResult weighted = solvers::allocateTimeWeighted(snap, initial, wo);
    certify("weighted snap + time (L-BFGS)", weighted.durations_s, weighted.knot_states);
  }
  if (candidates.empty()) certify("min-snap with heuristic times", initial, snap.solve(initial).knot_states);
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.result.trajectory.duration_s() < b.result.trajectory.duration_s();
  });
  return candidates;
}

}  // namespace cfplan::planner
