#include "planner/fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "core/error.hpp"

namespace cfplan::planner {
namespace {

constexpr int kN = kPolynomialCoefficients;  // 8
constexpr int kStates = 4;                   // position and its first three derivatives per knot
constexpr int kStencilHalf = 7;              // derivative estimates: up to 15 neighbouring points
constexpr int kMinRowsPerPiece = 12;         // least-squares rows per piece (> 8: full rank)
// Greedy spans are taken to these fractions of the tolerance, leaving room for the C3
// coupling of the global fit; merging afterwards removes the knots it did not need. Which
// fraction ends with the fewest pieces depends on the data (on the bench shapes, trying
// these four instead of 0.5 alone gives 45 -> 28 pieces for keyframes at 0.1 mm and
// 6 -> 4 for the figure-8 shape), so each is tried and the fewest pieces kept; above
// kAllFractionsUpTo points only the first (a 1000 s recording: 15 s instead of 4 s).
constexpr std::array<double, 4> kGreedyFractions = {0.5, 0.4, 0.3, 0.2};
constexpr std::size_t kAllFractionsUpTo = 20000;
constexpr double kMinTolerance = 1e-6;  // m and rad

using Vec4 = Eigen::Matrix<double, 4, 1>;  // x, y, z, yaw

// The septic Hermite basis on u in [0, 1]: column m of hermite() gives the ascending
// coefficients in u of the polynomial whose scaled end states s = (h^d p^(d)(0), d = 0..3,
// h^d p^(d)(h), d = 0..3) are the unit vector m.
const Eigen::Matrix<double, kN, kN>& hermite() {
  static const Eigen::Matrix<double, kN, kN> m = [] {
    Eigen::Matrix<double, kN, kN> c = Eigen::Matrix<double, kN, kN>::Zero();  // c * q = s
    for (int d = 0; d < kStates; ++d) {
      double f = 1.0;
      for (int i = 2; i <= d; ++i) f *= i;
      c(d, d) = f;  // q^(d)(0) = d! q_d
      for (int j = d; j < kN; ++j) {
        double falling = 1.0;  // j! / (j - d)!
        for (int i = 0; i < d; ++i) falling *= j - i;
        c(kStates + d, j) = falling;  // q^(d)(1)
      }
    }
    return Eigen::Matrix<double, kN, kN>(c.fullPivLu().inverse());
  }();
  return m;
}

// The segment of duration h between scaled-free states a (at 0) and b (at h): states[d] is
// the d-th derivative of (x, y, z, yaw).
Segment hermiteSegment(const std::array<Vec4, kStates>& a, const std::array<Vec4, kStates>& b, double h) {
  const auto& m = hermite();
  Segment s;
  s.duration_s = h;
  for (int axis = 0; axis < kAxisCount; ++axis) {
    Eigen::Matrix<double, kN, 1> st;
    double hd = 1.0;
    for (int d = 0; d < kStates; ++d) {
      st(d) = hd * a[static_cast<std::size_t>(d)](axis);
      st(kStates + d) = hd * b[static_cast<std::size_t>(d)](axis);
      hd *= h;
    }
    const Eigen::Matrix<double, kN, 1> q = m * st;
    double hj = 1.0;
    for (int j = 0; j < kN; ++j) {
      s.axes[static_cast<std::size_t>(axis)].c[static_cast<std::size_t>(j)] = q(j) / hj;
      hj *= h;
    }
  }
  return s;
}

struct Samples {
  std::vector<double> t;   // from 0
  std::vector<Vec4> value;  // x, y, z, yaw (unwrapped)
};

// Derivatives 0..3 at every point from a least-squares polynomial of degree <= 7 over a
// window of up to 15 consecutive points (exact for data that are one polynomial of degree 7
// there, and it amplifies noise less than the 8-point interpolant would). Of the windows
// that hold the point, the one the polynomial follows best is taken, ties to the most
// centred: where the data are pieces of polynomials (a trajectory's samples), a window
// inside one piece is exact and one across a join is not. Derivative 0 is the point.
struct Estimates {
  std::vector<std::array<Vec4, kStates>> states;
  // Points where the data stop being one polynomial and start another (both windows that
  // end and start there are exact, the ones across it are not): a trajectory's joins.
  std::vector<std::size_t> joins;
  // The points' scatter about the windows' polynomials (m rms per axis, the median window):
  // about the recording's noise, 0 for the samples of a trajectory.
  double scatter_rms_m = 0.0;
};

Estimates estimateStates(const Samples& s) {
  const int n = static_cast<int>(s.t.size());
  const int m = std::min(n, 2 * kStencilHalf + 1);
  const int degree = std::min(7, m - 1);
  struct Window {
    Eigen::MatrixXd coefficients;  // (degree + 1) x 4, in u = (t - centre) / scale
    double centre = 0.0, scale = 1.0, residual = 0.0;
    bool exact = false;
  };
  std::vector<Window> windows(static_cast<std::size_t>(n - m + 1));
  std::vector<double> scatter;
  for (int lo = 0; lo + m <= n; ++lo) {
    Window& w = windows[static_cast<std::size_t>(lo)];
    w.centre = s.t[static_cast<std::size_t>(lo + m / 2)];
    w.scale = s.t[static_cast<std::size_t>(lo + m - 1)] - s.t[static_cast<std::size_t>(lo)];
    Eigen::MatrixXd v(m, degree + 1);
    Eigen::MatrixXd y(m, kAxisCount);
    for (int r = 0; r < m; ++r) {
      const std::size_t k = static_cast<std::size_t>(lo + r);
      const double u = (s.t[k] - w.centre) / w.scale;
      double p = 1.0;
      for (int j = 0; j <= degree; ++j) {
        v(r, j) = p;
        p *= u;
      }
      y.row(r) = s.value[k].transpose();
    }
    w.coefficients = v.colPivHouseholderQr().solve(y);
    // The residual, in metres (yaw counted as radians), relative to nothing: windows of one
    // file are compared with each other only.
    const Eigen::MatrixXd residual = v * w.coefficients - y;
    w.residual = residual.norm();
    w.exact = w.residual <= 1e-11 * (1.0 + y.cwiseAbs().maxCoeff());
    const int dof = m - (degree + 1);
    if (dof > 0) scatter.push_back(residual.leftCols(3).norm() / std::sqrt(3.0 * dof));
  }
  Estimates e;
  if (!scatter.empty()) {
    std::nth_element(scatter.begin(), scatter.begin() + static_cast<std::ptrdiff_t>(scatter.size() / 2), scatter.end());
    e.scatter_rms_m = scatter[scatter.size() / 2];
  }
  std::vector<std::array<Vec4, kStates>>& out = e.states;
  out.resize(static_cast<std::size_t>(n));
  if (m == 2 * kStencilHalf + 1) {
    for (int i = m - 1; i + m - 1 < n; ++i) {
      bool join = windows[static_cast<std::size_t>(i - m + 1)].exact && windows[static_cast<std::size_t>(i)].exact;
      for (int lo = i - m + 2; join && lo < i; ++lo) join = !windows[static_cast<std::size_t>(lo)].exact;
      if (join) e.joins.push_back(static_cast<std::size_t>(i));
    }
  }
  for (int i = 0; i < n; ++i) {
    int best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    const int first = std::max(0, i - m + 1), last = std::min(i, n - m);
    for (int lo = first; lo <= last; ++lo) {
      const Window& w = windows[static_cast<std::size_t>(lo)];
      const double off_centre = std::abs(i - (lo + m / 2)) / static_cast<double>(std::max(1, m / 2));
      const double score = (w.residual + 1e-12) * (1.0 + 0.25 * off_centre);
      if (score < best_score) {
        best_score = score;
        best = lo;
      }
    }
    const Window& w = windows[static_cast<std::size_t>(best)];
    const double u0 = (s.t[static_cast<std::size_t>(i)] - w.centre) / w.scale;
    auto& st = out[static_cast<std::size_t>(i)];
    st[0] = s.value[static_cast<std::size_t>(i)];
    double sd = 1.0;
    for (int d = 1; d < kStates; ++d) {
      sd *= w.scale;
      Vec4 sum = Vec4::Zero();
      for (int j = d; j <= degree; ++j) {
        double falling = 1.0;
        for (int q = 0; q < d; ++q) falling *= j - q;
        sum += w.coefficients.row(j).transpose() * (falling * std::pow(u0, j - d));
      }
      st[static_cast<std::size_t>(d)] = sum / sd;
    }
  }
  return e;
}

// Value and derivatives 1..3 at every point from the least-squares cubic over the points
// within window_s / 2 of it (tricube weights, so that the estimates change smoothly as
// points enter and leave the window), centred at the point.
std::vector<std::array<Vec4, kStates>> smoothedStates(const Samples& s, double window_s) {
  const std::size_t n = s.t.size();
  std::vector<std::array<Vec4, kStates>> out(n);
  const double half = window_s / 2;
  std::size_t lo = 0, hi = 0;  // the window [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    // Near the ends the window keeps its length inside the recording (one-sided there).
    const double from = std::max(s.t.front(), std::min(s.t[i] - half, s.t.back() - window_s));
    const double to = from + window_s;
    while (lo < n && s.t[lo] < from * (1 - 1e-12) - 1e-12) ++lo;
    while (hi < n && s.t[hi] <= to * (1 + 1e-12) + 1e-12) ++hi;
    const std::size_t m = hi - lo;
    if (m < 5) {
      throw InputError("fit: --smooth " + std::to_string(window_s) + " s holds " + std::to_string(m) + " point(s) about t = " +
                       std::to_string(s.t[i]) + " s, expected at least 5: widen the window");
    }
    Eigen::MatrixXd v(static_cast<Eigen::Index>(m), 4);
    Eigen::MatrixXd y(static_cast<Eigen::Index>(m), kAxisCount);
    for (std::size_t r = 0; r < m; ++r) {
      const double dt = s.t[lo + r] - s.t[i], u = std::min(1.0, std::abs(dt) / (half * (1 + 1e-9)));
      const double w = std::sqrt(std::pow(1 - u * u * u, 3)) + 1e-6;  // sqrt: the rows are weighted
      const double x = dt / half;  // scaled for conditioning
      const auto row = static_cast<Eigen::Index>(r);
      v.row(row) << w, w * x, w * x * x, w * x * x * x;
      y.row(row) = w * s.value[lo + r].transpose();
    }
    const Eigen::MatrixXd c = v.colPivHouseholderQr().solve(y);
    out[i][0] = c.row(0).transpose();
    out[i][1] = c.row(1).transpose() / half;
    out[i][2] = 2 * c.row(2).transpose() / (half * half);
    out[i][3] = 6 * c.row(3).transpose() / (half * half * half);
  }
  return out;
}

// Bernstein control points of a degree-7 polynomial over [0, h]: b_i = sum_{k<=i} C(i,k)/C(7,k) c_k h^k.
std::array<double, kN> bernstein(const Polynomial& p, double h) {
  static const auto ratio = [] {
    std::array<std::array<double, kN>, kN> r{};
    auto binom = [](int n, int k) {
      double b = 1.0;
      for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
      return b;
    };
    for (int i = 0; i < kN; ++i) {
      for (int k = 0; k <= i; ++k) r[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = binom(i, k) / binom(kPolynomialDegree, k);
    }
    return r;
  }();
  std::array<double, kN> a{}, b{};
  double hk = 1.0;
  for (int k = 0; k < kN; ++k) {
    a[static_cast<std::size_t>(k)] = p.c[static_cast<std::size_t>(k)] * hk;
    hk *= h;
  }
  for (std::size_t i = 0; i < kN; ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k <= i; ++k) sum += ratio[i][k] * a[k];
    b[i] = sum;
  }
  return b;
}

// The certified bound of |d| (x, y, z) and |d_yaw| over [0, h] for the difference segment d,
// with a margin for the rounding of the conversion (relative to the magnitudes involved).
DeviationBound segmentBound(const Segment& fit_part, const Segment& ref) {
  Segment d;
  double magnitude = 0.0;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    for (std::size_t k = 0; k < kN; ++k) {
      d.axes[a].c[k] = fit_part.axes[a].c[k] - ref.axes[a].c[k];
    }
  }
  const double h = ref.duration_s;
  std::array<std::array<double, kN>, kAxisCount> b{};
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    b[a] = bernstein(d.axes[a], h);
    const auto bf = bernstein(fit_part.axes[a], h), br = bernstein(ref.axes[a], h);
    for (std::size_t k = 0; k < kN; ++k) magnitude = std::max({magnitude, std::abs(bf[k]), std::abs(br[k])});
  }
  // Each control point is a sum of at most 16 rounded products of that magnitude.
  const double margin = 64.0 * std::numeric_limits<double>::epsilon() * magnitude;
  DeviationBound out;
  for (std::size_t k = 0; k < kN; ++k) {
    out.position_m = std::max(out.position_m, std::sqrt(b[0][k] * b[0][k] + b[1][k] * b[1][k] + b[2][k] * b[2][k]));
    out.yaw_rad = std::max(out.yaw_rad, std::abs(b[3][k]));
  }
  out.position_m += margin;
  out.yaw_rad += margin;
  return out;
}

