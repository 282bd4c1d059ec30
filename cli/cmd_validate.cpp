// `cfplan validate MISSION...`: read and check missions, print a summary of each.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/json_util.hpp"
#include "cli/mission_reader.hpp"
#include "core/error.hpp"
#include "geometry/mission_check.hpp"
#include "geometry/world.hpp"

namespace cfplan::cli {
namespace {

struct ValidateOptions {
  std::vector<std::string> missions;
};

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fmt(const Eigen::Vector3d& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

std::map<std::string, int> obstacleKinds(const Mission& m) {
  std::map<std::string, int> kinds;
  for (const auto& o : m.obstacles) {
    const char* names[] = {"mesh", "box", "sphere", "cylinder"};
    ++kinds[names[o.shape.index()]];
  }
  return kinds;
}

Json summaryJson(const Mission& m, std::size_t triangles) {
  Json by_priority = Json::object();
  for (const auto& w : m.waypoints) {
    const std::string key = std::to_string(w.priority);
    by_priority[key] = by_priority.value(key, 0) + 1;
  }
  Json j = {{"name", m.name},
                      {"vehicle", toJson(m.vehicle)},
                      {"limits", toJson(m.limits)},
                      {"clearance", m.clearance_m},
                      {"start", {{"position", toJson(m.start.position_W)}, {"yaw", m.start.yaw_rad}}},
                      {"finish", finishModeName(m.finish.mode)},
                      {"waypoints", {{"total", m.waypoints.size()}, {"by_priority", by_priority}}},
                      {"obstacles", {{"total", m.obstacles.size()}, {"by_kind", obstacleKinds(m)}, {"mesh_triangles", triangles}}}};
  if (!m.legs.empty()) {
    Json legs = Json::array();
    for (const Leg& l : m.legs) {
      legs.push_back({{"id", l.id}, {"kind", legKindName(l.shape)}, {"priority", l.priority},
                      {"direction", l.direction == LegDirection::kFixed ? "fixed" : "either"}});
    }
    j["legs"] = legs;
  }
  if (m.fleet) {
    Json drones = Json::array();
    for (const auto& d : m.fleet->drones) {
      Json dj = {{"id", d.id}, {"start", {{"position", toJson(d.start.position_W)}, {"yaw", d.start.yaw_rad}}},
                 {"finish", finishModeName(d.finish.mode)}, {"group", d.group}, {"vehicle", d.vehicle.preset}};
      dj["pinned"] = std::count_if(m.waypoints.begin(), m.waypoints.end(), [&](const Waypoint& w) { return w.drone == d.id; });
      drones.push_back(dj);
    }
    j["fleet"] = {{"drones", drones}, {"objective", fleetObjectiveName(m.fleet->objective)},
                  {"separation", {{"radii", toJson(m.fleet->radii_m)}, {"margin", m.fleet->margin_m}}},
                  {"pad_conflicts", padConflicts(*m.fleet).size()}};
  }
  j["workspace"] = m.workspace ? Json{{"min", toJson(m.workspace->min_W)}, {"max", toJson(m.workspace->max_W)}}
                               : Json(nullptr);
  return j;
}

void printSummary(std::ostream& out, const std::string& file, const Mission& m, std::size_t triangles, const Terminal& term) {
  out << file << ": " << paintStatus("valid", term) << "\n";
  out << "  name        " << m.name << "\n";
  const Vehicle& v = m.vehicle;
  out << "  vehicle     " << v.preset << " (mass " << fmt(v.mass_kg) << " kg, controller mass " << fmt(v.controllerMass_kg()) << " kg, radius " << fmt(v.radius_m) << " m, motor thrust "
      << fmt(v.motor_thrust_min_N) << ".." << fmt(v.motor_thrust_max_N) << " N, heading " << headingName(v.heading)
      << (v.heading == HeadingConvention::kFirmware ? ": x_C, as the firmware flies" : ": the seed's y_C, not what the firmware flies")
      << ")\n";
  const Limits& l = m.limits;
  out << "  limits      velocity " << fmt(l.velocity_mps) << " m/s, acceleration " << fmt(l.acceleration_mps2)
      << " m/s^2, roll/pitch rate " << fmt(l.roll_pitch_rate_radps) << " rad/s, yaw rate " << fmt(l.yaw_rate_radps)
      << " rad/s, tilt " << fmt(l.tilt_rad) << " rad, motor thrust fraction " << fmt(l.motor_thrust_fraction) << "\n";
  out << "  workspace   " << (m.workspace ? fmt(m.workspace->min_W) + " .. " + fmt(m.workspace->max_W) : "none") << "\n";
  std::map<int, int> per_priority;
  for (const auto& w : m.waypoints) ++per_priority[w.priority];
  out << "  waypoints   " << m.waypoints.size();
  const char* sep = ": ";
  for (const auto& [p, n] : per_priority) {
    out << sep << "priority " << p << ": " << n;
    sep = ", ";
  }
  if (!m.legs.empty()) {
    std::vector<std::string> legs;
    for (const Leg& l : m.legs) legs.push_back(l.id + " (" + legKindName(l.shape) + ", priority " + std::to_string(l.priority) + ")");
    out << "\n" << listLines("  legs        ", legs, term, "legs", ", ");
  }
  out << "\n  obstacles   " << m.obstacles.size();
  sep = ": ";
  for (const auto& [kind, n] : obstacleKinds(m)) {
    out << sep << n << " " << kind;
    if (kind == "mesh") out << " (" << triangles << " triangles)";
    sep = ", ";
  }
  out << "\n  start       " << fmt(m.start.position_W) << " yaw " << fmt(m.start.yaw_rad) << ", finish: " << finishModeName(m.finish.mode);
  if (m.finish.mode == FinishMode::kFixed) out << " " << fmt(m.finish.pose.position_W);
  out << ", clearance " << fmt(m.clearance_m) << " m\n";
  if (m.fleet) {
    out << "  fleet       " << m.fleet->drones.size() << (m.fleet->drones.size() == 1 ? " drone" : " drones") << ", objective "
        << fleetObjectiveName(m.fleet->objective) << ", separation radii " << fmt(m.fleet->radii_m) << " + margin " << fmt(m.fleet->margin_m)
        << " m\n";
    for (const auto& d : m.fleet->drones) {
      const auto pinned = std::count_if(m.waypoints.begin(), m.waypoints.end(), [&](const Waypoint& w) { return w.drone == d.id; });
      out << "    " << d.id << "  start " << fmt(d.start.position_W) << ", finish " << finishModeName(d.finish.mode);
      if (d.finish.mode == FinishMode::kFixed) out << " " << fmt(d.finish.pose.position_W);
      out << ", group " << d.group << ", vehicle " << d.vehicle.preset << ", " << pinned << " pinned\n";
    }
  }
}

int runValidate(const ValidateOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  Json files = Json::array();
  int valid = 0, invalid = 0;
  for (const auto& path : o.missions) {
    MissionReadResult r = readMission(path);
    if (r.mission && !r.mission->obstacles.empty()) {
      // Points inside an obstacle or nearer than radius + clearance: as solve would refuse them.
      try {
        const geometry::CollisionWorld world = geometry::CollisionWorld::fromMission(*r.mission);
        const Diagnostics points = geometry::checkMissionPoints(*r.mission, world);
        for (const auto& d : points.items()) r.diagnostics.add(d);
      } catch (const Error& e) {
        r.diagnostics.error({path, 0, 0}, "obstacles", e.what());
      }
      if (r.diagnostics.hasErrors()) r.mission.reset();
    }
    for (const auto& d : r.diagnostics.items()) {
      if (!g.json && (d.severity == Severity::kError || !g.quiet)) err << d.format() << "\n";
    }
    if (r.mission) ++valid; else ++invalid;
    if (g.json) {
      Json entry = {{"file", path}, {"valid", r.mission.has_value()}};
      entry["diagnostics"] = Json::array();
      for (const auto& d : r.diagnostics.items()) entry["diagnostics"].push_back(toJson(d));
      entry["summary"] = r.mission ? summaryJson(*r.mission, r.mesh_triangles) : Json(nullptr);
      files.push_back(entry);
    } else if (r.mission && !g.quiet) {
      printSummary(out, path, *r.mission, r.mesh_triangles, g.terminal);
    } else if (!r.mission) {
      err << path << ": invalid (" << r.diagnostics.errorCount() << " error" << (r.diagnostics.errorCount() == 1 ? "" : "s") << ")\n";
    }
  }
  if (g.json) {
    Json doc = {{"files", files}, {"summary", {{"valid", valid}, {"invalid", invalid}}}};
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  return invalid > 0 ? static_cast<int>(ExitCode::kInvalidInput) : 0;
}

}  // namespace

void setupValidate(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "read and check missions, print a summary of each");
  cmd->add_option("MISSION", options->missions, "mission files (YAML, cfplan: 1)")->required();
  cmd->callback([options, &state, &out, &err] { state.exit_code = runValidate(*options, state.global, out, err); });
}

}  // namespace cfplan::cli
