#pragma once
// The distance from a point to a triangle mesh's surface. FCL's bounding-volume hierarchy
// (OBBRSS) gives it, in the module libcfplan_fcl.so (surface_distance_fcl.cpp, see
// core/module.hpp), loaded with the first mesh: FCL is never loaded by a command that
// measures no mesh.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace cfplan::geometry {

struct SurfacePoint {
  double distance_m = 0.0;
  Eigen::Vector3d nearest_W = Eigen::Vector3d::Zero();
};

class SurfaceDistance {
 public:
  virtual ~SurfaceDistance() = default;
  /// The nearest point of the surface to p_W and its distance, when nearer than cap_m
  /// (infinite: any); FCL prunes every bounding volume farther than the cap.
  virtual std::optional<SurfacePoint> nearest(const Eigen::Vector3d& p_W, double cap_m) const = 0;
};

/// The hierarchy of a mesh: its vertices and its triangles as indices into them.
std::unique_ptr<const SurfaceDistance> surfaceDistance(const std::vector<Eigen::Vector3d>& vertices_W,
                                                       const std::vector<std::array<int, 3>>& triangles);

}  // namespace cfplan::geometry
