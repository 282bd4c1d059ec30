#pragma once
// A polynomial of degree <= 7 in local time, the firmware's 8-coefficient piece.
#include <array>

namespace cfplan {

inline constexpr int kPolynomialDegree = 7;
inline constexpr int kPolynomialCoefficients = kPolynomialDegree + 1;

/// p(t) = sum_k c[k] t^k with **ascending** coefficients; t is local time in seconds
/// from the start of the piece. The unit of c[k] is (unit of p) / s^k.
struct Polynomial {
  std::array<double, kPolynomialCoefficients> c{};

  static Polynomial constant(double value);
  /// The polynomial whose coefficients are those given, highest ones zero.
  static Polynomial fromCoefficients(std::initializer_list<double> ascending);

  /// The order-th derivative at t (order 0 is the value). Orders above 7 give 0.
  double evaluate(double t, int order = 0) const;
  /// The order-th derivative as a polynomial (its high coefficients are zero).
  Polynomial derivative(int order = 1) const;
  /// The same curve in the time u = t / scale (duration multiplied by scale):
  /// coefficient k is divided by scale^k, as the firmware's timescale does.
  Polynomial stretched(double scale) const;
  /// Index of the highest coefficient whose magnitude exceeds tolerance (0 for constants).
  int degree(double tolerance = 0.0) const;
  bool isFinite() const;

  friend bool operator==(const Polynomial&, const Polynomial&) = default;
};

}  // namespace cfplan
