#include "solvers/minsnap.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace cfplan::solvers {

namespace {

constexpr int kYaw = 3;

std::string knotName(std::size_t k) { return "knot " + std::to_string(k); }

hermite::EndStates endStates(const KnotState& start, const KnotState& end, int axis) {
  hermite::EndStates x;
  x.head<4>() = start.row(axis).transpose();
  x.tail<4>() = end.row(axis).transpose();
  return x;
}

// Derivatives 0..3 of p at t in one Horner pass.
Eigen::Vector4d derivatives0to3(const Polynomial& p, double t) {
  Eigen::Vector4d d = Eigen::Vector4d::Zero();
  for (int k = kPolynomialDegree; k >= 0; --k) {
    d(3) = d(3) * t + d(2);
    d(2) = d(2) * t + d(1);
    d(1) = d(1) * t + d(0);
    d(0) = d(0) * t + p.c[static_cast<std::size_t>(k)];
  }
  // Horner's derivative recurrence yields p^(d) / d!.
  d(2) *= 2.0;
  d(3) *= 6.0;
  return d;
}

// Cholesky of a B x B SPD block, written out: Eigen's LLT solve takes its generic
// dynamic-size path for such small blocks and was a third of the solve time. L is stored
// with the reciprocal of its diagonal. False when the block is not positive definite.
template <int B>
bool choleskySmall(const Eigen::Matrix<double, B, B>& a, Eigen::Matrix<double, B, B>& l) {
  for (int j = 0; j < B; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(d);
    l(j, j) = inv;
    for (int i = j + 1; i < B; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v * inv;
    }
  }
  return true;
}

// Solves (L Lᵀ) X = B for every column of B.
template <int B, int C>
Eigen::Matrix<double, B, C> choleskySolveSmall(const Eigen::Matrix<double, B, B>& l, Eigen::Matrix<double, B, C> b) {
  for (int i = 0; i < B; ++i) {
    for (int k = 0; k < i; ++k) b.row(i) -= l(i, k) * b.row(k);
    b.row(i) *= l(i, i);
  }
  for (int i = B - 1; i >= 0; --i) {
    for (int k = i + 1; k < B; ++k) b.row(i) -= l(k, i) * b.row(k);
    b.row(i) *= l(i, i);
  }
  return b;
}

// Block Cholesky (block Thomas on an SPD matrix) of the stationarity conditions
// Σ_i ∂/∂z (x_iᵀ Q_i x_i) = 0 in the free knot derivatives z of one chain of pieces.
// Fixed entries keep a unit diagonal and no coupling, so every knot is a full block and
// every axis (a column of `fixed`) with the same free pattern shares one factorisation;
// the fixed values move to the right-hand side. B = 3 when every knot fixes the value
// (x, y, z always do), so the blocks hold orders 1..3 only; B = 4 otherwise.
template <int B>
void solveChainBlocks(const std::vector<hermite::Matrix8>& q, const std::vector<Eigen::Vector4d>& free,
                      const std::vector<Eigen::Matrix4d>& fixed, std::vector<Eigen::Matrix4d>& states,
                      ChainWorkspace<B>& ws) {
  using Block = Eigen::Matrix<double, B, B>;
  using Rhs = Eigen::Matrix<double, B, 4>;
  using Mask = Eigen::Matrix<double, B, 1>;
  constexpr int o = 4 - B;  // first order in the block
  const std::size_t m = q.size();
  ws.pivots.resize(m + 1);
  ws.couplings.resize(m);
  ws.rhs.resize(m + 1);
  ws.scales.resize(m + 1);
  states.resize(m + 1);
  // Symmetric diagonal scaling (unit diagonal): the entries of Q(T) go as T^(d_m + d_n - 7),
  // so for long pieces (minutes, or a free yaw run spanning many) value and jerk differ by
  // T^6 and an unscaled elimination loses every digit (yaw swung by tens of radians).
  for (std::size_t k = 0; k <= m; ++k) {
    Mask d = Mask::Zero();
    if (k > 0) d += q[k - 1].template block<B, B>(4 + o, 4 + o).diagonal();
    if (k < m) d += q[k].template block<B, B>(o, o).diagonal();
    for (int i = 0; i < B; ++i) ws.scales[k](i) = (free[k](o + i) != 0.0 && d(i) > 0.0) ? 1.0 / std::sqrt(d(i)) : 1.0;
  }
  for (std::size_t k = 0; k <= m; ++k) {
    const Mask f = free[k].template tail<B>();
    const auto sk = ws.scales[k].asDiagonal();
    Block h = Block::Zero();
    Rhs r = Rhs::Zero();
    if (k > 0) {
      h += q[k - 1].template block<B, B>(4 + o, 4 + o);
      r.noalias() -= q[k - 1].template block<B, 4>(4 + o, 4) * fixed[k];
      r.noalias() -= q[k - 1].template block<B, 4>(4 + o, 0) * fixed[k - 1];
    }
    if (k < m) {
      h += q[k].template block<B, B>(o, o);
      r.noalias() -= q[k].template block<B, 4>(o, 0) * fixed[k];
      r.noalias() -= q[k].template block<B, 4>(o, 4) * fixed[k + 1];
    }
    r = sk * (f.asDiagonal() * r);
    Block pivot = sk * (f.asDiagonal() * h * f.asDiagonal()) * sk;
    pivot.diagonal() += Mask::Ones() - f;
    if (k > 0) {
      const Block w = choleskySolveSmall<B, B>(ws.pivots[k - 1], ws.couplings[k - 1]);
      pivot.noalias() -= ws.couplings[k - 1].transpose() * w;
      r.noalias() -= w.transpose() * ws.rhs[k - 1];
    }
    if (!choleskySmall<B>(pivot, ws.pivots[k])) {
      throw LogicError("min-snap: the pivot at chain knot " + std::to_string(k) + " is not positive definite");
    }
    ws.rhs[k] = r;
    if (k < m) {
      ws.couplings[k] = sk * (f.asDiagonal() * q[k].template block<B, B>(o, 4 + o) * free[k + 1].template tail<B>().asDiagonal()) *
                        ws.scales[k + 1].asDiagonal();
    }
  }
  Rhs z = choleskySolveSmall<B, 4>(ws.pivots[m], ws.rhs[m]);
  for (std::size_t k = m + 1; k-- > 0;) {
    if (k < m) z = choleskySolveSmall<B, 4>(ws.pivots[k], ws.rhs[k] - ws.couplings[k] * z);
    states[k] = fixed[k];
    states[k].template bottomRows<B>() += ws.scales[k].asDiagonal() * z;
  }
}

}  // namespace

