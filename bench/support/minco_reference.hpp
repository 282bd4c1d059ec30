#pragma once
// The side-by-side reference of bench_minsnap (issue 27): fixed-time minimum snap as MINCO
// computes it (Wang, Zhou, Xu, Gao, "Geometrically Constrained Trajectory Optimization for
// Multicopters", T-RO 2022, s = 4), written here from the paper's construction. The 8M
// coefficients of M degree-7 pieces solve one banded system, factorised in place by LU
// without pivoting; the pieces are then built as a list of (duration, 3 x 8 coefficients).
// That is the work of GCOPTER's setConditions + setParameters + getTrajectory, rest to rest.
#include <algorithm>
#include <vector>

#include <Eigen/Core>

namespace cfplan::bench {

// A banded matrix, stored by rows: row i holds columns i - kBand .. i + kBand.
class BandedLu {
 public:
  static constexpr int kBand = 8;  // lower and upper bandwidth of the s = 4 system

  void reset(int rows) {
    rows_ = rows;
    band_.assign(static_cast<std::size_t>(rows) * kWidth, 0.0);
  }
  double& operator()(int i, int j) { return band_[static_cast<std::size_t>(i) * kWidth + static_cast<std::size_t>(j - i + kBand)]; }

  // Entries that are zero inside the band (most of them: a row couples at most 9 unknowns)
  // are skipped, as an in-place banded LU of this sparse system does.
  void factorize() {
    for (int k = 0; k < rows_; ++k) {
      const int last = std::min(k + kBand, rows_ - 1);
      const double pivot = (*this)(k, k);
      for (int i = k + 1; i <= last; ++i) {
        double& l = (*this)(i, k);
        if (l == 0.0) continue;
        l /= pivot;
        for (int j = k + 1; j <= last; ++j) {
          const double u = (*this)(k, j);
          if (u != 0.0) (*this)(i, j) -= l * u;
        }
      }
    }
  }

  // Solves in place for every column of b (one per axis).
  void solve(Eigen::Matrix<double, Eigen::Dynamic, 3>& b) {
    for (int i = 0; i < rows_; ++i) {
      for (int j = std::max(0, i - kBand); j < i; ++j) {
        const double l = (*this)(i, j);
        if (l != 0.0) b.row(i) -= l * b.row(j);
      }
    }
    for (int i = rows_ - 1; i >= 0; --i) {
      for (int j = i + 1; j <= std::min(i + kBand, rows_ - 1); ++j) {
        const double u = (*this)(i, j);
        if (u != 0.0) b.row(i) -= u * b.row(j);
      }
      b.row(i) /= (*this)(i, i);
    }
  }

 private:
  static constexpr std::size_t kWidth = 2 * kBand + 1;
  int rows_ = 0;
  std::vector<double> band_;
};

struct MincoPiece {
  double duration_s = 0.0;
  Eigen::Matrix<double, 3, 8> coefficients;  // row = axis, column = power, descending (as GCOPTER)
};

class MincoSnapReference {
 public:
  // Rest-to-rest through `points` (one column each) with these piece durations.
  void setParameters(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& durations_s) {
    const int m = static_cast<int>(durations_s.size());
    pieces_ = m;
    durations_ = durations_s;
    a_.reset(8 * m);
    b_.setZero(8 * m, 3);
    static constexpr double kFactorial[4] = {1.0, 1.0, 2.0, 6.0};
    static constexpr double kFalling[7][8] = {  // k! / (k - d)!, row d, column k
        {1, 1, 1, 1, 1, 1, 1, 1},        {0, 1, 2, 3, 4, 5, 6, 7},          {0, 0, 2, 6, 12, 20, 30, 42},
        {0, 0, 0, 6, 24, 60, 120, 210},  {0, 0, 0, 0, 24, 120, 360, 840},   {0, 0, 0, 0, 0, 120, 720, 2520},
        {0, 0, 0, 0, 0, 0, 720, 5040}};
    for (int d = 0; d < 4; ++d) a_(d, d) = kFactorial[d];  // head: p, v, a, j at t = 0
    b_.row(0) = points.front().transpose();
    for (int i = 0; i < m; ++i) {
      double powers[8];
      powers[0] = 1.0;
      for (int k = 1; k < 8; ++k) powers[k] = powers[k - 1] * durations_s[static_cast<std::size_t>(i)];
      // p^(d)(T_i) of piece i: Σ_k k!/(k-d)! c_k T^(k-d).
      auto end_row = [&](int row, int d) {
        for (int k = d; k < 8; ++k) a_(row, 8 * i + k) = kFalling[d][k] * powers[k - d];
      };
      if (i + 1 < m) {
        const int r = 8 * i + 4;
        for (int d = 4; d < 7; ++d) {  // continuity of snap, crackle, pop
          end_row(r + d - 4, d);
          a_(r + d - 4, 8 * (i + 1) + d) = -(d == 4 ? 24.0 : d == 5 ? 120.0 : 720.0);
        }
        end_row(r + 3, 0);  // the waypoint
        b_.row(r + 3) = points[static_cast<std::size_t>(i + 1)].transpose();
        for (int d = 0; d < 4; ++d) {  // continuity of position .. jerk
          end_row(r + 4 + d, d);
          a_(r + 4 + d, 8 * (i + 1) + d) = -kFactorial[d];
        }
      } else {
        for (int d = 0; d < 4; ++d) end_row(8 * i + 4 + d, d);  // tail: p, v, a, j at T
        b_.row(8 * i + 4) = points.back().transpose();
      }
    }
    a_.factorize();
    a_.solve(b_);
  }

  std::vector<MincoPiece> getTrajectory() const {
    std::vector<MincoPiece> pieces;
    pieces.reserve(static_cast<std::size_t>(pieces_));
    for (int i = 0; i < pieces_; ++i) {
      MincoPiece p;
      p.duration_s = durations_[static_cast<std::size_t>(i)];
      p.coefficients = b_.block<8, 3>(8 * i, 0).transpose().rowwise().reverse();
      pieces.push_back(p);
    }
    return pieces;
  }

 private:
  int pieces_ = 0;
  std::vector<double> durations_;
  BandedLu a_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> b_;
};

}  // namespace cfplan::bench
