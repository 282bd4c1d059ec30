#include "core/leg.hpp"

namespace cfplan {

const char* legKindName(const LegShape& shape) {
  static constexpr const char* kNames[] = {"line", "orbit", "figure8", "sinusoid", "bezier"};
  return kNames[shape.index()];
}

double bezierLength_m(const std::vector<Eigen::Vector3d>& control_points_W) {
  if (control_points_W.size() < 2) return 0.0;
  constexpr int kChords = 2000;
  double length = 0.0;
  Eigen::Vector3d previous = control_points_W.front();
  std::vector<Eigen::Vector3d> p;
  for (int i = 1; i <= kChords; ++i) {
    const double u = static_cast<double>(i) / kChords;
    p = control_points_W;  // de Casteljau
    for (std::size_t m = p.size(); m > 1; --m) {
      for (std::size_t k = 0; k + 1 < m; ++k) p[k] = (1 - u) * p[k] + u * p[k + 1];
    }
    length += (p.front() - previous).norm();
    previous = p.front();
  }
  return length;
}

}  // namespace cfplan