// Banded Cholesky of a symmetric positive definite matrix of half-bandwidth kBand, stored
// row-wise as band[i][j - i + kBand] for j in [i - kBand, i].
constexpr int kBand = 2 * kStates - 1;

class BandedSystem {
 public:
  explicit BandedSystem(int n) : n_(n), band_(static_cast<std::size_t>(n) * (kBand + 1), 0.0), rhs_(static_cast<std::size_t>(n), Vec4::Zero()) {}
  double& at(int i, int j) { return band_[static_cast<std::size_t>(i) * (kBand + 1) + static_cast<std::size_t>(j - i + kBand)]; }  // j <= i
  Vec4& rhs(int i) { return rhs_[static_cast<std::size_t>(i)]; }

  // Unknown i takes `value`: its couplings move to the right-hand side.
  void fix(int i, const Vec4& value) {
    for (int r = i + 1; r <= std::min(n_ - 1, i + kBand); ++r) {
      rhs(r) -= at(r, i) * value;
      at(r, i) = 0.0;
    }
    for (int c = std::max(0, i - kBand); c < i; ++c) {
      rhs(c) -= at(i, c) * value;
      at(i, c) = 0.0;
    }
    at(i, i) = 1.0;
    rhs(i) = value;
    fixed_.push_back(i);
  }

