// Meshes are FCL bounding-volume hierarchies (OBBRSS, surface_distance.hpp) that give the
// distance to the surface, plus a winding-number test for the inside of closed meshes (FCL
// reports no inside for a mesh). Boxes, spheres and vertical cylinders use
// their exact closed-form signed distances: FCL's GJK/EPA gives them only approximate
// penetration depths, which would make the sign and the gradient inside unreliable.
#include "geometry/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "geometry/inside_test.hpp"
#include "geometry/surface_distance.hpp"

namespace cfplan::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct PointHit {
  double signed_distance_m = 0.0;
  bool inside = false;
  Eigen::Vector3d nearest_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d gradient_W = Eigen::Vector3d::UnitZ();
};

/// Unit vector from `from` to `to`, or `fallback` when they coincide.
Eigen::Vector3d direction(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d d = to - from;
  const double n = d.norm();
  return n > 1e-12 ? Eigen::Vector3d(d / n) : fallback;
}

double aabbDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

}  // namespace

struct WorldObstacle {
  ObstacleInfo info;
  // mesh
  std::shared_ptr<const SurfaceDistance> model;
  std::unique_ptr<WindingNumberTest> inside_test;
  // primitives
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WL = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  ///< box half edges; cylinder (r, r, h/2); sphere (r, r, r)

  /// Signed distance from p to the surface; false (and nothing computed) when it is known to
  /// be at least `cap_m`.
  bool query(const Eigen::Vector3d& p, double cap_m, PointHit* hit) const;

 private:
  bool queryMesh(const Eigen::Vector3d& p, double cap_m, PointHit* hit) const;
  void queryBox(const Eigen::Vector3d& p, PointHit* hit) const;
  void querySphere(const Eigen::Vector3d& p, PointHit* hit) const;
  void queryCylinder(const Eigen::Vector3d& p, PointHit* hit) const;
};

bool WorldObstacle::query(const Eigen::Vector3d& p, double cap_m, PointHit* hit) const {
  switch (info.kind) {
    case ObstacleKind::kMesh: return queryMesh(p, cap_m, hit);
    case ObstacleKind::kBox: queryBox(p, hit); break;
    case ObstacleKind::kSphere: querySphere(p, hit); break;
    case ObstacleKind::kCylinder: queryCylinder(p, hit); break;
  }
  return hit->signed_distance_m < cap_m;
}

bool WorldObstacle::queryMesh(const Eigen::Vector3d& p, double cap_m, PointHit* hit) const {
  const bool in_bounds = (p.array() >= info.bounds_min_W.array()).all() && (p.array() <= info.bounds_max_W.array()).all();
  const bool inside = inside_test && in_bounds && inside_test->inside(p);
  // Inside, the depth is wanted whatever the cap (it is negative, below any useful cap).
  const double surface_cap = inside ? kInf : cap_m;
  if (!(surface_cap > 0)) return false;
  const std::optional<SurfacePoint> surface = model->nearest(p, surface_cap);
  if (!surface) return false;
  const double d = std::max(0.0, surface->distance_m);
  hit->nearest_W = d > 0 ? surface->nearest_W : p;
  hit->inside = inside;
  const Eigen::Vector3d fallback = direction(0.5 * (info.bounds_min_W + info.bounds_max_W), p, Eigen::Vector3d::UnitZ());
  if (inside) {
    hit->signed_distance_m = -d;
    hit->gradient_W = direction(p, hit->nearest_W, -fallback);
  } else {
    hit->signed_distance_m = d;
    hit->gradient_W = direction(hit->nearest_W, p, fallback);
  }
  return true;
}

void WorldObstacle::queryBox(const Eigen::Vector3d& p, PointHit* hit) const {
  const Eigen::Vector3d p_L = R_WL.transpose() * (p - center_W);
  const Eigen::Vector3d q = p_L.cwiseAbs() - half_size;
  if ((q.array() > 0).any()) {
    const Eigen::Vector3d nearest_L = p_L.cwiseMax(-half_size).cwiseMin(half_size);
    hit->nearest_W = center_W + R_WL * nearest_L;
    hit->signed_distance_m = (p_L - nearest_L).norm();
    hit->gradient_W = R_WL * direction(nearest_L, p_L, Eigen::Vector3d::UnitZ());
    hit->inside = false;
    return;
  }
  int k = 0;
  q.maxCoeff(&k);  // the face nearest to the inside point
  const double side = p_L[k] >= 0 ? 1.0 : -1.0;
  Eigen::Vector3d nearest_L = p_L;
  nearest_L[k] = side * half_size[k];
  hit->nearest_W = center_W + R_WL * nearest_L;
  hit->signed_distance_m = q[k];
  hit->gradient_W = R_WL.col(k) * side;
  hit->inside = true;
}

