#pragma once
// The degree-7 Hermite piece: the polynomial fixed by its derivatives 0..3 at both ends.
//
// Writing one piece through its end states instead of its coefficients turns fixed-time
// min-snap into a symmetric positive definite block-tridiagonal system in the free end
// derivatives (Richter, Bry & Roy, "Polynomial trajectory planning for aggressive
// quadrotor flight in dense indoor environments", ISRR 2013, section 3, restricted to
// derivatives 0..3). Internal to solvers/minsnap*.
#include <array>

#include <Eigen/Core>

namespace cfplan::solvers::hermite {

/// End states of one piece on one axis, x = [p(0), p'(0), p''(0), p'''(0), p(T), p'(T), p''(T), p'''(T)].
using EndStates = Eigen::Matrix<double, 8, 1>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Row8 = Eigen::Matrix<double, 1, 8>;

/// Derivative order of entry m of EndStates.
constexpr int orderOf(int m) { return m & 3; }

/// Snap cost matrix of a piece of duration T: xᵀ Q(T) x = ∫_0^T (p'''')² dt.
/// Q(T)_mn = Q̂_mn T^(d_m + d_n - 7), with Q̂ the Gram matrix of the normalised basis.
Matrix8 costMatrix(double duration_s);
/// Rows first..3 and 4 + first..7 of costMatrix(T), written into q (the rest is left as
/// it was): what the min-snap chain reads when orders below `first` are fixed.
template <int first>
void costMatrixRows(double duration_s, Matrix8& q);
extern template void costMatrixRows<0>(double, Matrix8&);
extern template void costMatrixRows<1>(double, Matrix8&);

/// dQ/dT, entrywise (d_m + d_n - 7) Q̂_mn T^(d_m + d_n - 8).
Matrix8 costMatrixDerivative(double duration_s);

/// Ascending coefficients in local time t in [0, T] of the piece with end states x.
std::array<double, 8> coefficients(const EndStates& x, double duration_s);

/// The piece in normalised time s = t / T through scaled end states y_m = T^(d_m) x_m:
/// q(s) = Σ_k ĉ_k s^k. Orders 0..3 of ĉ are y_0, y_1, y_2 / 2, y_3 / 6; orders 4..7 are
/// highFromScaled() * y. The real coefficients are c_k = ĉ_k T^(-k).
const Eigen::Matrix<double, 4, 8>& highFromScaled();
/// ∫_0^1 (q'''')² ds = ĉ_hiᵀ snapGram() ĉ_hi, with ĉ_hi the orders 4..7 of ĉ. So the cost
/// of the piece is T^-7 ĉ_hiᵀ snapGram() ĉ_hi, and Q̂ = highFromScaled()ᵀ snapGram() highFromScaled().
const Eigen::Matrix4d& snapGram();

/// Weights γ with p^(d)(θT) = Σ_m γ_m T^(d_m - d) x_m, for θ in [0, 1] and d in 0..7.
/// They do not depend on T, so a sampler can precompute them once per θ.
Row8 sampleWeights(double theta, int derivative);

}  // namespace cfplan::solvers::hermite
