#pragma once
// Point-in-solid for closed triangle meshes, which FCL's distance queries cannot answer
// (they measure the distance to the surface only).
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.hpp"

namespace cfplan::geometry {

/// Winding number of a closed, consistently oriented mesh around a point, counted along the
/// vertical ray from the point upwards: each crossed triangle adds the sign of its normal's
/// z component. Outward normals give +1 inside, inward (inverted) normals -1, overlapping
/// closed parts (a table top with its legs) 2 where they overlap; 0 is outside. Triangles
/// are found through a grid over their xy projections, so a query touches a few of them.
class WindingNumberTest {
 public:
  explicit WindingNumberTest(const TriangleMesh& mesh);

  int winding(const Eigen::Vector3d& p_W) const;
  /// Inside whatever the orientation: a nonzero winding number.
  bool inside(const Eigen::Vector3d& p_W) const { return winding(p_W) != 0; }

 private:
  struct Projected {
    std::array<Eigen::Vector3d, 3> corner;
    double area2 = 0.0;  ///< twice the signed xy area: its sign is that of the normal's z
  };
  enum class Hit { kMiss, kAbove, kAmbiguous };
  Hit crossing(const Projected& t, double x, double y, double z) const;
  int windingAt(double x, double y, double z, bool* ambiguous) const;

  std::vector<Projected> triangles_;
  std::vector<std::vector<int>> cells_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d cell_size_ = Eigen::Vector2d::Ones();
  int nx_ = 1;
  int ny_ = 1;
  double z_max_ = 0.0;
  double edge_tolerance_m_ = 1e-9;
};

}  // namespace cfplan::geometry
