#include "solvers/minsnap.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace cfplan::solvers {

namespace {

constexpr int kYaw = 3;

std::string knotName(std::size_t k) { return "knot " + std::to_string(k); }

// One piece through its end states, all axes at once (minsnap_hermite.hpp): the orders
// 4..7 of its normalised coefficients ĉ_hi = highFromScaled() S x, with S = diag(T^d_m),
// and its real coefficients c (row = power, column = axis).
struct HermitePiece {
  // Row-major, so that every row is one order of all four axes and the products below
  // run along rows (two vector operations per row).
  using Rows4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
  Rows4 high;
  Eigen::Matrix<double, 8, 4, Eigen::RowMajor> c;
  double inverse7;  // T^-7

  HermitePiece(const KnotState& start, const KnotState& end, double t) {
    const double t2 = t * t, powers[4] = {1.0, t, t2, t2 * t};
    Eigen::Matrix<double, 8, 4, Eigen::RowMajor> y;
    for (int d = 0; d < 4; ++d) {
      y.row(d) = start.col(d).transpose() * powers[d];
      y.row(4 + d) = end.col(d).transpose() * powers[d];
    }
    const Eigen::Matrix<double, 4, 8>& f = hermite::highFromScaled();
    for (int j = 0; j < 4; ++j) {
      high.row(j) = f(j, 0) * y.row(0);
      for (int m = 1; m < 8; ++m) high.row(j) += f(j, m) * y.row(m);
    }
    // c_k = ĉ_k T^-k: the low orders are the start's derivatives over k!.
    c.row(0) = start.col(0).transpose();
    c.row(1) = start.col(1).transpose();
    c.row(2) = start.col(2).transpose() * 0.5;
    c.row(3) = start.col(3).transpose() * (1.0 / 6.0);
    const double inv = 1.0 / t, inv2 = inv * inv, inv4 = inv2 * inv2;
    c.row(4) = high.row(0) * inv4;
    c.row(5) = high.row(1) * (inv4 * inv);
    c.row(6) = high.row(2) * (inv4 * inv2);
    inverse7 = inv4 * inv2 * inv;
    c.row(7) = high.row(3) * inverse7;
  }

  // ∫_0^T (p⁽⁴⁾)² dt of each axis: T^-7 ĉ_hiᵀ G ĉ_hi.
  Eigen::Vector4d axisCost() const {
    const Eigen::Matrix4d& g = hermite::snapGram();
    Eigen::RowVector4d sum = Eigen::RowVector4d::Zero();
    for (int j = 0; j < 4; ++j) {
      Eigen::RowVector4d g_high = g(j, 0) * high.row(0);
      for (int l = 1; l < 4; ++l) g_high += g(j, l) * high.row(l);
      sum += high.row(j).cwiseProduct(g_high);
    }
    return sum.transpose() * inverse7;
  }

  // dJ/dT of each axis with the end states held. J is the optimal cost of the fixed-end
  // problem min ∫ u², u = p⁽⁴⁾, so dJ/dT is its Hamiltonian, which is constant along the
  // piece: dJ/dT = -p⁽⁴⁾² + 2 p⁽³⁾ p⁽⁵⁾ - 2 p⁽²⁾ p⁽⁶⁾ + 2 p⁽¹⁾ p⁽⁷⁾, here at t = 0 (from rest:
  // -p⁽⁴⁾(0)², a longer piece costs less).
  Eigen::Vector4d durationGradient() const {
    return (-576.0 * c.row(4).cwiseAbs2() + 1440.0 * c.row(3).cwiseProduct(c.row(5)) -
            2880.0 * c.row(2).cwiseProduct(c.row(6)) + 10080.0 * c.row(1).cwiseProduct(c.row(7)))
        .transpose();
  }

  // dJ/dp at the start of each axis; the end's is its negative. The costate of the
  // position, 2 p⁽⁷⁾, is constant along the piece.
  Eigen::Vector4d startValueGradient() const { return 10080.0 * c.row(7).transpose(); }

