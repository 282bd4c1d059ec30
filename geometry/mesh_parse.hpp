#pragma once
// cfplan's own parsers for STL (ASCII and binary), OBJ, OFF and PLY (ASCII and binary).
//
// Why not CGAL's readers: they trust the file. A PLY `property` before any `element`, a
// negative or too large face index, or a binary list count of 0xFFFFFFF0 crashed them,
// corrupted the heap or allocated 16.8 GB for a 160-byte file. These parsers never
// allocate from a count in the file before checking it against the bytes that are left,
// check every index against the vertex count, and throw InputError naming the file (and the
// line, or the byte offset of binary data). CGAL still repairs the soup in mesh_io.cpp.
// No CGAL here, so the fuzz targets link only this file and core.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace cfplan::geometry {

struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;  ///< every index < points.size(), >= 3 corners
};

/// Mesh files above this size are refused before they are read.
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{256} << 20;

/// Parses `bytes` as the format named by `extension` (".stl", ".obj", ".off", ".ply",
/// lower case); `name` is the file named in errors. Throws InputError.
PolygonSoup parsePolygonSoup(std::string_view bytes, std::string_view extension, const std::string& name);

/// Reads and parses a mesh file (format from its extension, any case). Throws InputError.
PolygonSoup readPolygonSoup(const std::string& path);

}  // namespace cfplan::geometry
