// The fastest mode of time allocation (declared in time_allocation.hpp).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/error.hpp"
#include "core/flatness.hpp"
#include "solvers/minsnap_hermite.hpp"
#include "solvers/time_allocation.hpp"

namespace cfplan::solvers {
namespace {

enum class Kind { kSpeed, kAcceleration, kThrustMax, kThrustMin, kTilt, kRollPitchRate, kYawRate, kWorkspaceX, kWorkspaceY, kWorkspaceZ };

// The axes a row depends on: the body yaw rate on all four (yaw, and the attitude through
// acceleration and jerk), the others on x, y, z.
std::pair<int, int> axesOf(Kind kind) { return kind == Kind::kYawRate ? std::pair{0, 4} : std::pair{0, 3}; }

// Samples keep at least this far inside the workspace, more where samples are far apart
// (see buildProblem), less when a knot of the piece is closer to the wall.
constexpr double kWorkspaceMargin_m = 0.01;
constexpr double kWorkspaceMarginMax_m = 0.25;

struct Row {
  Kind kind;
  std::size_t piece;
  int sample;
};

// x = [T_0 .. T_{M-1}, free x/y/z/yaw knot values and derivatives]; see allocateTimeFastest.
class FastestNlp {
 public:
  // `pinned` (optional): the end states of a window of a longer flight, held entirely
  // (yaw's value included) so that the window joins its neighbours as it did.
  FastestNlp(const MinSnapProblem& problem, const FastestOptions& options, const DynamicLimits& enforced,
             const std::vector<KnotState>* pinned = nullptr)
      : problem_(problem), options_(options), limits_(enforced), m_(problem.pieceCount()), base_(problem.fixedStates()) {
    variables_ = static_cast<int>(m_);
    var_of_.assign(problem.knotCount(), Eigen::Matrix4i::Constant(-1));
    const std::size_t last = problem.knotCount() - 1;
    if (pinned) {
      base_.front() = pinned->front();
      base_.back() = pinned->back();
    }
    for (std::size_t k = 0; k < problem.knotCount(); ++k) {
      if (pinned && (k == 0 || k == last)) continue;
      for (int a = 0; a < 4; ++a) {
        for (int d = 0; d < 4; ++d) {
          if (problem.freeMasks()[k](a, d) != 0.0) var_of_[k](a, d) = variables_++;
        }
      }
    }
    const int samples = options.samples_per_piece;
    for (int j = 1; j <= samples; ++j) {
      const double theta = static_cast<double>(j) / samples;
      std::array<hermite::Row8, 4> w;
      for (int d = 0; d < 4; ++d) w[static_cast<std::size_t>(d)] = hermite::sampleWeights(theta, d);
      weights_.push_back(w);
    }
    cos2_tilt_ = std::pow(std::cos(limits_.tilt_rad), 2);
    if (std::isfinite(limits_.speed_mps)) kinds_.push_back(Kind::kSpeed);
    if (std::isfinite(limits_.acceleration_mps2)) kinds_.push_back(Kind::kAcceleration);
    if (std::isfinite(limits_.thrust_max_mps2)) kinds_.push_back(Kind::kThrustMax);
    if (limits_.thrust_min_mps2 > 0.0) kinds_.push_back(Kind::kThrustMin);
    if (limits_.tilt_rad < 0.5 * std::numbers::pi) kinds_.push_back(Kind::kTilt);
    if (std::isfinite(limits_.roll_pitch_rate_radps)) kinds_.push_back(Kind::kRollPitchRate);
    if (std::isfinite(limits_.yaw_rate_radps)) kinds_.push_back(Kind::kYawRate);
    const std::array<Kind, 3> walls{Kind::kWorkspaceX, Kind::kWorkspaceY, Kind::kWorkspaceZ};
    for (int a = 0; a < 3; ++a) {
      if (std::isfinite(limits_.workspace_min_W[a]) || std::isfinite(limits_.workspace_max_W[a])) {
        kinds_.push_back(walls[static_cast<std::size_t>(a)]);
      }
    }
    for (std::size_t i = 0; i < m_; ++i) {
      for (int j = 0; j < samples; ++j) {
        for (Kind kind : kinds_) rows_.push_back({kind, i, j});
      }
    }
  }

