// Mesh properties and generated meshes that need no CGAL.
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

#include "geometry/mesh.hpp"

namespace cfplan::geometry {

bool isClosedAndOriented(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  for (const auto& t : mesh.triangles) {
    for (std::size_t e = 0; e < 3; ++e) ++directed[key(t[e], t[(e + 1) % 3])];
  }
  return std::all_of(directed.begin(), directed.end(), [&](const auto& kv) {
    const int a = static_cast<int>(kv.first >> 32), b = static_cast<int>(kv.first & 0xffffffffu);
    auto it = directed.find(key(b, a));
    return it != directed.end() && it->second == kv.second;
  });
}

double signedVolume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  const Eigen::Vector3d o = mesh.vertices.front();  // a near origin keeps the sum accurate
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])] - o;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])] - o;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

TriangleMesh flipped(TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

TriangleMesh boxMesh(const Eigen::Vector3d& center_W, const Eigen::Vector3d& size, int divisions) {
  const int n = std::max(1, divisions);
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> index;  // shared corners on the grid of (n+1)^3 lattice points
  auto vertex = [&](std::array<int, 3> g) {
    auto [it, added] = index.try_emplace(g, static_cast<int>(mesh.vertices.size()));
    if (added) {
      Eigen::Vector3d u(g[0], g[1], g[2]);
      mesh.vertices.push_back(center_W + (u / n - Eigen::Vector3d::Constant(0.5)).cwiseProduct(size));
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // (a, b, axis) is right-handed
    for (int side = 0; side <= 1; ++side) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto g = [&](int di, int dj) {
            std::array<int, 3> p{};
            p[static_cast<std::size_t>(axis)] = side * n;
            p[static_cast<std::size_t>(a)] = i + di;
            p[static_cast<std::size_t>(b)] = j + dj;
            return vertex(p);
          };
          const int v00 = g(0, 0), v10 = g(1, 0), v11 = g(1, 1), v01 = g(0, 1);
          if (side == 1) {  // normal +axis: counter-clockwise seen from outside
            mesh.triangles.push_back({v00, v10, v11});
            mesh.triangles.push_back({v00, v11, v01});
          } else {
            mesh.triangles.push_back({v00, v11, v10});
            mesh.triangles.push_back({v00, v01, v11});
          }
        }
      }
    }
  }
  return mesh;
}

TriangleMesh icosphere(const Eigen::Vector3d& center_W, double radius_m, int subdivisions) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi}, {0, 1, phi},
                                    {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      auto [it, added] = midpoint.try_emplace({std::min(a, b), std::max(a, b)}, static_cast<int>(v.size()));
      if (added) v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& t : f) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  mesh.vertices.reserve(v.size());
  for (const auto& p : v) mesh.vertices.push_back(center_W + radius_m * p);
  mesh.triangles = std::move(f);
  return mesh;
}

}  // namespace cfplan::geometry
