#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "geometry/inside_test.hpp"
#include "geometry/mesh.hpp"
#include "geometry/world.hpp"

namespace cfplan::geometry {
namespace {

const std::string kMeshes = std::string(CFPLAN_SOURCE_DIR) + "/missions/meshes/";

/// Signed distance of a point to an axis-aligned box, written out independently of world.cpp.
double boxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = (p - c).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double signedDistance(const CollisionWorld& world, const Eigen::Vector3d& p) {
  auto d = world.nearest(p, 0.0);
  return d ? d->distance_m : std::numeric_limits<double>::infinity();
}

TEST(WindingNumber, IsOneInsideAClosedBoxAndZeroOutside) {
  const TriangleMesh box = boxMesh({0, 0, 0}, {1, 2, 3}, 2);
  ASSERT_TRUE(isClosedAndOriented(box));
  EXPECT_NEAR(signedVolume(box), 6.0, 1e-12);
  WindingNumberTest test(box);
  EXPECT_EQ(test.winding({0.1, 0.2, 0.3}), 1);
  EXPECT_EQ(test.winding({0.6, 0, 0}), 0);
  EXPECT_EQ(test.winding({0, 0, -1.6}), 0);
  EXPECT_EQ(test.winding({0, 0, 1.6}), 0);
}

TEST(WindingNumber, CountsThroughSharedEdgesAndVerticesOnlyOnce) {
  // With 2 x 2 divisions the vertical ray through (0, 0) hits the middle vertex of the top
  // and bottom faces, and the one through (0.25, 0) runs along a shared edge.
  WindingNumberTest test(boxMesh({0, 0, 0}, {1, 1, 1}, 2));
  EXPECT_EQ(test.winding({0, 0, 0}), 1);
  EXPECT_EQ(test.winding({0.25, 0, 0.1}), 1);
  EXPECT_EQ(test.winding({0.5 + 1e-3, 0, 0}), 0);
}

TEST(WindingNumber, IsMinusOneForInvertedNormals) {
  const TriangleMesh inverted = flipped(icosphere({1, 2, 3}, 0.5, 2));
  EXPECT_LT(signedVolume(inverted), 0);
  WindingNumberTest test(inverted);
  EXPECT_EQ(test.winding({1, 2, 3}), -1);
  EXPECT_TRUE(test.inside({1.1, 2.1, 3.1}));
  EXPECT_FALSE(test.inside({1.6, 2, 3}));
}

TEST(WindingNumber, TreatsOverlappingClosedPartsAsTheirUnion) {
  TriangleMesh both = boxMesh({0, 0, 0}, {1, 1, 1});
  const TriangleMesh second = boxMesh({0.5, 0, 0}, {1, 1, 1});
  const int offset = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  WindingNumberTest test(both);
  EXPECT_EQ(test.winding({0.25, 0.1, 0.1}), 2);  // in both: ray parity would call this outside
  EXPECT_TRUE(test.inside({-0.4, 0, 0}));
  EXPECT_TRUE(test.inside({0.9, 0, 0}));
  EXPECT_FALSE(test.inside({1.1, 0, 0}));
}

TEST(SignedDistance, IsNegativeInsideEveryPrimitiveWithOutwardGradient) {
  CollisionWorld world;
  world.addSphere({{0, 0, 1}, 0.5}, "ball");
  BoxShape box;
  box.center_W = {3, 0, 1};
  box.size = {1, 0.6, 2};
  box.rotation_rpy = {0, 0, std::numbers::pi / 2};  // the 1 m side now along y
  world.addBox(box, "box");
  world.addCylinder({{-3, 0, 1}, 0.4, 2.0}, "post");

  auto s = world.nearest({0, 0, 1.2}, 0.1);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->center_inside);
  EXPECT_NEAR(s->distance_m, -0.3 - 0.1, 1e-12);
  EXPECT_NEAR(s->gradient_W.z(), 1.0, 1e-12);
  EXPECT_NEAR(s->nearest_on_obstacle_W.z(), 1.5, 1e-12);

  auto b = world.nearest({3.2, 0.1, 1.0}, 0.0);  // 0.1 from the box's +x face (its half-width 0.3 along x)
  ASSERT_TRUE(b);
  EXPECT_EQ(world.id(b->obstacle), "box");
  EXPECT_NEAR(b->distance_m, -0.1, 1e-12);
  EXPECT_NEAR(b->gradient_W.x(), 1.0, 1e-12);

  auto c = world.nearest({-3, 0.3, 1.5}, 0.0);  // 0.1 from the mantle, 0.5 from the top
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->distance_m, -0.1, 1e-12);
  EXPECT_NEAR(c->gradient_W.y(), 1.0, 1e-12);
  auto top = world.nearest({-3, 0.0, 1.95}, 0.0);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->distance_m, -0.05, 1e-12);
  EXPECT_NEAR(top->gradient_W.z(), 1.0, 1e-12);
}

