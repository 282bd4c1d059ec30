#include "core/mission.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace cfplan {

const char* finishModeName(FinishMode mode) {
  switch (mode) {
    case FinishMode::kStart: return "start";
    case FinishMode::kLast: return "last";
    case FinishMode::kFixed: return "fixed";
  }
  return "?";
}

const char* formatName(OutputFormat f) {
  switch (f) {
    case OutputFormat::kPoly4d: return "poly4d";
    case OutputFormat::kCompressed: return "compressed";
    case OutputFormat::kCsv: return "csv";
    case OutputFormat::kJson: return "json";
    case OutputFormat::kHeader: return "header";
  }
  return "?";
}

std::optional<OutputFormat> parseOutputFormat(std::string_view name) {
  for (OutputFormat f : allOutputFormats()) {
    if (name == formatName(f)) return f;
  }
  return std::nullopt;
}

std::vector<OutputFormat> allOutputFormats() {
  return {OutputFormat::kPoly4d, OutputFormat::kCompressed, OutputFormat::kCsv, OutputFormat::kJson,
          OutputFormat::kHeader};
}

std::vector<int> Mission::priorityClasses() const {
  std::vector<int> classes;
  for (const auto& w : waypoints) classes.push_back(w.priority);
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  return classes;
}

std::string faceName(int axis, bool max_side) {
  if (axis == 2) return max_side ? "ceiling (z max)" : "floor (z min)";
  return std::string("wall ") + (axis == 0 ? "x" : "y") + (max_side ? " max" : " min");
}

std::optional<FlightVolume> Mission::flightVolume() const {
  if (!workspace) return std::nullopt;
  FlightVolume v(workspace->shrunk(requiredClearance_m()));
  std::vector<Eigen::Vector3d> ends{start.position_W};
  if (finish.mode == FinishMode::kFixed) ends.push_back(finish.pose.position_W);
  for (const Eigen::Vector3d& p : ends) {
    if (v.interior.empty() || v.interior.contains(p)) continue;
    const Eigen::Vector3d exit = v.interior.clamp(p);
    v.pads.push_back({p.cwiseMin(exit), p.cwiseMax(exit)});
  }
  return v;
}

Eigen::Vector3d Mission::padExit(const Eigen::Vector3d& p) const {
  if (!workspace) return p;
  const Workspace interior = workspace->shrunk(requiredClearance_m());
  return interior.empty() ? p : interior.clamp(p);
}

Pose Mission::finishPose(std::size_t last_waypoint) const {
  switch (finish.mode) {
    case FinishMode::kStart: return start;
    case FinishMode::kFixed: return finish.pose;
    case FinishMode::kLast: {
      if (waypoints.empty()) return start;
      if (last_waypoint >= waypoints.size()) throw LogicError("finishPose: waypoint index out of range");
      const Waypoint& w = waypoints[last_waypoint];
      return {w.position_W, w.yaw_rad.value_or(0.0), w.where};
    }
  }
  return start;
}

}  // namespace cfplan