  int variables() const { return variables_; }

  std::vector<double> pack(std::span<const double> durations, const std::vector<KnotState>& states) const {
    std::vector<double> x(static_cast<std::size_t>(variables_));
    for (std::size_t i = 0; i < m_; ++i) x[i] = durations[i];
    for (std::size_t k = 0; k < var_of_.size(); ++k) {
      for (int a = 0; a < 4; ++a) {
        for (int d = 0; d < 4; ++d) {
          if (var_of_[k](a, d) >= 0) x[static_cast<std::size_t>(var_of_[k](a, d))] = states[k](a, d);
        }
      }
    }
    return x;
  }

  void unpack(const double* x, std::vector<double>& durations, std::vector<KnotState>& states) const {
    durations.assign(x, x + m_);
    states = base_;
    for (std::size_t k = 0; k < var_of_.size(); ++k) {
      for (int a = 0; a < 4; ++a) {
        for (int d = 0; d < 4; ++d) {
          if (var_of_[k](a, d) >= 0) states[k](a, d) = x[var_of_[k](a, d)];
        }
      }
    }
  }

  // Objective ΣT + w Σ_i Σ_axes weight_a x_iᵀ Q(T_i) x_i with its gradient (yaw weighted
  // as in MinSnapOptions).
  double objective(const double* x, double* gradient, double snap_weight) const {
    std::vector<double> durations;
    std::vector<KnotState> states;
    unpack(x, durations, states);
    if (gradient) std::fill(gradient, gradient + variables_, 0.0);
    double value = 0.0;
    for (std::size_t i = 0; i < m_; ++i) {
      const double t = durations[i];
      const hermite::Matrix8 q = hermite::costMatrix(t);
      const hermite::Matrix8 dq = hermite::costMatrixDerivative(t);
      value += t;
      if (gradient) gradient[i] += 1.0;
      for (int a = 0; a < 4; ++a) {
        const double w = snap_weight * (a == 3 ? problem_.options().yaw_weight : 1.0);
        const hermite::EndStates e = endStates(states, i, a);
        const hermite::EndStates qe = q * e;
        value += w * e.dot(qe);
        if (!gradient) continue;
        gradient[i] += w * e.dot(dq * e);
        for (int mi = 0; mi < 8; ++mi) {
          const int v = varOf(i, a, mi);
          if (v >= 0) gradient[v] += 2.0 * w * qe(mi);
        }
      }
    }
    return value;
  }

  static NlpProblem build(const std::shared_ptr<const FastestNlp>& self, const std::vector<double>& x0,
                          double snap_weight) {
    return self->buildProblem(self, x0, snap_weight);
  }