  void writeTo(Segment& segment) const {
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t k = 0; k < 8; ++k) segment.axes[a].c[k] = c(static_cast<int>(k), static_cast<int>(a));
    }
  }
};

// The trajectory's layout of moving piece k: knot k's hover piece first when it holds,
// then the piece, and after the last piece the last knot's hover. Inlined, and the piece
// built in a local before it joins `segments`: as a call writing through a reference into
// the vector, it made a 10-piece solve 30 % slower (bench_minsnap).
[[gnu::always_inline]] inline void appendPiece(const std::vector<Knot>& knots, std::size_t k, const std::vector<KnotState>& states,
                                               double duration_s, const HermitePiece& piece, std::vector<Segment>& segments,
                                               std::vector<std::size_t>* segment_of_piece) {
  auto hover = [&](std::size_t knot) {
    Segment& h = segments.emplace_back();
    h.duration_s = knots[knot].hold_s;
    for (std::size_t a = 0; a < 4; ++a) h.axes[a] = Polynomial::constant(states[knot](static_cast<int>(a), 0));
  };
  if (knots[k].hold_s > 0.0) hover(k);
  if (segment_of_piece) segment_of_piece->push_back(segments.size());
  Segment moving;
  moving.duration_s = duration_s;
  piece.writeTo(moving);
  segments.push_back(moving);
  if (k + 2 == knots.size() && knots[k + 1].hold_s > 0.0) hover(k + 1);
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

// 2^-floor(e / 2) for h = 1.f 2^e, so that h times its square is in [1, 4); 1 unless h is
// positive, finite and normal.
double inverseSqrtPowerOfTwo(double h) {
  const auto bits = std::bit_cast<std::uint64_t>(h);
  const int biased = static_cast<int>(bits >> 52);  // sign bit included: 0 for h > 0
  if (biased == 0 || biased >= 0x7ff) return 1.0;
  const int half = (biased - 1023) >> 1;  // floor(e / 2)
  return std::bit_cast<double>(static_cast<std::uint64_t>(1023 - half) << 52);
}

// LDLᵀ of a B x B SPD block, written out (Eigen's solvers take their generic dynamic-size
// paths for such small blocks). It has one division per column and no square root, where
// Cholesky had one of each. The factor holds L below its diagonal and 1 / D on it. False
// when the block is not positive definite.
template <int B>
bool ldltSmall(const Eigen::Matrix<double, B, B>& a, Eigen::Matrix<double, B, B>& f) {
  double d[B];
  for (int j = 0; j < B; ++j) {
    double v = a(j, j);
    for (int k = 0; k < j; ++k) v -= f(j, k) * f(j, k) * d[k];
    if (!(v > 0.0)) return false;
    d[j] = v;
    const double inv = 1.0 / v;
    f(j, j) = inv;
    for (int i = j + 1; i < B; ++i) {
      double w = a(i, j);
      for (int k = 0; k < j; ++k) w -= f(i, k) * f(j, k) * d[k];
      f(i, j) = w * inv;
    }
  }
  return true;
}

// Solves (L D Lᵀ) X = B for every column of B.
template <int B, int C>
Eigen::Matrix<double, B, C> ldltSolveSmall(const Eigen::Matrix<double, B, B>& f, Eigen::Matrix<double, B, C> b) {
  for (int i = 1; i < B; ++i) {
    for (int k = 0; k < i; ++k) b.row(i) -= f(i, k) * b.row(k);
  }
  for (int i = 0; i < B; ++i) b.row(i) *= f(i, i);
  for (int i = B - 2; i >= 0; --i) {
    for (int k = i + 1; k < B; ++k) b.row(i) -= f(k, i) * b.row(k);
  }
  return b;
}

// Block elimination (block Thomas on an SPD matrix, so no pivoting) of the stationarity
// conditions Σ_i ∂/∂z (x_iᵀ Q_i x_i) = 0 in the free knot derivatives z of one chain of pieces.
// Fixed entries keep a unit diagonal and no coupling, so every knot is a full block and
// every axis (a column of `fixed`) with the same free pattern shares one factorisation;
// the fixed values move to the right-hand side. B = 3 when every knot fixes the value
// (x, y, z always do), so the blocks hold orders 1..3 only; B = 4 otherwise. Only values
// are ever fixed to non-zero numbers (row 0 of `fixed`; a fixed derivative is a rest), so
// the right-hand sides take column 0 and 4 of Q alone. The states come out as KnotStates
// (row = axis).
template <int B>
void solveChainBlocks(std::span<const double> durations_s, const std::vector<Eigen::Vector4d>& free,
                      const std::vector<Eigen::Matrix4d>& fixed, std::vector<KnotState>& states,
                      ChainWorkspace<B>& ws) {
  using Block = Eigen::Matrix<double, B, B>;
  using Rhs = Eigen::Matrix<double, B, 4>;
  using Mask = Eigen::Matrix<double, B, 1>;
  constexpr int o = 4 - B;  // first order in the block
  const std::size_t m = durations_s.size();
  ws.pivots.resize(m + 1);
  ws.couplings.resize(m);
  ws.rhs.resize(m + 1);
  ws.scales.resize(m + 1);
  states.resize(m + 1);
  // Each piece's Q is built when the elimination reaches its first knot and kept for the
  // next one: two live matrices instead of a table of them, and only their rows of the
  // block's orders.
  std::array<hermite::Matrix8, 2> q_pair;
  bool previous_free = false;  // whether knot k - 1 had a free entry (else it decouples)
  for (std::size_t k = 0; k <= m; ++k) {
    const hermite::Matrix8& q_before = q_pair[(k + 1) & 1];  // piece k - 1
    hermite::Matrix8& q_after = q_pair[k & 1];                // piece k
    if (k < m) hermite::costMatrixRows<o>(durations_s[k], q_after);
    const Mask f = free[k].template tail<B>();
    const int free_count = static_cast<int>(f.sum());
    Block h = Block::Zero();
    if (k > 0) h += q_before.template block<B, B>(4 + o, 4 + o);
    if (k < m) h += q_after.template block<B, B>(o, o);
    // Symmetric diagonal scaling (diagonal in [1, 4)): the entries of Q(T) go as
    // T^(d_m + d_n - 7), so for long pieces (minutes, or a free yaw run spanning many)
    // value and jerk differ by T^6 and an unscaled elimination loses every digit (yaw
    // swung by tens of radians). Powers of two scale without rounding.
    for (int i = 0; i < B; ++i) ws.scales[k](i) = f(i) != 0.0 ? inverseSqrtPowerOfTwo(h(i, i)) : 1.0;
    const auto sk = ws.scales[k].asDiagonal();
    // The coupling of knot k - 1 with this one, now that both scales are known.
    if (k > 0) {
      const Mask e = free[k - 1].template tail<B>();
      const Block c = q_before.template block<B, B>(o, 4 + o);
      if (free_count == 0 || !previous_free) {
        ws.couplings[k - 1].setZero();
      } else if (free_count == B && e.sum() == B) {
        ws.couplings[k - 1] = ws.scales[k - 1].asDiagonal() * c * sk;
      } else {
        ws.couplings[k - 1] = ws.scales[k - 1].asDiagonal() * (e.asDiagonal() * c * f.asDiagonal()) * sk;
      }
    }
    if (free_count == 0) {  // a rest (or fully given) knot: z = 0 here, and no coupling
      ws.pivots[k].setIdentity();
      ws.rhs[k].setZero();
      previous_free = false;
      continue;
    }
    Rhs r = Rhs::Zero();
    if (k > 0) {
      r.noalias() -= q_before.template block<B, 1>(4 + o, 4) * fixed[k].row(0);
      r.noalias() -= q_before.template block<B, 1>(4 + o, 0) * fixed[k - 1].row(0);
    }
    if (k < m) {
      r.noalias() -= q_after.template block<B, 1>(o, 0) * fixed[k].row(0);
      r.noalias() -= q_after.template block<B, 1>(o, 4) * fixed[k + 1].row(0);
    }
    Block pivot;
    if (free_count == B) {
      r = sk * r;
      pivot = sk * h * sk;
    } else {
      r = sk * (f.asDiagonal() * r);
      pivot = sk * (f.asDiagonal() * h * f.asDiagonal()) * sk;
      pivot.diagonal() += Mask::Ones() - f;
    }
    if (previous_free) {
      const Block w = ws.pivots[k - 1] * ws.couplings[k - 1];
      pivot.noalias() -= ws.couplings[k - 1].transpose() * w;
      r.noalias() -= w.transpose() * ws.rhs[k - 1];
    }
    Block factor;
    if (!ldltSmall<B>(pivot, factor)) {
      throw LogicError("min-snap: the pivot at chain knot " + std::to_string(k) + " is not positive definite");
    }
    // The inverse itself, from the stable factor: the products with it below are
    // independent operations, where substitutions were chains of dependent ones.
    ws.pivots[k] = ldltSolveSmall<B, B>(factor, Block::Identity());
    ws.rhs[k] = r;
    previous_free = true;
  }
  Rhs z = ws.pivots[m] * ws.rhs[m];
  for (std::size_t k = m + 1; k-- > 0;) {
    if (k < m) z = ws.pivots[k] * (ws.rhs[k] - ws.couplings[k] * z);
    states[k] = fixed[k].transpose();
    states[k].template rightCols<B>() += (ws.scales[k].asDiagonal() * z).transpose();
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
  // The chains' inputs (row = order, column = axis): x, y, z (and yaw when it shares their
  // pattern) on every knot, else yaw on its own chain of constrained knots.
  const Eigen::Vector4d xyz = yaw_shares_pattern_ ? Eigen::Vector4d::Ones() : Eigen::Vector4d(1, 1, 1, 0);
  for (std::size_t k = 0; k <= last; ++k) {
    xyz_free_.push_back(free_[k].row(0).transpose());
    xyz_fixed_.push_back(fixed_[k].transpose() * xyz.asDiagonal());
  }
  if (yaw_shares_pattern_) return;
  // Only the first knot fixes a yaw value, and fixed derivatives are rests: the constant
  // yaw meets every constraint at zero cost, so it is the optimum (no chain to solve).
  yaw_held_ = std::none_of(free_.begin() + 1, free_.end(), [](const Eigen::Matrix4d& f) { return f(kYaw, 0) == 0.0; });
  if (yaw_held_) return;
  for (const std::size_t k : yaw_nodes_) {
    yaw_free_.push_back(free_[k].row(kYaw).transpose());
    Eigen::Matrix4d f = Eigen::Matrix4d::Zero();
    f.col(kYaw) = fixed_[k].row(kYaw).transpose();
    yaw_fixed_.push_back(f);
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

void MinSnapProblem::solveChain(std::span<const double> durations_s, const std::vector<Eigen::Vector4d>& free,
                                const std::vector<Eigen::Matrix4d>& fixed, std::vector<KnotState>& states) const {
  bool values_fixed = true;
  for (const Eigen::Vector4d& f : free) values_fixed = values_fixed && f(0) == 0.0;
  if (values_fixed) {
    solveChainBlocks<3>(durations_s, free, fixed, states, workspace3_);
  } else {
    solveChainBlocks<4>(durations_s, free, fixed, states, workspace4_);
  }
}

void MinSnapProblem::solveStates(std::span<const double> durations_s) const {
  solveChain(durations_s, xyz_free_, xyz_fixed_, states_);
  if (yaw_shares_pattern_) return;
  if (yaw_held_) {
    for (KnotState& state : states_) state.row(kYaw) << fixed_.front()(kYaw, 0), 0.0, 0.0, 0.0;
    return;
  }

  // Yaw on the chain of its constrained knots: across a knot where yaw is entirely free
  // the optimum is one polynomial (C7), so each run of such knots is one piece spanning
  // the run. Eliminating them one by one instead would cancel catastrophically: the Schur
  // complement of a free run decays like (run duration)^-7.
  const std::size_t nodes = yaw_nodes_.size();
  yaw_spans_.resize(nodes - 1);
  for (std::size_t j = 0; j + 1 < nodes; ++j) {
    double span = 0.0;
    for (std::size_t i = yaw_nodes_[j]; i < yaw_nodes_[j + 1]; ++i) span += durations_s[i];
    yaw_spans_[j] = span;
  }
  solveChain(yaw_spans_, yaw_free_, yaw_fixed_, yaw_states_);
  for (std::size_t j = 0; j + 1 < nodes; ++j) {
    const std::size_t a = yaw_nodes_[j], b = yaw_nodes_[j + 1];
    hermite::EndStates x;
    x.head<4>() = yaw_states_[j].row(kYaw).transpose();
    x.tail<4>() = yaw_states_[j + 1].row(kYaw).transpose();
    Polynomial run;
    run.c = hermite::coefficients(x, yaw_spans_[j]);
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
  return costOfStates(durations_s, gradient, nullptr, nullptr);
}

double MinSnapProblem::costOfStates(std::span<const double> durations_s, std::span<double> gradient, MinSnapSolution* parts,
                                    std::vector<Segment>* segments) const {
  const Eigen::Vector4d weight(1.0, 1.0, 1.0, options_.yaw_weight);
  double total = 0.0;
  for (std::size_t i = 0; i < pieceCount(); ++i) {
    const HermitePiece piece(states_[i], states_[i + 1], durations_s[i]);
    const Eigen::Vector4d axis_cost = piece.axisCost();
    total += weight.dot(axis_cost);
    if (!gradient.empty()) gradient[i] = weight.dot(piece.durationGradient());
    if (parts == nullptr) continue;
    for (int a = 0; a < 4; ++a) parts->axis_cost[static_cast<std::size_t>(a)] += axis_cost(a);
    const Eigen::Vector4d value_gradient = weight.cwiseProduct(piece.startValueGradient());
    parts->cost_gradient_positions[i] += value_gradient.head<3>();
    parts->cost_gradient_positions[i + 1] -= value_gradient.head<3>();
    if (free_[i](kYaw, 0) == 0.0) parts->cost_gradient_yaws[i] += value_gradient(kYaw);
    if (free_[i + 1](kYaw, 0) == 0.0) parts->cost_gradient_yaws[i + 1] -= value_gradient(kYaw);
    // The trajectory from the same piece.
    if (segments) appendPiece(knots_, i, states_, durations_s[i], piece, *segments, &parts->segment_of_piece);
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
  std::vector<Segment> segments;
  segments.reserve(m + knots_.size());
  s.segment_of_piece.reserve(m);
  s.cost = costOfStates(durations_s, s.cost_gradient_durations, &s, &segments);
  s.knot_states = states_;
  s.durations_s.assign(durations_s.begin(), durations_s.end());
  s.trajectory = Trajectory(std::move(segments));
  return s;
}

Trajectory MinSnapProblem::buildTrajectory(std::span<const double> durations_s, const std::vector<KnotState>& states,
                                           std::vector<std::size_t>* segment_of_piece) const {
  checkDurations(durations_s);
  if (states.size() != knots_.size()) throw LogicError("buildTrajectory: one knot state per knot is needed");
  std::vector<Segment> segments;
  segments.reserve(2 * knots_.size());
  if (segment_of_piece) segment_of_piece->clear();
  for (std::size_t k = 0; k + 1 < knots_.size(); ++k) {
    appendPiece(knots_, k, states, durations_s[k], HermitePiece(states[k], states[k + 1], durations_s[k]), segments, segment_of_piece);
  }
  return Trajectory(std::move(segments));
}

MinSnapSolution solveMinSnap(const std::vector<Knot>& knots, const std::vector<double>& durations_s,
                             const MinSnapOptions& options) {
  return MinSnapProblem(knots, options).solve(durations_s);
}

}  // namespace cfplan::solvers
