#include "solvers/minsnap_hermite.hpp"

#include <Eigen/LU>

namespace cfplan::solvers::hermite {
namespace {

// k! / (k - d)!, 0 when d > k.
double falling(int k, int d) {
  if (d > k) return 0.0;
  double f = 1.0;
  for (int i = 0; i < d; ++i) f *= static_cast<double>(k - i);
  return f;
}

struct Basis {
  Matrix8 from_scaled;  // ĉ = from_scaled * y, y_m = T^(d_m) x_m, q(s) = Σ ĉ_k s^k, s = t / T
  Matrix8 gram;         // Q̂ = from_scaledᵀ G from_scaled, G_kl = ∫_0^1 (s^k)''''(s^l)'''' ds
  Eigen::Matrix<double, 4, 8> high;  // rows 4..7 of from_scaled
  Eigen::Matrix4d snap_gram;         // G of orders 4..7 (the rest of G is zero)
};

Basis makeBasis() {
  // Rows: q^(d)(0) and q^(d)(1) for d = 0..3, in the order of EndStates.
  Matrix8 conditions = Matrix8::Zero();
  for (int d = 0; d < 4; ++d) {
    conditions(d, d) = falling(d, d);
    for (int k = d; k < 8; ++k) conditions(4 + d, k) = falling(k, d);
  }
  Basis b;
  b.from_scaled = conditions.fullPivLu().inverse();
  Matrix8 g = Matrix8::Zero();
  for (int k = 4; k < 8; ++k) {
    for (int l = 4; l < 8; ++l) g(k, l) = falling(k, 4) * falling(l, 4) / static_cast<double>(k + l - 7);
  }
  Matrix8 q = b.from_scaled.transpose() * g * b.from_scaled;
  b.gram = 0.5 * (q + q.transpose());
  b.high = b.from_scaled.bottomRows<4>();
  b.snap_gram = g.bottomRightCorner<4, 4>();
  return b;
}

const Basis& basis() {
  static const Basis b = makeBasis();
  return b;
}

}  // namespace

// Q(T) = T^-7 S Q̂ S with S = diag(T^d_m), written as an outer product so that it vectorises.
Matrix8 costMatrix(double duration_s) {
  const double t = duration_s;
  const double inv = 1.0 / t;
  const double inv7 = inv * inv * inv * inv * inv * inv * inv;
  Eigen::Matrix<double, 8, 1> s;
  s << 1.0, t, t * t, t * t * t, 1.0, t, t * t, t * t * t;
  return basis().gram.cwiseProduct(s * s.transpose()) * inv7;
}

template <int first>
void costMatrixRows(double duration_s, Matrix8& q) {
  // Q_mn = Q̂_mn T^(d_m + d_n - 7), from a table of the seven powers.
  double power[7];
  const double inv = 1.0 / duration_s;
  power[6] = inv;
  for (int e = 5; e >= 0; --e) power[e] = power[e + 1] * inv;
  const Matrix8& gram = basis().gram;
  for (int n = 0; n < 8; ++n) {
    for (int d = first; d < 4; ++d) {
      q(d, n) = gram(d, n) * power[d + orderOf(n)];
      q(4 + d, n) = gram(4 + d, n) * power[d + orderOf(n)];
    }
  }
}

template void costMatrixRows<0>(double, Matrix8&);
template void costMatrixRows<1>(double, Matrix8&);

// dQ/dT: entry (m, n) times (d_m + d_n - 7) / T.
Matrix8 costMatrixDerivative(double duration_s) {
  static const Matrix8 exponents = [] {
    Matrix8 e;
    for (int n = 0; n < 8; ++n) {
      for (int m = 0; m < 8; ++m) e(m, n) = static_cast<double>(orderOf(m) + orderOf(n) - 7);
    }
    return e;
  }();
  return costMatrix(duration_s).cwiseProduct(exponents) / duration_s;
}

std::array<double, 8> coefficients(const EndStates& x, double duration_s) {
  const double t = duration_s;
  const std::array<double, 4> up{1.0, t, t * t, t * t * t};
  EndStates y;
  for (int m = 0; m < 8; ++m) y(m) = x(m) * up[static_cast<std::size_t>(orderOf(m))];
  const EndStates scaled = basis().from_scaled * y;
  std::array<double, 8> c{};
  double down = 1.0;
  const double inv = 1.0 / t;
  for (int k = 0; k < 8; ++k) {
    c[static_cast<std::size_t>(k)] = scaled(k) * down;
    down *= inv;
  }
  return c;
}

const Eigen::Matrix<double, 4, 8>& highFromScaled() { return basis().high; }

const Eigen::Matrix4d& snapGram() { return basis().snap_gram; }

Row8 sampleWeights(double theta, int derivative) {
  // p^(d)(θT) = T^(-d) Σ_k ĉ_k k!/(k-d)! θ^(k-d) and ĉ = from_scaled * S(T) x.
  Row8 beta = Row8::Zero();
  for (int k = derivative; k < 8; ++k) {
    double power = 1.0;
    for (int i = 0; i < k - derivative; ++i) power *= theta;
    beta(k) = falling(k, derivative) * power;
  }
  return beta * basis().from_scaled;
}

}  // namespace cfplan::solvers::hermite
