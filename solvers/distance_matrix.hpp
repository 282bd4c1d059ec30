#pragma once
// Symmetric route distances between mission points, in metres. The waypoint-ordering GA only
// ever sees this type, so straight-line and obstacle-aware distances plug in the same way.
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace cfplan::solvers {

/// A dense symmetric N x N matrix of non-negative, finite distances with a zero diagonal.
class DistanceMatrix {
 public:
  DistanceMatrix() = default;
  /// N points, every distance zero.
  explicit DistanceMatrix(std::size_t n);

  /// Straight-line (Euclidean) distances between 3-D points.
  static DistanceMatrix fromPoints(std::span<const Eigen::Vector3d> points_W);
  /// d(i, j) = distance_m(i, j) for i < j; throws cfplan::InputError on a negative or
  /// non-finite value.
  static DistanceMatrix fromFunction(std::size_t n,
                                     const std::function<double(std::size_t, std::size_t)>& distance_m);

  std::size_t size() const { return n_; }
  double operator()(std::size_t i, std::size_t j) const { return d_[i * n_ + j]; }
  /// Sets d(i, j) and d(j, i); throws cfplan::InputError on a negative or non-finite value
  /// or on i == j with a non-zero value.
  void set(std::size_t i, std::size_t j, double distance_m);
  /// The largest entry (0 for an empty matrix).
  double maxEntry() const;

 private:
  std::size_t n_ = 0;
  std::vector<double> d_;
};

}  // namespace cfplan::solvers
