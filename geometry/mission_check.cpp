#include "geometry/mission_check.hpp"

#include <cstdio>
#include <string>

namespace cfplan::geometry {
namespace {

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v);
  return buf;
}

void checkPoint(const CollisionWorld& world, const std::optional<Workspace>& workspace, const Eigen::Vector3d& p, double required_m,
                const std::string& what, const SourceLocation& where, const std::string& key_path, Diagnostics& out) {
  for (std::size_t i = 0; i < world.size(); ++i) {
    const ObstacleDistance d = world.distanceTo(i, p, 0.0);
    const ObstacleInfo& info = world.info(i);
    std::string hint;  // a point inside or beside a mesh in millimetres: say so
    if (info.kind == ObstacleKind::kMesh && (d.center_inside || d.distance_m < required_m)) {
      if (auto h = millimetreMeshHint(info.bounds_max_W - info.bounds_min_W, workspace)) hint = "; " + *h;
    }
    if (d.center_inside) {
      out.error(where, key_path, what + " is inside obstacle '" + info.id + "' (" + metres(-d.distance_m) + " deep)" + hint);
    } else if (d.distance_m < required_m) {
      out.error(where, key_path,
                what + " is " + metres(d.distance_m) + " from obstacle '" + info.id + "', closer than vehicle radius + clearance = " +
                    metres(required_m) + hint);
    } else if (!info.inside_detected && (p.array() >= info.bounds_min_W.array()).all() &&
               (p.array() <= info.bounds_max_W.array()).all()) {
      out.warning(where, key_path,
                  what + " lies within the bounds of obstacle '" + info.id + "', an open mesh whose inside cannot be told");
    }
  }
}

}  // namespace

Diagnostics checkMissionPoints(const Mission& mission, const CollisionWorld& world) {
  Diagnostics out;
  const double required = mission.vehicle.radius_m + mission.clearance_m;
  const SourceLocation file_only{mission.file, 0, 0};
  auto located = [&](const Pose& p) { return p.where.file.empty() ? file_only : p.where; };
  checkPoint(world, mission.workspace, mission.start.position_W, required, "the start", located(mission.start), "start.position", out);
  if (mission.finish.mode == FinishMode::kFixed) {
    checkPoint(world, mission.workspace, mission.finish.pose.position_W, required, "the finish", located(mission.finish.pose), "finish.position", out);
  }
  for (std::size_t k = 0; k < mission.waypoints.size(); ++k) {
    const Waypoint& w = mission.waypoints[k];
    checkPoint(world, mission.workspace, w.position_W, required, "waypoint '" + w.id + "'", w.where,
               "waypoints[" + std::to_string(k) + "].position", out);
  }
  return out;
}

}  // namespace cfplan::geometry
