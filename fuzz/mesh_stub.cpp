// For the fuzz build only: readMesh without CGAL (the mission reader calls it for mesh
// obstacles). It parses with the real parser and triangulates; the repair, closedness and
// self-intersection checks of geometry/mesh_io.cpp are CGAL's and are not fuzzed here.
#include "geometry/mesh.hpp"
#include "geometry/mesh_parse.hpp"

namespace cfplan::geometry {

TriangleMesh readMesh(const std::string& path, MeshReport* report) {
  PolygonSoup soup = readPolygonSoup(path);
  TriangleMesh mesh;
  mesh.vertices = std::move(soup.points);
  for (const auto& poly : soup.polygons) {
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      mesh.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
    }
  }
  if (report) *report = MeshReport{};
  return mesh;
}

}  // namespace cfplan::geometry
