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
  return b;
}

const Basis& basis() {
  static const Basis b = makeBasis();
  return b;
}

}  // namespace

Matrix8 costMatrix(double duration_s) {
  // powers[e] = T^(e - 7) for e = 0..6.
  std::array<double, 7> powers{};
  const double inv = 1.0 / duration_s;
  powers[6] = inv;
  for (int e = 5; e >= 0; --e) powers[static_cast<std::size_t>(e)] = powers[static_cast<std::size_t>(e + 1)] * inv;
  const Matrix8& g = basis().gram;
  Matrix8 q;
  for (int n = 0; n < 8; ++n) {
    for (int m = 0; m < 8; ++m) q(m, n) = g(m, n) * powers[static_cast<std::size_t>(orderOf(m) + orderOf(n))];
  }
  return q;
}

Matrix8 costMatrixDerivative(double duration_s) {
  std::array<double, 7> powers{};  // T^(e - 8)
  const double inv = 1.0 / duration_s;
  powers[6] = inv * inv;
  for (int e = 5; e >= 0; --e) powers[static_cast<std::size_t>(e)] = powers[static_cast<std::size_t>(e + 1)] * inv;
  const Matrix8& g = basis().gram;
  Matrix8 q;
  for (int n = 0; n < 8; ++n) {
    for (int m = 0; m < 8; ++m) {
      const int e = orderOf(m) + orderOf(n);
      q(m, n) = static_cast<double>(e - 7) * g(m, n) * powers[static_cast<std::size_t>(e)];
    }
  }
  return q;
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
