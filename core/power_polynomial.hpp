#pragma once
// Polynomials of any degree in power form (ascending), used to build the squared
// magnitudes whose maxima the feasibility checker certifies (speed^2 has degree 12, the
// roll/pitch-rate numerator degree 18), and their Bernstein range enclosures.
#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <vector>

#include "core/interval.hpp"
#include "core/polynomial.hpp"

namespace cfplan {

/// Coefficients stored inline (no allocation: the checker builds some twenty of these per
/// segment). Degree up to kCapacity - 1; more is a LogicError.
class CoefficientList {
 public:
  static constexpr std::size_t kCapacity = 24;  // the checker's largest is |a + g e3|^4, degree 20
  CoefficientList() = default;
  CoefficientList(std::initializer_list<double> values) { assign(values.begin(), values.end()); }
  template <class It>
  CoefficientList(It first, It last) { assign(first, last); }

  template <class It>
  void assign(It first, It last) {
    n_ = 0;
    for (; first != last; ++first) push_back(*first);
  }
  /// From a contiguous array: one size check, one copy (the checker stores some ten per
  /// segment).
  void assign(const double* first, const double* last) {
    const auto n = static_cast<std::size_t>(last - first);
    if (n > kCapacity) tooLong(n);
    n_ = n;
    for (std::size_t i = 0; i < n; ++i) d_[i] = first[i];
  }
  // Inline: the checker fills some twenty lists per segment. (Beyond the capacity: a
  // LogicError, thrown out of line.)
  void assign(std::size_t n, double value) {
    if (n > kCapacity) tooLong(n);
    n_ = n;
    for (std::size_t i = 0; i < n; ++i) d_[i] = value;
  }
  void push_back(double value) {
    if (n_ == kCapacity) tooLong(n_ + 1);
    d_[n_++] = value;
  }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  double& operator[](std::size_t i) { return d_[i]; }
  double operator[](std::size_t i) const { return d_[i]; }
  double* begin() { return d_.data(); }
  double* end() { return d_.data() + n_; }
  const double* begin() const { return d_.data(); }
  const double* end() const { return d_.data() + n_; }

 private:
  [[noreturn]] static void tooLong(std::size_t n);
  std::array<double, kCapacity> d_;
  std::size_t n_ = 0;
};

struct PowerPolynomial {
  CoefficientList c;  ///< ascending coefficients

  PowerPolynomial() = default;
  explicit PowerPolynomial(const std::vector<double>& ascending) : c(ascending.begin(), ascending.end()) {}
  PowerPolynomial(std::initializer_list<double> ascending) : c(ascending) {}
  explicit PowerPolynomial(const Polynomial& p) : c(p.c.begin(), p.c.end()) {}
  /// The first `count` coefficients of p (drops a zero tail known in advance).
  PowerPolynomial(const Polynomial& p, std::size_t count) : c(p.c.begin(), p.c.begin() + static_cast<std::ptrdiff_t>(count)) {}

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

/// Range enclosure of num / den over [t0, t1] when den > 0 there: with both in Bernstein
/// form of one degree, num / den is a convex combination of the coefficient ratios
/// (weights b_i(den) B_i / den), so their smallest and largest enclose it, and like the
/// polynomial ranges they converge quadratically under subdivision (an interval quotient of
/// the two ranges only linearly). Nullopt when some denominator coefficient is not positive.
std::optional<Interval> rationalBernsteinRange(const PowerPolynomial& num, const PowerPolynomial& den, double t0, double t1);

/// Bernstein range enclosures over [t0, t1] of the derivatives min_order..max_order (<= 7)
/// of a degree-7 polynomial, sharing one Taylor shift: out[k] encloses p^(k) (the entries
/// below min_order are left as they are).
void bernsteinDerivativeRanges(const Polynomial& p, double t0, double t1, int max_order, Interval* out, int min_order = 0);

}  // namespace cfplan
