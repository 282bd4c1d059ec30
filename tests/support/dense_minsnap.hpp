#pragma once
// A dense reference for fixed-time min-snap, independent of the banded solver: the tests
// compare against it, and bench/bench_minsnap reports its agreement.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace cfplan::testing {

inline double falling(int k, int d) {
  double f = 1.0;
  for (int i = 0; i < d; ++i) f *= static_cast<double>(k - i);
  return d > k ? 0.0 : f;
}

// Row of the functional "T^d times derivative d at s" on one piece's normalised
// coefficients q(s) = Σ ĉ_k s^k, s = t / T: rows stay O(1) whatever the durations.
inline Eigen::RowVectorXd derivativeRow(double s, int d) {
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(8);
  for (int k = d; k < 8; ++k) row(k) = falling(k, d) * std::pow(s, k - d);
  return row;
}

struct AxisReference {
  double cost = 0.0;
  std::vector<std::array<double, 8>> coefficients;
  bool constraints_independent = false;  ///< the constraint rows have full rank
  double constraint_residual = 0.0;      ///< |A c - b| of the solution
  double rhs_norm = 0.0;                 ///< |b|
};

// Minimises Σ ∫ (p'''')² over every piece's coefficients subject to C3 continuity and the
// values of `fixed` where `is_fixed`, densely: a particular solution and a null-space
// basis from one Householder QR of the constraint matrix, then the reduced normal
// equations. It knows nothing of the natural conditions (C6, one polynomial where yaw is
// free) nor of knot derivatives: those must come out of the optimum.
inline AxisReference denseReference(const std::vector<double>& durations, const std::vector<Eigen::Vector4d>& fixed,
                             const std::vector<Eigen::Vector4d>& is_fixed) {
  const int m = static_cast<int>(durations.size());
  const int n = 8 * m;
  auto T = [&](int i) { return durations[static_cast<std::size_t>(i)]; };
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (int k = 0; k <= m; ++k) {
    for (int d = 0; d < 4; ++d) {
      if (is_fixed[static_cast<std::size_t>(k)](d) == 0.0) continue;
      // p^(d) = T^-d q^(d): the row is q^(d) = T^d * value.
      const int piece = k < m ? k : m - 1;
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      row.segment(8 * piece, 8) = derivativeRow(k < m ? 0.0 : 1.0, d);
      rows.push_back(row);
      rhs.push_back(fixed[static_cast<std::size_t>(k)](d) * std::pow(T(piece), d));
    }
    if (k > 0 && k < m) {
      for (int d = 0; d < 4; ++d) {
        // T_L^-d q_L^(d)(1) = T_R^-d q_R^(d)(0), scaled by (T_L T_R)^(d/2).
        const double scale = std::pow(T(k - 1) * T(k), 0.5 * d);
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
        row.segment(8 * (k - 1), 8) = scale * std::pow(T(k - 1), -d) * derivativeRow(1.0, d);
        row.segment(8 * k, 8) = -scale * std::pow(T(k), -d) * derivativeRow(0.0, d);
        rows.push_back(row);
        rhs.push_back(0.0);
      }
    }
  }
  const int c = static_cast<int>(rows.size());
  Eigen::MatrixXd a(c, n);
  Eigen::VectorXd b(c);
  for (int r = 0; r < c; ++r) {
    a.row(r) = rows[static_cast<std::size_t>(r)];
    b(r) = rhs[static_cast<std::size_t>(r)];
  }
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < m; ++i) {
    for (int k = 4; k < 8; ++k) {
      for (int l = 4; l < 8; ++l) {
        g(8 * i + k, 8 * i + l) = falling(k, 4) * falling(l, 4) / (k + l - 7) * std::pow(T(i), -7);
      }
    }
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a.transpose());
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd r = qr.matrixQR().topLeftCorner(c, c).triangularView<Eigen::Upper>();
  const Eigen::VectorXd particular = q.leftCols(c) * r.transpose().triangularView<Eigen::Lower>().solve(b);
  const Eigen::MatrixXd z = q.rightCols(n - c);
  const Eigen::VectorXd y = (z.transpose() * g * z).ldlt().solve(-z.transpose() * g * particular);
  const Eigen::VectorXd coef = particular + z * y;
  AxisReference ref;
  ref.constraints_independent = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(a).rank() == c;
  ref.constraint_residual = (a * coef - b).norm();
  ref.rhs_norm = b.norm();
  ref.cost = coef.dot(g * coef);
  for (int i = 0; i < m; ++i) {
    std::array<double, 8> ci{};
    for (int k = 0; k < 8; ++k) ci[static_cast<std::size_t>(k)] = coef(8 * i + k) * std::pow(T(i), -k);
    ref.coefficients.push_back(ci);
  }
  return ref;
}

}  // namespace cfplan::testing
