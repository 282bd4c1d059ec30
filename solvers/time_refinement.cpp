#include "solvers/time_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/flatness.hpp"

namespace cfplan::solvers {
namespace {

// The duration factor one piece needs: max over limits of ratio^(1/k), where a limit's
// quantity scales as T^-k when the piece is played slower.
double pieceFactor(const Segment& seg, const Limits& limits, const Vehicle& vehicle, const RefineOptions& o,
                   double* worst_ratio) {
  const double f_max = limits.motor_thrust_fraction * vehicle.motor_thrust_max_N;
  const double f_hover = vehicle.hoverMotorThrust_N();
  double factor = 0.0;
  for (int k = 0; k <= o.samples_per_piece; ++k) {
    const double t = seg.duration_s * k / o.samples_per_piece;
    const FlatState s = seg.state(t);
    auto need = [&](double ratio, double power) {
      *worst_ratio = std::max(*worst_ratio, ratio);
      factor = std::max(factor, std::pow(std::max(ratio, 1e-9) / o.target_ratio, 1.0 / power));
    };
    need(s.velocity_W.norm() / limits.velocity_mps, 1.0);
    need(s.acceleration_W.norm() / limits.acceleration_mps2, 2.0);
    const FlatnessOutputs f = flatnessMap(s, vehicle);
    if (!f.defined) {
      need(10.0, 2.0);  // free fall: far too fast
      continue;
    }
    need(f.tilt_rad / limits.tilt_rad, 2.0);
    need(std::hypot(f.omega_B.x(), f.omega_B.y()) / limits.roll_pitch_rate_radps, 3.0);
    need(std::abs(f.omega_B.z()) / limits.yaw_rate_radps, 1.0);
    if (f_max > f_hover) {  // the part above hover shrinks as the piece slows down
      need(std::max(0.0, f.motor_thrust_N.maxCoeff() - f_hover) / (f_max - f_hover), 2.0);
    }
    if (f_hover > vehicle.motor_thrust_min_N) {
      need(std::max(0.0, f_hover - f.motor_thrust_N.minCoeff()) / (f_hover - vehicle.motor_thrust_min_N), 2.0);
    }
  }
  return factor;
}

}  // namespace

RefineResult refineTimesPerSegment(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                   const Limits& limits, const Vehicle& vehicle, const RefineOptions& o) {
  const std::size_t n = initial_durations_s.size();
  // Each piece stays between its straight-line time at the speed limit and three times its
  // rest-to-rest heuristic: without bounds the coupling through the free derivatives can
  // run away (one long piece makes its neighbours overshoot, which makes them longer...).
  std::vector<double> lo(n), hi(n);
  const auto& knots = problem.knots();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (knots[i + 1].position_W - knots[i].position_W).norm();
    lo[i] = std::max(o.min_duration_s, d / limits.velocity_mps);
    hi[i] = std::max(lo[i], 3.0 * initial_durations_s[i]);
  }
  std::vector<double> T(initial_durations_s.begin(), initial_durations_s.end());
  for (std::size_t i = 0; i < n; ++i) T[i] = std::clamp(T[i], lo[i], hi[i]);
  RefineResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  int iteration = 0;
  for (; iteration < o.iterations; ++iteration) {
    MinSnapSolution sol = problem.solve(T);
    double worst = 0.0;
    std::vector<double> factor(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Segment& seg = sol.trajectory.segment(sol.segment_of_piece[i]);
      double piece_worst = 0.0;
      factor[i] = pieceFactor(seg, limits, vehicle, o, &piece_worst);
      worst = std::max(worst, piece_worst);
    }
    // What this iterate would cost once stretched uniformly to meet the limits (speed
    // scales as 1/T, the slowest-responding limit, so this never underestimates).
    const double moving = sol.trajectory.duration_s() - problem.holdDuration_s();
    const double cost = moving * std::max(1.0, worst / o.target_ratio) + problem.holdDuration_s();
    if (cost < best_cost) {
      best_cost = cost;
      best.durations_s = T;
      best.solution = std::move(sol);
      best.worst_ratio = worst;
    }
    bool settled = true;
    for (std::size_t i = 0; i < n; ++i) {
      // Damped (square root) and bounded: neighbours move too when one piece changes.
      const double f = std::clamp(std::sqrt(factor[i]), 0.8, 1.25);
      if (std::abs(f - 1.0) > 0.005) settled = false;
      T[i] = std::clamp(T[i] * f, lo[i], hi[i]);
    }
    if (settled) break;
  }
  best.iterations = iteration;
  return best;
}

}  // namespace cfplan::solvers