std::vector<Knot> knotsThrough(const std::vector<Eigen::Vector3d>& positions_W) {
  std::vector<Knot> knots(positions_W.size());
  for (std::size_t k = 0; k < positions_W.size(); ++k) knots[k].position_W = positions_W[k];
  if (!knots.empty()) {
    knots.front().rest = true;
    knots.back().rest = true;
  }
  return knots;
}

std::vector<std::optional<double>> unwrappedYaws(const std::vector<Knot>& knots) {
  std::vector<std::optional<double>> out(knots.size());
  double previous = 0.0;  // the first knot's yaw when it has none
  for (std::size_t k = 0; k < knots.size(); ++k) {
    if (!knots[k].yaw_rad) continue;
    // remainder() maps the difference into [-pi, pi]: the shorter way round.
    previous += std::remainder(*knots[k].yaw_rad - previous, 2.0 * std::numbers::pi);
    out[k] = previous;
  }
  return out;
}

MinSnapProblem::MinSnapProblem(std::vector<Knot> knots, MinSnapOptions options)
    : knots_(std::move(knots)),
      options_(options),
      workspace3_(),
      workspace4_() {
  if (knots_.size() < 2) {
    throw InputError("min-snap needs at least 2 knots, got " + std::to_string(knots_.size()));
  }
  if (!std::isfinite(options_.yaw_weight) || options_.yaw_weight < 0.0) {
    throw InputError("min-snap yaw_weight must be finite and >= 0, got " + std::to_string(options_.yaw_weight));
  }
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    const Knot& knot = knots_[k];
    if (!knot.position_W.allFinite()) throw InputError(knotName(k) + ": position must be finite");
    if (knot.yaw_rad && !std::isfinite(*knot.yaw_rad)) throw InputError(knotName(k) + ": yaw must be finite");
    if (!std::isfinite(knot.hold_s) || knot.hold_s < 0.0) {
      throw InputError(knotName(k) + ": hold must be finite and >= 0 s, got " + std::to_string(knot.hold_s));
    }
  }
  std::vector<std::optional<double>> yaws = unwrappedYaws(knots_);
  if (options_.yaws_unwrapped) {
    for (std::size_t k = 0; k < knots_.size(); ++k) yaws[k] = knots_[k].yaw_rad;
  }
  const std::size_t last = knots_.size() - 1;
  fixed_.assign(knots_.size(), KnotState::Zero());
  free_.assign(knots_.size(), Eigen::Matrix4d::Zero());
  for (std::size_t k = 0; k <= last; ++k) {
    const bool at_rest = k == 0 || k == last || knots_[k].stops();
    fixed_[k].block<3, 1>(0, 0) = knots_[k].position_W;
    fixed_[k](kYaw, 0) = yaws[k].value_or(0.0);
    const double derivatives_free = at_rest ? 0.0 : 1.0;
    for (int a = 0; a < 4; ++a) free_[k].block<1, 3>(a, 1).setConstant(derivatives_free);
    free_[k](kYaw, 0) = (yaws[k] || k == 0) ? 0.0 : 1.0;
    if (yaws[k] && options_.yaw_rests_at_given) free_[k].block<1, 3>(kYaw, 1).setZero();
    if (free_[k].row(kYaw) != free_[k].row(0)) yaw_shares_pattern_ = false;
    if (free_[k].row(kYaw).sum() < 4.0) yaw_nodes_.push_back(k);
  }
}