  // Solves with a Jacobi scaling (the unknowns mix metres and metres per second cubed) and
  // a tiny ridge so that a rounding-level rank loss cannot stop the fit.
  std::vector<Vec4> solve() {
    std::vector<double> scale(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) scale[static_cast<std::size_t>(i)] = at(i, i) > 0 ? 1.0 / std::sqrt(at(i, i)) : 1.0;
    for (int i = 0; i < n_; ++i) {
      for (int j = std::max(0, i - kBand); j <= i; ++j) at(i, j) *= scale[static_cast<std::size_t>(i)] * scale[static_cast<std::size_t>(j)];
      if (std::find(fixed_.begin(), fixed_.end(), i) == fixed_.end()) at(i, i) += 1e-13;
      rhs(i) *= scale[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < n_; ++i) {
      for (int j = std::max(0, i - kBand); j <= i; ++j) {
        double sum = at(i, j);
        for (int k = std::max(0, i - kBand); k < j; ++k) sum -= at(i, k) * at(j, k);
        if (i == j) {
          at(i, i) = std::sqrt(std::max(sum, 1e-300));
        } else {
          at(i, j) = sum / at(j, j);
        }
      }
    }
    std::vector<Vec4> x(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      Vec4 sum = rhs(i);
      for (int k = std::max(0, i - kBand); k < i; ++k) sum -= at(i, k) * x[static_cast<std::size_t>(k)];
      x[static_cast<std::size_t>(i)] = sum / at(i, i);
    }
    for (int i = n_ - 1; i >= 0; --i) {
      Vec4 sum = x[static_cast<std::size_t>(i)];
      for (int k = i + 1; k <= std::min(n_ - 1, i + kBand); ++k) sum -= at(k, i) * x[static_cast<std::size_t>(k)];
      x[static_cast<std::size_t>(i)] = sum / at(i, i);
    }
    for (int i = 0; i < n_; ++i) x[static_cast<std::size_t>(i)] *= scale[static_cast<std::size_t>(i)];
    return x;
  }

 private:
  int n_;
  std::vector<double> band_;
  std::vector<Vec4> rhs_;
  std::vector<int> fixed_;
};

using States = std::array<Vec4, kStates>;

// Derivatives 0..3 of a segment at local time t.
States statesOf(const Segment& s, double t) {
  States out;
  for (int d = 0; d < kStates; ++d) {
    for (int a = 0; a < kAxisCount; ++a) out[static_cast<std::size_t>(d)](a) = s.axes[static_cast<std::size_t>(a)].evaluate(t, d);
  }
  return out;
}

class Fitter {
 public:
  Fitter(Samples samples, const FitOptions& options) : s_(std::move(samples)), options_(options) {
    const Estimates e = estimateStates(s_);
    const auto& states = e.states;
    joins_ = e.joins;
    scatter_rms_m_ = e.scatter_rms_m;
    for (std::size_t i = 0; i + 1 < s_.t.size(); ++i) {
      reference_.push_back(hermiteSegment(states[i], states[i + 1], s_.t[i + 1] - s_.t[i]));
    }
  }

