#pragma once
// The obstacles of a mission as a collision world that answers distance queries.
// FCL is used in world.cpp only; this header shows cfplan types.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"
#include "geometry/mesh.hpp"

namespace cfplan::geometry {

struct ObstacleDistance {
  std::size_t obstacle = 0;      ///< index in the world (the mission's obstacle order)
  double distance_m = 0.0;       ///< between the query sphere's surface and the obstacle; <= 0 when touching
  Eigen::Vector3d nearest_on_obstacle_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d nearest_on_sphere_W = Eigen::Vector3d::Zero();
};

class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Every obstacle of the mission; mesh files are read (InputError names the file).
  static CollisionWorld fromMission(const Mission& mission, std::vector<std::string>* warnings = nullptr);

  std::size_t addMesh(const TriangleMesh& mesh_W, std::string id);
  std::size_t addBox(const BoxShape& box, std::string id);
  std::size_t addSphere(const SphereShape& sphere, std::string id);
  std::size_t addCylinder(const CylinderShape& cylinder, std::string id);

  std::size_t size() const;
  const std::string& id(std::size_t obstacle) const;

  /// The obstacle nearest to a sphere of `radius_m` at `center_W`; nothing for an empty world.
  std::optional<ObstacleDistance> nearest(const Eigen::Vector3d& center_W, double radius_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfplan::geometry