double MinSnapProblem::holdDuration_s() const {
  double total = 0.0;
  for (const Knot& k : knots_) total += k.hold_s;
  return total;
}

void MinSnapProblem::checkDurations(std::span<const double> durations_s) const {
  if (durations_s.size() != pieceCount()) {
    throw InputError("min-snap: " + std::to_string(durations_s.size()) + " durations given for " +
                     std::to_string(pieceCount()) + " pieces");
  }
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    if (!std::isfinite(durations_s[i]) || durations_s[i] <= 0.0) {
      throw InputError("min-snap: piece " + std::to_string(i) + " duration must be finite and > 0 s, got " +
                       std::to_string(durations_s[i]));
    }
  }
}

void MinSnapProblem::solveChain(const std::vector<hermite::Matrix8>& q, const std::vector<Eigen::Vector4d>& free,
                                const std::vector<Eigen::Matrix4d>& fixed, std::vector<Eigen::Matrix4d>& states) const {
  bool values_fixed = true;
  for (const Eigen::Vector4d& f : free) values_fixed = values_fixed && f(0) == 0.0;
  if (values_fixed) {
    solveChainBlocks<3>(q, free, fixed, states, workspace3_);
  } else {
    solveChainBlocks<4>(q, free, fixed, states, workspace4_);
  }
}

