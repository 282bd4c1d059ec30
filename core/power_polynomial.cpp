#include "core/power_polynomial.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace cfplan {

void CoefficientList::tooLong(std::size_t n) {
  throw LogicError("PowerPolynomial: degree " + std::to_string(n - 1) + " is beyond the supported " + std::to_string(kCapacity - 1));
}

double PowerPolynomial::evaluate(double t) const {
  double r = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) r = r * t + c[k];
  return r;
}

PowerPolynomial operator+(const PowerPolynomial& a, const PowerPolynomial& b) {
  PowerPolynomial r;
  r.c.assign(std::max(a.c.size(), b.c.size()), 0.0);
  for (std::size_t i = 0; i < a.c.size(); ++i) r.c[i] += a.c[i];
  for (std::size_t i = 0; i < b.c.size(); ++i) r.c[i] += b.c[i];
  return r;
}

PowerPolynomial operator-(const PowerPolynomial& a, const PowerPolynomial& b) { return a + (-1.0) * b; }

PowerPolynomial operator*(const PowerPolynomial& a, const PowerPolynomial& b) {
  PowerPolynomial r;
  if (a.c.empty() || b.c.empty()) return r;
  r.c.assign(a.c.size() + b.c.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.c.size(); ++i) {
    if (a.c[i] == 0.0) continue;
    for (std::size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  }
  return r;
}

PowerPolynomial operator*(double s, const PowerPolynomial& a) {
  PowerPolynomial r = a;
  for (double& v : r.c) v *= s;
  return r;
}

namespace {

// Range of the Bernstein coefficients of q(u) = sum_k q[k] u^k on [0, 1]; q is overwritten.
// 1 / C(n, k) for every degree the coefficient lists hold, computed once.
const std::vector<std::vector<double>>& reciprocalBinomials() {
  static const std::vector<std::vector<double>> table = [] {
    std::vector<std::vector<double>> t(CoefficientList::kCapacity);
    for (std::size_t n = 0; n < t.size(); ++n) {
      double binom = 1.0;  // C(n, k)
      for (std::size_t k = 0; k <= n; ++k) {
        t[n].push_back(1.0 / binom);
        binom = binom * static_cast<double>(n - k) / static_cast<double>(k + 1);
      }
    }
    return t;
  }();
  return table;
}

// The running sums below with the size known at compile time (unrolled): the sizes of
// the flat outputs' derivatives, which the checker converts most often.
template <std::size_t N1>
void toBernsteinFixed(double* q, const double* inverse) {
  for (std::size_t k = 0; k < N1; ++k) q[k] *= inverse[k];
  for (std::size_t level = 1; level < N1; ++level) {
    for (std::size_t i = N1 - 1; i >= level; --i) q[i] += q[i - 1];
  }
}

// q <- the Bernstein coefficients (degree n1 - 1, on [0, 1]) of q(u) = sum_k q[k] u^k.
void toBernstein(double* q, std::size_t n1) {
  const std::size_t n = n1 - 1;
  switch (n1) {
    case 2: return toBernsteinFixed<2>(q, reciprocalBinomials()[n].data());
    case 3: return toBernsteinFixed<3>(q, reciprocalBinomials()[n].data());
    case 4: return toBernsteinFixed<4>(q, reciprocalBinomials()[n].data());
    case 5: return toBernsteinFixed<5>(q, reciprocalBinomials()[n].data());
    case 6: return toBernsteinFixed<6>(q, reciprocalBinomials()[n].data());
    case 7: return toBernsteinFixed<7>(q, reciprocalBinomials()[n].data());
    case 8: return toBernsteinFixed<8>(q, reciprocalBinomials()[n].data());
    // |a|^2 and |a + g e3|^2 (and tan^2 of the tilt's parts), |v|^2, the roll/pitch rate's
    // numerator and denominator
    case 11: return toBernsteinFixed<11>(q, reciprocalBinomials()[n].data());
    case 13: return toBernsteinFixed<13>(q, reciprocalBinomials()[n].data());
    case 21: return toBernsteinFixed<21>(q, reciprocalBinomials()[n].data());
    default: break;
  }
  const std::vector<double>* inverse = n < CoefficientList::kCapacity ? &reciprocalBinomials()[n] : nullptr;
  if (inverse == nullptr) {
    double binom = 1.0;  // C(n, k)
    for (std::size_t k = 0; k <= n; ++k) {
      q[k] /= binom;
      binom = binom * static_cast<double>(n - k) / static_cast<double>(k + 1);
    }
  } else {
    for (std::size_t k = 0; k <= n; ++k) q[k] *= (*inverse)[k];
  }
  // b_i = sum_{k<=i} C(i,k) q_k / C(n,k): n passes of running sums.
  for (std::size_t level = 1; level <= n; ++level) {
    for (std::size_t i = n; i >= level; --i) q[i] += q[i - 1];
  }
}

Interval bernsteinOfUnitPolynomial(double* q, std::size_t n1) {
  toBernstein(q, n1);
  auto [lo, hi] = std::minmax_element(q, q + n1);
  return {*lo, *hi};
}

// q <- coefficients of p(t0 + h u) in u (Taylor shift to t0, then scaling by h^k).
void shiftToUnit(double* q, std::size_t n1, double t0, double h) {
  if (t0 != 0.0) {
    for (std::size_t i = 0; i < n1; ++i) {
      for (std::size_t k = n1 - 1; k > i; --k) q[k - 1] += t0 * q[k];
    }
  }
  double hk = 1.0;
  for (std::size_t k = 0; k < n1; ++k) {
    q[k] *= hk;
    hk *= h;
  }
}

// C(k, j) for k, j < N1.
template <std::size_t N1>
constexpr std::array<std::array<double, N1>, N1> kPascal = [] {
  std::array<std::array<double, N1>, N1> c{};
  for (std::size_t k = 0; k < N1; ++k) {
    c[k][0] = 1.0;
    for (std::size_t j = 1; j <= k; ++j) c[k][j] = c[k - 1][j - 1] + (j < k ? c[k - 1][j] : 0.0);
  }
  return c;
}();

// W[i][j] for Bernstein degree M - 1 of the order-E u-derivative.
template <std::size_t M, std::size_t E>
constexpr std::array<std::array<double, M>, M> kDerivativeToBernstein = [] {
  std::array<std::array<double, M>, M> w{};
  const auto& binom = kPascal<M>;
  for (std::size_t i = 0; i < M; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double falling = 1.0;
      for (std::size_t r = 1; r <= E; ++r) falling *= static_cast<double>(j + r);
      w[i][j] = binom[i][j] / binom[M - 1][j] * falling;
    }
  }
  return w;
}();

// The Bernstein coefficients b (degree N1 - 1, on [0, 1]) of p(t0 + h u), p = sum_k c_k t^k:
// the Taylor shift by repeated synthetic division (as shiftToUnit: numerically the stable
// order, which the expanded sums of binomial terms are not at degree 20), then
// b_i = sum_{j<=i} C(i, j) / C(N1 - 1, j) s_j as independent sums with constant positive
// weights: the same terms as toBernstein's running sums, without their chains of dependent
// additions. Count polynomials at once (the rational range's numerator and denominator):
// their shifts' chains interleave.
template <std::size_t N1, std::size_t Count>
void unitBernsteinFixed(const std::array<const double*, Count>& c, double t0, double h, const std::array<double*, Count>& b) {
  std::array<std::array<double, Count>, N1> s;
  for (std::size_t k = 0; k < N1; ++k) {
    for (std::size_t m = 0; m < Count; ++m) s[k][m] = c[m][k];
  }
  if (t0 != 0.0) {
    for (std::size_t i = 0; i < N1; ++i) {
      for (std::size_t k = N1 - 1; k > i; --k) {
        for (std::size_t m = 0; m < Count; ++m) s[k - 1][m] += t0 * s[k][m];
      }
    }
  }
  double hk = 1.0;
  for (std::size_t k = 0; k < N1; ++k) {
    for (std::size_t m = 0; m < Count; ++m) s[k][m] *= hk;
    hk *= h;
  }
  const auto& w = kDerivativeToBernstein<N1, 0>;
  for (std::size_t i = 0; i < N1; ++i) {
    std::array<double, Count> sum{};
    for (std::size_t j = 0; j <= i; ++j) {
      for (std::size_t m = 0; m < Count; ++m) sum[m] += w[i][j] * s[j][m];
    }
    for (std::size_t m = 0; m < Count; ++m) b[m][i] = sum[m];
  }
}

// unitBernsteinFixed for the sizes the checker's polynomials have (the position, a_z + g,
// the squared magnitudes, the roll/pitch rate's numerator and |a + g e3|^4); false otherwise.
template <std::size_t Count>
bool unitBernstein(const std::array<const double*, Count>& c, std::size_t n1, double t0, double h, const std::array<double*, Count>& b) {
  switch (n1) {
    case 6: unitBernsteinFixed<6>(c, t0, h, b); return true;
    case 8: unitBernsteinFixed<8>(c, t0, h, b); return true;
    case 11: unitBernsteinFixed<11>(c, t0, h, b); return true;
    case 13: unitBernsteinFixed<13>(c, t0, h, b); return true;
    case 19: unitBernsteinFixed<19>(c, t0, h, b); return true;
    case 21: unitBernsteinFixed<21>(c, t0, h, b); return true;
    default: return false;
  }
}

}  // namespace