  // A curve whose states at the sample times are known (a shape): the reference is their
  // Hermite interpolant, with no joins.
  Fitter(Samples samples, const std::vector<States>& states, const FitOptions& options) : s_(std::move(samples)), options_(options) {
    if (options.keep_end_states) {
      first_state_ = states.front();
      last_state_ = states.back();
    }
    for (std::size_t i = 0; i + 1 < s_.t.size(); ++i) {
      reference_.push_back(hermiteSegment(states[i], states[i + 1], s_.t[i + 1] - s_.t[i]));
    }
  }

  const std::vector<Segment>& reference() const { return reference_; }
  const std::vector<std::size_t>& joins() const { return joins_; }
  double scatterRms_m() const { return scatter_rms_m_; }
  const Samples& samples() const { return s_; }
  const FitOptions& tolerance() const { return options_; }
  std::size_t points() const { return s_.t.size(); }

  // The least-squares C3 fit of the reference with pieces between consecutive `knots`
  // (point indices, front first, back last): the end states of every piece are the
  // unknowns, except the first and last knot's when given (a window inside a longer fit).
  std::vector<Segment> fit(const std::vector<std::size_t>& knots, std::optional<States> first = std::nullopt,
                           std::optional<States> last = std::nullopt) const {
    if (!first && knots.front() == 0) first = first_state_;
    if (!last && knots.back() + 1 == s_.t.size()) last = last_state_;
    const int pieces = static_cast<int>(knots.size()) - 1;
    BandedSystem sys(kStates * (pieces + 1));
    const auto& m = hermite();
    for (int p = 0; p < pieces; ++p) {
      const std::size_t a = knots[static_cast<std::size_t>(p)], b = knots[static_cast<std::size_t>(p) + 1];
      const double t0 = s_.t[a], h = s_.t[b] - t0;
      const std::size_t intervals = b - a;
      const std::size_t rows = std::max<std::size_t>(1, (kMinRowsPerPiece + intervals - 1) / intervals);
      auto addRow = [&](double u, const Vec4& target) {
        std::array<double, kN> w{};  // weight of each scaled end state
        std::array<double, kN> powers{};
        double pu = 1.0;
        for (int j = 0; j < kN; ++j) {
          powers[static_cast<std::size_t>(j)] = pu;
          pu *= u;
        }
        for (int col = 0; col < kN; ++col) {
          double sum = 0.0;
          for (int j = 0; j < kN; ++j) sum += m(j, col) * powers[static_cast<std::size_t>(j)];
          w[static_cast<std::size_t>(col)] = sum * std::pow(h, col % kStates);
        }
        const int base = kStates * p;  // unknowns base..base+7
        for (int r = 0; r < kN; ++r) {
          sys.rhs(base + r) += w[static_cast<std::size_t>(r)] * target;
          for (int c = 0; c <= r; ++c) sys.at(base + r, base + c) += w[static_cast<std::size_t>(r)] * w[static_cast<std::size_t>(c)];
        }
      };
      for (std::size_t i = a; i < b; ++i) {
        const Segment& ref = reference_[i];
        for (std::size_t r = 0; r < rows; ++r) {
          const double local = ref.duration_s * static_cast<double>(r) / static_cast<double>(rows);
          const double t = s_.t[i] + local;
          Vec4 target = r == 0 ? s_.value[i] : Vec4(ref.axes[0].evaluate(local), ref.axes[1].evaluate(local), ref.axes[2].evaluate(local), ref.axes[3].evaluate(local));
          addRow((t - t0) / h, target);
        }
      }
      addRow(1.0, s_.value[b]);
    }
    for (int d = 0; d < kStates; ++d) {
      if (first) sys.fix(d, (*first)[static_cast<std::size_t>(d)]);
      if (last) sys.fix(kStates * pieces + d, (*last)[static_cast<std::size_t>(d)]);
    }
    const std::vector<Vec4> x = sys.solve();
    std::vector<Segment> out;
    for (int p = 0; p < pieces; ++p) {
      std::array<Vec4, kStates> sa, sb;
      for (int d = 0; d < kStates; ++d) {
        sa[static_cast<std::size_t>(d)] = x[static_cast<std::size_t>(kStates * p + d)];
        sb[static_cast<std::size_t>(d)] = x[static_cast<std::size_t>(kStates * (p + 1) + d)];
      }
      const std::size_t a = knots[static_cast<std::size_t>(p)], b = knots[static_cast<std::size_t>(p) + 1];
      out.push_back(hermiteSegment(sa, sb, s_.t[b] - s_.t[a]));
    }
    return out;
  }

