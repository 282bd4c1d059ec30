#include "solvers/time_allocation.hpp"

#include "core/flatness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "solvers/lbfgs.hpp"

namespace cfplan::solvers {

std::vector<double> heuristicDurations(const std::vector<Knot>& knots, double speed_mps, double acceleration_mps2,
                                       double min_duration_s, double yaw_rate_radps) {
  if (!(speed_mps > 0.0) || !(acceleration_mps2 > 0.0) || !(yaw_rate_radps > 0.0) || !(min_duration_s > 0.0)) {
    throw InputError("heuristicDurations: speed, acceleration, yaw rate and minimum duration must be > 0");
  }
  const std::vector<std::optional<double>> yaws = unwrappedYaws(knots);
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double d = (knots[i + 1].position_W - knots[i].position_W).norm();
    // Accelerate at a to v, cruise, brake; a triangle when v is never reached.
    const double ramp_m = speed_mps * speed_mps / acceleration_mps2;
    double t = d >= ramp_m ? d / speed_mps + speed_mps / acceleration_mps2 : 2.0 * std::sqrt(d / acceleration_mps2);
    if (yaws[i] && yaws[i + 1]) t = std::max(t, std::abs(*yaws[i + 1] - *yaws[i]) / yaw_rate_radps);
    out.push_back(std::max(t, min_duration_s));
  }
  return out;
}

std::string TimeAllocationSummary::brief() const {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%s (%s): objective %.6g -> %.6g, duration %.4g s, snap %.6g, %d evaluations",
                terminationName(termination), !backend ? "L-BFGS" : *backend == NlpBackend::kIpopt ? "Ipopt" : "NLopt", initial_objective,
                final_objective, total_duration_s, snap_cost, evaluations);
  return buffer;
}

TimeAllocationResult allocateTimeWeighted(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                          const WeightedTimeOptions& options) {
  if (!(options.time_weight > 0.0) || !std::isfinite(options.time_weight)) {
    throw InputError("weighted time allocation: time_weight must be finite and > 0");
  }
  const std::size_t m = problem.pieceCount();
  if (initial_durations_s.size() != m) throw InputError("weighted time allocation: one initial duration per piece");
  const double w = options.time_weight;
  const double holds = problem.holdDuration_s();
  // ln T within 1e-4 s .. 1e6 s: outside, the value is +inf and the line search steps back
  // (a wild step would otherwise overflow T).
  const double tau_min = std::log(1e-4), tau_max = std::log(1e6);
  std::vector<double> durations(m), gradient(m);
  auto objective = [&](std::span<const double> tau, std::span<double> grad) {
    for (std::size_t i = 0; i < m; ++i) {
      if (!(tau[i] >= tau_min && tau[i] <= tau_max)) return std::numeric_limits<double>::infinity();
      durations[i] = std::exp(tau[i]);
    }
    const double snap = problem.cost(durations, grad.empty() ? std::span<double>() : std::span<double>(gradient));
    double total = holds;
    for (double t : durations) total += t;
    for (std::size_t i = 0; i < grad.size(); ++i) grad[i] = durations[i] * (gradient[i] + w);
    return snap + w * total;
  };

  std::vector<double> tau0;
  for (double t : initial_durations_s) {
    if (!(t > 0.0) || !std::isfinite(t)) throw InputError("weighted time allocation: initial durations must be > 0");
    tau0.push_back(std::clamp(std::log(t), tau_min, tau_max));
  }
  TimeAllocationResult result;
  result.summary.initial_objective = objective(tau0, {});
  // Scaling every duration by s scales the snap integral E by s^-7 (the same curve, played
  // s times slower), so E s^-7 + w (s T + holds) is least at s = (7 E / (w T))^(1/8): one
  // step along the start's ray for free, which saves the search a few iterations.
  double moving = 0.0;
  for (double t : initial_durations_s) moving += t;
  const double snap0 = result.summary.initial_objective - w * (moving + holds);
  if (snap0 > 0.0 && moving > 0.0) {
    const double scale = std::pow(7.0 * snap0 / (w * moving), 1.0 / 8.0);
    if (std::isfinite(scale) && scale > 0.0) {
      for (double& tau : tau0) tau = std::clamp(tau + std::log(scale), tau_min, tau_max);
    }
  }
  LbfgsOptions lbfgs;
  lbfgs.max_evaluations = options.max_evaluations;
  lbfgs.relative_tolerance = options.relative_tolerance;
  lbfgs.time_limit_s = options.time_limit_s;
  const LbfgsResult r = minimizeLbfgs(objective, tau0, lbfgs);
  result.durations_s.resize(m);
  for (std::size_t i = 0; i < m; ++i) result.durations_s[i] = std::exp(r.x[i]);
  MinSnapSolution s = problem.solve(result.durations_s);
  result.knot_states = std::move(s.knot_states);
  result.trajectory = std::move(s.trajectory);
  result.summary.termination = r.stop == LbfgsStop::kConverged ? NlpTermination::kConverged
                               : r.stop == LbfgsStop::kBudget  ? NlpTermination::kBudgetExhausted
                                                               : NlpTermination::kFailed;
  result.summary.message = "L-BFGS: " + r.message;
  result.summary.evaluations = r.evaluations;
  result.summary.snap_cost = s.cost;
  result.summary.total_duration_s = result.trajectory.duration_s();
  result.summary.final_objective = s.cost + w * result.summary.total_duration_s;
  return result;
}

