#pragma once
// Polynomials of any degree in power form (ascending), used to build the squared
// magnitudes whose maxima the feasibility checker certifies (speed^2 has degree 12, the
// roll/pitch-rate numerator degree 18), and their Bernstein range enclosures.
#include <initializer_list>
#include <vector>

#include "core/interval.hpp"
#include "core/polynomial.hpp"

namespace cfplan {

struct PowerPolynomial {
  std::vector<double> c;  ///< ascending coefficients

  PowerPolynomial() = default;
  explicit PowerPolynomial(std::vector<double> ascending) : c(std::move(ascending)) {}
  PowerPolynomial(std::initializer_list<double> ascending) : c(ascending) {}
  explicit PowerPolynomial(const Polynomial& p) : c(p.c.begin(), p.c.end()) {}

  double evaluate(double t) const;
  int degree() const { return c.empty() ? 0 : static_cast<int>(c.size()) - 1; }

  friend PowerPolynomial operator+(const PowerPolynomial& a, const PowerPolynomial& b);
  friend PowerPolynomial operator-(const PowerPolynomial& a, const PowerPolynomial& b);
  friend PowerPolynomial operator*(const PowerPolynomial& a, const PowerPolynomial& b);
  friend PowerPolynomial operator*(double s, const PowerPolynomial& a);
};

/// Range enclosure of p over [t0, t1]: the smallest and largest Bernstein coefficients
/// after mapping [t0, t1] to [0, 1] (convex-hull property). Exact at both ends, and the
/// overestimation shrinks quadratically with the interval width.
Interval bernsteinRange(const PowerPolynomial& p, double t0, double t1);

/// Bernstein range enclosures over [t0, t1] of the derivatives 0..max_order (<= 7) of a
/// degree-7 polynomial, sharing one Taylor shift: out[k] encloses p^(k).
void bernsteinDerivativeRanges(const Polynomial& p, double t0, double t1, int max_order, Interval* out);

}  // namespace cfplan
