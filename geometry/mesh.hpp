#pragma once
// Triangle meshes read from STL (ASCII or binary), OBJ, OFF and PLY files.
// The reading is done with CGAL in mesh_io.cpp; this header shows only cfplan types.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"

namespace cfplan::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices

  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;
};

/// What the reader noticed about a mesh that may make distances wrong.
struct MeshReport {
  std::size_t polygons_read = 0;
  std::size_t degenerate_triangles_removed = 0;
  bool closed = false;             ///< every edge shared by exactly two triangles
  bool self_intersection_checked = false;  ///< only closed meshes are checked
  bool self_intersecting = false;  ///< two triangles cross (e.g. overlapping parts of a union)
  bool inverted = false;           ///< closed, with its normals pointing inwards
  std::vector<std::string> warnings;
};

/// Reads a mesh file (format from the extension: .stl .obj .off .ply); polygons with more
/// than three corners are split into triangles. Throws InputError naming the file when it
/// cannot be read or holds no triangle.
TriangleMesh readMesh(const std::string& path, MeshReport* report = nullptr);

/// The mesh of a mission obstacle, placed in the world: scale, then R = Rz Ry Rx, then translation.
TriangleMesh placeMesh(const TriangleMesh& mesh, const MeshShape& placement);

/// R = Rz(yaw) Ry(pitch) Rx(roll), the mission file's rotation convention.
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& roll_pitch_yaw);

/// Closed and consistently oriented: every directed edge a->b is matched by as many b->a.
/// (Counting undirected uses would call a union of touching closed boxes open.)
bool isClosedAndOriented(const TriangleMesh& mesh);

/// Volume enclosed by a closed mesh, negative when its normals point inwards.
double signedVolume(const TriangleMesh& mesh);

/// The same surface with every triangle's winding reversed (normals flipped).
TriangleMesh flipped(TriangleMesh mesh);

/// A closed, outward-oriented box mesh, each face split into `divisions` x `divisions` squares.
TriangleMesh boxMesh(const Eigen::Vector3d& center_W, const Eigen::Vector3d& size, int divisions = 1);

/// A closed, outward-oriented icosphere: 20 * 4^subdivisions triangles with corners on the
/// sphere (so it lies inside the sphere, touching it at its vertices).
TriangleMesh icosphere(const Eigen::Vector3d& center_W, double radius_m, int subdivisions);

}  // namespace cfplan::geometry