DynamicLimits DynamicLimits::from(const Limits& limits, const Vehicle& vehicle) {
  DynamicLimits d;
  d.speed_mps = limits.velocity_mps;
  d.acceleration_mps2 = limits.acceleration_mps2;
  d.tilt_rad = limits.tilt_rad;
  d.roll_pitch_rate_radps = limits.roll_pitch_rate_radps;
  d.yaw_rate_radps = limits.yaw_rate_radps;
  d.heading = vehicle.heading;
  if (vehicle.mass_kg > 0.0) {
    d.thrust_min_mps2 = 4.0 * vehicle.motor_thrust_min_N / vehicle.mass_kg;
    d.thrust_max_mps2 = 4.0 * limits.motor_thrust_fraction * vehicle.motor_thrust_max_N / vehicle.mass_kg;
  }
  return d;
}

FeasibilityOracle oracleFromPredicate(std::function<bool(const Trajectory&)> feasible) {
  return [feasible = std::move(feasible)](const Trajectory& t) { return feasible(t) ? 1.0 : 2.0; };
}

FeasibilityOracle sampledOracle(const DynamicLimits& limits, int samples_per_piece) {
  if (samples_per_piece < 1) throw InputError("sampledOracle: at least one sample per piece");
  return [limits, samples_per_piece](const Trajectory& trajectory) {
    double worst = 0.0;
    for (const Segment& seg : trajectory.segments()) {
      for (int j = 0; j <= samples_per_piece; ++j) {
        const FlatState s = seg.state(seg.duration_s * j / samples_per_piece);
        const Eigen::Vector3d f = s.acceleration_W + Eigen::Vector3d(0, 0, kGravity_mps2);
        const double fn = f.norm();
        worst = std::max(worst, s.velocity_W.norm() / limits.speed_mps);
        worst = std::max(worst, s.acceleration_W.norm() / limits.acceleration_mps2);
        worst = std::max(worst, fn / limits.thrust_max_mps2);
        if (limits.thrust_min_mps2 > 0.0) worst = std::max(worst, fn > 0.0 ? limits.thrust_min_mps2 / fn : 1e9);
        worst = std::max(worst, std::atan2(f.head<2>().norm(), f.z()) / limits.tilt_rad);
        if (fn > 0.0) {
          const Eigen::Vector3d z = f / fn;
          const double rate = (s.jerk_W - s.jerk_W.dot(z) * z).norm() / fn;
          worst = std::max(worst, rate / limits.roll_pitch_rate_radps);
        }
        const BodyYawRate w = bodyYawRate(s.acceleration_W, s.jerk_W, s.yaw_rad, s.yaw_rate_radps, limits.heading, false);
        worst = std::max(worst, w.defined ? std::abs(w.omega_z_radps) / limits.yaw_rate_radps : 1e9);
      }
    }
    return worst;
  };
}

StretchResult stretchUntilFeasible(const MinSnapProblem& problem, std::span<const double> durations_s,
                                   const std::vector<KnotState>& knot_states, const FeasibilityOracle& oracle,
                                   const StretchOptions& options) {
  if (!oracle) throw LogicError("stretchUntilFeasible: no oracle");
  StretchResult best;
  std::vector<double> durations(durations_s.size());
  std::vector<KnotState> states(knot_states.size());
  auto evaluate = [&](double scale) {
    for (std::size_t i = 0; i < durations.size(); ++i) durations[i] = scale * durations_s[i];
    for (std::size_t k = 0; k < states.size(); ++k) {
      for (int d = 0; d < 4; ++d) states[k].col(d) = knot_states[k].col(d) / std::pow(scale, d);
    }
    Trajectory t = problem.buildTrajectory(durations, states);
    double ratio = oracle(t);
    if (std::isnan(ratio)) ratio = std::numeric_limits<double>::infinity();  // not accepted; scales stay finite
    ++best.evaluations;
    if (ratio <= 1.0 && (!best.feasible || scale < best.scale)) {
      best.feasible = true;
      best.scale = scale;
      best.worst_ratio = ratio;
      best.durations_s = durations;
      best.knot_states = states;
      best.trajectory = std::move(t);
    }
    return ratio;
  };

  double lo = 0.0, hi = 0.0;  // largest infeasible and smallest feasible scale seen
  const double r1 = evaluate(1.0);
  if (r1 <= 1.0) {
    hi = 1.0;
    lo = hi;
    if (options.allow_shrink) {
      double s = 1.0, r = r1;
      while (best.evaluations < options.max_evaluations && s > 1.0 / options.max_scale) {
        s *= std::clamp(r, 0.25, 0.9);
        r = evaluate(s);
        if (r > 1.0) {
          lo = s;
          break;
        }
        hi = s;
        lo = s;
      }
    }
  } else {
    lo = 1.0;
    double s = 1.0, r = r1;
    while (best.evaluations < options.max_evaluations && s < options.max_scale) {
      s *= std::clamp(r, 1.1, 4.0);
      r = evaluate(s);
      if (r <= 1.0) {
        hi = s;
        break;
      }
      lo = s;
    }
  }
  if (hi > 0.0 && lo < hi) {
    while (best.evaluations < options.max_evaluations && hi / lo - 1.0 > options.scale_tolerance) {
      const double mid = std::sqrt(lo * hi);
      if (evaluate(mid) <= 1.0) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
  }
  if (!best.feasible) {
    // Report the last scale tried so that the caller can say how far it got.
    best.scale = lo;
    best.worst_ratio = evaluate(lo);
    best.durations_s = durations;
    best.knot_states = states;
    best.trajectory = problem.buildTrajectory(durations, states);
  }
  return best;
}

}  // namespace cfplan::solvers
