#include "cli/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "solvers/minsnap.hpp"
#include "solvers/time_allocation.hpp"
#include "solvers/time_refinement.hpp"
#include "solvers/tsp.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::cli {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool isLowerCheck(const LimitCheck& c) { return c.name == "thrust_min" || c.name == "motor_thrust_min"; }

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
  return [limits, vehicle, &m](const Trajectory& t) {
    FeasibilityOptions o;
    o.refine_peaks = false;
    const FeasibilityReport r = checkFeasibility(t, vehicle, limits, m.workspace, o);
    double worst = 0.0;
    for (const auto& c : r.checks) {
      double ratio = 0.0;
      if (c.name == "workspace" || c.name == "continuity") {
        ratio = c.ok() ? 0.0 : 1e6;  // the path itself, not its timing: stretching cannot help
      } else if (isLowerCheck(c)) {
        ratio = c.peak > 0 ? c.limit / c.peak : 1e6;
      } else {
        ratio = c.limit > 0 ? c.peak / c.limit : 1e6;
      }
      if (c.verdict == Verdict::kSatisfied) ratio = std::min(ratio, 1.0);
      else ratio = std::max(ratio, 1.0 + 1e-6);
      worst = std::max(worst, ratio);
    }
    return worst;
  };
}

std::vector<solvers::Knot> knotsFor(const Mission& m, const std::vector<std::size_t>& order) {
  std::vector<solvers::Knot> knots;
  solvers::Knot start;
  start.position_W = m.start.position_W;
  start.yaw_rad = m.start.yaw_rad;
  start.rest = true;
  knots.push_back(start);
  for (std::size_t w : order) {
    const Waypoint& wp = m.waypoints[w];
    solvers::Knot k;
    k.position_W = wp.position_W;
    k.yaw_rad = wp.yaw_rad;
    k.hold_s = wp.hold_s;
    knots.push_back(k);
  }
  if (m.finish.mode != FinishMode::kLast || order.empty()) {
    const Pose end = m.finish.mode == FinishMode::kFixed ? m.finish.pose : m.start;
    solvers::Knot k;
    k.position_W = end.position_W;
    k.yaw_rad = end.yaw_rad;
    k.rest = true;
    knots.push_back(k);
  } else if (knots.back().hold_s > 0.0) {
    // Ends with a hold at the last waypoint: the hover piece is the end of the flight.
    knots.back().rest = true;
  }
  return knots;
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

Plan planMission(const Mission& mission, const PlanOptions& options) {
  const auto t_total = Clock::now();
  Plan plan;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };

  // 1. order
  auto t0 = Clock::now();
  say("ordering waypoints");
  const solvers::TspProblem problem = solvers::missionProblem(mission);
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

  // 2. trajectory: min-snap knots, time allocation, then the smallest stretch that the
  //    certified checker accepts.
  t0 = Clock::now();
  say("optimising the trajectory");
  const std::vector<solvers::Knot> knots = knotsFor(mission, plan.order);
  const solvers::MinSnapProblem snap(knots);
  const Limits& L = mission.limits;
  const std::vector<double> initial =
      solvers::heuristicDurations(knots, L.velocity_mps, L.acceleration_mps2, 0.1, L.yaw_rate_radps);
  const TrajectorySettings& ts = mission.solver.trajectory;
  const solvers::FeasibilityOracle oracle = certifiedOracle(mission);
  // Candidates, each stretched until the certified checker accepts it; the shortest wins.
  std::vector<std::pair<std::string, solvers::StretchResult>> candidates;
  auto certify = [&](const std::string& name, const std::vector<double>& durations, const std::vector<solvers::KnotState>& states) {
    say("certifying " + name);
    solvers::StretchResult s = solvers::stretchUntilFeasible(snap, durations, states, oracle);
    if (s.feasible) candidates.emplace_back(name, std::move(s));
  };
  if (ts.objective == TrajectoryObjective::kFastest) {
    // Segment-wise refinement of min-snap times: milliseconds, and close to the fastest.
    say("refining segment times");
    const solvers::RefineResult refined = solvers::refineTimesPerSegment(snap, initial, L, mission.vehicle);
    certify("min-snap with segment-wise time refinement (" + std::to_string(refined.iterations) + " iterations)",
            refined.durations_s, refined.solution.knot_states);
    if (ts.backend == TrajectoryBackend::kIpopt || ts.backend == TrajectoryBackend::kNlopt) {
      // The constrained NLP (limits at collocation points, exact Jacobians), started from the
      // refined times, within the remaining budget.
      solvers::FastestOptions fo;
      fo.limits = solvers::DynamicLimits::from(L, mission.vehicle);
      fo.backend = ts.backend == TrajectoryBackend::kIpopt ? solvers::NlpBackend::kIpopt : solvers::NlpBackend::kNlopt;
      fo.max_iterations = ts.max_iterations;
      fo.time_limit_s = std::max(0.1, ts.time_limit_s - since(t0));
      if (knots.size() <= static_cast<std::size_t>(ts.nlp_max_knots)) {
        say("optimising times and derivatives (" + std::string(ts.backend == TrajectoryBackend::kIpopt ? "Ipopt" : "NLopt") + ")");
        const solvers::TimeAllocationResult nlp = solvers::allocateTimeFastest(snap, refined.durations_s, fo);
        certify(std::string("fastest NLP (") + solvers::terminationName(nlp.summary.termination) + ")", nlp.durations_s,
                nlp.knot_states);
      }
    }
  } else {
    solvers::WeightedTimeOptions wo;
    wo.time_weight = ts.time_weight;
    wo.time_limit_s = ts.time_limit_s;
    const solvers::TimeAllocationResult weighted = solvers::allocateTimeWeighted(snap, initial, wo);
    certify("weighted snap + time (L-BFGS)", weighted.durations_s, weighted.knot_states);
  }
  if (candidates.empty()) {
    // Last resort: the plain min-snap split of the heuristic times, stretched.
    certify("min-snap with heuristic times", initial, snap.solve(initial).knot_states);
  }
  solvers::StretchResult stretched;
  if (!candidates.empty()) {
    auto best = std::min_element(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.second.trajectory.duration_s() < b.second.trajectory.duration_s();
    });
    plan.optimiser = best->first;
    stretched = std::move(best->second);
  } else {
    stretched = solvers::stretchUntilFeasible(snap, initial, snap.solve(initial).knot_states, oracle);
    plan.optimiser = "none certified";
  }
  plan.time_scale = stretched.scale;
  plan.trajectory = stretched.trajectory;
  plan.times.trajectory_s = since(t0);

  // 3. verify with refined peaks
  t0 = Clock::now();
  plan.report = checkFeasibility(plan.trajectory, mission.vehicle, mission.limits, mission.workspace);
  plan.times.verify_s = since(t0);
  plan.times.total_s = since(t_total);
  if (!plan.report.feasible()) {
    throw PlanningError(mission.file + ": no trajectory within the limits was found: " + failedChecks(plan.report) +
                        ". Raise the limits (e.g. limits.motor_thrust_fraction, limits.velocity) or move the waypoints");
  }
  return plan;
}

}  // namespace cfplan::cli