  // The certified bound of piece `piece` (over points a..b) against the reference.
  DeviationBound pieceBound(const Segment& piece, std::size_t a, std::size_t b) const {
    DeviationBound worst;
    for (std::size_t i = a; i < b; ++i) {
      const DeviationBound d = segmentBound(piece.part(s_.t[i] - s_.t[a], reference_[i].duration_s), reference_[i]);
      worst.position_m = std::max(worst.position_m, d.position_m);
      worst.yaw_rad = std::max(worst.yaw_rad, d.yaw_rad);
    }
    return worst;
  }

  bool within(const DeviationBound& d, double fraction) const {
    return d.position_m <= fraction * options_.tolerance_m && d.yaw_rad <= fraction * options_.yaw_tolerance_rad;
  }

  // Per piece: within the tolerance?
  std::vector<bool> check(const std::vector<std::size_t>& knots, const std::vector<Segment>& pieces) const {
    std::vector<bool> ok(pieces.size());
    for (std::size_t p = 0; p < pieces.size(); ++p) ok[p] = within(pieceBound(pieces[p], knots[p], knots[p + 1]), 1.0);
    return ok;
  }

  // The largest b in (a, last] such that one free piece on points a..b stays within
  // `fraction` of the tolerance (at least a + 1: a single interval is the reference itself).
  std::size_t longestSpan(std::size_t a, double fraction, std::size_t last) const {
    auto fits = [&](std::size_t b) {
      const std::vector<std::size_t> k = {a, b};
      return within(pieceBound(fit(k).front(), a, b), fraction);
    };
    std::size_t good = a + 1, step = 1;
    std::size_t bad = last + 1;
    while (good < last) {
      const std::size_t next = std::min(last, good + step);
      if (!fits(next)) {
        bad = next;
        break;
      }
      good = next;
      step *= 2;
    }
    while (bad - good > 1) {
      const std::size_t mid = good + (bad - good) / 2;
      (fits(mid) ? good : bad) = mid;
    }
    return good;
  }