Interval bernsteinRange(const PowerPolynomial& p, double t0, double t1) {
  const std::size_t n1 = p.c.size();
  if (n1 == 0) return {0.0, 0.0};
  if (n1 == 1) return {p.c[0], p.c[0]};
  std::array<double, CoefficientList::kCapacity> q;
  if (unitBernstein<1>({p.c.begin()}, n1, t0, t1 - t0, {q.data()})) {
    const auto [lo, hi] = std::minmax_element(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(n1));
    return {*lo, *hi};
  }
  std::copy(p.c.begin(), p.c.end(), q.begin());
  shiftToUnit(q.data(), n1, t0, t1 - t0);
  return bernsteinOfUnitPolynomial(q.data(), n1);
}

std::optional<Interval> rationalBernsteinRange(const PowerPolynomial& num, const PowerPolynomial& den, double t0, double t1) {
  // Both in the degree of the larger (zero power coefficients elevate the other's degree).
  const std::size_t n1 = std::max<std::size_t>({num.c.size(), den.c.size(), 1});
  std::array<double, CoefficientList::kCapacity> p{}, q{};
  std::copy(num.c.begin(), num.c.end(), p.begin());
  std::copy(den.c.begin(), den.c.end(), q.begin());
  std::array<double, CoefficientList::kCapacity> bp, bq;
  if (unitBernstein<2>({p.data(), q.data()}, n1, t0, t1 - t0, {bp.data(), bq.data()})) {
    p = bp;
    q = bq;
  } else {
    for (double* x : {p.data(), q.data()}) {
      shiftToUnit(x, n1, t0, t1 - t0);
      toBernstein(x, n1);
    }
  }
  Interval r(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n1; ++i) {
    if (!(q[i] > 0.0)) return std::nullopt;
    const double ratio = p[i] / q[i];
    r = Interval(std::min(r.lo, ratio), std::max(r.hi, ratio));
  }
  return r;
}

