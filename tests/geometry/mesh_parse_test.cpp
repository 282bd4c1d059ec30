// Malformed mesh files: each is a clear InputError naming the file (and the line), never a
// crash, a heap corruption or a huge allocation. These crashed CGAL's readers.
#include "geometry/mesh_parse.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "geometry/mesh.hpp"

namespace cfplan::geometry {
namespace {

namespace fs = std::filesystem;

std::string writeTemp(const std::string& name, const std::string& bytes) {
  const fs::path p = fs::temp_directory_path() / ("cfplan_mesh_parse_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

/// The message of the InputError readMesh throws for `bytes` saved as `name`; "" if none.
std::string meshError(const std::string& name, const std::string& bytes) {
  const std::string path = writeTemp(name, bytes);
  std::string message;
  try {
    readMesh(path);
  } catch (const InputError& e) {
    message = e.what();
  }
  fs::remove(path);
  EXPECT_NE(message.find(path), std::string::npos) << "the message must name the file: " << message;
  return message;
}

const std::string kPlyTetraHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

TEST(MeshParse, ReadsAValidAsciiPlyTetrahedron) {
  const std::string path = writeTemp("ok.ply", kPlyTetraHeader + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  MeshReport report;
  TriangleMesh mesh = readMesh(path, &report);
  fs::remove(path);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_TRUE(report.closed);
}

TEST(MeshParse, PlyPropertyBeforeAnyElementIsAnErrorWithItsLine) {
  const std::string e = meshError("prop_first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n");
  EXPECT_NE(e.find(":3: 'property' before any 'element'"), std::string::npos) << e;
}

TEST(MeshParse, PlyMisspelledElementIsAnErrorWithItsLine) {
  const std::string e = meshError("elemnt.ply",
                                  "ply\nformat ascii 1.0\nelemnt vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_NE(e.find(":3: unknown PLY header line"), std::string::npos) << e;
}

TEST(MeshParse, PlyNegativeFaceIndexIsAnError) {
  const std::string e = meshError("neg.ply", kPlyTetraHeader + "3 0 2 -1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  EXPECT_NE(e.find("face 0: vertex index -1 is negative"), std::string::npos) << e;
}

TEST(MeshParse, PlyFaceIndexPastTheVerticesIsAnError) {
  for (const char* index : {"4", "1000000"}) {  // just past, and far past (both read freed memory before)
    const std::string e = meshError("past.ply", kPlyTetraHeader + "3 0 2 1\n3 0 1 " + index + "\n3 1 2 3\n3 0 3 2\n");
    EXPECT_NE(e.find(":15: face 1: vertex index " + std::string(index) + " is out of range (the file has 4 vertices"), std::string::npos) << e;
  }
}

TEST(MeshParse, BinaryPlyHugeListCountIsRefusedBeforeAllocating) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  ply.append(36, '\0');  // three vertices at the origin
  const std::uint32_t count = 0xFFFFFFF0u;
  char b[4];
  std::memcpy(b, &count, 4);
  ply.append(b, 4);
  ply.append(12, '\0');
  const std::string e = meshError("huge.ply", ply);
  EXPECT_NE(e.find("list count 4294967280 needs at least 4 bytes each, but only 12 bytes follow"), std::string::npos) << e;
}

TEST(MeshParse, PlyElementCountBeyondTheFileIsRefused) {
  const std::string e = meshError("count.ply",
                                  "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n");
  EXPECT_NE(e.find("element vertex: count 4000000000 needs at least 12 bytes each, but only 0 bytes follow"), std::string::npos) << e;
}

TEST(MeshParse, BinaryStlCountThatDisagreesWithTheSizeNamesBothNumbers) {
  std::string stl(80, ' ');
  const std::uint32_t count = 1000000;
  char b[4];
  std::memcpy(b, &count, 4);
  stl.append(b, 4);
  stl.append(100, '\0');  // two triangles' worth
  const std::string e = meshError("short.stl", stl);
  EXPECT_NE(e.find("header says 1000000 triangles, which take 50000084 bytes (84 + 50 per triangle), but the file has 184 bytes"),
            std::string::npos) << e;
}

TEST(MeshParse, BinaryStlWhoseHeaderSaysSolidStillGetsTheCountMessage) {
  std::string stl = "solid exported by a CAD tool";
  stl.resize(80, ' ');
  const std::uint32_t count = 7;
  char b[4];
  std::memcpy(b, &count, 4);
  stl.append(b, 4);
  stl.append(50, '\0');  // one triangle's worth
  const std::string e = meshError("solid.stl", stl);
  EXPECT_NE(e.find("header says 7 triangles, which take 434 bytes (84 + 50 per triangle), but the file has 134 bytes"), std::string::npos) << e;
}

TEST(MeshParse, ObjIndexOutOfRangeNamesTheLine) {
  const std::string e = meshError("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  EXPECT_NE(e.find(":5: f: vertex index 9 is out of range (the file has 3 vertices"), std::string::npos) << e;
  const std::string neg = meshError("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  EXPECT_NE(neg.find(":4: f: vertex index -4 is out of range"), std::string::npos) << neg;
}

TEST(MeshParse, ObjNegativeIndicesCountBackFromTheLastVertex) {
  const std::string path = writeTemp("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n");
  TriangleMesh mesh = readMesh(path);
  fs::remove(path);
  ASSERT_EQ(mesh.triangles.size(), 1u);
}

TEST(MeshParse, OffIndexAndCountErrors) {
  const std::string e = meshError("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_NE(e.find(":6: face 0: vertex index 3 is out of range (the file has 3 vertices"), std::string::npos) << e;
  const std::string c = meshError("count.off", "OFF\n2000000000 1 0\n0 0 0\n");
  EXPECT_NE(c.find("vertex count 2000000000 needs at least 6 bytes each"), std::string::npos) << c;
  const std::string k = meshError("corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n");
  EXPECT_NE(k.find("face 0: corner count 4000000000 needs at least 2 bytes each"), std::string::npos) << k;
}

TEST(MeshParse, ParsesEveryBundledMeshLikeBefore) {
  // Counts as CGAL's readers gave them (soup before repair).
  const std::string dir = std::string(CFPLAN_SOURCE_DIR) + "/missions/meshes/";
  EXPECT_EQ(readPolygonSoup(dir + "crate.stl").polygons.size(), 12u);
  EXPECT_EQ(readPolygonSoup(dir + "pillar.ply").points.size(), 8u);
  EXPECT_EQ(readPolygonSoup(dir + "shelf.off").points.size(), 56u);
  EXPECT_EQ(readPolygonSoup(dir + "shelf.off").polygons.size(), 84u);
}

}  // namespace
}  // namespace cfplan::geometry