  NlpProblem buildProblem(const std::shared_ptr<const FastestNlp>& self, const std::vector<double>& x0,
                          double snap_weight) const {
    NlpProblem nlp;
    nlp.variables = variables_;
    nlp.constraints = static_cast<int>(rows_.size());
    nlp.x_initial = x0;
    nlp.x_lower.assign(static_cast<std::size_t>(variables_), -kNlpInfinity);
    nlp.x_upper.assign(static_cast<std::size_t>(variables_), kNlpInfinity);
    for (std::size_t i = 0; i < m_; ++i) nlp.x_lower[i] = options_.min_duration_s;
    // Typical sizes: the start's durations, the limits for velocity and acceleration, and
    // a^2 / v for jerk (the jerk of reaching the acceleration limit at the speed limit).
    nlp.x_scale.assign(static_cast<std::size_t>(variables_), 1.0);
    const double v_typ = std::isfinite(limits_.speed_mps) ? limits_.speed_mps : 1.0;
    const double a_typ = std::isfinite(limits_.acceleration_mps2) ? limits_.acceleration_mps2 : kGravity_mps2;
    const std::array<double, 4> typical{1.0, v_typ, a_typ, a_typ * a_typ / v_typ};
    // Yaw: 1 rad, and the yaw rate limit's powers (capped: a loose limit is no scale).
    const double w_typ = std::isfinite(limits_.yaw_rate_radps) ? std::min(limits_.yaw_rate_radps, 3.0) : 1.0;
    const std::array<double, 4> typical_yaw{1.0, w_typ, w_typ * w_typ, w_typ * w_typ * w_typ};
    for (std::size_t i = 0; i < m_; ++i) nlp.x_scale[i] = std::max(x0[i], options_.min_duration_s);
    for (const auto& vars : var_of_) {
      for (int a = 0; a < 4; ++a) {
        for (int d = 0; d < 4; ++d) {
          const auto ud = static_cast<std::size_t>(d);
          if (vars(a, d) >= 0) nlp.x_scale[static_cast<std::size_t>(vars(a, d))] = a == 3 ? typical_yaw[ud] : typical[ud];
        }
      }
    }
    for (const Row& row : rows_) {
      double lower = -kNlpInfinity, upper = kNlpInfinity;
      switch (row.kind) {
        case Kind::kSpeed:
        case Kind::kAcceleration:
        case Kind::kThrustMax:
        case Kind::kYawRate: upper = 1.0; break;
        case Kind::kThrustMin: lower = 1.0; break;
        case Kind::kTilt:
        case Kind::kRollPitchRate: upper = 0.0; break;
        case Kind::kWorkspaceX:
        case Kind::kWorkspaceY:
        case Kind::kWorkspaceZ: {
          // The last sample is the knot itself, fixed and inside: no row there.
          if (row.sample + 1 == options_.samples_per_piece) break;
          const int a = static_cast<int>(row.kind) - static_cast<int>(Kind::kWorkspaceX);
          const double p0 = base_[row.piece](a, 0), p1 = base_[row.piece + 1](a, 0);
          const double lo = limits_.workspace_min_W[a], hi = limits_.workspace_max_W[a];
          // A piece with an end outside (a take-off from or landing on a pad in the
          // workspace's margin) rests at both ends and so stays on its chord: no rows.
          if (p0 < lo || p1 < lo || p0 > hi || p1 > hi) break;
          // Between samples h = T/K apart a curve with acceleration a bulges at most a h^2 / 8
          // beyond the line through them; twice that, from the start's durations.
          const double h = x0[row.piece] / options_.samples_per_piece;
          const double a_max = std::isfinite(limits_.acceleration_mps2) ? limits_.acceleration_mps2 : kGravity_mps2;
          const double margin = std::clamp(a_max * h * h / 4.0, kWorkspaceMargin_m, kWorkspaceMarginMax_m);
          if (std::isfinite(lo)) lower = lo + std::min(margin, 0.5 * (std::min(p0, p1) - lo));
          if (std::isfinite(hi)) upper = hi - std::min(margin, 0.5 * (hi - std::max(p0, p1)));
          break;
        }
      }
      nlp.g_lower.push_back(lower);
      nlp.g_upper.push_back(upper);
    }
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const std::size_t i = rows_[r].piece;
      nlp.jacobian_structure.emplace_back(static_cast<int>(r), static_cast<int>(i));
      const auto [first_axis, end_axis] = axesOf(rows_[r].kind);
      for (int a = first_axis; a < end_axis; ++a) {
        for (int mi = 0; mi < 8; ++mi) {
          const int v = varOf(i, a, mi);
          if (v >= 0) nlp.jacobian_structure.emplace_back(static_cast<int>(r), v);
        }
      }
    }
    // The callbacks own the formulation, so the problem outlives this call.
    nlp.objective = [self, snap_weight](const double* x, double* g) { return self->objective(x, g, snap_weight); };
    nlp.constraint_values = [self](const double* x, double* g) { self->evaluate(x, g, nullptr); };
    nlp.jacobian_values = [self](const double* x, double* values) { self->evaluate(x, nullptr, values); };
    nlp.jacobian_transpose_product = [self](const double* x, const double* weights, double* out) {
      self->evaluate(x, nullptr, nullptr, weights, out);
    };
    return nlp;
  }