namespace {

// bernsteinDerivativeRanges with its orders known at compile time (the checker's four
// combinations). Written as independent sums with constant weights instead of the general
// case's running sums, whose chains of dependent additions (and a division per
// coefficient) the processor must wait on: the same terms, all with positive weights, so
// the same accuracy, in about half the time.
//   shift:  s_j = h^j sum_{k>=j} C(k, j) t0^(k-j) c_k   (p(t0 + h u) = sum_j s_j u^j)
//   order e of p's derivatives in u has Bernstein coefficients (degree m - 1 = n1 - 1 - e)
//           b_i = sum_{j<=i} C(i, j) / C(m - 1, j) * (j + e)! / j! * s_{j+e},
//   and its range in t is h^-e [min b, max b].
template <int Skip, int MaxOrder>
void derivativeRangesFixed(const Polynomial& p, double t0, double h, Interval* out) {
  constexpr std::size_t n1 = kPolynomialCoefficients - Skip;
  std::array<double, n1> c;  // the Skip-th derivative's coefficients in t
  for (std::size_t k = 0; k < n1; ++k) {
    double factor = 1.0;
    for (std::size_t m = 1; m <= static_cast<std::size_t>(Skip); ++m) factor *= static_cast<double>(k + m);
    c[k] = factor * p.c[k + static_cast<std::size_t>(Skip)];
  }
  std::array<double, n1> t0k, hk;  // powers
  t0k[0] = hk[0] = 1.0;
  for (std::size_t k = 1; k < n1; ++k) {
    t0k[k] = t0k[k - 1] * t0;
    hk[k] = hk[k - 1] * h;
  }
  const auto& binom = kPascal<n1>;
  std::array<double, n1> s;
  for (std::size_t j = 0; j < n1; ++j) {
    double sum = 0.0;
    for (std::size_t k = j; k < n1; ++k) sum += binom[k][j] * t0k[k - j] * c[k];
    s[j] = sum * hk[j];
  }
  [&]<int... E>(std::integer_sequence<int, E...>) {
    (
        [&] {
          constexpr std::size_t e = static_cast<std::size_t>(E);
          constexpr std::size_t m = n1 - e;
          if constexpr (m == 1) {
            // a constant in u: e! s_e / h^e
            double falling = 1.0;
            for (std::size_t r = 1; r <= e; ++r) falling *= static_cast<double>(r);
            const double v = falling * s[e] / hk[e];
            out[Skip + E] = {v, v};
          } else {
            const auto& w = kDerivativeToBernstein<m, e>;
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (std::size_t i = 0; i < m; ++i) {
              double b = 0.0;
              for (std::size_t j = 0; j <= i; ++j) b += w[i][j] * s[j + e];
              lo = std::min(lo, b);
              hi = std::max(hi, b);
            }
            out[Skip + E] = e == 0 ? Interval(lo, hi) : Interval(lo / hk[e], hi / hk[e]);
          }
        }(),
        ...);
  }(std::make_integer_sequence<int, MaxOrder - Skip + 1>{});
}

}  // namespace