void WorldObstacle::querySphere(const Eigen::Vector3d& p, PointHit* hit) const {
  const double r = half_size.x();
  hit->gradient_W = direction(center_W, p, Eigen::Vector3d::UnitZ());
  hit->signed_distance_m = (p - center_W).norm() - r;
  hit->nearest_W = center_W + r * hit->gradient_W;
  hit->inside = hit->signed_distance_m < 0;
}

void WorldObstacle::queryCylinder(const Eigen::Vector3d& p, PointHit* hit) const {
  const double r = half_size.x(), h = half_size.z();
  const Eigen::Vector3d v = p - center_W;
  const double rho = v.head<2>().norm();
  const Eigen::Vector3d radial = rho > 1e-12 ? Eigen::Vector3d(v.x() / rho, v.y() / rho, 0.0) : Eigen::Vector3d::UnitX();
  const double q_r = rho - r, q_z = std::abs(v.z()) - h;
  const double up = v.z() >= 0 ? 1.0 : -1.0;
  if (q_r > 0 || q_z > 0) {
    hit->nearest_W = center_W + std::min(rho, r) * radial + Eigen::Vector3d(0, 0, std::clamp(v.z(), -h, h));
    hit->signed_distance_m = (p - hit->nearest_W).norm();
    hit->gradient_W = direction(hit->nearest_W, p, Eigen::Vector3d::UnitZ());
    hit->inside = false;
    return;
  }
  hit->inside = true;
  if (q_r > q_z) {  // nearer to the mantle than to a cap
    hit->nearest_W = center_W + r * radial + Eigen::Vector3d(0, 0, v.z());
    hit->signed_distance_m = q_r;
    hit->gradient_W = radial;
  } else {
    hit->nearest_W = Eigen::Vector3d(p.x(), p.y(), center_W.z() + up * h);
    hit->signed_distance_m = q_z;
    hit->gradient_W = Eigen::Vector3d(0, 0, up);
  }
}

struct CollisionWorld::Impl {
  std::vector<WorldObstacle> obstacles;

  std::size_t add(WorldObstacle o) {
    obstacles.push_back(std::move(o));
    return obstacles.size() - 1;
  }

  /// The nearest obstacle's signed point distance if below cap_m. Obstacles are visited by
  /// their bounding-box distance, which bounds theirs from below, so most are never queried.
  std::optional<std::pair<std::size_t, PointHit>> nearest(const Eigen::Vector3d& p, double cap_m) const {
    thread_local std::vector<std::pair<double, std::size_t>> order;
    order.clear();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double lb = aabbDistance(p, obstacles[i].info.bounds_min_W, obstacles[i].info.bounds_max_W);
      if (lb < cap_m) order.emplace_back(lb, i);
    }
    std::sort(order.begin(), order.end());
    std::optional<std::pair<std::size_t, PointHit>> best;
    double bound = cap_m;
    for (const auto& [lb, i] : order) {
      if (lb >= bound) break;  // an inside point has lb = 0 and is never skipped
      PointHit hit;
      if (obstacles[i].query(p, bound, &hit) && hit.signed_distance_m < bound) {
        bound = hit.signed_distance_m;
        best.emplace(i, hit);
      }
    }
    return best;
  }
};