 private:
  static hermite::EndStates endStates(const std::vector<KnotState>& states, std::size_t piece, int axis) {
    hermite::EndStates e;
    e.head<4>() = states[piece].row(axis).transpose();
    e.tail<4>() = states[piece + 1].row(axis).transpose();
    return e;
  }

  int varOf(std::size_t piece, int axis, int entry) const {
    return var_of_[piece + (entry >= 4 ? 1 : 0)](axis, hermite::orderOf(entry));
  }

  // Constraint values into g and/or Jacobian values (in jacobian_structure's order). Rows
  // come grouped by piece, then sample, then kind, so the kinematics of a sample are
  // computed once for all its kinds; every row is divided by a typical value of its limit,
  // so that all rows are of order one (bounds 1 or 0).
  // With `weights`, adds Jᵀ weights to `out` instead, skipping the samples whose rows all
  // have weight zero (most of them: the inactive limits of an augmented Lagrangian).
  void evaluate(const double* x, double* g, double* jac, const double* weights = nullptr, double* out = nullptr) const {
    std::vector<double> durations;
    std::vector<KnotState> states;
    unpack(x, durations, states);
    const Eigen::Vector3d e3(0, 0, 1);
    const auto samples = static_cast<std::size_t>(options_.samples_per_piece);
    std::size_t r = 0, next = 0;
    for (std::size_t i = 0; i < m_; ++i) {
      const double t = durations[i];
      // T^e for e = -4 .. 3 at power[e + 4]: the exponents d_m - d and d_m - d - 1 below.
      std::array<double, 8> power;
      power[4] = 1.0;
      for (int e = 5; e < 8; ++e) power[static_cast<std::size_t>(e)] = power[static_cast<std::size_t>(e - 1)] * t;
      for (int e = 3; e >= 0; --e) power[static_cast<std::size_t>(e)] = power[static_cast<std::size_t>(e + 1)] / t;
      std::array<hermite::EndStates, 4> ends;
      for (int a = 0; a < 4; ++a) ends[static_cast<std::size_t>(a)] = endStates(states, i, a);
      for (std::size_t j = 0; j < samples; ++j) {
        if (weights && !g && !jac &&
            std::all_of(weights + r, weights + r + kinds_.size(), [](double v) { return v == 0.0; })) {
          r += kinds_.size();
          continue;
        }
        const auto& w = weights_[j];
        // p^(d) = Σ_m w_d,m T^(d_m - d) x_m: value rows P[d] and their T derivatives.
        std::array<hermite::Row8, 4> p, dp;
        for (std::size_t d = 0; d < 4; ++d) {
          for (int mi = 0; mi < 8; ++mi) {
            const int e = hermite::orderOf(mi) - static_cast<int>(d);
            p[d](mi) = w[d](mi) * power[static_cast<std::size_t>(e + 4)];
            dp[d](mi) = e == 0 ? 0.0 : w[d](mi) * e * power[static_cast<std::size_t>(e + 3)];
          }
        }
        // Index = derivative order; entries x, y, z, yaw.
        std::array<Eigen::Vector4d, 4> value, d_dt;
        for (std::size_t a = 0; a < 4; ++a) {
          for (std::size_t d = 0; d < 4; ++d) {
            value[d](static_cast<Eigen::Index>(a)) = p[d].dot(ends[a]);
            d_dt[d](static_cast<Eigen::Index>(a)) = dp[d].dot(ends[a]);
          }
        }
        const Eigen::Vector3d v = value[1].head<3>();
        const Eigen::Vector3d acc = value[2].head<3>();
        const Eigen::Vector3d jerk = value[3].head<3>();
        const Eigen::Vector3d f = acc + kGravity_mps2 * e3;
        for (Kind kind : kinds_) {
          double c = 0.0;
          // ∂c/∂(derivative d of each axis)
          std::array<Eigen::Vector4d, 4> grad{Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(),
                                              Eigen::Vector4d::Zero()};
          switch (kind) {
            case Kind::kSpeed:
              c = v.squaredNorm();
              grad[1].head<3>() = 2.0 * v;
              break;
            case Kind::kAcceleration:
              c = acc.squaredNorm();
              grad[2].head<3>() = 2.0 * acc;
              break;
            case Kind::kThrustMax:
            case Kind::kThrustMin:
              c = f.squaredNorm();
              grad[2].head<3>() = 2.0 * f;
              break;
            case Kind::kTilt: {
              // cos²(tilt)|f|² - f_z² <= 0 is "angle of f from e3 <= tilt" for f_z > 0.
              c = cos2_tilt_ * f.squaredNorm() - f.z() * f.z();
              grad[2].head<3>() = 2.0 * cos2_tilt_ * f - 2.0 * f.z() * e3;
              break;
            }
            case Kind::kRollPitchRate: {
              const double w2 = limits_.roll_pitch_rate_radps * limits_.roll_pitch_rate_radps;
              c = jerk.squaredNorm() - w2 * f.squaredNorm();
              grad[3].head<3>() = 2.0 * jerk;
              grad[2].head<3>() = -2.0 * w2 * f;
              break;
            }
            case Kind::kYawRate: {
              // ω_z² of the exact body yaw rate in the vehicle's heading convention; its
              // gradient by forward differentiation of the flatness map.
              // The gradient only where it is used: Jacobians, and active rows of Jᵀw.
              const bool with_gradient = jac != nullptr || (out != nullptr && weights != nullptr && weights[r] != 0.0);
              const BodyYawRate w = bodyYawRate(acc, jerk, value[0](3), value[1](3), limits_.heading, with_gradient);
              if (!w.defined) {  // free fall or the heading singularity: far outside the limits
                c = 1e6 * scaleOf(kind);
                break;
              }
              c = w.omega_z_radps * w.omega_z_radps;
              grad[2].head<3>() = 2.0 * w.omega_z_radps * w.d_acceleration;
              grad[3].head<3>() = 2.0 * w.omega_z_radps * w.d_jerk;
              grad[0](3) = 2.0 * w.omega_z_radps * w.d_yaw;
              grad[1](3) = 2.0 * w.omega_z_radps * w.d_yaw_rate;
              break;
            }
            case Kind::kWorkspaceX:
            case Kind::kWorkspaceY:
            case Kind::kWorkspaceZ: {
              const int axis = static_cast<int>(kind) - static_cast<int>(Kind::kWorkspaceX);
              c = value[0](axis);
              grad[0](axis) = 1.0;
              break;
            }
          }
          const double inv = 1.0 / scaleOf(kind);
          if (g) g[r] = c * inv;
          const double weight = weights ? weights[r] : 0.0;
          ++r;
          const auto [first_axis, end_axis] = axesOf(kind);
          if (out && weight != 0.0) {
            const double wi = weight * inv;
            for (std::size_t d = 0; d < 4; ++d) out[i] += wi * grad[d].dot(d_dt[d]);
            for (auto a = static_cast<std::size_t>(first_axis); a < static_cast<std::size_t>(end_axis); ++a) {
              for (int mi = 0; mi < 8; ++mi) {
                const int var = varOf(i, static_cast<int>(a), mi);
                if (var < 0) continue;
                double sum = 0.0;
                for (std::size_t d = 0; d < 4; ++d) sum += grad[d](static_cast<Eigen::Index>(a)) * p[d](mi);
                out[var] += wi * sum;
              }
            }
          }
          if (!jac) continue;
          double dt = 0.0;
          for (std::size_t d = 0; d < 4; ++d) dt += grad[d].dot(d_dt[d]);
          jac[next++] = dt * inv;
          for (auto a = static_cast<std::size_t>(first_axis); a < static_cast<std::size_t>(end_axis); ++a) {
            for (int mi = 0; mi < 8; ++mi) {
              if (varOf(i, static_cast<int>(a), mi) < 0) continue;
              double s = 0.0;
              for (std::size_t d = 0; d < 4; ++d) s += grad[d](static_cast<Eigen::Index>(a)) * p[d](mi);
              jac[next++] = s * inv;
            }
          }
        }
      }
    }
  }