void bernsteinDerivativeRanges(const Polynomial& p, double t0, double t1, int max_order, Interval* out, int min_order) {
  const double h = t1 - t0;
  if (min_order == 2 && max_order == 5) return derivativeRangesFixed<2, 5>(p, t0, h, out);
  if (min_order == 2 && max_order == 4) return derivativeRangesFixed<2, 4>(p, t0, h, out);
  if (min_order == 0 && max_order == 3) return derivativeRangesFixed<0, 3>(p, t0, h, out);
  if (min_order == 0 && max_order == 2) return derivativeRangesFixed<0, 2>(p, t0, h, out);

  // The derivatives below min_order are not wanted: differentiate in t first, so that the
  // Taylor shift (quadratic in the size) works on the shorter polynomial.
  const int skip = std::clamp(min_order, 0, kPolynomialDegree);
  const std::size_t n1 = static_cast<std::size_t>(kPolynomialCoefficients - skip);
  std::array<double, kPolynomialCoefficients> q{};
  for (std::size_t k = 0; k < n1; ++k) {
    double factor = 1.0;
    for (std::size_t m = 1; m <= static_cast<std::size_t>(skip); ++m) factor *= static_cast<double>(k + m);
    q[k] = factor * p.c[k + static_cast<std::size_t>(skip)];
  }
  shiftToUnit(q.data(), n1, t0, h);
  // d^d/dt^d p(t0 + h u) = h^-d d^d/du^d q(u): differentiate the u-coefficients in place.
  // (Differences of the Bernstein coefficients would save the conversions but cancel: on
  // short subintervals their rounding, divided by h^d, swamps the fourth derivative.)
  std::array<double, kPolynomialCoefficients> r{};
  for (int d = skip; d <= max_order; ++d) {
    const std::size_t m = static_cast<std::size_t>(kPolynomialCoefficients - d);  // coefficients left
    if (d > skip) {
      for (std::size_t k = 0; k < m; ++k) q[k] = q[k + 1] * static_cast<double>(k + 1) / h;
    }
    if (m == 1) {
      out[d] = {q[0], q[0]};
      continue;
    }
    std::copy(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(m), r.begin());
    out[d] = bernsteinOfUnitPolynomial(r.data(), m);
  }
}

}  // namespace cfplan
