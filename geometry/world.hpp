#pragma once
// The obstacles of a mission as a collision world that answers signed distance queries.
// FCL is used in world.cpp only; this header shows cfplan types.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"
#include "geometry/mesh.hpp"

namespace cfplan::geometry {

enum class ObstacleKind { kMesh, kBox, kSphere, kCylinder };

struct ObstacleDistance {
  std::size_t obstacle = 0;      ///< index in the world (the mission's obstacle order)
  /// Signed, between the query sphere's surface and the obstacle: < 0 when they overlap; when
  /// the centre is inside the obstacle it is -(depth of the centre) - radius.
  double distance_m = 0.0;
  bool center_inside = false;    ///< the query centre lies inside the obstacle's solid
  Eigen::Vector3d nearest_on_obstacle_W = Eigen::Vector3d::Zero();  ///< on its surface
  Eigen::Vector3d nearest_on_sphere_W = Eigen::Vector3d::Zero();    ///< centre - radius * gradient
  /// Unit gradient of distance_m with respect to the centre: points away from the obstacle.
  Eigen::Vector3d gradient_W = Eigen::Vector3d::UnitZ();
};

/// What the world knows about one obstacle.
struct ObstacleInfo {
  std::string id;
  ObstacleKind kind = ObstacleKind::kBox;
  Eigen::Vector3d bounds_min_W = Eigen::Vector3d::Zero();  ///< axis-aligned bounds of the solid
  Eigen::Vector3d bounds_max_W = Eigen::Vector3d::Zero();
  std::size_t triangles = 0;     ///< meshes only
  /// False for open meshes: their distance is to the surface and the inside is not detected.
  bool inside_detected = true;
};

class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Every obstacle of the mission; mesh files are read (InputError names the file). The
  /// readers' warnings (open, inverted, self-intersecting meshes) name the file and obstacle.
  static CollisionWorld fromMission(const Mission& mission, std::vector<std::string>* warnings = nullptr);

  /// A closed, consistently oriented mesh (either orientation) gets an inside test; an open
  /// one is a surface. Throws InputError naming `id` for a mesh without a usable triangle.
  std::size_t addMesh(const TriangleMesh& mesh_W, std::string id);
  std::size_t addBox(const BoxShape& box, std::string id);
  std::size_t addSphere(const SphereShape& sphere, std::string id);
  std::size_t addCylinder(const CylinderShape& cylinder, std::string id);

  std::size_t size() const;
  bool empty() const { return size() == 0; }
  const std::string& id(std::size_t obstacle) const;
  const ObstacleInfo& info(std::size_t obstacle) const;

  /// The obstacle nearest to a sphere of `radius_m` at `center_W`; nothing for an empty world.
  std::optional<ObstacleDistance> nearest(const Eigen::Vector3d& center_W, double radius_m) const;

  /// As nearest(), but obstacles whose distance is at least `cap_m` may be skipped: nothing
  /// means every obstacle is at least `cap_m` away. Much faster for "is there room" questions.
  std::optional<ObstacleDistance> nearestWithin(const Eigen::Vector3d& center_W, double radius_m, double cap_m) const;

  /// Signed distance from a sphere to one obstacle.
  ObstacleDistance distanceTo(std::size_t obstacle, const Eigen::Vector3d& center_W, double radius_m) const;

  /// Signed distance from a point to the nearest obstacle surface (negative inside), capped
  /// at `cap_m`; +cap for an empty world.
  double pointDistance(const Eigen::Vector3d& p_W, double cap_m = std::numeric_limits<double>::infinity()) const;

  /// Axis-aligned bounds of every obstacle together (empty box for an empty world).
  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfplan::geometry
