// The one file that parses YAML. Each reader function takes the node and its key path,
// reports every problem it finds and keeps going, so that one run lists them all.
#include "cli/mission_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/utf8.hpp"
#include "geometry/mesh.hpp"
#include "geometry/mesh_units.hpp"

namespace cfplan::cli {
namespace {

namespace fs = std::filesystem;

// The smallest limits and durations a mission may give (README, mission format).
constexpr double kMinVelocityLimit_mps = 1e-3;
constexpr double kMinAccelerationLimit_mps2 = 1e-2;
constexpr double kMinRateLimit_radps = 1e-3;
constexpr double kMinTiltLimit_rad = 1e-3;
constexpr double kMinHold_s = 1e-3;
constexpr double kMinTimeLimit_s = 1e-3;
constexpr double kMaxDuration_s = 86400.0;
// Beyond these a value is probably in the wrong unit: a warning, not an error.
constexpr double kRateLooksLikeDegrees_radps = 30.0;
constexpr double kFarCoordinate_m = 100.0;
// Beyond this a value is no place in a room: the firmware's float32 positions lose
// millimetres past 10 km, and distances of 1e300 m overflow. An error, named where it is.
constexpr double kMaxCoordinate_m = 1e4;

// Where a second document with content starts, if there is one: the parser's events for at
// most two documents (an empty document after a trailing `---` holds nothing to ignore).
std::optional<YAML::Mark> secondDocument(const std::string& text) {
  struct Probe : YAML::EventHandler {
    std::optional<YAML::Mark> content;
    void note(const YAML::Mark& m) {
      if (!content) content = m;
    }
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
    void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { note(m); }
    void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { note(m); }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { note(m); }
    void OnMapEnd() override {}
  };
  std::istringstream in(text);
  YAML::Parser parser(in);
  Probe first, second;
  if (!parser.HandleNextDocument(first) || !parser.HandleNextDocument(second)) return std::nullopt;
  return second.content;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return n.Tag() == "!" ? "the string \"" + n.Scalar() + "\"" : "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

// Edit distance, for "did you mean" hints on misspelt keys.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

class Reader {
 public:
  Reader(std::string file, Diagnostics& d) : file_(std::move(file)), diag_(d) {
    folder_ = fs::path(file_).parent_path();
  }

  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }

  void error(const YAML::Node& n, const std::string& path, const std::string& message) {
    diag_.error(at(n), path, message);
  }
  void warning(const YAML::Node& n, const std::string& path, const std::string& message) {
    diag_.warning(at(n), path, message);
  }

  static std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  // Reports unknown and repeated keys of a mapping; returns false when `n` is not a mapping.
  bool checkMapping(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) {
    if (!n.IsMap()) {
      error(n, path, "expected a mapping with keys " + join(allowed) + ", got " + describe(n));
      return false;
    }
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second) {
        error(it->first, child(path, key), "key given twice");
        continue;
      }
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string hint;
        std::size_t best = 3;
        for (const auto& a : allowed) {
          std::size_t d = editDistance(key, a);
          if (d < best) {
            best = d;
            hint = a;
          }
        }
        error(it->first, child(path, key),
              "unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; allowed here: " + join(allowed));
      }
    }
    return true;
  }

  std::optional<double> number(const YAML::Node& n, const std::string& path) {
    double v = 0;
    if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<double>::decode(n, v)) {
      error(n, path, "expected a number, got " + describe(n));
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      error(n, path, "expected a finite number, got " + n.Scalar());
      return std::nullopt;
    }
    return v;
  }

  // A number with a lower bound; `strict` excludes the bound itself.
  std::optional<double> numberAtLeast(const YAML::Node& n, const std::string& path, double bound, bool strict,
                                      const std::string& unit = "") {
    auto v = number(n, path);
    if (!v) return v;
    if (strict ? !(*v > bound) : !(*v >= bound)) {
      error(n, path, "expected a number " + std::string(strict ? "> " : ">= ") + trim(bound) + unit + ", got " + n.Scalar());
      return std::nullopt;
    }
    return v;
  }

  std::optional<long long> integer(const YAML::Node& n, const std::string& path) {
    long long v = 0;
    if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<long long>::decode(n, v)) {
      error(n, path, "expected an integer, got " + describe(n));
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::string> string(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) {
      error(n, path, "expected a string, got " + describe(n));
      return std::nullopt;
    }
    return n.Scalar();
  }

  std::optional<Eigen::Vector3d> vector3(const YAML::Node& n, const std::string& path) {
    if (!n.IsSequence() || n.size() != 3) {
      std::string got = n.IsSequence() ? "a list of " + std::to_string(n.size()) : describe(n);
      error(n, path, "expected a list of 3 numbers [x, y, z], got " + got);
      return std::nullopt;
    }
    Eigen::Vector3d v;
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
      auto c = number(n[i], index(path, i));
      if (c && std::abs(*c) > kMaxCoordinate_m) {
        error(n[i], index(path, i), "expected a value within " + trim(kMaxCoordinate_m) + " (metres: 10 km of the origin), got " + n[i].Scalar());
        c.reset();
      }
      if (c) v[static_cast<Eigen::Index>(i)] = *c; else ok = false;
    }
    if (!ok) return std::nullopt;
    return v;
  }

  // Six significant digits: std::to_string printed 1e-300 as 0 and 1e300 with 300 digits.
  static std::string trim(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }

  // Degrees where radians are expected are a common slip (yaw: 90): a yaw beyond a full
  // turn is still valid (the flight turns that far), so this warns rather than refuses.
  double radiansOrWarn(const YAML::Node& n, const std::string& path, double v) {
    if (std::abs(v) > 2 * std::numbers::pi) {
      warning(n, path, "yaw " + trim(v) + " rad is more than a full turn: radians are expected (" + trim(v) + " degrees would be " +
                           trim(v * std::numbers::pi / 180) + " rad)");
    }
    return v;
  }

  // ---- sections ----

  void vehicle(const YAML::Node& n, Mission& m) {
    const std::string path = "vehicle";
    auto preset_error = [&](const YAML::Node& at_node, const std::string& p, const std::string& name) {
      error(at_node, p, "unknown vehicle preset '" + name + "', expected one of " + join(Vehicle::presetNames()));
    };
    if (n.IsScalar()) {
      auto v = Vehicle::fromPreset(n.Scalar());
      if (!v) return preset_error(n, path, n.Scalar());
      m.vehicle = *v;
      return;
    }
    if (!checkMapping(n, path, {"preset", "mass", "radius", "arm_length", "inertia", "yaw_torque_coefficient",
                                "motor_thrust_min", "motor_thrust_max", "heading", "controller_mass"})) {
      return;
    }
    if (!n["preset"]) {
      error(n, child(path, "preset"), "missing: a vehicle mapping starts from a preset (" + join(Vehicle::presetNames()) + ")");
      return;
    }
    auto v = Vehicle::fromPreset(n["preset"].Scalar());
    if (!v) return preset_error(n["preset"], child(path, "preset"), n["preset"].Scalar());
    auto positive = [&](const char* key, double& target) {
      if (const YAML::Node x = n[key]) {
        if (auto val = numberAtLeast(x, child(path, key), 0.0, true)) target = *val;
      }
    };
    positive("mass", v->mass_kg);
    positive("radius", v->radius_m);
    positive("arm_length", v->arm_length_m);
    positive("yaw_torque_coefficient", v->yaw_torque_coefficient_m);
    positive("motor_thrust_max", v->motor_thrust_max_N);
    // What ctrlMel.mass / ctrlLee.mass are set to on board; absent: the firmware's CF_MASS.
    positive("controller_mass", v->controller_mass_kg);
    if (const YAML::Node x = n["motor_thrust_min"]) {
      if (auto val = numberAtLeast(x, child(path, "motor_thrust_min"), 0.0, false)) v->motor_thrust_min_N = *val;
    }
    if (const YAML::Node x = n["inertia"]) {
      if (auto j = vector3(x, child(path, "inertia"))) {
        if ((j->array() > 0).all()) v->inertia_kgm2 = *j;
        else error(x, child(path, "inertia"), "expected three positive numbers [Jxx, Jyy, Jzz] in kg m^2");
      }
    }
    if (const YAML::Node x = n["heading"]) {
      const std::optional<HeadingConvention> h = x.IsScalar() ? parseHeading(x.Scalar()) : std::nullopt;
      if (h) v->heading = *h;
      else error(x, child(path, "heading"), "expected firmware (x_C, as the Crazyflie flies: the default) or seed (the thesis' y_C)");
    }
    if (v->motor_thrust_min_N >= v->motor_thrust_max_N) {
      error(n, path, "motor_thrust_min (" + trim(v->motor_thrust_min_N) + " N) must be below motor_thrust_max (" +
                         trim(v->motor_thrust_max_N) + " N)");
    }
    if (4.0 * v->motor_thrust_max_N <= v->mass_kg * kGravity_mps2) {
      error(n, path, "four motors at motor_thrust_max give " + trim(4.0 * v->motor_thrust_max_N) +
                         " N, not enough to hover a mass of " + trim(v->mass_kg) + " kg (needs " +
                         trim(v->mass_kg * kGravity_mps2) + " N)");
    }
    m.vehicle = *v;
  }

  void limits(const YAML::Node& n, Mission& m) {
    const std::string path = "limits";
    if (!checkMapping(n, path, {"velocity", "acceleration", "roll_pitch_rate", "yaw_rate", "tilt", "motor_thrust_fraction"})) {
      return;
    }
    // Physical lower bounds, not just > 0: 1e-300 m/s broke the min-snap factorisation,
    // 1e-12 the compressed export and 1e-5 ran for minutes. Below these the flight is
    // days long or the vehicle cannot move at all (README, mission format).
    auto positive = [&](const char* key, double& target, double minimum, const char* unit) {
      if (const YAML::Node x = n[key]) {
        if (auto v = numberAtLeast(x, child(path, key), minimum, false, unit)) target = *v;
      }
    };
    positive("velocity", m.limits.velocity_mps, kMinVelocityLimit_mps, " m/s");
    positive("acceleration", m.limits.acceleration_mps2, kMinAccelerationLimit_mps2, " m/s^2");
    positive("roll_pitch_rate", m.limits.roll_pitch_rate_radps, kMinRateLimit_radps, " rad/s");
    positive("yaw_rate", m.limits.yaw_rate_radps, kMinRateLimit_radps, " rad/s");
    for (const char* key : {"roll_pitch_rate", "yaw_rate"}) {
      const YAML::Node x = n[key];
      double v = 0;
      // 30 rad/s is five turns a second, beyond any Crazyflie: likely degrees per second.
      if (x && x.IsScalar() && YAML::convert<double>::decode(x, v) && v > kRateLooksLikeDegrees_radps) {
        warning(x, child(path, key), trim(v) + " rad/s is more than " + trim(kRateLooksLikeDegrees_radps) +
                                         " rad/s: radians per second are expected (" + trim(v) + " deg/s would be " +
                                         trim(v * std::numbers::pi / 180) + " rad/s)");
      }
    }
    if (const YAML::Node x = n["tilt"]) {
      if (auto v = numberAtLeast(x, child(path, "tilt"), kMinTiltLimit_rad, false, " rad")) {
        if (*v >= std::numbers::pi / 2) error(x, child(path, "tilt"), "expected a tilt below pi/2 rad (90 degrees), got " + x.Scalar());
        else m.limits.tilt_rad = *v;
      }
    }
    if (const YAML::Node x = n["motor_thrust_fraction"]) {
      if (auto v = numberAtLeast(x, child(path, "motor_thrust_fraction"), 0.0, true)) {
        if (*v > 1.0) error(x, child(path, "motor_thrust_fraction"), "expected a fraction in (0, 1], got " + x.Scalar());
        else m.limits.motor_thrust_fraction = *v;
      }
    }
  }

  void workspace(const YAML::Node& n, Mission& m) {
    const std::string path = "workspace";
    if (!checkMapping(n, path, {"min", "max"})) return;
    std::optional<Eigen::Vector3d> lo, hi;
    if (n["min"]) lo = vector3(n["min"], child(path, "min")); else error(n, child(path, "min"), "missing: expected [x, y, z]");
    if (n["max"]) hi = vector3(n["max"], child(path, "max")); else error(n, child(path, "max"), "missing: expected [x, y, z]");
    if (!lo || !hi) return;
    if (!(lo->array() < hi->array()).all()) {
      error(n["max"], child(path, "max"), "every coordinate of max must be greater than min");
      return;
    }
    m.workspace = Workspace{*lo, *hi};
    workspace_node_ = n;
  }

  std::optional<Pose> pose(const YAML::Node& n, const std::string& path) {
    if (!checkMapping(n, path, {"position", "yaw"})) return std::nullopt;
    Pose p;
    bool ok = true;
    if (!n["position"]) {
      error(n, child(path, "position"), "missing: expected [x, y, z] in metres");
      ok = false;
    } else if (auto v = vector3(n["position"], child(path, "position"))) {
      p.position_W = *v;
      p.where = at(n["position"]);
    } else {
      ok = false;
    }
    if (n["yaw"]) {
      if (auto y = number(n["yaw"], child(path, "yaw"))) p.yaw_rad = radiansOrWarn(n["yaw"], child(path, "yaw"), *y); else ok = false;
    }
    if (!ok) return std::nullopt;
    return p;
  }

  void finish(const YAML::Node& n, Mission& m) {
    if (n.IsScalar()) {
      if (n.Scalar() == "start") m.finish.mode = FinishMode::kStart;
      else if (n.Scalar() == "last") m.finish.mode = FinishMode::kLast;
      else error(n, "finish", "expected 'start', 'last' or {position: [x, y, z], yaw: y}, got " + describe(n));
      return;
    }
    if (auto p = pose(n, "finish")) {
      m.finish.mode = FinishMode::kFixed;
      m.finish.pose = *p;
      finish_node_ = n["position"];
    }
  }

  // The unique, non-empty id at n["id"]; `ids` maps the ids read so far to where.
  std::optional<std::string> uniqueId(const YAML::Node& n, const std::string& path, std::map<std::string, std::string>& ids,
                                      const std::string& missing) {
    if (!n["id"]) {
      error(n, child(path, "id"), missing);
      return std::nullopt;
    }
    auto id = string(n["id"], child(path, "id"));
    if (!id) return std::nullopt;
    if (id->empty()) {
      error(n["id"], child(path, "id"), "expected a non-empty id");
      return std::nullopt;
    }
    if (auto [it, fresh] = ids.emplace(*id, path); !fresh) {
      error(n["id"], child(path, "id"), "duplicate id '" + *id + "' (first used by " + it->second + ")");
      return std::nullopt;
    }
    return id;
  }

  // n["priority"]: an integer >= 1, 1 when absent.
  std::optional<int> priorityAt(const YAML::Node& n, const std::string& path) {
    if (!n["priority"]) return 1;
    const auto pr = integer(n["priority"], child(path, "priority"));
    if (!pr) return std::nullopt;
    if (*pr < 1 || *pr > 1000000) {
      error(n["priority"], child(path, "priority"), "expected an integer >= 1, got " + n["priority"].Scalar());
      return std::nullopt;
    }
    return static_cast<int>(*pr);
  }

  void waypoints(const YAML::Node& n, Mission& m) {
    if (!n.IsSequence()) {
      error(n, "waypoints", "expected a list of waypoints, got " + describe(n));
      return;
    }
    if (n.size() == 0) error(n, "waypoints", "expected at least one waypoint");
    if (n.size() > Mission::kMaxWaypoints) {
      // Up front: the distance matrix alone would need n² doubles (80 GB at 100000).
      error(n, "waypoints", "expected at most " + std::to_string(Mission::kMaxWaypoints) + " waypoints (the largest mission cfplan plans), got " +
                                std::to_string(n.size()) + "; split the mission");
      return;
    }
    std::map<std::string, std::string> ids;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node w = n[i];
      const std::string path = index("waypoints", i);
      if (!checkMapping(w, path, {"id", "position", "priority", "yaw", "hold", "drone"})) continue;
      Waypoint wp;
      wp.where = at(w);
      bool ok = true;
      if (auto id = uniqueId(w, path, ids, "missing: every waypoint needs a unique id")) wp.id = *id; else ok = false;
      if (!w["position"]) {
        error(w, child(path, "position"), "missing: expected [x, y, z] in metres");
        ok = false;
      } else if (auto p = vector3(w["position"], child(path, "position"))) {
        wp.position_W = *p;
        waypoint_nodes_.push_back({w["position"], child(path, "position"), *p, "waypoint '" + wp.id + "'"});
      } else {
        ok = false;
      }
      if (auto pr = priorityAt(w, path)) wp.priority = *pr; else ok = false;
      if (w["yaw"]) {
        if (auto y = number(w["yaw"], child(path, "yaw"))) wp.yaw_rad = radiansOrWarn(w["yaw"], child(path, "yaw"), *y); else ok = false;
      }
      if (w["hold"]) {
        // 0 or at least 1 ms: the firmware tables store milliseconds (compressed) and float32
        // seconds, so a shorter hover piece is 0 there; at most a day.
        if (auto h = numberAtLeast(w["hold"], child(path, "hold"), 0.0, false, " s")) {
          if (*h != 0.0 && (*h < kMinHold_s || *h > kMaxDuration_s)) {
            error(w["hold"], child(path, "hold"), "expected 0 or a hold of " + trim(kMinHold_s) + " .. " + trim(kMaxDuration_s) +
                                                      " s, got " + w["hold"].Scalar());
            ok = false;
          } else {
            wp.hold_s = *h;
          }
        } else {
          ok = false;
        }
      }
      if (ok) m.waypoints.push_back(wp);
    }
  }

  // ---- legs (core/leg.hpp) ----

  // A positive number at key `key` of `n` (required unless `fallback` is given).
  std::optional<double> positiveAt(const YAML::Node& n, const std::string& path, const char* key, const char* unit,
                                   std::optional<double> fallback = std::nullopt) {
    if (!n[key]) {
      if (fallback) return fallback;
      error(n, child(path, key), std::string("missing: expected a number > 0") + unit);
      return std::nullopt;
    }
    return numberAtLeast(n[key], child(path, key), 0.0, true, unit);
  }

  std::optional<Eigen::Vector3d> pointAt(const YAML::Node& n, const std::string& path, const char* key) {
    if (!n[key]) {
      error(n, child(path, key), "missing: expected [x, y, z] in metres");
      return std::nullopt;
    }
    return vector3(n[key], child(path, key));
  }

  std::optional<double> yawAt(const YAML::Node& n, const std::string& path) {
    if (!n["yaw"]) return 0.0;
    auto y = number(n["yaw"], child(path, "yaw"));
    if (y) return radiansOrWarn(n["yaw"], child(path, "yaw"), *y);
    return std::nullopt;
  }

  // `from` and `to` of a line or sinusoid, at least 1 mm apart.
  bool endpoints(const YAML::Node& n, const std::string& path, Eigen::Vector3d& from, Eigen::Vector3d& to) {
    auto a = pointAt(n, path, "from"), b = pointAt(n, path, "to");
    if (!a || !b) return false;
    if ((*a - *b).norm() < 1e-3) {
      error(n["to"], child(path, "to"), "expected a point at least 1 mm from `from`, got the same point");
      return false;
    }
    from = *a;
    to = *b;
    return true;
  }

  std::optional<LegShape> legShape(const YAML::Node& n, const std::string& kind, const std::string& path) {
    if (kind == "line") {
      if (!checkMapping(n, path, {"from", "to", "speed", "yaw"})) return std::nullopt;
      LineShape l;
      const bool ends = endpoints(n, path, l.from_W, l.to_W);
      auto v = positiveAt(n, path, "speed", " m/s");
      auto y = yawAt(n, path);
      if (!ends || !v || !y) return std::nullopt;
      l.speed_mps = *v;
      l.yaw_rad = *y;
      return l;
    }
    if (kind == "orbit") {
      if (!checkMapping(n, path, {"center", "radius", "turns", "speed", "start_angle", "yaw"})) return std::nullopt;
      OrbitShape o;
      auto c = pointAt(n, path, "center");
      auto r = positiveAt(n, path, "radius", " m");
      auto v = positiveAt(n, path, "speed", " m/s");
      double turns = 1.0, start = 0.0;
      bool numbers_ok = true;
      if (n["turns"]) {
        const auto t = number(n["turns"], child(path, "turns"));
        if (t && (std::abs(*t) < 1e-3 || std::abs(*t) > 1000)) {
          error(n["turns"], child(path, "turns"), "expected a number of turns of 0.001 .. 1000 (negative: clockwise), got " + n["turns"].Scalar());
        }
        if (t && std::abs(*t) >= 1e-3 && std::abs(*t) <= 1000) turns = *t; else numbers_ok = false;
      }
      if (n["start_angle"]) {
        if (const auto a = number(n["start_angle"], child(path, "start_angle"))) start = *a; else numbers_ok = false;
      }
      bool yaw_ok = true;
      if (const YAML::Node y = n["yaw"]) {
        double value = 0;
        if (y.IsScalar() && y.Scalar() == "facing_center") o.yaw = OrbitYaw::kFacingCenter;
        else if (y.IsScalar() && y.Scalar() == "tangent") o.yaw = OrbitYaw::kTangent;
        else if (y.IsScalar() && y.Scalar() == "fixed") o.yaw = OrbitYaw::kFixed;
        else if (y.IsScalar() && y.Tag() != "!" && YAML::convert<double>::decode(y, value) && std::isfinite(value)) {
          o.yaw = OrbitYaw::kFixed;
          o.fixed_yaw_rad = radiansOrWarn(y, child(path, "yaw"), value);
        } else {
          error(y, child(path, "yaw"), "expected facing_center, tangent, fixed or a yaw in radians, got " + describe(y));
          yaw_ok = false;
        }
      }
      if (!c || !r || !v || !numbers_ok || !yaw_ok) return std::nullopt;
      o.center_W = *c;
      o.radius_m = *r;
      o.speed_mps = *v;
      o.turns = turns;
      o.start_angle_rad = start;
      return o;
    }
    if (kind == "figure8") {
      if (!checkMapping(n, path, {"center", "size", "period", "turns", "yaw"})) return std::nullopt;
      Figure8Shape f;
      auto c = pointAt(n, path, "center");
      auto size = positiveAt(n, path, "size", " m");
      auto period = positiveAt(n, path, "period", " s");
      auto turns = positiveAt(n, path, "turns", "", 1.0);
      auto y = yawAt(n, path);
      if (turns && *turns > 1000) {
        error(n["turns"], child(path, "turns"), "expected at most 1000 turns, got " + n["turns"].Scalar());
        turns.reset();
      }
      if (!c || !size || !period || !turns || !y) return std::nullopt;
      f.center_W = *c;
      f.size_m = *size;
      f.period_s = *period;
      f.turns = *turns;
      f.yaw_rad = *y;
      return f;
    }
    if (kind == "sinusoid") {
      if (!checkMapping(n, path, {"from", "to", "amplitude", "wavelength", "speed", "normal", "yaw"})) return std::nullopt;
      SinusoidShape w;
      const bool ends = endpoints(n, path, w.from_W, w.to_W);
      auto a = n["amplitude"] ? numberAtLeast(n["amplitude"], child(path, "amplitude"), 0.0, false, " m") : std::nullopt;
      if (!n["amplitude"]) error(n, child(path, "amplitude"), "missing: expected a number >= 0 m");
      auto lambda = positiveAt(n, path, "wavelength", " m");
      auto v = positiveAt(n, path, "speed", " m/s");
      auto y = yawAt(n, path);
      bool normal_ok = true;
      if (n["normal"]) {
        if (auto nv = vector3(n["normal"], child(path, "normal"))) {
          w.normal_W = *nv;
          if (ends && (nv->norm() < 1e-9 || nv->cross(w.to_W - w.from_W).norm() < 1e-9 * nv->norm() * (w.to_W - w.from_W).norm())) {
            error(n["normal"], child(path, "normal"), "expected a direction not along the line from `from` to `to`");
            normal_ok = false;
          }
        } else {
          normal_ok = false;
        }
      }
      if (!ends || !a || !lambda || !v || !y || !normal_ok) return std::nullopt;
      w.amplitude_m = *a;
      w.wavelength_m = *lambda;
      w.speed_mps = *v;
      w.yaw_rad = *y;
      return w;
    }
    // bezier
    if (!checkMapping(n, path, {"control_points", "duration", "speed", "yaw"})) return std::nullopt;
    BezierShape b;
    bool ok = true;
    const YAML::Node cp = n["control_points"];
    if (!cp) {
      error(n, child(path, "control_points"), "missing: expected 2 to 8 points [x, y, z] (degree 1 to 7)");
      ok = false;
    } else if (!cp.IsSequence() || cp.size() < 2 || cp.size() > 8) {
      error(cp, child(path, "control_points"), "expected a list of 2 to 8 points [x, y, z] (degree 1 to 7), got " +
                                                   (cp.IsSequence() ? "a list of " + std::to_string(cp.size()) : describe(cp)));
      ok = false;
    } else {
      for (std::size_t i = 0; i < cp.size(); ++i) {
        if (auto p = vector3(cp[i], index(child(path, "control_points"), i))) b.control_points_W.push_back(*p); else ok = false;
      }
    }
    if (n["duration"] && n["speed"]) {
      error(n["speed"], child(path, "speed"), "give either duration or speed, not both");
      ok = false;
    } else if (!n["duration"] && !n["speed"]) {
      error(n, child(path, "duration"), "missing: expected duration (s) or speed (m/s, the mean along the curve)");
      ok = false;
    } else if (n["duration"]) {
      if (auto d = numberAtLeast(n["duration"], child(path, "duration"), 0.0, true, " s")) b.duration_s = *d; else ok = false;
    } else if (auto v = numberAtLeast(n["speed"], child(path, "speed"), 0.0, true, " m/s"); v && ok) {
      const double length = bezierLength_m(b.control_points_W);
      if (!(length >= 1e-3)) {
        error(cp, child(path, "control_points"), "expected a curve at least 1 mm long to fly at a speed, got " + trim(length) + " m");
        ok = false;
      } else {
        b.duration_s = length / *v;
      }
    } else {
      ok = false;
    }
    if (ok && b.duration_s > kMaxDuration_s) {
      error(n, path, "the curve lasts " + trim(b.duration_s) + " s, more than " + trim(kMaxDuration_s) + " s");
      ok = false;
    }
    auto y = yawAt(n, path);
    if (!ok || !y) return std::nullopt;
    b.yaw_rad = *y;
    return b;
  }

  void legs(const YAML::Node& n, Mission& m) {
    if (!n.IsSequence()) {
      error(n, "legs", "expected a list of legs ({id, priority, direction, line | orbit | figure8 | sinusoid | bezier: {...}}), got " + describe(n));
      return;
    }
    if (n.size() + m.waypoints.size() > Mission::kMaxWaypoints) {
      error(n, "legs", "expected at most " + std::to_string(Mission::kMaxWaypoints) + " waypoints and legs together, got " +
                           std::to_string(n.size() + m.waypoints.size()));
      return;
    }
    std::map<std::string, std::string> ids;
    for (std::size_t i = 0; i < m.waypoints.size(); ++i) ids.emplace(m.waypoints[i].id, index("waypoints", i));
    const std::vector<std::string> kinds = {"line", "orbit", "figure8", "sinusoid", "bezier"};
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node l = n[i];
      const std::string path = index("legs", i);
      if (!checkMapping(l, path, {"id", "priority", "direction", "drone", "line", "orbit", "figure8", "sinusoid", "bezier"})) continue;
      Leg leg;
      leg.where = at(l);
      bool ok = true;
      if (auto id = uniqueId(l, path, ids, "missing: every leg needs an id, unique among waypoints and legs")) leg.id = *id; else ok = false;
      if (auto pr = priorityAt(l, path)) leg.priority = *pr; else ok = false;
      if (const YAML::Node d = l["direction"]) {
        if (d.IsScalar() && d.Scalar() == "fixed") leg.direction = LegDirection::kFixed;
        else if (d.IsScalar() && d.Scalar() == "either") leg.direction = LegDirection::kEither;
        else {
          error(d, child(path, "direction"), "expected fixed (flown as given) or either (may be flown reversed), got " + describe(d));
          ok = false;
        }
      }
      std::vector<std::string> given;
      for (const auto& k : kinds) {
        if (l[k]) given.push_back(k);
      }
      if (given.size() != 1) {
        error(l, path, given.empty() ? "missing: expected one shape, " + join(kinds)
                                     : "expected one shape, got " + std::to_string(given.size()) + ": " + join(given));
        continue;
      }
      auto shape = legShape(l[given.front()], given.front(), child(path, given.front()));
      if (!shape || !ok) continue;
      leg.shape = *shape;
      m.legs.push_back(std::move(leg));
    }
  }

  void obstacles(const YAML::Node& n, Mission& m, std::size_t& triangles) {
    if (!n.IsSequence()) {
      error(n, "obstacles", "expected a list of obstacles, got " + describe(n));
      return;
    }
    std::map<std::string, std::size_t> ids;
    const std::vector<std::string> kinds = {"mesh", "box", "sphere", "cylinder"};
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node o = n[i];
      const std::string path = index("obstacles", i);
      if (!o.IsMap()) {
        error(o, path, "expected a mapping with one of mesh, box, sphere or cylinder, got " + describe(o));
        continue;
      }
      std::vector<std::string> present;
      for (const auto& k : kinds) {
        if (o[k]) present.push_back(k);
      }
      const bool is_mesh = present.size() == 1 && present[0] == "mesh";
      std::vector<std::string> allowed = {"id", "mesh", "box", "sphere", "cylinder"};
      if (is_mesh) allowed.insert(allowed.end(), {"scale", "position", "rotation"});
      checkMapping(o, path, allowed);
      if (present.size() != 1) {
        error(o, path, present.empty() ? "expected one of mesh, box, sphere or cylinder"
                                       : "expected exactly one of mesh, box, sphere or cylinder, got " + join(present));
        continue;
      }
      Obstacle obstacle;
      obstacle.where = at(o);
      obstacle.id = path;
      if (o["id"]) {
        if (auto id = string(o["id"], child(path, "id"))) {
          obstacle.id = *id;
          if (auto [it, fresh] = ids.emplace(*id, i); !fresh) {
            error(o["id"], child(path, "id"), "duplicate id '" + *id + "' (first used by obstacles[" + std::to_string(it->second) + "])");
          }
        }
      }
      const std::string kind = present[0];
      const YAML::Node body = o[kind];
      const std::string bpath = child(path, kind);
      bool ok = true;
      auto need_vec = [&](const YAML::Node& parent, const char* key, const std::string& ppath, Eigen::Vector3d& target) {
        if (!parent[key]) {
          error(parent, child(ppath, key), "missing: expected [x, y, z]");
          ok = false;
        } else if (auto v = vector3(parent[key], child(ppath, key))) {
          target = *v;
        } else {
          ok = false;
        }
      };
      auto opt_vec = [&](const YAML::Node& parent, const char* key, const std::string& ppath, Eigen::Vector3d& target) {
        if (parent[key]) {
          if (auto v = vector3(parent[key], child(ppath, key))) target = *v; else ok = false;
        }
      };
      auto need_positive = [&](const YAML::Node& parent, const char* key, const std::string& ppath, double& target) {
        if (!parent[key]) {
          error(parent, child(ppath, key), "missing: expected a positive number in metres");
          ok = false;
        } else if (auto v = numberAtLeast(parent[key], child(ppath, key), 0.0, true, " m")) {
          target = *v;
        } else {
          ok = false;
        }
      };
      if (kind == "mesh") {
        MeshShape mesh;
        std::optional<Eigen::Vector3d> mesh_extent;  // of the file, before its scale
        auto file = string(body, bpath);
        if (file && std::any_of(file->begin(), file->end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; })) {
          // A NUL cut every message that names the path off at it, reason and all.
          error(body, bpath, "expected a file name, got one holding a control character (NUL, newline, tab, ...)");
          file.reset();
        }
        if (file) {
          fs::path p(*file);
          if (p.is_relative()) p = folder_ / p;
          mesh.path = p.lexically_normal().string();
          try {
            geometry::MeshReport report;
            geometry::TriangleMesh loaded = geometry::readMesh(mesh.path, &report);
            triangles += loaded.triangles.size();
            for (const auto& w : report.warnings) warning(body, bpath, w);
            if (!loaded.vertices.empty()) mesh_extent = loaded.boundsMax() - loaded.boundsMin();
          } catch (const Error& e) {
            error(body, bpath, e.what());
            ok = false;
          }
        } else {
          ok = false;
        }
        if (const YAML::Node s = o["scale"]) {
          if (s.IsSequence()) {
            if (auto v = vector3(s, child(path, "scale"))) {
              if ((v->array() > 0).all()) mesh.scale = *v;
              else { error(s, child(path, "scale"), "expected positive scale factors"); ok = false; }
            } else {
              ok = false;
            }
          } else if (auto v = numberAtLeast(s, child(path, "scale"), 0.0, true)) {
            mesh.scale = Eigen::Vector3d::Constant(*v);
          } else {
            ok = false;
          }
        }
        opt_vec(o, "position", path, mesh.position_W);
        opt_vec(o, "rotation", path, mesh.rotation_rpy);
        // CAD exports millimetres: a mesh tens of metres wide in a room is one (as a yaw of
        // 90 is degrees). A warning: the mission stays valid, the points inside it are errors.
        if (mesh_extent) {
          if (auto hint = geometry::millimetreMeshHint(mesh_extent->cwiseProduct(mesh.scale), m.workspace)) {
            warning(body, bpath, mesh.path + ": " + *hint);
          }
        }
        obstacle.shape = mesh;
      } else if (kind == "box") {
        BoxShape box;
        if (checkMapping(body, bpath, {"center", "size", "rotation"})) {
          need_vec(body, "center", bpath, box.center_W);
          need_vec(body, "size", bpath, box.size);
          if (ok && !(box.size.array() > 0).all()) {
            error(body["size"], child(bpath, "size"), "expected three positive edge lengths in metres");
            ok = false;
          }
          opt_vec(body, "rotation", bpath, box.rotation_rpy);
        } else {
          ok = false;
        }
        obstacle.shape = box;
      } else if (kind == "sphere") {
        SphereShape sphere;
        if (checkMapping(body, bpath, {"center", "radius"})) {
          need_vec(body, "center", bpath, sphere.center_W);
          need_positive(body, "radius", bpath, sphere.radius_m);
        } else {
          ok = false;
        }
        obstacle.shape = sphere;
      } else {
        CylinderShape cylinder;
        if (checkMapping(body, bpath, {"center", "radius", "height"})) {
          need_vec(body, "center", bpath, cylinder.center_W);
          need_positive(body, "radius", bpath, cylinder.radius_m);
          need_positive(body, "height", bpath, cylinder.height_m);
        } else {
          ok = false;
        }
        obstacle.shape = cylinder;
      }
      if (ok) m.obstacles.push_back(obstacle);
    }
  }

  void solver(const YAML::Node& n, Mission& m) {
    const std::string path = "solver";
    if (!checkMapping(n, path, {"seed", "order", "tsp", "trajectory"})) return;
    if (n["seed"]) {
      if (auto s = integer(n["seed"], child(path, "seed"))) {
        if (*s < 0) error(n["seed"], child(path, "seed"), "expected an integer >= 0, got " + n["seed"].Scalar());
        else m.solver.seed = static_cast<std::uint64_t>(*s);
      }
    }
    if (n["order"]) {
      const YAML::Node o = n["order"];
      if (o.IsScalar() && o.Scalar() == "optimize") m.solver.order = OrderMode::kOptimize;
      else if (o.IsScalar() && o.Scalar() == "as_given") m.solver.order = OrderMode::kAsGiven;
      else error(o, child(path, "order"), "expected 'optimize' or 'as_given', got " + describe(o));
    }
    if (const YAML::Node t = n["tsp"]) {
      const std::string tpath = child(path, "tsp");
      if (checkMapping(t, tpath, {"time_limit", "population", "max_generations", "stagnation_generations"})) {
        if (t["time_limit"]) {
          if (auto v = numberAtLeast(t["time_limit"], child(tpath, "time_limit"), kMinTimeLimit_s, false, " s")) {
            if (*v > kMaxDuration_s) error(t["time_limit"], child(tpath, "time_limit"), "expected at most " + trim(kMaxDuration_s) + " s (a day), got " + t["time_limit"].Scalar());
            else m.solver.tsp.time_limit_s = *v;
          }
        }
        auto count = [&](const char* key, int& target, long long minimum, long long maximum) {
          if (!t[key]) return;
          if (auto v = integer(t[key], child(tpath, key))) {
            if (*v < minimum || *v > maximum) {
              error(t[key], child(tpath, key), "expected an integer from " + std::to_string(minimum) + " to " + std::to_string(maximum) + ", got " + t[key].Scalar());
            } else {
              target = static_cast<int>(*v);
            }
          }
        };
        // The solver's own bounds, so that what validate accepts solve runs.
        count("population", m.solver.tsp.population, 2, TspSettings::kMaxPopulation);
        count("max_generations", m.solver.tsp.max_generations, 1, 100000000);
        count("stagnation_generations", m.solver.tsp.stagnation_generations, 1, 100000000);
      }
    }
    if (const YAML::Node t = n["trajectory"]) {
      const std::string tpath = child(path, "trajectory");
      if (checkMapping(t, tpath, {"objective", "backend", "time_weight", "time_limit", "max_iterations", "nlp_max_knots", "limit_margin"})) {
        if (const YAML::Node o = t["objective"]) {
          if (o.IsScalar() && o.Scalar() == "fastest") m.solver.trajectory.objective = TrajectoryObjective::kFastest;
          else if (o.IsScalar() && o.Scalar() == "weighted") m.solver.trajectory.objective = TrajectoryObjective::kWeighted;
          else error(o, child(tpath, "objective"), "expected 'fastest' or 'weighted', got " + describe(o));
        }
        if (const YAML::Node b = t["backend"]) {
          if (b.IsScalar() && b.Scalar() == "ipopt") m.solver.trajectory.backend = TrajectoryBackend::kIpopt;
          else if (b.IsScalar() && b.Scalar() == "nlopt") m.solver.trajectory.backend = TrajectoryBackend::kNlopt;
          else error(b, child(tpath, "backend"), "expected 'ipopt' or 'nlopt', got " + describe(b));
        }
        if (t["time_weight"]) {
          if (auto v = numberAtLeast(t["time_weight"], child(tpath, "time_weight"), 0.0, true)) m.solver.trajectory.time_weight = *v;
        }
        if (t["time_limit"]) {
          if (auto v = numberAtLeast(t["time_limit"], child(tpath, "time_limit"), kMinTimeLimit_s, false, " s")) {
            if (*v > kMaxDuration_s) error(t["time_limit"], child(tpath, "time_limit"), "expected at most " + trim(kMaxDuration_s) + " s (a day), got " + t["time_limit"].Scalar());
            else m.solver.trajectory.time_limit_s = *v;
          }
        }
        if (t["max_iterations"]) {
          if (auto v = integer(t["max_iterations"], child(tpath, "max_iterations"))) {
            if (*v < 1 || *v > 100000000) error(t["max_iterations"], child(tpath, "max_iterations"), "expected an integer >= 1");
            else m.solver.trajectory.max_iterations = static_cast<int>(*v);
          }
        }
        if (t["limit_margin"]) {
          if (auto v = numberAtLeast(t["limit_margin"], child(tpath, "limit_margin"), 0.0, false)) {
            if (*v >= 0.5) error(t["limit_margin"], child(tpath, "limit_margin"), "expected a fraction in [0, 0.5), got " + t["limit_margin"].Scalar());
            else m.solver.trajectory.limit_margin = *v;
          }
        }
        if (t["nlp_max_knots"]) {
          if (auto v = integer(t["nlp_max_knots"], child(tpath, "nlp_max_knots"))) {
            if (*v < 0 || *v > 100000) error(t["nlp_max_knots"], child(tpath, "nlp_max_knots"), "expected an integer >= 0");
            else m.solver.trajectory.nlp_max_knots = static_cast<int>(*v);
          }
        }
      }
    }
  }

  void output(const YAML::Node& n, Mission& m) {
    const std::string path = "output";
    if (!checkMapping(n, path, {"directory", "formats", "memory_bytes", "simulate", "firmware"})) return;
    if (const YAML::Node fw = n["firmware"]) firmwareTarget(fw, child(path, "firmware"), m);
    if (const YAML::Node sim = n["simulate"]) {
      // true / false only: a quoted or numeric value is a mistake worth naming.
      if (!sim.IsScalar() || sim.Tag() == "!" || (sim.Scalar() != "true" && sim.Scalar() != "false")) {
        error(sim, child(path, "simulate"), "expected true or false, got " + describe(sim));
      } else {
        m.output.simulate = sim.Scalar() == "true";
      }
    }
    if (n["directory"]) {
      if (auto d = string(n["directory"], child(path, "directory"))) {
        if (d->empty()) error(n["directory"], child(path, "directory"), "expected a non-empty folder name");
        else m.output.directory = *d;
      }
    }
    if (const YAML::Node f = n["formats"]) {
      const std::string fpath = child(path, "formats");
      if (!f.IsSequence()) {
        error(f, fpath, "expected a list of formats (poly4d, compressed, csv, json, header), got " + describe(f));
      } else {
        std::vector<OutputFormat> formats;
        m.output.report = false;  // a list names every output, the report included
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (f[i].IsScalar() && f[i].Scalar() == "report") {
            if (m.output.report) error(f[i], index(fpath, i), "format 'report' listed twice");
            m.output.report = true;
            continue;
          }
          auto parsed = f[i].IsScalar() ? parseOutputFormat(f[i].Scalar()) : std::nullopt;
          if (!parsed) {
            error(f[i], index(fpath, i), "unknown format " + describe(f[i]) + ", expected poly4d, compressed, csv, json, header or report");
          } else if (std::find(formats.begin(), formats.end(), *parsed) != formats.end()) {
            error(f[i], index(fpath, i), "format '" + f[i].Scalar() + "' listed twice");
          } else {
            formats.push_back(*parsed);
          }
        }
        m.output.formats = formats;
      }
    }
    if (n["memory_bytes"]) {
      if (auto b = integer(n["memory_bytes"], child(path, "memory_bytes"))) {
        // A flight longer than the memory is double-buffered: each half must hold a piece.
        if (*b < static_cast<long long>(OutputSettings::kMinMemoryBytes) || *b > static_cast<long long>(OutputSettings::kMaxMemoryBytes)) {
          error(n["memory_bytes"], child(path, "memory_bytes"),
                "expected an integer from 264 (two 132-byte poly4d pieces: one per half of the double buffer) to 1073741824, got " +
                    n["memory_bytes"].Scalar());
        } else {
          m.output.memory_bytes = static_cast<std::size_t>(*b);
        }
      }
    }
  }

  // output.firmware: a release such as "2025.02" (a YAML number 2025.02 reads the same).
  void firmwareTarget(const YAML::Node& n, const std::string& path, Mission& m) {
    const auto v = n.IsScalar() ? parseFirmwareVersion(n.Scalar()) : std::nullopt;
    if (!v) error(n, path, std::string("expected ") + kFirmwareVersionExpected + ", got " + describe(n));
    else m.output.firmware = *v;
  }

  // `fleet:` (issue 22) and the waypoints' `drone:` pins. Reads the drones after every other
  // section: a drone's vehicle starts from the mission's, its finish defaults to the mission's.
  void fleet(const YAML::Node& root, Mission& m) {
    const YAML::Node n = root["fleet"];
    if (!n) {
      for (const char* list : {"waypoints", "legs"}) {
        const YAML::Node ws = root[list];
        for (std::size_t i = 0; ws && ws.IsSequence() && i < ws.size(); ++i) {
          if (ws[i].IsMap() && ws[i]["drone"]) {
            error(ws[i]["drone"], child(index(list, i), "drone"),
                  std::string("pins the ") + (list[0] == 'w' ? "waypoint" : "leg") + " to a drone, but the mission has no fleet: section");
          }
        }
      }
      return;
    }
    const std::string path = "fleet";
    if (!checkMapping(n, path, {"separation", "objective", "drones"})) return;
    FleetSpec f;
    if (const YAML::Node s = n["separation"]) {
      const std::string spath = child(path, "separation");
      if (checkMapping(s, spath, {"radii", "margin"})) {
        if (s["radii"]) {
          if (auto r = vector3(s["radii"], child(spath, "radii"))) {
            if ((r->array() > 0).all()) f.radii_m = *r;
            else error(s["radii"], child(spath, "radii"), "expected three positive radii [rx, ry, rz] in metres");
          }
        }
        if (s["margin"]) {
          if (auto v = numberAtLeast(s["margin"], child(spath, "margin"), 0.0, false, " m")) f.margin_m = *v;
        }
      }
    }
    if (const YAML::Node o = n["objective"]) {
      if (o.IsScalar() && o.Scalar() == "makespan") f.objective = FleetObjective::kMakespan;
      else if (o.IsScalar() && o.Scalar() == "longest_route") f.objective = FleetObjective::kLongestRoute;
      else error(o, child(path, "objective"), "expected 'makespan' or 'longest_route', got " + describe(o));
    }
    const YAML::Node ds = n["drones"];
    const std::string dpath = child(path, "drones");
    if (!ds) {
      error(n, dpath, "missing: expected a list of drones [{id, start: {position: [x, y, z]}}, ...]");
    } else if (!ds.IsSequence() || ds.size() == 0) {
      error(ds, dpath, "expected a list of at least one drone, got " + describe(ds));
    } else {
      std::map<std::string, std::size_t> ids;
      for (std::size_t i = 0; i < ds.size(); ++i) {
        const YAML::Node d = ds[i];
        const std::string p = index(dpath, i);
        if (!checkMapping(d, p, {"id", "start", "finish", "group", "vehicle"})) continue;
        FleetDrone drone;
        drone.where = at(d);
        drone.finish = m.finish;
        drone.vehicle = m.vehicle;
        bool ok = true;
        if (!d["id"]) {
          error(d, child(p, "id"), "missing: every drone needs a unique id");
          ok = false;
        } else if (auto id = string(d["id"], child(p, "id")); id && !id->empty()) {
          drone.id = *id;
          if (auto [it, fresh] = ids.emplace(*id, i); !fresh) {
            error(d["id"], child(p, "id"), "duplicate drone id '" + *id + "' (first used by " + index(dpath, it->second) + ")");
            ok = false;
          }
        } else {
          if (id) error(d["id"], child(p, "id"), "expected a non-empty id");
          ok = false;
        }
        if (!d["start"]) {
          error(d, child(p, "start"), "missing: expected start: {position: [x, y, z], yaw: 0}");
          ok = false;
        } else if (auto s = pose(d["start"], child(p, "start"))) {
          drone.start = *s;
          fleetPoint(d["start"]["position"], child(child(p, "start"), "position"), s->position_W, "drone '" + drone.id + "' start", m);
        } else {
          ok = false;
        }
        if (const YAML::Node fin = d["finish"]) {
          if (fin.IsScalar() && (fin.Scalar() == "start" || fin.Scalar() == "last")) {
            drone.finish.mode = fin.Scalar() == "start" ? FinishMode::kStart : FinishMode::kLast;
          } else if (fin.IsScalar()) {
            error(fin, child(p, "finish"), "expected 'start', 'last' or {position: [x, y, z], yaw: y}, got " + describe(fin));
            ok = false;
          } else if (auto fp = pose(fin, child(p, "finish"))) {
            drone.finish.mode = FinishMode::kFixed;
            drone.finish.pose = *fp;
            fleetPoint(fin["position"], child(child(p, "finish"), "position"), fp->position_W, "drone '" + drone.id + "' finish", m);
          } else {
            ok = false;
          }
        }
        if (const YAML::Node g = d["group"]) {
          if (auto v = integer(g, child(p, "group"))) {
            if (*v < 1 || *v > 8) {
              error(g, child(p, "group"), "expected a group 1 .. 8 (the firmware's 8-bit group mask), got " + g.Scalar());
              ok = false;
            } else {
              drone.group = static_cast<int>(*v);
            }
          } else {
            ok = false;
          }
        }
        if (const YAML::Node v = d["vehicle"]) {
          if (!droneVehicle(root["vehicle"], v, child(p, "vehicle"), m, drone.vehicle)) ok = false;
        }
        if (ok) f.drones.push_back(std::move(drone));
      }
    }
    // Waypoints and legs pinned to a drone.
    for (const char* list : {"waypoints", "legs"}) {
      const YAML::Node ws = root[list];
      for (std::size_t i = 0; ws && ws.IsSequence() && i < ws.size(); ++i) {
        const YAML::Node w = ws[i];
        if (!w.IsMap() || !w["drone"]) continue;
        const std::string p = child(index(list, i), "drone");
        const auto id = string(w["drone"], p);
        if (!id) continue;
        if (!ids_contain(ds, *id)) {
          std::vector<std::string> known;
          for (std::size_t k = 0; ds && ds.IsSequence() && k < ds.size(); ++k) {
            if (ds[k].IsMap() && ds[k]["id"] && ds[k]["id"].IsScalar()) known.push_back(ds[k]["id"].Scalar());
          }
          error(w["drone"], p, "unknown drone id '" + *id + "'; fleet.drones has " + (known.empty() ? "none" : join(known)));
          continue;
        }
        if (w["id"] && w["id"].IsScalar()) {
          for (Waypoint& wp : m.waypoints) {
            if (wp.id == w["id"].Scalar()) wp.drone = *id;
          }
          for (Leg& leg : m.legs) {
            if (leg.id == w["id"].Scalar()) leg.drone = *id;
          }
        }
      }
    }
    // Pads closer than the separation: only `solve` refuses them (padConflicts), `order`
    // allocates anyway (mTSPLib's drones share one depot).
    for (const PadConflict& c : padConflicts(f)) {
      const FleetDrone& second = f.drones[c.second];
      diag_.warning(second.where, index(dpath, droneIndex(ds, second.id)) + (c.at_finish ? ".finish" : ".start"),
                    c.describe(f) + "; cfplan solve refuses this fleet (cfplan order allocates anyway)");
    }
    if (!root["start"] && !f.drones.empty()) {
      // Single-drone code paths (the summary, the world's start) see the first drone's pads.
      m.start = f.drones.front().start;
      m.finish = f.drones.front().finish;
    }
    m.fleet = std::move(f);
  }

  static bool ids_contain(const YAML::Node& ds, const std::string& id) {
    for (std::size_t k = 0; ds && ds.IsSequence() && k < ds.size(); ++k) {
      if (ds[k].IsMap() && ds[k]["id"] && ds[k]["id"].IsScalar() && ds[k]["id"].Scalar() == id) return true;
    }
    return false;
  }

  static std::size_t droneIndex(const YAML::Node& ds, const std::string& id) {
    for (std::size_t k = 0; ds && ds.IsSequence() && k < ds.size(); ++k) {
      if (ds[k].IsMap() && ds[k]["id"] && ds[k]["id"].IsScalar() && ds[k]["id"].Scalar() == id) return k;
    }
    return 0;
  }

  // A drone's pad: inside the workspace when there is one (as the mission's start).
  void fleetPoint(const YAML::Node& n, const std::string& path, const Eigen::Vector3d& p, const std::string& what, const Mission& m) {
    if (m.workspace && !m.workspace->contains(p)) {
      error(n, path, what + " at [" + trim(p.x()) + ", " + trim(p.y()) + ", " + trim(p.z()) + "] lies outside the workspace");
    }
  }

  // A drone's `vehicle:` is read as the top-level one; a mapping without `preset` starts from
  // the mission's vehicle (its preset and the keys the top level gives), then overrides.
  bool droneVehicle(const YAML::Node& top, const YAML::Node& n, const std::string& path, const Mission& m, Vehicle& out) {
    // (yaml-cpp nodes are references: assigning to one that refers to `n` would change `n`.)
    const bool merge = n.IsMap() && !n["preset"];
    YAML::Node merged(YAML::NodeType::Map);
    if (merge) {
      // The merged mapping refers to the original value nodes, which keep their lines.
      if (top && top.IsMap()) {
        for (auto it = top.begin(); it != top.end(); ++it) merged[it->first.Scalar()] = it->second;
      } else {
        merged["preset"] = m.vehicle.preset;
      }
      for (auto it = n.begin(); it != n.end(); ++it) merged[it->first.Scalar()] = it->second;
    }
    const YAML::Node v = merge ? merged : n;
    Diagnostics local;
    Reader sub(file_, local);
    Mission tmp;
    tmp.vehicle = m.vehicle;
    sub.vehicle(v, tmp);
    bool ok = true;
    for (Diagnostic d : local.items()) {
      if (d.key_path.rfind("vehicle", 0) == 0) d.key_path = path + d.key_path.substr(7);
      if (d.where.line <= 0 || (v.Mark().is_null() && d.where.line == 1 && d.where.column == 1)) d.where = at(n);  // merged keys have no line
      if (d.severity == Severity::kError) ok = false;
      diag_.add(d);
    }
    if (ok) out = tmp.vehicle;
    return ok;
  }

  // Rules that need several sections at once.
  void crossChecks(Mission& m) {
    if (!m.workspace) {
      // No room to check against: a point this far out is more likely millimetres or
      // centimetres than a flight of hundreds of metres.
      auto far = [&](const YAML::Node& n, const std::string& path, const Eigen::Vector3d& p) {
        if (p.cwiseAbs().maxCoeff() > kFarCoordinate_m) {
          warning(n, path, "a coordinate beyond " + trim(kFarCoordinate_m) + " m (" + trim(p.cwiseAbs().maxCoeff()) +
                               " m) and no workspace: positions are in metres (were these millimetres or centimetres?)");
        }
      };
      if (start_node_) far(start_node_, "start.position", m.start.position_W);
      if (finish_node_ && m.finish.mode == FinishMode::kFixed) far(finish_node_, "finish.position", m.finish.pose.position_W);
      for (const auto& w : waypoint_nodes_) far(w.node, w.path, w.position);
      return;
    }
    auto outside = [&](const YAML::Node& n, const std::string& path, const Eigen::Vector3d& p, const std::string& what) {
      if (!m.workspace->contains(p)) {
        error(n, path, what + " at [" + trim(p.x()) + ", " + trim(p.y()) + ", " + trim(p.z()) + "] lies outside the workspace [" +
                           trim(m.workspace->min_W.x()) + ", " + trim(m.workspace->min_W.y()) + ", " + trim(m.workspace->min_W.z()) +
                           "] .. [" + trim(m.workspace->max_W.x()) + ", " + trim(m.workspace->max_W.y()) + ", " +
                           trim(m.workspace->max_W.z()) + "]");
      }
    };
    if (start_node_) outside(start_node_, "start.position", m.start.position_W, "the start");
    if (finish_node_ && m.finish.mode == FinishMode::kFixed) outside(finish_node_, "finish.position", m.finish.pose.position_W, "the finish");
    for (const auto& w : waypoint_nodes_) outside(w.node, w.path, w.position, w.what);

    // The faces are surfaces: the vehicle keeps radius + clearance from them. Waypoints
    // must have that room; the start and the finish may be nearer (a pad on the floor),
    // the flight then leaves and reaches them along the face's normal.
    const double margin = m.requiredClearance_m();
    const Workspace interior = m.workspace->shrunk(margin);
    const std::string need = "the vehicle keeps radius " + trim(m.vehicle.radius_m) + " m + clearance " + trim(m.clearance_m) +
                             " m = " + trim(margin) + " m from every face";
    for (int k = 0; k < 3; ++k) {
      if (interior.min_W[k] > interior.max_W[k]) {
        error(workspace_node_, "workspace", std::string("the workspace is ") + trim(m.workspace->max_W[k] - m.workspace->min_W[k]) +
                                                " m along " + "xyz"[k] + ", too small for the vehicle: " + need);
        return;
      }
    }
    for (const auto& w : waypoint_nodes_) {
      if (!m.workspace->contains(w.position)) continue;  // reported above
      for (int k = 0; k < 3; ++k) {
        for (bool max_side : {false, true}) {
          const double gap = max_side ? m.workspace->max_W[k] - w.position[k] : w.position[k] - m.workspace->min_W[k];
          if (gap >= margin) continue;
          error(w.node, w.path, w.what + " is " + trim(gap) + " m from the workspace's " + faceName(k, max_side) + " at " +
                                    trim(max_side ? m.workspace->max_W[k] : m.workspace->min_W[k]) + " m; " + need +
                                    " (only the start and the finish may be nearer: take-off and landing)");
        }
      }
    }
  }

  std::optional<Mission> read(const YAML::Node& root, std::size_t& triangles) {
    if (!root.IsMap()) {
      error(root, "", "expected a mission mapping (cfplan: 1, start, waypoints, ...), got " + describe(root));
      return std::nullopt;
    }
    checkMapping(root, "", {"cfplan", "name", "vehicle", "limits", "workspace", "clearance", "start", "finish", "waypoints",
                            "legs", "obstacles", "solver", "output", "fleet"});
    Mission m;
    m.file = file_;
    m.vehicle = *Vehicle::fromPreset("cf21");
    if (!root["cfplan"]) {
      error(root, "cfplan", "missing: the format version line 'cfplan: 1' is required");
    } else if (auto v = integer(root["cfplan"], "cfplan"); v && *v != 1) {
      error(root["cfplan"], "cfplan", "unsupported format version " + root["cfplan"].Scalar() + ", this cfplan reads version 1");
    }
    if (root["name"]) {
      if (auto s = string(root["name"], "name")) m.name = *s;
    }
    if (m.name.empty()) m.name = fs::path(file_).stem().string();
    if (root["vehicle"]) vehicle(root["vehicle"], m);
    if (root["limits"]) limits(root["limits"], m);
    if (root["workspace"]) workspace(root["workspace"], m);
    if (root["clearance"]) {
      if (auto c = numberAtLeast(root["clearance"], "clearance", 0.0, false, " m")) m.clearance_m = *c;
    }
    if (!root["start"]) {
      // A fleet's drones have their own starts.
      if (!root["fleet"]) error(root, "start", "missing: expected start: {position: [x, y, z], yaw: 0}");
    } else if (auto p = pose(root["start"], "start")) {
      m.start = *p;
      start_node_ = root["start"]["position"];
    }
    if (root["finish"]) finish(root["finish"], m);
    // Legs may stand in for waypoints: a mission flies at least one of either.
    const bool has_legs = root["legs"] && root["legs"].IsSequence() && root["legs"].size() > 0;
    if (!root["waypoints"]) {
      if (!has_legs) error(root, "waypoints", "missing: expected a list of waypoints (or of legs)");
    } else if (!(has_legs && root["waypoints"].IsSequence() && root["waypoints"].size() == 0)) {
      waypoints(root["waypoints"], m);
    }
    if (root["legs"] && !root["legs"].IsNull()) legs(root["legs"], m);
    if (root["obstacles"] && !root["obstacles"].IsNull()) obstacles(root["obstacles"], m, triangles);
    if (root["solver"]) solver(root["solver"], m);
    if (root["output"]) output(root["output"], m);
    fleet(root, m);
    crossChecks(m);
    if (diag_.hasErrors()) return std::nullopt;
    return m;
  }

 private:
  struct PointNode {
    YAML::Node node;
    std::string path;
    Eigen::Vector3d position;
    std::string what;
  };
  std::string file_;
  fs::path folder_;
  Diagnostics& diag_;
  YAML::Node start_node_;
  YAML::Node finish_node_;
  YAML::Node workspace_node_;
  std::vector<PointNode> waypoint_nodes_;
};

}  // namespace