  // The typical size of a row: its bound, or for the forms bounded by 0, the bound's
  // factor times the hover thrust squared.
  double scaleOf(Kind kind) const {
    const double g2 = kGravity_mps2 * kGravity_mps2;
    switch (kind) {
      case Kind::kSpeed: return limits_.speed_mps * limits_.speed_mps;
      case Kind::kAcceleration: return limits_.acceleration_mps2 * limits_.acceleration_mps2;
      case Kind::kThrustMax: return limits_.thrust_max_mps2 * limits_.thrust_max_mps2;
      case Kind::kThrustMin: return limits_.thrust_min_mps2 * limits_.thrust_min_mps2;
      case Kind::kTilt: return g2;
      case Kind::kRollPitchRate: return limits_.roll_pitch_rate_radps * limits_.roll_pitch_rate_radps * g2;
      case Kind::kYawRate: return limits_.yaw_rate_radps * limits_.yaw_rate_radps;
      case Kind::kWorkspaceX:
      case Kind::kWorkspaceY:
      case Kind::kWorkspaceZ: return 1.0;  // metres
    }
    return 1.0;
  }

  const MinSnapProblem& problem_;
  FastestOptions options_;
  DynamicLimits limits_;
  std::size_t m_;
  std::vector<KnotState> base_;  // fixed entries: the problem's, or the pinned end states
  int variables_ = 0;
  std::vector<Eigen::Matrix4i> var_of_;  // per knot: variable of (axis, order), -1 when fixed
  std::vector<std::array<hermite::Row8, 4>> weights_;  // per sample θ = j / K, derivative 0..3
  std::vector<Kind> kinds_;
  std::vector<Row> rows_;
  double cos2_tilt_ = 0.0;
};

DynamicLimits tightened(const DynamicLimits& l, double margin) {
  DynamicLimits t = l;
  t.speed_mps *= margin;
  t.acceleration_mps2 *= margin;
  t.thrust_max_mps2 *= margin;
  t.thrust_min_mps2 /= margin;
  t.tilt_rad *= margin;
  t.roll_pitch_rate_radps *= margin;
  t.yaw_rate_radps *= margin;
  return t;
}

}  // namespace

