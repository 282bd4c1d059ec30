#include "geometry/surface_distance.hpp"

#include "core/error.hpp"
#include "core/module.hpp"

namespace cfplan::geometry {

std::unique_ptr<const SurfaceDistance> surfaceDistance(const std::vector<Eigen::Vector3d>& vertices_W,
                                                       const std::vector<std::array<int, 3>>& triangles) {
  using Entry = SurfaceDistance* (*)(const std::vector<Eigen::Vector3d>*, const std::vector<std::array<int, 3>>*);
  static const auto entry = reinterpret_cast<Entry>(moduleSymbol("fcl", "cfplan_fcl_surface_distance"));
  SurfaceDistance* built = entry(&vertices_W, &triangles);
  if (built == nullptr) throw LogicError("FCL could not build the bounding-volume hierarchy of a mesh");
  return std::unique_ptr<const SurfaceDistance>(built);
}

}  // namespace cfplan::geometry
