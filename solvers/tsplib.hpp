#pragma once
// A reader for the symmetric TSPLIB95 instances the benchmark and tests use (NODE_COORD_SECTION
// with EUC_2D or EUC_3D, or CEIL_2D / ATT are refused).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "solvers/distance_matrix.hpp"

namespace cfplan::solvers {

struct TsplibInstance {
  std::string name;
  std::string edge_weight_type;               ///< "EUC_2D" or "EUC_3D"
  std::vector<Eigen::Vector3d> points;        ///< z = 0 for EUC_2D
  /// TSPLIB's rounding: nint of the Euclidean distance (round half up).
  DistanceMatrix roundedDistances() const;
};

/// Reads a .tsp file; throws cfplan::InputError with the file and line on anything it cannot use.
TsplibInstance readTsplib(const std::string& path);

/// Reads a .opt.tour file: 0-based node indices in tour order.
std::vector<std::size_t> readTsplibTour(const std::string& path);

}  // namespace cfplan::solvers