MissionReadResult parseMission(const std::string& text, const std::string& path) {
  MissionReadResult result;
  // YAML is UTF-8 text; yaml-cpp passes invalid bytes through to names, ids and keys, where
  // they broke every JSON document that echoes them (nlohmann type_error.316, exit 70).
  if (const auto bad = firstInvalidUtf8(text)) {
    const std::size_t line_start = text.rfind('\n', *bad);  // text[*bad] >= 0x80 is no newline
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(*bad), '\n');
    const std::size_t column = line_start == std::string::npos ? *bad + 1 : *bad - line_start;
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[*bad])));
    result.diagnostics.error({path, static_cast<int>(line), static_cast<int>(column)}, "", std::string("invalid UTF-8 (byte ") + hex + "): a mission file must be UTF-8 text");
    return result;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
    // A second document (after `---`, or text after `...`) would be ignored, errors and all.
    // (Not YAML::LoadAll: on some malformed streams it never returns.)
    if (const std::optional<YAML::Mark> second = secondDocument(text)) {
      result.diagnostics.error({path, second->line + 1, second->column + 1}, "",
                               "a second YAML document: a mission file holds one (remove the '---' or the text after '...')");
      return result;
    }
  } catch (const YAML::ParserException& e) {
    result.diagnostics.error({path, e.mark.line + 1, e.mark.column + 1}, "", "not valid YAML: " + e.msg);
    return result;
  } catch (const YAML::Exception& e) {
    result.diagnostics.error({path, 0, 0}, "", std::string("not valid YAML: ") + e.what());
    return result;
  }
  try {
    Reader reader(path, result.diagnostics);
    result.mission = reader.read(root, result.mesh_triangles);
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws on some malformed structures (e.g. aliases to nowhere).
    result.diagnostics.error({path, e.mark.line + 1, e.mark.column + 1}, "", std::string("cannot read: ") + e.what());
    result.mission.reset();
  }
  return result;
}

MissionReadResult readMission(const std::string& path) {
  std::string text;
  try {
    text = readFile(path);
  } catch (const Error& e) {
    MissionReadResult result;
    std::string why = e.what();
    if (why.rfind(path + ": ", 0) == 0) why = why.substr(path.size() + 2);  // the location already names the file
    result.diagnostics.error({path, 0, 0}, "", why);
    return result;
  }
  return parseMission(text, path);
}

Mission loadMissionOrThrow(const std::string& path) {
  MissionReadResult r = readMission(path);
  if (!r.mission) throw InputError(r.diagnostics.format());
  return *r.mission;
}

}  // namespace cfplan::cli
