// The one file that includes FCL.
#include "geometry/world.hpp"

#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <filesystem>
#include <limits>

#include "core/error.hpp"

namespace cfplan::geometry {

struct CollisionWorld::Impl {
  std::vector<std::shared_ptr<fcl::CollisionObjectd>> objects;
  std::vector<std::string> ids;

  std::size_t add(std::shared_ptr<fcl::CollisionGeometryd> geometry, const fcl::Transform3d& pose, std::string id) {
    auto object = std::make_shared<fcl::CollisionObjectd>(std::move(geometry), pose);
    object->computeAABB();
    objects.push_back(std::move(object));
    ids.push_back(std::move(id));
    return objects.size() - 1;
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

CollisionWorld CollisionWorld::fromMission(const Mission& mission, std::vector<std::string>* warnings) {
  CollisionWorld world;
  for (const Obstacle& o : mission.obstacles) {
    std::visit(
        [&](const auto& shape) {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, MeshShape>) {
            MeshReport report;
            TriangleMesh mesh = readMesh(shape.path, &report);
            if (warnings) warnings->insert(warnings->end(), report.warnings.begin(), report.warnings.end());
            world.addMesh(placeMesh(mesh, shape), o.id);
          } else if constexpr (std::is_same_v<T, BoxShape>) {
            world.addBox(shape, o.id);
          } else if constexpr (std::is_same_v<T, SphereShape>) {
            world.addSphere(shape, o.id);
          } else {
            world.addCylinder(shape, o.id);
          }
        },
        o.shape);
  }
  return world;
}

std::size_t CollisionWorld::addMesh(const TriangleMesh& mesh_W, std::string id) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh_W.triangles.size());
  for (const auto& t : mesh_W.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  }
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh_W.vertices.size()));
  model->addSubModel(mesh_W.vertices, triangles);
  model->endModel();
  return impl_->add(model, fcl::Transform3d::Identity(), std::move(id));
}

std::size_t CollisionWorld::addBox(const BoxShape& box, std::string id) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = rotationFromRpy(box.rotation_rpy);
  pose.translation() = box.center_W;
  return impl_->add(std::make_shared<fcl::Boxd>(box.size), pose, std::move(id));
}

std::size_t CollisionWorld::addSphere(const SphereShape& sphere, std::string id) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = sphere.center_W;
  return impl_->add(std::make_shared<fcl::Sphered>(sphere.radius_m), pose, std::move(id));
}

std::size_t CollisionWorld::addCylinder(const CylinderShape& cylinder, std::string id) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = cylinder.center_W;  // FCL's cylinder axis is its local z: world z here
  return impl_->add(std::make_shared<fcl::Cylinderd>(cylinder.radius_m, cylinder.height_m), pose, std::move(id));
}

std::size_t CollisionWorld::size() const { return impl_->objects.size(); }

const std::string& CollisionWorld::id(std::size_t obstacle) const { return impl_->ids.at(obstacle); }

std::optional<ObstacleDistance> CollisionWorld::nearest(const Eigen::Vector3d& center_W, double radius_m) const {
  if (impl_->objects.empty()) return std::nullopt;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = center_W;
  fcl::CollisionObjectd probe(std::make_shared<fcl::Sphered>(std::max(radius_m, 1e-9)), pose);
  probe.computeAABB();
  std::optional<ObstacleDistance> best;
  for (std::size_t i = 0; i < impl_->objects.size(); ++i) {
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.enable_signed_distance = true;
    fcl::DistanceResultd result;
    // Obstacle first: FCL's mesh-shape distance is registered in that order, and its nearest
    // points come back in that order too.
    fcl::distance(impl_->objects[i].get(), &probe, request, result);
    if (!best || result.min_distance < best->distance_m) {
      ObstacleDistance d;
      d.obstacle = i;
      d.distance_m = result.min_distance;
      d.nearest_on_obstacle_W = result.nearest_points[0];
      d.nearest_on_sphere_W = result.nearest_points[1];
      best = d;
    }
  }
  return best;
}

}  // namespace cfplan::geometry