NlpProblem fastestTimeNlp(const MinSnapProblem& problem, std::span<const double> durations_s,
                          const std::vector<KnotState>& knot_states, const FastestOptions& options, double snap_weight) {
  const auto formulation = std::make_shared<const FastestNlp>(problem, options, tightened(options.limits, options.limit_margin));
  return FastestNlp::build(formulation, formulation->pack(durations_s, knot_states), snap_weight);
}

std::vector<KnotState> stopAtEveryKnot(const MinSnapProblem& problem, std::span<const double> durations_s) {
  std::vector<KnotState> states = problem.knotStates(durations_s);
  for (KnotState& k : states) k.block<3, 3>(0, 1).setZero();
  return states;
}

TimeAllocationResult allocateTimeFastest(const MinSnapProblem& problem, std::span<const double> initial_durations_s,
                                         const FastestOptions& options, const std::vector<KnotState>* initial_states) {
  if (options.samples_per_piece < 1) throw InputError("fastest time allocation: samples_per_piece must be >= 1");
  if (!(options.limit_margin > 0.0 && options.limit_margin <= 1.0)) {
    throw InputError("fastest time allocation: limit_margin must be in (0, 1]");
  }
  if (options.limits.thrust_min_mps2 >= kGravity_mps2 || options.limits.thrust_max_mps2 <= kGravity_mps2) {
    throw InputError("fastest time allocation: hover (g = 9.81 m/s^2 of thrust per mass) is outside the thrust range [" +
                     std::to_string(options.limits.thrust_min_mps2) + ", " + std::to_string(options.limits.thrust_max_mps2) +
                     "] m/s^2");
  }
  const DynamicLimits enforced = tightened(options.limits, options.limit_margin);

  // Start: min-snap for the initial durations, stretched until the samples are feasible.
  std::vector<double> start(initial_durations_s.begin(), initial_durations_s.end());
  for (double& t : start) t = std::max(t, options.min_duration_s);
  StretchOptions stretch;
  stretch.allow_shrink = false;
  stretch.scale_tolerance = 1e-2;
  if (initial_states && initial_states->size() != problem.knotCount()) {
    throw InputError("fastest time allocation: " + std::to_string(initial_states->size()) + " initial knot states for " +
                     std::to_string(problem.knotCount()) + " knots");
  }
  if (options.pin_end_states && !initial_states) throw LogicError("fastest time allocation: pinned end states need initial states");
  // A window keeps its start as it is: stretching it would change the pinned end states.
  StretchResult s0;
  if (options.pin_end_states) {
    s0.durations_s = start;
    s0.knot_states = *initial_states;
  } else {
    s0 = stretchUntilFeasible(problem, start, initial_states ? *initial_states : problem.knotStates(start),
                              sampledOracle(enforced, options.samples_per_piece), stretch);
  }

  const auto formulation =
      std::make_shared<const FastestNlp>(problem, options, enforced, options.pin_end_states ? initial_states : nullptr);
  const FastestNlp& fastest = *formulation;
  const std::vector<double> x0 = fastest.pack(s0.durations_s, s0.knot_states);
  const double time0 = fastest.objective(x0.data(), nullptr, 0.0);
  const double snap0 = fastest.objective(x0.data(), nullptr, 1.0) - time0;
  const double snap_weight = snap0 > 0.0 ? options.snap_share * time0 / snap0 : 0.0;
  const NlpProblem nlp = FastestNlp::build(formulation, x0, snap_weight);

  NlpOptions nlp_options;
  nlp_options.max_iterations = options.max_iterations;
  nlp_options.tolerance = options.tolerance;
  nlp_options.constraint_tolerance = 1e-4;  // rows are of order one; the certified stretch absorbs the rest
  nlp_options.time_limit_s = options.time_limit_s;
  const NlpResult r = solve(nlp, options.backend, nlp_options);

  TimeAllocationResult result;
  result.summary.backend = options.backend;
  result.summary.termination = r.termination;
  result.summary.message = r.message;
  result.summary.evaluations = r.iterations;
  result.summary.initial_objective = fastest.objective(x0.data(), nullptr, snap_weight);
  const bool usable = r.x.size() == x0.size() && r.termination != NlpTermination::kFailed &&
                      std::all_of(r.x.begin(), r.x.end(), [](double v) { return std::isfinite(v); });
  const std::vector<double>& x = usable ? r.x : x0;
  if (!usable) result.summary.message += "; kept the stretched min-snap start";
  fastest.unpack(x.data(), result.durations_s, result.knot_states);
  result.trajectory = problem.buildTrajectory(result.durations_s, result.knot_states);
  result.summary.final_objective = fastest.objective(x.data(), nullptr, snap_weight);
  result.summary.total_duration_s = result.trajectory.duration_s();
  double snap = 0.0;
  for (std::size_t i = 0; i < result.durations_s.size(); ++i) {
    const hermite::Matrix8 q = hermite::costMatrix(result.durations_s[i]);
    for (int a = 0; a < 4; ++a) {
      hermite::EndStates e;
      e.head<4>() = result.knot_states[i].row(a).transpose();
      e.tail<4>() = result.knot_states[i + 1].row(a).transpose();
      snap += (a == 3 ? problem.options().yaw_weight : 1.0) * e.dot(q * e);
    }
  }
  result.summary.snap_cost = snap;
  const double ratio = sampledOracle(options.limits, options.samples_per_piece)(result.trajectory);
  result.summary.max_sampled_violation = std::max(0.0, ratio - 1.0);
  return result;
}

}  // namespace cfplan::solvers