void MinSnapProblem::solveStates(std::span<const double> durations_s) const {
  const std::size_t m = pieceCount();
  q_.resize(m);
  for (std::size_t i = 0; i < m; ++i) q_[i] = hermite::costMatrix(durations_s[i]);
  chain_free_.resize(m + 1);
  chain_fixed_.resize(m + 1);
  const Eigen::Vector4d xyz = yaw_shares_pattern_ ? Eigen::Vector4d::Ones() : Eigen::Vector4d(1, 1, 1, 0);
  for (std::size_t k = 0; k <= m; ++k) {
    chain_free_[k] = free_[k].row(0).transpose();
    chain_fixed_[k] = fixed_[k].transpose() * xyz.asDiagonal();
  }
  solveChain(q_, chain_free_, chain_fixed_, chain_states_);
  states_.resize(m + 1);
  for (std::size_t k = 0; k <= m; ++k) states_[k] = chain_states_[k].transpose();
  if (yaw_shares_pattern_) return;

  // Yaw on the chain of its constrained knots: across a knot where yaw is entirely free
  // the optimum is one polynomial (C7), so each run of such knots is one piece spanning
  // the run. Eliminating them one by one instead would cancel catastrophically: the Schur
  // complement of a free run decays like (run duration)^-7.
  const std::size_t nodes = yaw_nodes_.size();
  yaw_q_.resize(nodes - 1);
  chain_free_.resize(nodes);
  chain_fixed_.resize(nodes);
  for (std::size_t j = 0; j < nodes; ++j) {
    const std::size_t k = yaw_nodes_[j];
    chain_free_[j] = free_[k].row(kYaw).transpose();
    chain_fixed_[j] = Eigen::Matrix4d::Zero();
    chain_fixed_[j].col(kYaw) = fixed_[k].row(kYaw).transpose();
    if (j + 1 < nodes) {
      double span = 0.0;
      for (std::size_t i = k; i < yaw_nodes_[j + 1]; ++i) span += durations_s[i];
      yaw_q_[j] = hermite::costMatrix(span);
    }
  }
  solveChain(yaw_q_, chain_free_, chain_fixed_, chain_states_);
  for (std::size_t j = 0; j + 1 < nodes; ++j) {
    const std::size_t a = yaw_nodes_[j], b = yaw_nodes_[j + 1];
    hermite::EndStates x;
    x.head<4>() = chain_states_[j].col(kYaw);
    x.tail<4>() = chain_states_[j + 1].col(kYaw);
    double span = 0.0;
    for (std::size_t i = a; i < b; ++i) span += durations_s[i];
    Polynomial run;
    run.c = hermite::coefficients(x, span);
    states_[a].row(kYaw) = x.head<4>().transpose();
    double t = 0.0;
    for (std::size_t k = a + 1; k < b; ++k) {
      t += durations_s[k - 1];
      states_[k].row(kYaw) = derivatives0to3(run, t).transpose();
    }
    states_[b].row(kYaw) = x.tail<4>().transpose();
  }
}

double MinSnapProblem::cost(std::span<const double> durations_s, std::span<double> gradient) const {
  checkDurations(durations_s);
  if (!gradient.empty() && gradient.size() != pieceCount()) {
    throw LogicError("min-snap cost: gradient has the wrong size");
  }
  solveStates(durations_s);
  return costOfStates(durations_s, gradient, nullptr);
}