 private:
  Samples s_;
  FitOptions options_;
  std::vector<Segment> reference_;
  std::vector<std::size_t> joins_;
  double scatter_rms_m_ = 0.0;
  std::optional<States> first_state_, last_state_;  // kept end states (FitOptions::keep_end_states)
};

void requireTolerances(const FitOptions& o) {
  if (!(o.tolerance_m >= kMinTolerance) || !(o.yaw_tolerance_rad >= kMinTolerance) || !std::isfinite(o.tolerance_m) || !std::isfinite(o.yaw_tolerance_rad)) {
    throw InputError("fit: the tolerances must be at least 1e-6 (m, rad): below it the rounding of the certificate and of the firmware's float32 tables dominates");
  }
}

struct KnotsAndPieces {
  std::vector<std::size_t> knots;
  std::vector<Segment> pieces;
};

// Steps 1 to 3 of the knot search (fit.hpp) with greedy spans at `fraction` of the tolerance.
KnotsAndPieces knotSearch(const Fitter& fitter, double fraction) {
  const std::size_t last = fitter.points() - 1;

  // 1. Knots at the joins the data show (where they stop being one polynomial: the samples
  //    of a trajectory), then greedy spans between them, each the longest that one piece
  //    follows within `fraction` of the tolerance.
  std::vector<std::size_t> knots = {0};
  std::vector<std::size_t> stops = fitter.joins();
  stops.push_back(last);
  for (std::size_t stop : stops) {
    while (knots.back() < stop) knots.push_back(std::min(stop, fitter.longestSpan(knots.back(), fraction, stop)));
  }
  // 2. The global C3 fit; a piece above the tolerance is split at its middle point, and a
  //    failing piece of one interval splits its neighbours (its end states are shared with
  //    them). With a knot at every point the fit is the reference itself, so this ends; a
  //    fit still above the tolerance then (rounding) takes that knot at every point.
  std::vector<Segment> pieces = fitter.fit(knots);
  for (std::vector<bool> ok = fitter.check(knots, pieces); std::find(ok.begin(), ok.end(), false) != ok.end(); ok = fitter.check(knots, pieces)) {
    std::vector<bool> split(ok.size(), false);
    for (std::size_t p = 0; p < ok.size(); ++p) {
      if (ok[p]) continue;
      if (knots[p + 1] - knots[p] > 1) {
        split[p] = true;
      } else {
        if (p > 0) split[p - 1] = true;
        if (p + 1 < ok.size()) split[p + 1] = true;
      }
    }
    std::vector<std::size_t> refined = {knots.front()};
    for (std::size_t p = 0; p + 1 < knots.size(); ++p) {
      if (split[p] && knots[p + 1] - knots[p] > 1) refined.push_back(knots[p] + (knots[p + 1] - knots[p]) / 2);
      refined.push_back(knots[p + 1]);
    }
    if (refined.size() == knots.size()) {
      knots.resize(fitter.points());
      for (std::size_t i = 0; i < knots.size(); ++i) knots[i] = i;
      pieces = fitter.reference();
      break;
    }
    knots = std::move(refined);
    pieces = fitter.fit(knots);
  }
  // 3. Fewer pieces: remove each interior knot whose removal keeps the pieces around it
  //    within the tolerance, trying the shortest pairs of pieces first. The pieces within
  //    kRefitWindow of the knot are fitted again between the fixed states of their
  //    neighbours (C3 kept), so a trial costs the same however long the flight is.
  constexpr std::size_t kRefitWindow = 3;
  for (bool removed = true; removed && knots.size() > 2;) {
    removed = false;
    std::vector<std::size_t> candidates;  // knot positions, then their point indices
    for (std::size_t k = 1; k + 1 < knots.size(); ++k) candidates.push_back(k);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&](std::size_t x, std::size_t y) { return knots[x + 1] - knots[x - 1] < knots[y + 1] - knots[y - 1]; });
    for (std::size_t& k : candidates) k = knots[k];
    for (std::size_t point : candidates) {
      const std::size_t k = static_cast<std::size_t>(std::lower_bound(knots.begin(), knots.end(), point) - knots.begin());
      const std::size_t lo = k > kRefitWindow ? k - kRefitWindow : 0;
      const std::size_t hi = std::min(knots.size() - 1, k + kRefitWindow);
      std::vector<std::size_t> window;
      for (std::size_t i = lo; i <= hi; ++i) {
        if (i != k) window.push_back(knots[i]);
      }
      const std::optional<States> first = lo > 0 ? std::optional<States>(statesOf(pieces[lo - 1], pieces[lo - 1].duration_s)) : std::nullopt;
      const std::optional<States> last = hi + 1 < knots.size() ? std::optional<States>(statesOf(pieces[hi], 0.0)) : std::nullopt;
      std::vector<Segment> trial = fitter.fit(window, first, last);
      const std::vector<bool> ok = fitter.check(window, trial);
      if (std::find(ok.begin(), ok.end(), false) == ok.end()) {
        pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(lo), pieces.begin() + static_cast<std::ptrdiff_t>(hi));
        pieces.insert(pieces.begin() + static_cast<std::ptrdiff_t>(lo), trial.begin(), trial.end());
        knots.erase(knots.begin() + static_cast<std::ptrdiff_t>(k));
        removed = true;
      }
    }
  }

  return {std::move(knots), std::move(pieces)};
}