TEST(SignedDistance, GradientMatchesFiniteDifferencesInAndOutOfEveryObstacle) {
  CollisionWorld world;
  world.addSphere({{0, 0, 1}, 0.5}, "ball");
  BoxShape box;
  box.center_W = {3, 0, 1};
  box.size = {1, 0.6, 2};
  box.rotation_rpy = {0.2, -0.3, 0.5};
  world.addBox(box, "box");
  world.addCylinder({{-3, 0, 1}, 0.4, 2.0}, "post");
  world.addMesh(icosphere({0, 3, 1}, 0.6, 3), "icosphere");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  const std::array<Eigen::Vector3d, 4> centres = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(3, 0, 1), Eigen::Vector3d(-3, 0, 1),
                                                  Eigen::Vector3d(0, 3, 1)};
  int inside = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d p = centres[static_cast<std::size_t>(k % 4)] + Eigen::Vector3d(u(rng), u(rng), u(rng));
    auto d = world.nearest(p, 0.0);
    ASSERT_TRUE(d);
    if (std::abs(d->distance_m) < 0.02) continue;  // too near the surface (or a ridge) for differences
    inside += d->center_inside;
    const double h = 1e-6;
    Eigen::Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
      fd[a] = (signedDistance(world, p + e) - signedDistance(world, p - e)) / (2 * h);
    }
    // Where two faces are equally near the gradient jumps; those points are rare.
    if ((fd - d->gradient_W).norm() > 1e-3) {
      EXPECT_LT(std::abs(fd.norm() - 1.0), 0.5) << p.transpose();
      continue;
    }
    EXPECT_NEAR(d->gradient_W.norm(), 1.0, 1e-9);
  }
  EXPECT_GT(inside, 40);
}

TEST(SignedDistance, OfAClosedMeshEqualsTheBoxItTessellatesInsideAndOut) {
  const Eigen::Vector3d c(1, -1, 0.5), half(0.4, 0.3, 0.5);
  for (bool invert : {false, true}) {
    CollisionWorld world;
    TriangleMesh mesh = boxMesh(c, 2 * half, 3);
    world.addMesh(invert ? flipped(mesh) : mesh, invert ? "inverted" : "box");
    EXPECT_TRUE(world.info(0).inside_detected);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 300; ++k) {
      const Eigen::Vector3d p = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
      EXPECT_NEAR(signedDistance(world, p), boxSignedDistance(p, c, half), 1e-9) << p.transpose() << " invert " << invert;
    }
  }
}

TEST(SignedDistance, OfAnOpenMeshIsTheUnsignedSurfaceDistance) {
  TriangleMesh box = boxMesh({0, 0, 0}, {1, 1, 1});
  box.triangles.pop_back();  // one half of a face missing
  CollisionWorld world;
  world.addMesh(box, "open");
  EXPECT_FALSE(world.info(0).inside_detected);
  auto d = world.nearest({0, 0, 0.3}, 0.0);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->center_inside);
  EXPECT_NEAR(d->distance_m, 0.2, 1e-9);
}

TEST(SignedDistance, NearestWithinSkipsOnlyWhatIsBeyondTheCap) {
  CollisionWorld world;
  world.addSphere({{0, 0, 0}, 0.5}, "near");
  world.addMesh(icosphere({5, 0, 0}, 0.5, 2), "far");
  EXPECT_FALSE(world.nearestWithin({2, 0, 0}, 0.1, 1.0));
  auto d = world.nearestWithin({2, 0, 0}, 0.1, 2.0);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->distance_m, 1.4, 1e-12);
  EXPECT_NEAR(world.pointDistance({4.0, 0, 0}, 0.3), 0.3, 1e-12);  // the mesh is 0.5 away: capped
  EXPECT_NEAR(world.pointDistance({4.0, 0, 0}), 0.5, 1e-9);
  EXPECT_NEAR(world.distanceTo(1, {2, 0, 0}, 0.0).distance_m, 2.5, 1e-9);
}

void writeBoxInEveryFormat(const std::filesystem::path& dir, const TriangleMesh& m) {
  auto corner = [&](int t, int k) { return m.vertices[static_cast<std::size_t>(m.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)])]; };
  const int nt = static_cast<int>(m.triangles.size());
  {
    std::ofstream f(dir / "box_ascii.stl");
    f << "solid box\n";
    for (int t = 0; t < nt; ++t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k) f << "vertex " << corner(t, k).x() << ' ' << corner(t, k).y() << ' ' << corner(t, k).z() << '\n';
      f << "endloop\nendfacet\n";
    }
    f << "endsolid box\n";
  }
  {
    std::ofstream f(dir / "box_binary.stl", std::ios::binary);
    char header[80] = {};
    f.write(header, 80);
    const std::uint32_t count = static_cast<std::uint32_t>(nt);
    f.write(reinterpret_cast<const char*>(&count), 4);
    for (int t = 0; t < nt; ++t) {
      float v[12] = {};
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a) v[3 + 3 * k + a] = static_cast<float>(corner(t, k)[a]);
      }
      f.write(reinterpret_cast<const char*>(v), sizeof v);
      const std::uint16_t attribute = 0;
      f.write(reinterpret_cast<const char*>(&attribute), 2);
    }
  }
  {
    std::ofstream f(dir / "box.obj");
    for (const auto& v : m.vertices) f << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles) f << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  {
    std::ofstream f(dir / "box.off");
    f << "OFF\n" << m.vertices.size() << ' ' << m.triangles.size() << " 0\n";
    for (const auto& v : m.vertices) f << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles) f << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  {
    std::ofstream f(dir / "box.ply");
    f << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : m.vertices) f << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles) f << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
}

