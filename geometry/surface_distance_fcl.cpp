// The one file that includes FCL: built alone as the module libcfplan_fcl.so, whose entry
// point surfaceDistance() (surface_distance.cpp) calls. It uses nothing of cfplan but the
// interface in surface_distance.hpp.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>

#include "geometry/surface_distance.hpp"

namespace {

using cfplan::geometry::SurfaceDistance;
using cfplan::geometry::SurfacePoint;

class FclSurface final : public SurfaceDistance {
 public:
  FclSurface(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles) {
    std::vector<fcl::Triangle> t;
    t.reserve(triangles.size());
    for (const auto& f : triangles) t.emplace_back(static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2]));
    model_.beginModel(static_cast<int>(t.size()), static_cast<int>(vertices.size()));
    model_.addSubModel(vertices, t);
    model_.endModel();
  }

  std::optional<SurfacePoint> nearest(const Eigen::Vector3d& p_W, double cap_m) const override {
    static const fcl::Sphered probe(0.0);
    fcl::Transform3d at = fcl::Transform3d::Identity();
    at.translation() = p_W;
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    // Starting from the cap lets FCL prune every bounding volume farther than it.
    fcl::DistanceResultd result(std::isfinite(cap_m) ? cap_m : std::numeric_limits<double>::max());
    fcl::distance(&model_, fcl::Transform3d::Identity(), &probe, at, request, result);
    if (!(result.min_distance < cap_m)) return std::nullopt;
    return SurfacePoint{result.min_distance, result.nearest_points[0]};
  }

 private:
  fcl::BVHModel<fcl::OBBRSSd> model_;
};

}  // namespace

// The module's entry point (C linkage: found by name); nullptr when the build fails.
extern "C" SurfaceDistance* cfplan_fcl_surface_distance(const std::vector<Eigen::Vector3d>* vertices,
                                                        const std::vector<std::array<int, 3>>* triangles) {
  try {
    return new FclSurface(*vertices, *triangles);
  } catch (...) {
    return nullptr;
  }
}
