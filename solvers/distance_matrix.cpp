#include "solvers/distance_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace cfplan::solvers {

DistanceMatrix::DistanceMatrix(std::size_t n) : n_(n), d_(n * n, 0.0) {}

DistanceMatrix DistanceMatrix::fromPoints(std::span<const Eigen::Vector3d> points_W) {
  DistanceMatrix m(points_W.size());
  for (std::size_t i = 0; i < m.n_; ++i) {
    for (std::size_t j = i + 1; j < m.n_; ++j) m.set(i, j, (points_W[i] - points_W[j]).norm());
  }
  return m;
}

DistanceMatrix DistanceMatrix::fromFunction(
    std::size_t n, const std::function<double(std::size_t, std::size_t)>& distance_m) {
  DistanceMatrix m(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) m.set(i, j, distance_m(i, j));
  }
  return m;
}

void DistanceMatrix::set(std::size_t i, std::size_t j, double distance_m) {
  if (i >= n_ || j >= n_) {
    throw InputError("distance matrix index (" + std::to_string(i) + ", " + std::to_string(j) +
                     ") is outside a matrix of " + std::to_string(n_) + " points");
  }
  if (!std::isfinite(distance_m) || distance_m < 0.0 || (i == j && distance_m != 0.0)) {
    throw InputError("distance d(" + std::to_string(i) + ", " + std::to_string(j) + ") = " +
                     std::to_string(distance_m) +
                     " must be finite and >= 0 (and 0 on the diagonal)");
  }
  d_[i * n_ + j] = distance_m;
  d_[j * n_ + i] = distance_m;
}

double DistanceMatrix::maxEntry() const {
  return d_.empty() ? 0.0 : *std::max_element(d_.begin(), d_.end());
}

}  // namespace cfplan::solvers