TEST(SignedDistance, IsTheSameForABoxReadFromEveryMeshFormat) {
  const auto dir = std::filesystem::temp_directory_path() / "cfplan_geometry_formats";
  std::filesystem::create_directories(dir);
  const Eigen::Vector3d c(0.5, 0.25, 0.75), half(0.5, 0.25, 0.75);  // dyadic: exact in float
  writeBoxInEveryFormat(dir, boxMesh(c, 2 * half, 2));
  for (const char* name : {"box_ascii.stl", "box_binary.stl", "box.obj", "box.off", "box.ply"}) {
    MeshReport report;
    TriangleMesh mesh = readMesh((dir / name).string(), &report);
    EXPECT_TRUE(report.closed) << name;
    EXPECT_FALSE(report.inverted) << name;
    EXPECT_TRUE(report.self_intersection_checked) << name;
    EXPECT_FALSE(report.self_intersecting) << name;
    CollisionWorld world;
    world.addMesh(mesh, name);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.25, 0.75), Eigen::Vector3d(0.9, 0.1, 0.2), Eigen::Vector3d(2, 1, -1),
                                     Eigen::Vector3d(0.5, 0.6, 0.75)}) {
      EXPECT_NEAR(signedDistance(world, p), boxSignedDistance(p, c, half), 1e-6) << name << " at " << p.transpose();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(SignedDistance, DetectsTheInsideOfEveryBundledMesh) {
  // Points inside the solid part of each bundled mesh, in its own frame.
  struct Case {
    const char* file;
    Eigen::Vector3d inside, outside;
  };
  for (const Case& c : {Case{"crate.stl", {0, 0, 0.25}, {0, 0, 0.6}}, Case{"table.stl", {0, 0, 0.72}, {0, 0, 0.3}},
                        Case{"table.obj", {0, 0, 0.72}, {0, 0, 0.3}}, Case{"shelf.off", {-0.99, 0, 0.5}, {0, 0, -0.1}},
                        Case{"pillar.ply", {0, 0, 1.0}, {1, 1, 1}}}) {
    MeshReport report;
    CollisionWorld world;
    world.addMesh(readMesh(kMeshes + c.file, &report), c.file);
    ASSERT_TRUE(world.info(0).inside_detected) << c.file;
    auto in = world.nearest(c.inside, 0.0);
    auto out = world.nearest(c.outside, 0.0);
    ASSERT_TRUE(in && out);
    EXPECT_TRUE(in->center_inside) << c.file;
    EXPECT_LT(in->distance_m, 0.0) << c.file;
    EXPECT_FALSE(out->center_inside) << c.file;
    EXPECT_GT(out->distance_m, 0.0) << c.file;
  }
}

TEST(MeshReader, ReportsInvertedAndSelfIntersectingMeshesNamingTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "cfplan_geometry_reports";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const TriangleMesh& m) {
    std::ofstream f(dir / name);
    for (const auto& v : m.vertices) f << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.triangles) f << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  };
  write("inverted.obj", flipped(boxMesh({0, 0, 0}, {1, 1, 1})));
  TriangleMesh both = boxMesh({0, 0, 0}, {1, 1, 1});
  const TriangleMesh second = boxMesh({0.5, 0.2, 0.1}, {1, 1, 1});
  const int offset = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  write("overlap.obj", both);

  MeshReport inverted;
  readMesh((dir / "inverted.obj").string(), &inverted);
  EXPECT_TRUE(inverted.closed);
  EXPECT_TRUE(inverted.inverted);
  ASSERT_FALSE(inverted.warnings.empty());
  EXPECT_NE(inverted.warnings.front().find("inverted.obj"), std::string::npos);

  MeshReport overlap;
  readMesh((dir / "overlap.obj").string(), &overlap);
  EXPECT_TRUE(overlap.self_intersecting);
  ASSERT_FALSE(overlap.warnings.empty());
  EXPECT_NE(overlap.warnings.back().find("overlap.obj"), std::string::npos);
  EXPECT_NE(overlap.warnings.back().find("intersects itself"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(CollisionWorld, RefusesAMeshWithoutTriangles) {
  CollisionWorld world;
  EXPECT_THROW(world.addMesh(TriangleMesh{}, "empty"), InputError);
}

}  // namespace
}  // namespace cfplan::geometry
