// The one file that includes CGAL: mesh reading, repair and the self-intersection check.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "geometry/mesh.hpp"
#include "geometry/mesh_parse.hpp"

namespace cfplan::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

// Only closed meshes: for them the inside test depends on it. Overlapping closed parts are
// still a valid solid for the winding-number test (inside where any part is), so this is
// a warning, not a refusal.
void checkSelfIntersection(const TriangleMesh& mesh, MeshReport& report) {
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  }
  // A closed mesh with a non-manifold vertex is no Surface_mesh: left unchecked.
  if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(triangles)) return;
  CGAL::Surface_mesh<Point> surface;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, surface);
  report.self_intersection_checked = true;
  report.self_intersecting = CGAL::Polygon_mesh_processing::does_self_intersect(surface);
}

}  // namespace

TriangleMesh readMesh(const std::string& path, MeshReport* report) {
  // Our own parser, not CGAL::IO::read_polygon_soup: see mesh_parse.hpp.
  PolygonSoup soup = readPolygonSoup(path);
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons = std::move(soup.polygons);
  MeshReport local;
  local.polygons_read = polygons.size();
  // Merges duplicate points (STL stores each triangle's corners apart) and drops
  // degenerate polygons, so that edges can be matched for the closedness test.
  const std::size_t before = polygons.size();
  CGAL::Polygon_mesh_processing::repair_polygon_soup(points, polygons);
  local.degenerate_triangles_removed = before > polygons.size() ? before - polygons.size() : 0;

  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (const Point& p : points) {
    Eigen::Vector3d v(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    if (!v.allFinite()) throw InputError(path + ": mesh has a vertex that is not a finite number");
    mesh.vertices.push_back(v);
  }
  for (const auto& poly : polygons) {
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {  // fan triangulation
      mesh.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
    }
  }
  if (mesh.triangles.empty()) throw InputError(path + ": mesh holds no triangle");

  local.closed = isClosedAndOriented(mesh);
  if (!local.closed) {
    local.warnings.push_back(path + ": mesh is not closed (or its triangles are not consistently oriented); distances are to its surface only, its inside is not detected");
  } else {
    local.inverted = signedVolume(mesh) < 0;
    if (local.inverted) {
      local.warnings.push_back(path + ": mesh normals point inwards; it is used as the solid it encloses");
    }
    checkSelfIntersection(mesh, local);
    if (local.self_intersecting) {
      local.warnings.push_back(path + ": mesh intersects itself; it is used as the union of the parts it encloses");
    }
  }
  if (local.degenerate_triangles_removed > 0) {
    local.warnings.push_back(path + ": removed " + std::to_string(local.degenerate_triangles_removed) +
                             " degenerate or duplicate polygons");
  }
  if (report) *report = std::move(local);
  return mesh;
}

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TriangleMesh placeMesh(const TriangleMesh& mesh, const MeshShape& placement) {
  TriangleMesh out = mesh;
  const Eigen::Matrix3d R = rotationFromRpy(placement.rotation_rpy);
  for (auto& v : out.vertices) v = R * v.cwiseProduct(placement.scale) + placement.position_W;
  // A mirroring scale flips the winding; keep outward normals outward.
  if (placement.scale.prod() < 0) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  }
  return out;
}

}  // namespace cfplan::geometry