namespace {

ObstacleDistance toSphereDistance(std::size_t obstacle, const PointHit& hit, const Eigen::Vector3d& center, double radius) {
  ObstacleDistance d;
  d.obstacle = obstacle;
  d.distance_m = hit.signed_distance_m - radius;
  d.center_inside = hit.inside;
  d.nearest_on_obstacle_W = hit.nearest_W;
  d.gradient_W = hit.gradient_W;
  d.nearest_on_sphere_W = center - radius * hit.gradient_W;
  return d;
}

}  // namespace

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
            if (warnings) {
              for (const auto& w : report.warnings) warnings->push_back("obstacle '" + o.id + "': " + w);
            }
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
  WorldObstacle o;
  o.info.id = std::move(id);
  o.info.kind = ObstacleKind::kMesh;
  o.info.triangles = mesh_W.triangles.size();
  o.info.bounds_min_W = mesh_W.boundsMin();
  o.info.bounds_max_W = mesh_W.boundsMax();
  if (mesh_W.triangles.empty() || !o.info.bounds_min_W.allFinite() || !o.info.bounds_max_W.allFinite()) {
    throw InputError("obstacle '" + o.info.id + "': mesh has no triangle with finite corners");
  }
  o.model = surfaceDistance(mesh_W.vertices, mesh_W.triangles);
  o.info.inside_detected = isClosedAndOriented(mesh_W);
  if (o.info.inside_detected) o.inside_test = std::make_unique<WindingNumberTest>(mesh_W);
  return impl_->add(std::move(o));
}

std::size_t CollisionWorld::addBox(const BoxShape& box, std::string id) {
  WorldObstacle o;
  o.info.id = std::move(id);
  o.info.kind = ObstacleKind::kBox;
  o.center_W = box.center_W;
  o.R_WL = rotationFromRpy(box.rotation_rpy);
  o.half_size = 0.5 * box.size.cwiseAbs();
  const Eigen::Vector3d reach = o.R_WL.cwiseAbs() * o.half_size;
  o.info.bounds_min_W = box.center_W - reach;
  o.info.bounds_max_W = box.center_W + reach;
  return impl_->add(std::move(o));
}

std::size_t CollisionWorld::addSphere(const SphereShape& sphere, std::string id) {
  WorldObstacle o;
  o.info.id = std::move(id);
  o.info.kind = ObstacleKind::kSphere;
  o.center_W = sphere.center_W;
  o.half_size = Eigen::Vector3d::Constant(sphere.radius_m);
  o.info.bounds_min_W = sphere.center_W - o.half_size;
  o.info.bounds_max_W = sphere.center_W + o.half_size;
  return impl_->add(std::move(o));
}

std::size_t CollisionWorld::addCylinder(const CylinderShape& cylinder, std::string id) {
  WorldObstacle o;
  o.info.id = std::move(id);
  o.info.kind = ObstacleKind::kCylinder;
  o.center_W = cylinder.center_W;
  o.half_size = Eigen::Vector3d(cylinder.radius_m, cylinder.radius_m, 0.5 * cylinder.height_m);
  o.info.bounds_min_W = cylinder.center_W - o.half_size;
  o.info.bounds_max_W = cylinder.center_W + o.half_size;
  return impl_->add(std::move(o));
}

std::size_t CollisionWorld::size() const { return impl_->obstacles.size(); }

const std::string& CollisionWorld::id(std::size_t obstacle) const { return impl_->obstacles.at(obstacle).info.id; }

const ObstacleInfo& CollisionWorld::info(std::size_t obstacle) const { return impl_->obstacles.at(obstacle).info; }

std::optional<ObstacleDistance> CollisionWorld::nearest(const Eigen::Vector3d& center_W, double radius_m) const {
  return nearestWithin(center_W, radius_m, kInf);
}

std::optional<ObstacleDistance> CollisionWorld::nearestWithin(const Eigen::Vector3d& center_W, double radius_m,
                                                              double cap_m) const {
  auto best = impl_->nearest(center_W, cap_m + radius_m);
  if (!best) return std::nullopt;
  return toSphereDistance(best->first, best->second, center_W, radius_m);
}

ObstacleDistance CollisionWorld::distanceTo(std::size_t obstacle, const Eigen::Vector3d& center_W, double radius_m) const {
  PointHit hit;
  impl_->obstacles.at(obstacle).query(center_W, kInf, &hit);
  return toSphereDistance(obstacle, hit, center_W, radius_m);
}

double CollisionWorld::pointDistance(const Eigen::Vector3d& p_W, double cap_m) const {
  auto best = impl_->nearest(p_W, cap_m);
  return best ? best->second.signed_distance_m : cap_m;
}

Eigen::Vector3d CollisionWorld::boundsMin() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf);
  for (const auto& o : impl_->obstacles) lo = lo.cwiseMin(o.info.bounds_min_W);
  return lo;
}

Eigen::Vector3d CollisionWorld::boundsMax() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-kInf);
  for (const auto& o : impl_->obstacles) hi = hi.cwiseMax(o.info.bounds_max_W);
  return hi;
}

}  // namespace cfplan::geometry
