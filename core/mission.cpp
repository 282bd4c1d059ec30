#include "core/mission.hpp"

#include <algorithm>
#include <cstdio>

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

bool OutputSettings::writes(OutputFormat f) const { return std::find(formats.begin(), formats.end(), f) != formats.end(); }

const char* fleetObjectiveName(FleetObjective o) {
  switch (o) {
    case FleetObjective::kMakespan: return "makespan";
    case FleetObjective::kLongestRoute: return "longest_route";
  }
  return "?";
}

std::optional<Eigen::Vector3d> FleetDrone::finishPosition() const {
  switch (finish.mode) {
    case FinishMode::kStart: return start.position_W;
    case FinishMode::kFixed: return finish.pose.position_W;
    case FinishMode::kLast: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<std::size_t> FleetSpec::find(const std::string& id) const {
  for (std::size_t i = 0; i < drones.size(); ++i) {
    if (drones[i].id == id) return i;
  }
  return std::nullopt;
}

std::string PadConflict::describe(const FleetSpec& fleet) const {
  char b[320];
  std::snprintf(b, sizeof b, "drones '%s' and '%s' %s %.3g m apart: scaled distance %.3g < 2 under the separation radii [%.3g, %.3g, %.3g] + margin %.3g m",
                fleet.drones[first].id.c_str(), fleet.drones[second].id.c_str(), at_finish ? "land" : "start", distance_m,
                scaled_distance, fleet.radii_m.x(), fleet.radii_m.y(), fleet.radii_m.z(), fleet.margin_m);
  return b;
}

std::vector<PadConflict> padConflicts(const FleetSpec& fleet) {
  std::vector<PadConflict> out;
  const std::size_t k = fleet.drones.size();
  for (bool at_finish : {false, true}) {
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) {
        std::optional<Eigen::Vector3d> a = fleet.drones[i].start.position_W, b = fleet.drones[j].start.position_W;
        if (at_finish) {
          a = fleet.drones[i].finishPosition();
          b = fleet.drones[j].finishPosition();
          if (!a || !b) continue;
        }
        const Eigen::Vector3d d = *a - *b;
        const double s = fleet.scaledDistance(d);
        if (s < 2.0) out.push_back({i, j, at_finish, s, d.norm()});
      }
    }
  }
  return out;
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
  if (fleet) {
    // Every drone's pads: `check --mission` of a fleet's files flies each from its own.
    for (const FleetDrone& d : fleet->drones) {
      ends.push_back(d.start.position_W);
      if (auto f = d.finishPosition()) ends.push_back(*f);
    }
  }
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
