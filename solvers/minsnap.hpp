#pragma once
// Fixed-time minimum-snap trajectories through ordered knots, in x, y, z and yaw.
//
// Each moving piece is a degree-7 polynomial (the firmware's 8 coefficients, and exactly
// the min-snap optimum: the Euler-Lagrange equation of ∫ (p'''')² is p^(8) = 0). The
// piece is written through its end derivatives 0..3 (solvers/minsnap_hermite.hpp), so the
// optimality conditions are a symmetric positive definite block-tridiagonal system with
// one 4x4 block per knot, solved by block elimination in O(M) for M pieces, with no pivoting
// needed and no dense KKT system. Its stationarity conditions are the natural conditions
// of the variational problem, so the result is:
//   - C6 at a knot with a fixed position and free derivatives (derivative 7 jumps);
//   - one single polynomial across a knot where the axis is free (yaw without a value);
//   - v = a = j = 0 at rest knots, the first and the last knot, and knots with a hold.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/trajectory.hpp"
#include "solvers/minsnap_hermite.hpp"

namespace cfplan::solvers {

/// Block-tridiagonal factors of one chain of knots, B x B blocks (a solver workspace).
template <int B>
struct ChainWorkspace {
  std::vector<Eigen::Matrix<double, B, B>> pivots;     ///< inverses of the eliminated diagonal blocks
  std::vector<Eigen::Matrix<double, B, B>> couplings;  ///< scaled, masked off-diagonal blocks (knots k, k + 1)
  std::vector<Eigen::Matrix<double, B, 4>> rhs;        ///< eliminated right-hand sides, column = axis
  std::vector<Eigen::Matrix<double, B, 1>> scales;     ///< symmetric diagonal scaling per knot
};

/// One point the trajectory passes through.
struct Knot {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  ///< m
  /// Yaw there; free when absent (only continuity). Given yaws are unwrapped, each relative
  /// to the previous given one, so 179° then -179° is a 2° turn. The first knot's yaw is 0
  /// when absent, which also fixes the otherwise arbitrary yaw offset.
  std::optional<double> yaw_rad;
  bool rest = false;   ///< v = a = j = 0 here (always true at the first and the last knot)
  double hold_s = 0.0; ///< > 0: rest here and hover this long (a constant piece is inserted)
  /// A waypoint, the start or the finish (not a route corner or a point added on a chord):
  /// where a planner prefers to put the stops it needs.
  bool mission_point = false;

  bool stops() const { return rest || hold_s > 0.0; }
};

/// Builds knots from a list of positions, resting only at the ends.
std::vector<Knot> knotsThrough(const std::vector<Eigen::Vector3d>& positions_W);

/// Given yaws unwrapped as documented on Knot::yaw_rad; empty where the yaw is free.
std::vector<std::optional<double>> unwrappedYaws(const std::vector<Knot>& knots);

struct MinSnapOptions {
  /// J = Jx + Jy + Jz + yaw_weight * Jyaw, each J the integral of the squared 4th
  /// derivative (m²/s⁷ and rad²/s⁷): 1 rad of yaw costs as much as 1 m of position.
  /// The weight changes J and its gradients, not the trajectory (the axes are separate).
  double yaw_weight = 1.0;
  /// Yaw comes to rest (rate, acceleration, jerk zero) at every knot with a given yaw, so
  /// that it moves monotonically from one given yaw to the next. With free derivatives
  /// there, a short piece between long ones sets the yaw rate and the long piece, where snap
  /// is cheap, carries it on: measured swings of 9 turns between two given yaws 1 rad apart.
  bool yaw_rests_at_given = true;
  /// The given yaws are already unwrapped (a window of a longer flight, whose first knot
  /// need not have a yaw): they are used as they are.
  bool yaws_unwrapped = false;
};

/// Derivatives 0..3 of every axis at every knot: row = axis (x, y, z, yaw), column = order.
using KnotState = Eigen::Matrix4d;

struct MinSnapSolution {
  Trajectory trajectory;                       ///< moving pieces, hover pieces inserted at holds
  std::vector<std::size_t> segment_of_piece;   ///< trajectory segment of moving piece i
  std::vector<double> durations_s;             ///< moving-piece durations, as given
  std::vector<KnotState> knot_states;          ///< one per knot
  double cost = 0.0;                           ///< J (see MinSnapOptions::yaw_weight)
  std::array<double, 4> axis_cost{};           ///< unweighted snap integral of each axis
  std::vector<double> cost_gradient_durations; ///< dJ/dT_i, one per moving piece
  /// dJ/dp_k for each knot's position (envelope theorem: the free derivatives stay optimal).
  std::vector<Eigen::Vector3d> cost_gradient_positions;
  /// dJ/dψ_k for each knot with a given yaw (0 where yaw is free).
  std::vector<double> cost_gradient_yaws;
};

/// The min-snap problem for one knot list, reusable for many duration vectors (time
/// allocation calls it per evaluation). Validates the knots on construction (InputError
/// naming the knot). Holds a workspace: not safe to share between threads.
class MinSnapProblem {
 public:
  explicit MinSnapProblem(std::vector<Knot> knots, MinSnapOptions options = {});