// The knot search at each greedy fraction, the fewest pieces kept (the first on a tie), and
// the result's bounds.
void searchKnots(const Fitter& fitter, FitResult& result) {
  KnotsAndPieces best = knotSearch(fitter, kGreedyFractions.front());
  for (std::size_t f = 1; f < kGreedyFractions.size() && fitter.points() <= kAllFractionsUpTo; ++f) {
    KnotsAndPieces c = knotSearch(fitter, kGreedyFractions[f]);
    if (c.pieces.size() < best.pieces.size()) best = std::move(c);
  }
  const std::vector<std::size_t>& knots = best.knots;
  const std::vector<Segment>& pieces = best.pieces;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const DeviationBound d = fitter.pieceBound(pieces[p], knots[p], knots[p + 1]);
    result.deviation_bound_m = std::max(result.deviation_bound_m, d.position_m);
    result.yaw_deviation_bound_rad = std::max(result.yaw_deviation_bound_rad, d.yaw_rad);
  }
  if (result.deviation_bound_m > fitter.tolerance().tolerance_m || result.yaw_deviation_bound_rad > fitter.tolerance().yaw_tolerance_rad) {
    throw LogicError("fit: the knot search ended above the tolerance");
  }
  result.trajectory = Trajectory(pieces);
  result.reference = Trajectory(fitter.reference());
  result.point_scatter_rms_m = fitter.scatterRms_m();
  result.knots = knots;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    for (std::size_t i = knots[p]; i <= knots[p + 1]; ++i) {
      const Eigen::Vector3d e = pieces[p].position(result.reference.startTime(i) - result.reference.startTime(knots[p])) -
                                fitter.samples().value[i].head<3>();
      result.max_point_residual_m = std::max(result.max_point_residual_m, e.norm());
    }
  }
}

