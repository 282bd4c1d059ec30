#pragma once
// Is a mesh in millimetres? (Header-only: the mission reader's fuzz build links no geometry.)
#include <cstdio>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/mission.hpp"

namespace cfplan::geometry {

/// A mesh wider than this along some axis (m) is probably in millimetres, CAD's default.
inline constexpr double kMillimetreMeshExtent_m = 50.0;

/// "is this mesh in millimetres? use scale: 0.001 (it spans 1200 m along x, ...)" when a
/// mesh of this extent (after its scale) is wider than kMillimetreMeshExtent_m along an
/// axis and, with a workspace, wider than the workspace along that axis too; else nothing.
inline std::optional<std::string> millimetreMeshHint(const Eigen::Vector3d& extent_m, const std::optional<Workspace>& workspace) {
  Eigen::Index axis = 0;
  const double widest = extent_m.maxCoeff(&axis);
  if (!(widest > kMillimetreMeshExtent_m)) return std::nullopt;
  if (workspace && widest <= workspace->max_W[axis] - workspace->min_W[axis]) return std::nullopt;
  char buf[160];
  std::snprintf(buf, sizeof buf, "is this mesh in millimetres? use scale: 0.001 (it spans %.4g m along %c%s)", widest, "xyz"[axis],
                workspace ? ", more than the workspace" : "");
  return std::string(buf);
}

}  // namespace cfplan::geometry