double MinSnapProblem::costOfStates(std::span<const double> durations_s, std::span<double> gradient, MinSnapSolution* parts) const {
  const std::array<double, 4> weight{1.0, 1.0, 1.0, options_.yaw_weight};
  double total = 0.0;
  for (std::size_t i = 0; i < pieceCount(); ++i) {
    Eigen::Matrix<double, 8, 4> x;  // column = axis
    x.topRows<4>() = states_[i].transpose();
    x.bottomRows<4>() = states_[i + 1].transpose();
    const Eigen::Matrix<double, 8, 4> qx = q_[i].lazyProduct(x);
    for (int a = 0; a < 4; ++a) total += weight[static_cast<std::size_t>(a)] * x.col(a).dot(qx.col(a));
    if (!gradient.empty()) {
      // Envelope theorem: the free derivatives are stationary, so dJ/dT_i = xᵀ Q'(T_i) x.
      // Q'_mn = Q_mn (d_m + d_n - 7) / T (d: the order of entry m), so
      // xᵀ Q' x = (2 Σ_m d_m x_m (Qx)_m - 7 xᵀ Q x) / T: from Qx, without forming Q'.
      static constexpr std::array<double, 8> kOrder{0, 1, 2, 3, 0, 1, 2, 3};
      gradient[i] = 0.0;
      for (int a = 0; a < 4; ++a) {
        double weighted = 0.0;
        for (int m = 0; m < 8; ++m) weighted += kOrder[static_cast<std::size_t>(m)] * x(m, a) * qx(m, a);
        gradient[i] += weight[static_cast<std::size_t>(a)] * (2.0 * weighted - 7.0 * x.col(a).dot(qx.col(a))) / durations_s[i];
      }
    }
    if (parts == nullptr) continue;
    for (int a = 0; a < 4; ++a) {
      parts->axis_cost[static_cast<std::size_t>(a)] += x.col(a).dot(qx.col(a));
      // ∂(xᵀQx)/∂x = 2Qx; entries 0 and 4 are this piece's start and end values.
      const double w = 2.0 * weight[static_cast<std::size_t>(a)];
      if (a < 3) {
        parts->cost_gradient_positions[i](a) += w * qx(0, a);
        parts->cost_gradient_positions[i + 1](a) += w * qx(4, a);
      } else {
        if (free_[i](kYaw, 0) == 0.0) parts->cost_gradient_yaws[i] += w * qx(0, a);
        if (free_[i + 1](kYaw, 0) == 0.0) parts->cost_gradient_yaws[i + 1] += w * qx(4, a);
      }
    }
  }
  return total;
}

std::vector<KnotState> MinSnapProblem::knotStates(std::span<const double> durations_s) const {
  checkDurations(durations_s);
  solveStates(durations_s);
  return states_;
}

MinSnapSolution MinSnapProblem::solve(std::span<const double> durations_s) const {
  MinSnapSolution s;
  checkDurations(durations_s);
  const std::size_t m = pieceCount();
  s.cost_gradient_durations.assign(m, 0.0);
  s.cost_gradient_positions.assign(m + 1, Eigen::Vector3d::Zero());
  s.cost_gradient_yaws.assign(m + 1, 0.0);
  solveStates(durations_s);
  s.cost = costOfStates(durations_s, s.cost_gradient_durations, &s);
  s.knot_states = states_;
  s.durations_s.assign(durations_s.begin(), durations_s.end());
  s.trajectory = buildTrajectory(durations_s, s.knot_states, &s.segment_of_piece);
  return s;
}

Trajectory MinSnapProblem::buildTrajectory(std::span<const double> durations_s, const std::vector<KnotState>& states,
                                           std::vector<std::size_t>* segment_of_piece) const {
  checkDurations(durations_s);
  if (states.size() != knots_.size()) throw LogicError("buildTrajectory: one knot state per knot is needed");
  std::vector<Segment> segments;
  segments.reserve(2 * knots_.size());
  if (segment_of_piece) segment_of_piece->clear();
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    if (knots_[k].hold_s > 0.0) {
      Segment hover;
      hover.duration_s = knots_[k].hold_s;
      for (int a = 0; a < 4; ++a) hover.axes[static_cast<std::size_t>(a)] = Polynomial::constant(states[k](a, 0));
      segments.push_back(hover);
    }
    if (k + 1 == knots_.size()) break;
    Segment piece;
    piece.duration_s = durations_s[k];
    for (int a = 0; a < 4; ++a) {
      piece.axes[static_cast<std::size_t>(a)].c = hermite::coefficients(endStates(states[k], states[k + 1], a), durations_s[k]);
    }
    if (segment_of_piece) segment_of_piece->push_back(segments.size());
    segments.push_back(piece);
  }
  return Trajectory(std::move(segments));
}

MinSnapSolution solveMinSnap(const std::vector<Knot>& knots, const std::vector<double>& durations_s,
                             const MinSnapOptions& options) {
  return MinSnapProblem(knots, options).solve(durations_s);
}

}  // namespace cfplan::solvers