  std::size_t knotCount() const { return knots_.size(); }
  /// Moving pieces: knotCount() - 1. Hover pieces are extra and have fixed durations.
  std::size_t pieceCount() const { return knots_.size() - 1; }
  const std::vector<Knot>& knots() const { return knots_; }
  const MinSnapOptions& options() const { return options_; }
  /// Sum of the hold times, s.
  double holdDuration_s() const;

  /// J at these durations, and dJ/dT_i into `gradient` when it is not empty. O(M); it
  /// allocates nothing after the first call of the same size.
  double cost(std::span<const double> durations_s, std::span<double> gradient = {}) const;

  /// The full solution: trajectory, knot states, cost and every gradient.
  MinSnapSolution solve(std::span<const double> durations_s) const;

  /// Knot states of the min-snap optimum (the trajectory's defining data).
  std::vector<KnotState> knotStates(std::span<const double> durations_s) const;

  /// Which entries of a knot state are free: row = axis, column = order, 1 = free.
  const std::vector<Eigen::Matrix4d>& freeMasks() const { return free_; }
  /// Fixed values of each knot state (the entries with mask 0 are the constraints).
  const std::vector<KnotState>& fixedStates() const { return fixed_; }

  /// A trajectory from any knot states and durations (hover pieces inserted), e.g. the
  /// result of time allocation with free derivatives.
  Trajectory buildTrajectory(std::span<const double> durations_s, const std::vector<KnotState>& states,
                             std::vector<std::size_t>* segment_of_piece = nullptr) const;

 private:
  void checkDurations(std::span<const double> durations_s) const;
  void solveStates(std::span<const double> durations_s) const;
  /// J (and dJ/dT_i into `gradient` when it is not empty) from the states just solved;
  /// with `parts`, also each axis' cost and dJ/dp, dJ/dψ at the knots, and with `segments`
  /// the trajectory's segments (hover pieces inserted), from the same pieces.
  double costOfStates(std::span<const double> durations_s, std::span<double> gradient, MinSnapSolution* parts,
                      std::vector<Segment>* segments) const;
  void solveChain(std::span<const double> durations_s, const std::vector<Eigen::Vector4d>& free,
                  const std::vector<Eigen::Matrix4d>& fixed, std::vector<KnotState>& states) const;

  std::vector<Knot> knots_;
  MinSnapOptions options_;
  std::vector<KnotState> fixed_;
  std::vector<Eigen::Matrix4d> free_;
  bool yaw_shares_pattern_ = true;  // yaw's free pattern equals x/y/z's at every knot
  std::vector<std::size_t> yaw_nodes_;  // knots where yaw is not entirely free
  bool yaw_held_ = false;  // yaw given at the first knot only: it holds that value throughout
  // The chains' free masks and fixed values, row = order, column = axis (solveStates).
  std::vector<Eigen::Vector4d> xyz_free_, yaw_free_;
  std::vector<Eigen::Matrix4d> xyz_fixed_, yaw_fixed_;

  // Workspace of the block-tridiagonal solves.
  mutable ChainWorkspace<3> workspace3_;
  mutable ChainWorkspace<4> workspace4_;
  mutable std::vector<KnotState> states_;
  mutable std::vector<double> yaw_spans_;  // durations of the yaw chain's pieces
  mutable std::vector<KnotState> yaw_states_;  // on the yaw chain's knots
};

/// One-shot convenience: MinSnapProblem(knots, options).solve(durations_s).
MinSnapSolution solveMinSnap(const std::vector<Knot>& knots, const std::vector<double>& durations_s,
                             const MinSnapOptions& options = {});

}  // namespace cfplan::solvers
