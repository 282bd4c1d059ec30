#include "cli/report_builder.hpp"

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "geometry/clearance.hpp"
#include "geometry/mesh.hpp"
#include "planner/shapes.hpp"

namespace cfplan::cli {

std::vector<report::SceneLeg> sceneLegs(const Mission& m, const std::vector<planner::PlannedLeg>& legs) {
  std::vector<report::SceneLeg> out;
  for (const planner::PlannedLeg& l : legs) {
    const Leg& leg = m.legs.at(l.leg);
    report::SceneLeg s{leg.id, legKindName(leg.shape), {}, l.deviation_bound_m};
    const planner::LegTiming timing{l.ramp_s, l.reversed};
    const double d = planner::legDuration_s(leg.shape, timing);
    // 20 points a second, 50 to 2000: smooth at the report's scale.
    const int n = std::clamp(static_cast<int>(d * 20), 50, 2000);
    for (int k = 0; k <= n; ++k) s.exact_W.push_back(planner::legState(leg.shape, timing, d * k / n).position_W);
    out.push_back(std::move(s));
  }
  return out;
}

report::Scene sceneOf(const Mission& m, const std::vector<std::size_t>& order, const std::vector<Eigen::Vector3d>& route_W) {
  report::Scene s;
  s.mission_name = m.name;
  s.workspace = m.workspace;
  s.start_W = m.start.position_W;
  if (m.finish.mode == FinishMode::kFixed) s.finish_W = m.finish.pose.position_W;
  for (const Waypoint& w : m.waypoints) s.waypoints.push_back({w.id, w.position_W, w.priority});
  for (std::size_t i : order) {
    if (i < m.waypoints.size()) s.order.push_back(m.waypoints[i].id);
    else if (i - m.waypoints.size() < m.legs.size()) s.order.push_back(m.legs[i - m.waypoints.size()].id);
  }
  s.route_W = route_W;
  // A leg's path is the same whichever way, ramps or time scale it is flown.
  for (const Leg& leg : m.legs) {
    report::SceneLeg l{leg.id, legKindName(leg.shape), {}, 0.0};
    const double d = planner::shapeDuration_s(leg.shape);
    const int n = std::clamp(static_cast<int>(d * 20), 50, 2000);
    for (int k = 0; k <= n; ++k) l.exact_W.push_back(planner::shapeState(leg.shape, d * k / n).position_W);
    s.legs.push_back(std::move(l));
  }
  for (const Obstacle& o : m.obstacles) {
    report::SceneObstacle d;
    d.id = o.id;
    std::visit(
        [&](const auto& shape) {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, MeshShape>) {
            const geometry::TriangleMesh mesh = geometry::placeMesh(geometry::readMesh(shape.path), shape);
            d.kind = "mesh";
            d.vertices_W = mesh.vertices;
            d.triangles = mesh.triangles;
          } else if constexpr (std::is_same_v<T, BoxShape>) {
            d.kind = "box";
            d.center_W = shape.center_W;
            d.size_m = shape.size;
            d.rotation_rpy = shape.rotation_rpy;
          } else if constexpr (std::is_same_v<T, SphereShape>) {
            d.kind = "sphere";
            d.center_W = shape.center_W;
            d.radius_m = shape.radius_m;
          } else {
            d.kind = "cylinder";
            d.center_W = shape.center_W;
            d.radius_m = shape.radius_m;
            d.height_m = shape.height_m;
          }
        },
        o.shape);
    s.obstacles.push_back(std::move(d));
  }
  return s;
}

report::Item reportItem(const std::string& label, const std::string& status, const Trajectory& trajectory,
                        const FeasibilityReport& checks, const firmware::TrajectoryMetadata& metadata, const Vehicle& vehicle,
                        const geometry::CollisionWorld* world, double clearance_m, std::vector<double> blob_starts_s) {
  report::Item item;
  item.label = label;
  item.status = status;
  item.trajectory = trajectory;
  item.trajectory_json = trajectory.empty() ? std::string() : firmware::writeJsonTrajectory(trajectory, metadata);
  item.report = checks;
  item.blob_starts_s = std::move(blob_starts_s);
  item.required_clearance_m = clearance_m;
  item.vehicle = vehicle;
  if (world && !world->empty() && !trajectory.empty()) {
    const double T = trajectory.duration_s();
    const int n = std::clamp(static_cast<int>(T * 20.0), 200, 2000);
    for (int k = 0; k <= n; ++k) {
      const double t = T * k / n;
      if (auto d = world->nearest(trajectory.state(t).position_W, vehicle.radius_m)) item.clearance_profile.emplace_back(t, d->distance_m);
    }
    if (auto minimum = geometry::minimumClearance(trajectory, *world)) {
      item.markers.push_back({"min_clearance",
                              "minimum clearance " + std::to_string(minimum->distance_m - vehicle.radius_m) + " m to " +
                                  world->id(minimum->obstacle),
                              minimum->time_s, minimum->position_W});
    }
  }
  return item;
}

namespace {

std::string reportContent(const std::string& path, const report::ReportInput& input) {
  const bool svg = std::filesystem::path(path).extension() == ".svg";
  return svg ? report::svgPicture(input) : report::htmlReport(input);
}

}  // namespace

void writeReport(const std::string& path, const report::ReportInput& input) { writeFileAtomically(path, reportContent(path, input)); }

void stageReport(StagedFiles& staged, const std::string& path, const report::ReportInput& input) {
  staged.stage(path, reportContent(path, input));
}

}  // namespace cfplan::cli