// max and rms |F(t_i) - p_i| over the points as given.
void pointResiduals(const Samples& s, FitResult& result) {
  double worst = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const double e = (result.trajectory.state(s.t[i]).position_W - s.value[i].head<3>()).norm();
    worst = std::max(worst, e);
    sum += e * e;
  }
  result.max_point_residual_m = worst;
  result.rms_point_residual_m = s.t.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(s.t.size()));
}

}  // namespace

FitResult fitTimedPoints(const std::vector<TimedPoint>& points, const FitOptions& options) {
  if (points.size() < 2) throw InputError("fit: " + std::to_string(points.size()) + " timed point(s), expected at least 2");
  requireTolerances(options);
  FitResult result;
  result.start_time_s = points.front().t_s;
  Samples s;
  double wrap = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TimedPoint& p = points[i];
    if (!std::isfinite(p.t_s) || !p.p_W.allFinite() || !std::isfinite(p.yaw_rad)) {
      throw InputError("fit: point " + std::to_string(i) + " is not finite");
    }
    if (i > 0) {
      if (!(p.t_s > points[i - 1].t_s)) throw InputError("fit: point " + std::to_string(i) + ": time does not increase");
      // Yaw from mocap wraps at +-pi: between two yaws in [-pi, pi], a jump above pi is a
      // wrap, not a turn in one sample (a yaw outside that range is taken as it is).
      const double jump = p.yaw_rad + wrap - s.value.back()(3);
      constexpr double kPi = std::numbers::pi * (1.0 + 1e-9);
      if (std::abs(jump) > std::numbers::pi && std::abs(p.yaw_rad) <= kPi && std::abs(points[i - 1].yaw_rad) <= kPi) {
        wrap -= 2 * std::numbers::pi * std::round(jump / (2 * std::numbers::pi));
        result.yaw_unwrapped = true;
      }
    }
    s.t.push_back(p.t_s - result.start_time_s);
    s.value.push_back(Vec4(p.p_W.x(), p.p_W.y(), p.p_W.z(), p.yaw_rad + wrap));
  }
  if (!(options.smooth_window_s > 0.0)) {
    searchKnots(Fitter(Samples(s), options), result);
    pointResiduals(s, result);
    return result;
  }
  if (!std::isfinite(options.smooth_window_s)) throw InputError("fit: the smoothing window must be a finite number of seconds");
  const double scatter = estimateStates(s).scatter_rms_m;
  std::vector<std::array<Vec4, kStates>> states = smoothedStates(s, options.smooth_window_s);
  Samples smooth;
  smooth.t = s.t;
  for (const auto& st : states) smooth.value.push_back(st[0]);
  searchKnots(Fitter(std::move(smooth), states, options), result);
  result.point_scatter_rms_m = scatter;  // the points', not the smoothed curve's
  result.smoothed = true;
  pointResiduals(s, result);
  return result;
}

FitResult fitCurveSamples(const std::vector<CurveSample>& samples, const FitOptions& options) {
  if (samples.size() < 2) throw InputError("fit: " + std::to_string(samples.size()) + " curve sample(s), expected at least 2");
  requireTolerances(options);
  Samples s;
  std::vector<States> states;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0 && !(samples[i].t_s > samples[i - 1].t_s)) throw InputError("fit: curve sample " + std::to_string(i) + ": time does not increase");
    s.t.push_back(samples[i].t_s);
    s.value.push_back(samples[i].derivatives[0]);
    states.push_back(samples[i].derivatives);
  }
  FitResult result;
  result.start_time_s = samples.front().t_s;
  searchKnots(Fitter(std::move(s), states, options), result);
  return result;
}

DeviationBound certifiedDeviation(const Trajectory& fit, const Trajectory& reference) {
  DeviationBound worst;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double r0 = reference.startTime(i), h = reference.segment(i).duration_s;
    const std::size_t k = fit.segmentIndexAt(r0 + 0.5 * h);
    const double from = r0 - fit.startTime(k);
    const double tol = 1e-9 * std::max(1.0, fit.duration_s());
    if (from < -tol || r0 + h > fit.startTime(k + 1) + tol) {
      throw LogicError("certifiedDeviation: reference interval " + std::to_string(i) + " crosses a join of the fit");
    }
    const DeviationBound d = segmentBound(fit.segment(k).part(std::max(0.0, from), h), reference.segment(i));
    worst.position_m = std::max(worst.position_m, d.position_m);
    worst.yaw_rad = std::max(worst.yaw_rad, d.yaw_rad);
  }
  return worst;
}

}  // namespace cfplan::planner
