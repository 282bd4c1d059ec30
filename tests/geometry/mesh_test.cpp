#include "geometry/mesh.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "geometry/world.hpp"

namespace cfplan::geometry {
namespace {

const std::string kMeshes = std::string(CFPLAN_SOURCE_DIR) + "/missions/meshes/";

TEST(MeshReader, ReadsEveryBundledFormat) {
  // table.stl: ASCII STL, table.obj: OBJ, shelf.off: OFF, crate.stl: binary STL, pillar.ply: PLY.
  for (const char* name : {"table.stl", "table.obj", "shelf.off", "crate.stl", "pillar.ply"}) {
    MeshReport report;
    TriangleMesh mesh = readMesh(kMeshes + name, &report);
    EXPECT_FALSE(mesh.triangles.empty()) << name;
    EXPECT_TRUE(report.closed) << name;
  }
}

TEST(MeshReader, ReadsABinaryStlBoxWithItsExactBounds) {
  TriangleMesh crate = readMesh(kMeshes + "crate.stl");
  EXPECT_EQ(crate.triangles.size(), 12u);
  EXPECT_EQ(crate.vertices.size(), 8u);  // STL corners merged
  EXPECT_NEAR((crate.boundsMax() - crate.boundsMin()).x(), 0.5, 1e-6);
  EXPECT_NEAR(crate.boundsMin().z(), 0.0, 1e-6);
}

TEST(MeshReader, RejectsMissingGarbageAndUnknownFiles) {
  EXPECT_THROW(readMesh(kMeshes + "does_not_exist.stl"), InputError);
  EXPECT_THROW(readMesh(std::string(CFPLAN_TESTS_DIR) + "/missions/garbage.stl"), InputError);
  EXPECT_THROW(readMesh(std::string(CFPLAN_TESTS_DIR) + "/missions/garbage.txt"), InputError);
}

TEST(MeshReader, WarnsAboutAnOpenMesh) {
  const auto path = std::filesystem::temp_directory_path() / "cfplan_open_mesh.obj";
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\n";  // a tetrahedron missing a face
  }
  MeshReport report;
  TriangleMesh mesh = readMesh(path.string(), &report);
  EXPECT_EQ(mesh.triangles.size(), 3u);
  EXPECT_FALSE(report.closed);
  EXPECT_FALSE(report.warnings.empty());
  std::filesystem::remove(path);
}

TEST(MeshPlacement, AppliesScaleThenRotationThenTranslation) {
  TriangleMesh crate = readMesh(kMeshes + "crate.stl");  // 0.5 m cube on the floor
  MeshShape placement;
  placement.scale = {2.0, 1.0, 1.0};
  placement.rotation_rpy = {0, 0, std::numbers::pi / 2};
  placement.position_W = {1, 2, 3};
  TriangleMesh placed = placeMesh(crate, placement);
  // After scaling x by 2 and turning 90 degrees about z, the long side lies along y.
  EXPECT_NEAR((placed.boundsMax() - placed.boundsMin()).y(), 1.0, 1e-9);
  EXPECT_NEAR((placed.boundsMax() - placed.boundsMin()).x(), 0.5, 1e-9);
  EXPECT_NEAR(placed.boundsMin().z(), 3.0, 1e-9);
}

TEST(CollisionWorld, MeshDistanceFromFclMatchesTheAnalyticBoxDistance) {
  CollisionWorld world;
  MeshShape placement;
  placement.position_W = {0, 0, 0};
  world.addMesh(placeMesh(readMesh(kMeshes + "crate.stl"), placement), "crate");  // [-0.25,0.25]^2 x [0,0.5]
  const double radius = 0.1;
  auto d = world.nearest({1.0, 0.0, 0.25}, radius);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->distance_m, 1.0 - 0.25 - radius, 1e-6);
  EXPECT_NEAR(d->nearest_on_obstacle_W.x(), 0.25, 1e-6);
  auto corner = world.nearest({1.25, 1.25, 1.5}, radius);
  ASSERT_TRUE(corner);
  EXPECT_NEAR(corner->distance_m, std::sqrt(1.0 + 1.0 + 1.0) - radius, 1e-6);
}

TEST(CollisionWorld, PrimitiveDistancesMatchGeometry) {
  CollisionWorld world;
  world.addSphere({{0, 0, 1}, 0.5}, "ball");
  world.addCylinder({{3, 0, 1}, 0.2, 2.0}, "post");
  BoxShape box;
  box.center_W = {0, 3, 1};
  box.size = {1, 1, 1};
  box.rotation_rpy = {0, 0, std::numbers::pi / 4};
  world.addBox(box, "turned");
  EXPECT_EQ(world.size(), 3u);
  auto s = world.nearest({0, 0, 3}, 0.1);
  ASSERT_TRUE(s);
  EXPECT_EQ(world.id(s->obstacle), "ball");
  EXPECT_NEAR(s->distance_m, 2.0 - 0.5 - 0.1, 1e-6);
  auto c = world.nearest({3, 1, 1.5}, 0.0);
  ASSERT_TRUE(c);
  EXPECT_EQ(world.id(c->obstacle), "post");
  EXPECT_NEAR(c->distance_m, 0.8, 1e-6);
  auto b = world.nearest({1, 3, 1}, 0.0);  // the turned box's corner points at +x: half diagonal sqrt(0.5)
  ASSERT_TRUE(b);
  EXPECT_EQ(world.id(b->obstacle), "turned");
  EXPECT_NEAR(b->distance_m, 1.0 - std::sqrt(0.5), 1e-6);
}

TEST(CollisionWorld, EmptyWorldHasNoNearestObstacle) {
  CollisionWorld world;
  EXPECT_FALSE(world.nearest({0, 0, 0}, 0.1));
}

}  // namespace
}  // namespace cfplan::geometry
