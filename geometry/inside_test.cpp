#include "geometry/inside_test.hpp"

#include <algorithm>
#include <cmath>

namespace cfplan::geometry {
namespace {

double cross2(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double x, double y) {
  return (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
}

}  // namespace

WindingNumberTest::WindingNumberTest(const TriangleMesh& mesh) {
  const Eigen::Vector3d lo = mesh.boundsMin();
  const Eigen::Vector3d hi = mesh.boundsMax();
  const double scale = std::max(1.0, (hi - lo).norm());
  edge_tolerance_m_ = 1e-10 * scale;
  z_max_ = hi.z();
  for (const auto& t : mesh.triangles) {
    Projected p;
    for (int k = 0; k < 3; ++k) p.corner[static_cast<std::size_t>(k)] = mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
    p.area2 = cross2(p.corner[0], p.corner[1], p.corner[2].x(), p.corner[2].y());
    // Vertical triangles are crossed by no vertical ray except along their edges, where the
    // neighbouring triangles decide (and the query is shifted as ambiguous).
    if (std::abs(p.area2) <= 1e-14 * scale * scale) continue;
    triangles_.push_back(p);
  }
  lo_ = lo.head<2>();
  const Eigen::Vector2d extent = (hi - lo).head<2>().cwiseMax(1e-9);
  const int per_side = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(triangles_.size()) / 2.0)), 1, 256);
  nx_ = ny_ = per_side;
  cell_size_ = extent / per_side;
  cells_.assign(static_cast<std::size_t>(nx_ * ny_), {});
  auto cellOf = [&](double v, int axis, int n) {
    return std::clamp(static_cast<int>(std::floor((v - lo_[axis]) / cell_size_[axis])), 0, n - 1);
  };
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const auto& c = triangles_[i].corner;
    const double x0 = std::min({c[0].x(), c[1].x(), c[2].x()}), x1 = std::max({c[0].x(), c[1].x(), c[2].x()});
    const double y0 = std::min({c[0].y(), c[1].y(), c[2].y()}), y1 = std::max({c[0].y(), c[1].y(), c[2].y()});
    for (int ix = cellOf(x0 - edge_tolerance_m_, 0, nx_); ix <= cellOf(x1 + edge_tolerance_m_, 0, nx_); ++ix) {
      for (int iy = cellOf(y0 - edge_tolerance_m_, 1, ny_); iy <= cellOf(y1 + edge_tolerance_m_, 1, ny_); ++iy) {
        cells_[static_cast<std::size_t>(iy * nx_ + ix)].push_back(static_cast<int>(i));
      }
    }
  }
}

WindingNumberTest::Hit WindingNumberTest::crossing(const Projected& t, double x, double y, double z) const {
  const auto& c = t.corner;
  const double w0 = cross2(c[1], c[2], x, y);
  const double w1 = cross2(c[2], c[0], x, y);
  const double w2 = cross2(c[0], c[1], x, y);
  const double s = t.area2 > 0 ? 1.0 : -1.0;
  if (s * w0 < 0 || s * w1 < 0 || s * w2 < 0) {
    // Outside by more than the tolerance on some edge: a clear miss.
    const double e0 = (c[2] - c[1]).head<2>().norm(), e1 = (c[0] - c[2]).head<2>().norm(), e2 = (c[1] - c[0]).head<2>().norm();
    if (s * w0 < -edge_tolerance_m_ * e0 || s * w1 < -edge_tolerance_m_ * e1 || s * w2 < -edge_tolerance_m_ * e2) return Hit::kMiss;
    return Hit::kAmbiguous;
  }
  const double e0 = (c[2] - c[1]).head<2>().norm(), e1 = (c[0] - c[2]).head<2>().norm(), e2 = (c[1] - c[0]).head<2>().norm();
  if (s * w0 <= edge_tolerance_m_ * e0 || s * w1 <= edge_tolerance_m_ * e1 || s * w2 <= edge_tolerance_m_ * e2) {
    return Hit::kAmbiguous;  // on an edge or a corner: the two sides may count it twice or never
  }
  const double z_hit = (w0 * c[0].z() + w1 * c[1].z() + w2 * c[2].z()) / t.area2;
  return z_hit > z ? Hit::kAbove : Hit::kMiss;
}

int WindingNumberTest::windingAt(double x, double y, double z, bool* ambiguous) const {
  *ambiguous = false;
  const int ix = static_cast<int>(std::floor((x - lo_.x()) / cell_size_.x()));
  const int iy = static_cast<int>(std::floor((y - lo_.y()) / cell_size_.y()));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return 0;
  int winding = 0;
  for (int i : cells_[static_cast<std::size_t>(iy * nx_ + ix)]) {
    const Projected& t = triangles_[static_cast<std::size_t>(i)];
    switch (crossing(t, x, y, z)) {
      case Hit::kMiss: break;
      case Hit::kAbove: winding += t.area2 > 0 ? 1 : -1; break;
      case Hit::kAmbiguous: *ambiguous = true; return 0;
    }
  }
  return winding;
}

int WindingNumberTest::winding(const Eigen::Vector3d& p_W) const {
  if (p_W.z() >= z_max_ || triangles_.empty()) return 0;
  // A ray through an edge or a vertex is moved sideways by far less than any clearance:
  // the answer can then only differ for points within that distance of the surface, whose
  // distance is ~0 either way.
  const double step = 1e3 * edge_tolerance_m_;
  int winding = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    bool ambiguous = false;
    winding = windingAt(p_W.x() + step * 0.7548776662 * attempt, p_W.y() + step * 0.5698402910 * attempt, p_W.z(), &ambiguous);
    if (!ambiguous) return winding;
  }
  return winding;
}

}  // namespace cfplan::geometry
