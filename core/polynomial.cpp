#include "core/polynomial.hpp"

#include <cmath>

namespace cfplan {

Polynomial Polynomial::constant(double value) {
  Polynomial p;
  p.c[0] = value;
  return p;
}

Polynomial Polynomial::fromCoefficients(std::initializer_list<double> ascending) {
  Polynomial p;
  int k = 0;
  for (double v : ascending) {
    if (k >= kPolynomialCoefficients) break;
    p.c[static_cast<std::size_t>(k++)] = v;
  }
  return p;
}

namespace {

// k! / (k - order)! for every order and k <= 7, exact in double: the same factors the loop
// of products gave, without it (the checker evaluates pieces millions of times).
constexpr auto kFallingFactorials = [] {
  std::array<std::array<double, kPolynomialCoefficients>, kPolynomialCoefficients> f{};
  for (int order = 0; order <= kPolynomialDegree; ++order) {
    for (int k = order; k <= kPolynomialDegree; ++k) {
      double factor = 1.0;
      for (int m = 0; m < order; ++m) factor *= static_cast<double>(k - m);
      f[static_cast<std::size_t>(order)][static_cast<std::size_t>(k)] = factor;
    }
  }
  return f;
}();

}  // namespace

double Polynomial::evaluate(double t, int order) const {
  if (order < 0 || order > kPolynomialDegree) return 0.0;
  // Horner on the differentiated coefficients: c[k] * k!/(k-order)! * t^(k-order).
  const auto& factor = kFallingFactorials[static_cast<std::size_t>(order)];
  double result = 0.0;
  for (int k = kPolynomialDegree; k >= order; --k) result = result * t + factor[static_cast<std::size_t>(k)] * c[static_cast<std::size_t>(k)];
  return result;
}

Polynomial Polynomial::derivative(int order) const {
  Polynomial d;
  if (order < 0) return *this;
  if (order > kPolynomialDegree) return d;
  const auto& factor = kFallingFactorials[static_cast<std::size_t>(order)];
  for (int k = order; k <= kPolynomialDegree; ++k) {
    d.c[static_cast<std::size_t>(k - order)] = factor[static_cast<std::size_t>(k)] * c[static_cast<std::size_t>(k)];
  }
  return d;
}

Polynomial Polynomial::stretched(double scale) const {
  Polynomial s;
  double power = 1.0;
  for (int k = 0; k <= kPolynomialDegree; ++k) {
    s.c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)] / power;
    power *= scale;
  }
  return s;
}

int Polynomial::degree(double tolerance) const {
  for (int k = kPolynomialDegree; k > 0; --k) {
    if (std::abs(c[static_cast<std::size_t>(k)]) > tolerance) return k;
  }
  return 0;
}

bool Polynomial::isFinite() const {
  // v * 0 is 0 for a finite v and NaN for an infinite or NaN one, and NaN survives the sum:
  // one branch instead of eight (every trajectory built or read checks its coefficients).
  double sum = 0.0;
  for (double v : c) sum += v * 0.0;
  return sum == 0.0;
}

}  // namespace cfplan
