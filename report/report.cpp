#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/flatness.hpp"
#include "report/embedded_js.hpp"

namespace cfplan::report {

namespace {

// The decimals a step's multiples need: 2.5 needs 1, 0.25 needs 2, 20 needs none.
int decimalsOf(double step) {
  step = std::abs(step);
  int d = 0;
  while (d < 17) {
    const double scaled = step * std::pow(10.0, d);
    if (std::round(scaled) >= 1.0 && std::abs(scaled - std::round(scaled)) <= 1e-6 * scaled) break;
    ++d;
  }
  return d;
}

// k steps, as the decimal the label shows: 3 * 0.1 is 0.3, not 0.30000000000000004.
double multiple(double k, double step, int decimals) {
  const double v = k * step;
  if (!(std::abs(v) < 1e15)) return v;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const double clean = std::strtod(buf, nullptr);
  return clean == 0.0 ? 0.0 : clean;  // never -0
}

}  // namespace

Ticks niceTicks(double lo, double hi, int max_ticks) {
  Ticks out;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return out;
  if (hi < lo) std::swap(lo, hi);
  max_ticks = std::max(max_ticks, 2);
  if (!(hi - lo > 1e-12 * std::max(1.0, std::abs(lo)))) {  // one value: a unit around it
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / (max_ticks - 1);
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  // base <= raw < 10 base: a step of 10 base gives fewer than max_ticks values.
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    const double step = m * base;
    const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
    if (last - first + 1 > max_ticks && m < 10.0) continue;
    out.step = step;
    const int decimals = decimalsOf(step);
    for (double k = first; k <= last; k += 1.0) out.values.push_back(multiple(k, step, decimals));
    break;
  }
  return out;
}

std::string tickLabel(double value, double step) {
  const int decimals = decimalsOf(step);
  char buf[64];
  if (!(std::abs(value) < 1e15)) std::snprintf(buf, sizeof buf, "%g", value);
  else std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // "-0.0" is "0.0"
  return s;
}

const std::vector<Meaning>& meanings() {
  // Okabe & Ito's colours for the waypoints and markers; the rest from Paul Tol's schemes.
  static const std::vector<Meaning> all{
      {"waypoint_1", "waypoint, priority 1", "#0072B2"},
      {"waypoint_2", "waypoint, priority 2", "#56B4E9"},
      {"waypoint_3", "waypoint, priority 3", "#009E73"},
      {"waypoint_4", "waypoint, priority 4 or later", "#332288"},
      {"start", "start", "#000000"},
      {"finish", "finish", "#994F00"},
      {"violation", "violation (where a limit is exceeded)", "#D7191C"},
      {"min_clearance", "minimum clearance", "#E69F00"},
      {"closest_approach", "closest approach of two drones", "#CC79A7"},
      {"blob", "blob hand-over", "#882255"},
      {"position", "position at the slider's time", "#FFFFFF"},
  };
  return all;
}

std::string meaningColour(const std::string& key) {
  for (const Meaning& m : meanings()) {
    if (m.key == key) return m.colour;
  }
  return "#000000";
}

std::string priorityKey(int priority) { return "waypoint_" + std::to_string(std::clamp(priority, 1, 4)); }

std::string trajectoryColour(std::size_t index) {
  static const char* const colours[] = {"#4477AA", "#228833", "#AA3377", "#66CCEE", "#CCBB44", "#777777", "#EE8866", "#44BB99"};
  return colours[index % (sizeof colours / sizeof colours[0])];
}

namespace {
// Anchors of a viridis-like map, interpolated linearly in RGB.
constexpr std::array<std::array<int, 3>, 5> kSpeedStops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
}  // namespace

std::string speedColour(double fraction) {
  if (!std::isfinite(fraction)) fraction = 0.0;
  const double f = std::clamp(fraction, 0.0, 1.0) * (kSpeedStops.size() - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(f), kSpeedStops.size() - 2);
  const double u = f - static_cast<double>(k);
  char buf[16];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(kSpeedStops[k][static_cast<std::size_t>(c)] * (1 - u) + kSpeedStops[k + 1][static_cast<std::size_t>(c)] * u));
  }
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", rgb[0], rgb[1], rgb[2]);
  return buf;
}

namespace {

using Json = nlohmann::ordered_json;

// Short numbers keep the SVG paths small; 4 significant digits is finer than a pixel.
std::string num(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Times the page computes with (the slider's end, a profile's time axis): to the microsecond.
std::string precise(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string escapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Which trajectory a profile belongs to: the page's slider moves a cursor across it.
struct CursorSlot {
  std::size_t item = 0;
};

struct Series {
  std::string name;
  std::string colour;
  std::vector<std::pair<double, double>> points;  // (t, value)
  bool dashed = false;
};

struct Peak {
  double t = 0.0, value = 0.0;
  std::string label;
  std::string colour = "#000000";
};

struct Chart {
  std::string key;    // "speed", "x", ...: charts of several files are merged by it
  std::string title;
  std::string unit;
  std::vector<Series> series;
  std::optional<double> upper, lower;  // the limits
  std::vector<Peak> peaks;             // the certified peaks
  bool legend = false;                 // name the series (x, y, z; M1..M4)
};

// A value's estimated width in the SVG's 10-11 px sans-serif, for laying out legends.
double textWidth(const std::string& s, double px) { return 0.58 * px * static_cast<double>(s.size()); }

// One profile against its limits, as an SVG element of the given size: round ticks on both
// axes, "time (s)" below, the quantity and its unit beside the value axis. With a cursor
// slot, the page moves a vertical cursor across it (data-x0/x1: the time axis in pixels).
std::string chartSvg(const Chart& c, double width, double height, std::optional<CursorSlot> cursor = std::nullopt) {
  const double left = 58, right = 12, top = 24, bottom = 34;
  double t_max = 0.0, y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
  for (const auto& s : c.series) {
    for (const auto& [t, y] : s.points) {
      t_max = std::max(t_max, t);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
  }
  if (!std::isfinite(y_lo)) y_lo = y_hi = 0.0;
  if (c.upper) y_hi = std::max(y_hi, *c.upper);
  if (c.lower) y_lo = std::min(y_lo, *c.lower);
  // Magnitudes start at zero; signed quantities (x, y, z, yaw) keep their own range.
  if (c.key != "x" && c.key != "y" && c.key != "z" && c.key != "position" && c.key != "yaw") y_lo = std::min(y_lo, 0.0);
  if (!(y_hi - y_lo > 1e-9)) {
    y_lo -= 0.5;
    y_hi += 0.5;
  }
  const Ticks yt = niceTicks(y_lo, y_hi, 6);
  y_lo = std::floor(y_lo / yt.step + 1e-9) * yt.step;  // the axis ends on ticks
  y_hi = std::ceil(y_hi / yt.step - 1e-9) * yt.step;
  const Ticks ys = niceTicks(y_lo, y_hi, 7);
  if (!(t_max > 0)) t_max = 1.0;
  const Ticks ts = niceTicks(0.0, t_max, 8);
  const double x0 = left, x1 = width - right, py0 = top, py1 = height - bottom;
  auto X = [&](double t) { return x0 + (x1 - x0) * t / t_max; };
  auto Y = [&](double y) { return py0 + (py1 - py0) * (y_hi - y) / (y_hi - y_lo); };
  std::ostringstream o;
  o << "<svg class=\"profile\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
    << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\" data-chart=\"" << escapeXml(c.key) << "\"";
  if (cursor) o << " data-item=\"" << cursor->item << "\" data-x0=\"" << num(x0) << "\" data-x1=\"" << num(x1) << "\" data-t1=\"" << precise(t_max) << "\"";
  o << " font-family=\"sans-serif\">";
  o << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height) << "\" fill=\"#fff\"/>";
  o << "<text x=\"" << num(left) << "\" y=\"15\" font-size=\"12\" font-weight=\"bold\">" << escapeXml(c.title) << "</text>";
  for (double y : ys.values) {
    o << "<line x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(Y(y)) << "\" y2=\"" << num(Y(y))
      << "\" stroke=\"#e8e8e8\"/><text class=\"tick\" x=\"" << num(x0 - 4) << "\" y=\"" << num(Y(y) + 3.5)
      << "\" font-size=\"10\" text-anchor=\"end\">" << tickLabel(y, ys.step) << "</text>";
  }
  for (double t : ts.values) {
    o << "<line x1=\"" << num(X(t)) << "\" x2=\"" << num(X(t)) << "\" y1=\"" << num(py0) << "\" y2=\"" << num(py1 + 3)
      << "\" stroke=\"#e8e8e8\"/><text class=\"tick\" x=\"" << num(X(t)) << "\" y=\"" << num(py1 + 14)
      << "\" font-size=\"10\" text-anchor=\"middle\">" << tickLabel(t, ts.step) << "</text>";
  }
  o << "<rect x=\"" << num(x0) << "\" y=\"" << num(py0) << "\" width=\"" << num(x1 - x0) << "\" height=\"" << num(py1 - py0)
    << "\" fill=\"none\" stroke=\"#999\"/>";
  o << "<text class=\"axis-label\" x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(height - 4) << "\" font-size=\"10\" text-anchor=\"middle\">time (s)</text>";
  o << "<text class=\"axis-label\" transform=\"translate(12," << num((py0 + py1) / 2) << ") rotate(-90)\" font-size=\"10\" text-anchor=\"middle\">"
    << escapeXml(c.key == "position" ? "position" : c.key) << " (" << escapeXml(c.unit) << ")</text>";
  auto limitLine = [&](double y, const char* what) {
    o << "<line class=\"limit\" x1=\"" << num(x0) << "\" x2=\"" << num(x1) << "\" y1=\"" << num(Y(y)) << "\" y2=\"" << num(Y(y))
      << "\" stroke=\"#333\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"><title>" << what << " " << num(y) << " " << escapeXml(c.unit)
      << "</title></line>";
  };
  if (c.upper) limitLine(*c.upper, "limit");
  if (c.lower) limitLine(*c.lower, "lower limit");
  for (const auto& s : c.series) {
    if (s.points.empty()) continue;
    o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.4\"" << (s.dashed ? " stroke-dasharray=\"4 2\"" : "")
      << " points=\"";
    for (const auto& [t, y] : s.points) o << num(X(t)) << "," << num(Y(y)) << " ";
    o << "\"><title>" << escapeXml(s.name) << "</title></polyline>";
  }
  for (const Peak& p : c.peaks) {
    o << "<circle class=\"peak\" cx=\"" << num(X(p.t)) << "\" cy=\"" << num(Y(p.value)) << "\" r=\"3.5\" fill=\"none\" stroke=\"" << p.colour
      << "\" stroke-width=\"1.5\"><title>" << escapeXml(p.label) << "</title></circle>";
  }
  if (c.legend && c.series.size() > 1) {
    double x = x1 - 4;
    for (auto it = c.series.rbegin(); it != c.series.rend(); ++it) x -= 22 + textWidth(it->name, 10);
    for (const auto& s : c.series) {
      o << "<g class=\"series-legend\"><line x1=\"" << num(x) << "\" x2=\"" << num(x + 14) << "\" y1=\"11\" y2=\"11\" stroke=\"" << s.colour
        << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"4 2\"" : "") << "/><text x=\"" << num(x + 17) << "\" y=\"15\" font-size=\"10\">"
        << escapeXml(s.name) << "</text></g>";
      x += 22 + textWidth(s.name, 10);
    }
  }
  if (cursor) {
    o << "<line class=\"cursor\" x1=\"" << num(x0) << "\" x2=\"" << num(x0) << "\" y1=\"" << num(py0) << "\" y2=\"" << num(py1)
      << "\" stroke=\"#000\" stroke-width=\"1\" visibility=\"hidden\"/>";
  }
  o << "</svg>";
  return o.str();
}

const LimitCheck* findCheck(const FeasibilityReport& r, const std::string& name) { return r.find(name); }

// The profiles of one trajectory, sampled densely through the flatness map. `several`: the
// charts of one file among several (merged by key, a colour a file): x, y and z each get a
// chart of their own, and the four motors become the largest and the smallest.
std::vector<Chart> profiles(const Item& item, const Vehicle& vehicle, const Limits& limits, bool several = false) {
  const Trajectory& tr = item.trajectory;
  const double T = tr.duration_s();
  const int n = std::clamp(static_cast<int>(T * 40.0), 200, 1200);
  const char* blue = "#0072B2";
  Series speed{"speed", blue, {}}, accel{"acceleration", blue, {}}, tilt{"tilt", blue, {}};
  Series rp{"roll/pitch rate", blue, {}}, yaw_rate{"yaw rate", blue, {}}, yaw{"yaw", blue, {}};
  std::array<Series, 3> axes{Series{"x", "#D55E00", {}}, Series{"y", "#009E73", {}}, Series{"z", "#0072B2", {}}};
  std::array<Series, 4> motors{Series{"M1", "#0072B2", {}}, Series{"M2", "#E69F00", {}}, Series{"M3", "#009E73", {}},
                               Series{"M4", "#CC79A7", {}}};
  Series motor_max{"largest motor", blue, {}}, motor_min{"smallest motor", blue, {}, true};
  for (int k = 0; k <= n && !tr.empty(); ++k) {
    const double t = T * k / n;
    const FlatState s = tr.state(t);
    for (int a = 0; a < 3; ++a) axes[static_cast<std::size_t>(a)].points.emplace_back(t, s.position_W[a]);
    yaw.points.emplace_back(t, s.yaw_rad);
    speed.points.emplace_back(t, s.velocity_W.norm());
    accel.points.emplace_back(t, s.acceleration_W.norm());
    const FlatnessOutputs f = flatnessMap(s, vehicle);
    if (!f.defined) continue;
    tilt.points.emplace_back(t, f.tilt_rad);
    rp.points.emplace_back(t, std::hypot(f.omega_B.x(), f.omega_B.y()));
    yaw_rate.points.emplace_back(t, std::abs(f.omega_B.z()));
    double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
    for (int m = 0; m < 4; ++m) {
      motors[static_cast<std::size_t>(m)].points.emplace_back(t, f.motor_thrust_N[m]);
      hi = std::max(hi, f.motor_thrust_N[m]);
      lo = std::min(lo, f.motor_thrust_N[m]);
    }
    motor_max.points.emplace_back(t, hi);
    motor_min.points.emplace_back(t, lo);
  }
  std::vector<Chart> charts;
  auto add = [&](const std::string& key, const std::string& title, const std::string& unit, std::vector<Series> series,
                 std::optional<double> upper, std::optional<double> lower, const std::string& check) {
    Chart c{key, title, unit, std::move(series), upper, lower, {}, !several};
    if (const LimitCheck* chk = findCheck(item.report, check)) {
      c.peaks.push_back({chk->time_s, chk->attained,
                         check + ": certified " + std::string(chk->lowerBound() ? ">= " : "<= ") + num(chk->peak) + " " + chk->unit + ", limit " +
                             num(chk->limit) + " (" + verdictName(chk->verdict) + ")"});
    }
    charts.push_back(std::move(c));
  };
  if (several) {
    for (std::size_t a = 0; a < 3; ++a) add(axes[a].name, axes[a].name, "m", {axes[a]}, std::nullopt, std::nullopt, "");
  } else {
    add("position", "position x, y, z", "m", {axes.begin(), axes.end()}, std::nullopt, std::nullopt, "");
  }
  add("yaw", "yaw", "rad", {yaw}, std::nullopt, std::nullopt, "");
  add("speed", "speed", "m/s", {speed}, limits.velocity_mps, std::nullopt, "velocity");
  add("acceleration", "acceleration", "m/s^2", {accel}, limits.acceleration_mps2, std::nullopt, "acceleration");
  add("tilt", "tilt", "rad", {tilt}, limits.tilt_rad, std::nullopt, "tilt");
  add("roll/pitch rate", "roll/pitch rate", "rad/s", {rp}, limits.roll_pitch_rate_radps, std::nullopt, "roll_pitch_rate");
  add("yaw rate", "yaw rate (" + std::string(headingName(vehicle.heading)) + " heading)", "rad/s", {yaw_rate}, limits.yaw_rate_radps,
      std::nullopt, "yaw_rate");
  add("motor thrust", "motor thrusts", "N", several ? std::vector<Series>{motor_max, motor_min} : std::vector<Series>{motors.begin(), motors.end()},
      limits.motor_thrust_fraction * vehicle.motor_thrust_max_N, vehicle.motor_thrust_min_N, "motor_thrust_max");
  if (!item.clearance_profile.empty()) {
    Series cl{"clearance", blue, item.clearance_profile};
    Chart c{"clearance", "clearance (vehicle surface to obstacle)", "m", {cl}, std::nullopt, item.required_clearance_m, {}, false};
    if (const LimitCheck* chk = findCheck(item.report, "clearance")) {
      c.peaks.push_back({chk->time_s, chk->attained - vehicle.radius_m,
                         "clearance: certified >= " + num(chk->peak - vehicle.radius_m) + " m (" + verdictName(chk->verdict) + ")"});
    }
    charts.push_back(std::move(c));
  }
  return charts;
}

// The charts of several files merged by key, each file in its colour (the first file's limits).
std::vector<Chart> mergedProfiles(const ReportInput& in) {
  std::vector<Chart> merged;
  for (std::size_t i = 0; i < in.items.size(); ++i) {
    const Item& item = in.items[i];
    if (item.trajectory.empty()) continue;
    const std::string colour = trajectoryColour(i);
    for (Chart& c : profiles(item, item.vehicle.value_or(in.vehicle), item.limits.value_or(in.limits), true)) {
      for (Series& s : c.series) {
        s.colour = colour;
        s.name = item.label + ": " + s.name;
      }
      for (Peak& p : c.peaks) {
        p.colour = colour;
        p.label = item.label + ": " + p.label;
      }
      auto it = std::find_if(merged.begin(), merged.end(), [&](const Chart& m) { return m.key == c.key; });
      if (it == merged.end()) {
        merged.push_back(std::move(c));
      } else {
        for (Series& s : c.series) it->series.push_back(std::move(s));
        for (Peak& p : c.peaks) it->peaks.push_back(std::move(p));
      }
    }
  }
  return merged;
}

Json checkJson(const LimitCheck& c) {
  return {{"name", c.name}, {"verdict", verdictName(c.verdict)}, {"peak", c.peak},    {"attained", c.attained},
          {"limit", c.limit}, {"time_s", c.time_s},               {"segment", c.segment}, {"unit", c.unit}};
}

// The markers of an item: its own, the witness of every violation, and blob hand-overs.
std::vector<Marker> markersOf(const Item& item) {
  std::vector<Marker> out = item.markers;
  for (const auto& c : item.report.checks) {
    if (c.verdict != Verdict::kViolated || item.trajectory.empty()) continue;
    const double t = std::clamp(c.time_s, 0.0, item.trajectory.duration_s());
    out.push_back({"violation", c.name + " " + num(c.attained) + " " + c.unit + " (limit " + num(c.limit) + ")", t,
                   item.trajectory.state(t).position_W});
  }
  for (std::size_t k = 1; k < item.blob_starts_s.size(); ++k) {
    const double t = std::clamp(item.blob_starts_s[k], 0.0, item.trajectory.duration_s());
    out.push_back({"blob", "blob " + std::to_string(k) + " starts", t, item.trajectory.state(t).position_W});
  }
  return out;
}

Json sceneJson(const Scene& s) {
  Json m;
  m["name"] = s.mission_name;
  m["workspace"] = s.workspace ? Json{{"min", vec(s.workspace->min_W)}, {"max", vec(s.workspace->max_W)}} : Json(nullptr);
  m["start"] = s.start_W ? vec(*s.start_W) : Json(nullptr);
  m["finish"] = s.finish_W ? vec(*s.finish_W) : Json(nullptr);
  Json wps = Json::array();
  for (const auto& w : s.waypoints) wps.push_back({{"id", w.id}, {"position", vec(w.position_W)}, {"priority", w.priority}});
  m["waypoints"] = wps;
  m["order"] = s.order;
  Json route = Json::array();
  for (const auto& p : s.route_W) route.push_back(vec(p));
  m["route"] = route;
  Json legs = Json::array();
  for (const auto& l : s.legs) {
    Json exact = Json::array();
    for (const auto& p : l.exact_W) exact.push_back(vec(p));
    legs.push_back({{"id", l.id}, {"kind", l.kind}, {"exact", exact}, {"deviation_bound_m", l.deviation_bound_m}});
  }
  m["legs"] = legs;
  Json obstacles = Json::array();
  for (const auto& o : s.obstacles) {
    Json j{{"id", o.id}, {"kind", o.kind}};
    if (o.kind == "mesh") {
      Json v = Json::array(), t = Json::array();
      for (const auto& p : o.vertices_W) {
        v.push_back(p.x());
        v.push_back(p.y());
        v.push_back(p.z());
      }
      for (const auto& tri : o.triangles) {
        for (int k : tri) t.push_back(k);
      }
      j["vertices"] = v;
      j["triangles"] = t;
    } else {
      j["center"] = vec(o.center_W);
      if (o.kind == "box") {
        j["size"] = vec(o.size_m);
        j["rotation"] = vec(o.rotation_rpy);
      } else {
        j["radius"] = o.radius_m;
        if (o.kind == "cylinder") j["height"] = o.height_m;
      }
    }
    obstacles.push_back(j);
  }
  m["obstacles"] = obstacles;
  return m;
}


Eigen::Matrix3d rotationRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Points whose projections outline an obstacle: a box's corners, a mesh's vertices, a
// sphere's or cylinder's bounding box (the SVG draws those two as circles from above).
std::vector<Eigen::Vector3d> outlinePoints(const SceneObstacle& o) {
  std::vector<Eigen::Vector3d> out;
  if (o.kind == "mesh") return o.vertices_W;
  Eigen::Vector3d half = 0.5 * o.size_m;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (o.kind == "box") R = rotationRpy(o.rotation_rpy);
  if (o.kind == "sphere") half.setConstant(o.radius_m);
  if (o.kind == "cylinder") half = {o.radius_m, o.radius_m, 0.5 * o.height_m};
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d sign((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    out.push_back(o.center_W + R * sign.cwiseProduct(half));
  }
  return out;
}

// The box around everything drawn: workspace, obstacles, waypoints, trajectories, flight.
struct Extent {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  void grow(const Eigen::Vector3d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

Extent sceneExtent(const ReportInput& in) {
  Extent e;
  const Scene& s = in.scene;
  if (s.workspace) {
    e.grow(s.workspace->min_W);
    e.grow(s.workspace->max_W);
  }
  for (const auto& o : s.obstacles) {
    for (const auto& p : outlinePoints(o)) e.grow(p);
  }
  for (const auto& w : s.waypoints) e.grow(w.position_W);
  if (s.start_W) e.grow(*s.start_W);
  if (s.finish_W) e.grow(*s.finish_W);
  for (const auto& p : s.route_W) e.grow(p);
  for (const auto& l : s.legs) {
    for (const auto& p : l.exact_W) e.grow(p);
  }
  for (const auto& item : in.items) {
    const double T = item.trajectory.duration_s();
    for (int k = 0; k <= 400 && !item.trajectory.empty(); ++k) e.grow(item.trajectory.state(T * k / 400).position_W);
  }
  if (in.simulation) {
    for (const auto& p : in.simulation->flown_W) e.grow(p);
  }
  if (!e.lo.allFinite()) {
    e.lo = Eigen::Vector3d(-1, -1, 0);
    e.hi = Eigen::Vector3d(1, 1, 1);
  }
  return e;
}

// One scale for the pictures: a grid step common to x, y and z, the grid's box on multiples
// of it, and the floor (the workspace's, else z = 0 unless something is below it).
struct Frame {
  double step = 1.0;
  double floor_z = 0.0;
  Eigen::Vector3d lo, hi;  // the grid's box, z from the floor
  std::array<std::vector<double>, 3> ticks;
};

Frame frameOf(const ReportInput& in) {
  const Extent e = sceneExtent(in);
  Frame f;
  const double span = std::max({e.hi.x() - e.lo.x(), e.hi.y() - e.lo.y(), e.hi.z() - e.lo.z(), 0.1});
  f.step = niceTicks(0.0, span, 8).step;
  f.floor_z = in.scene.workspace ? in.scene.workspace->min_W.z() : std::min(0.0, std::floor(e.lo.z() / f.step + 1e-9) * f.step);
  for (int a = 0; a < 3; ++a) {
    f.lo[a] = std::floor(e.lo[a] / f.step + 1e-9) * f.step;
    f.hi[a] = std::ceil(e.hi[a] / f.step - 1e-9) * f.step;
  }
  f.lo.z() = std::min(f.floor_z, f.lo.z());
  if (f.hi.z() <= f.floor_z) f.hi.z() = f.floor_z + f.step;
  for (int a = 0; a < 3; ++a) {
    for (double k = std::ceil(f.lo[a] / f.step - 1e-9); k * f.step <= f.hi[a] + 1e-9 * f.step; k += 1.0) {
      f.ticks[static_cast<std::size_t>(a)].push_back(multiple(k, f.step, decimalsOf(f.step)));
    }
  }
  return f;
}

Json frameJson(const Frame& f) {
  Json ticks = Json::object(), labels = Json::object();
  const char* names[] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& t = f.ticks[a];
    ticks[names[a]] = t;
    Json l = Json::array();
    const double step = t.size() > 1 ? t[1] - t[0] : f.step;
    for (double v : t) l.push_back(tickLabel(v, step));
    labels[names[a]] = l;
  }
  return {{"step_m", f.step}, {"floor_z", f.floor_z}, {"min", vec(f.lo)}, {"max", vec(f.hi)}, {"ticks", ticks}, {"labels", labels}};
}

// Convex hull of 2-D points (monotone chain), counter-clockwise.
std::vector<std::pair<double, double>> hull(std::vector<std::pair<double, double>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The velocity limit a speed colour is a fraction of: the first trajectory's.
double speedLimit(const ReportInput& in) {
  const double v = in.items.empty() ? in.limits.velocity_mps : in.items.front().limits.value_or(in.limits).velocity_mps;
  return std::isfinite(v) && v > 0 ? v : 1.0;
}

// What the legend lists: the meanings present in this picture, in the palette's order.
std::vector<Meaning> presentMeanings(const ReportInput& in) {
  std::vector<std::string> keys;
  for (const auto& w : in.scene.waypoints) keys.push_back(priorityKey(w.priority));
  if (in.scene.start_W) keys.push_back("start");
  if (in.scene.finish_W) keys.push_back("finish");
  bool any_trajectory = false;
  for (const auto& item : in.items) {
    any_trajectory |= !item.trajectory.empty();
    for (const Marker& m : markersOf(item)) keys.push_back(m.kind);
  }
  if (any_trajectory) keys.push_back("position");
  std::vector<Meaning> out;
  for (const Meaning& m : meanings()) {
    if (std::find(keys.begin(), keys.end(), m.key) != keys.end()) out.push_back(m);
  }
  return out;
}

// The colour bar of the speed colours, 0 to the limit, ticked in m/s.
std::string speedBarSvg(double limit, const std::string& attributes) {
  const double w = 300, h = 44, x0 = 10, x1 = w - 14, bar_y = 16, bar_h = 10;
  std::ostringstream o;
  o << "<svg " << attributes << " xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(w) << "\" height=\"" << num(h) << "\" viewBox=\"0 0 "
    << num(w) << " " << num(h) << "\" font-family=\"sans-serif\" data-limit=\"" << num(limit) << "\">";
  o << "<text x=\"" << num(x0) << "\" y=\"11\" font-size=\"10\">speed (m/s), the top colour at the velocity limit " << num(limit) << " m/s</text>";
  const int bins = 24;
  for (int k = 0; k < bins; ++k) {
    const double a = x0 + (x1 - x0) * k / bins, b = x0 + (x1 - x0) * (k + 1) / bins;
    o << "<rect class=\"speed-bin\" x=\"" << num(a) << "\" y=\"" << num(bar_y) << "\" width=\"" << num(b - a + 0.3) << "\" height=\"" << num(bar_h)
      << "\" fill=\"" << speedColour((k + 0.5) / bins) << "\"/>";
  }
  const Ticks ts = niceTicks(0.0, limit, 6);
  for (double v : ts.values) {
    const double x = x0 + (x1 - x0) * v / limit;
    o << "<line x1=\"" << num(x) << "\" x2=\"" << num(x) << "\" y1=\"" << num(bar_y + bar_h) << "\" y2=\"" << num(bar_y + bar_h + 3)
      << "\" stroke=\"#333\"/><text class=\"tick\" x=\"" << num(x) << "\" y=\"" << num(h - 4) << "\" font-size=\"9\" text-anchor=\"middle\">"
      << tickLabel(v, ts.step) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

}  // namespace

std::string dataIsland(const ReportInput& in) {
  Json doc;
  doc["format"] = "cfplan-report";
  doc["version"] = 1;
  doc["title"] = in.title;
  doc["mission"] = sceneJson(in.scene);
  Json trajectories = Json::array(), checks = Json::array();
  for (const Item& item : in.items) {
    Json t = item.trajectory_json.empty() ? Json::object() : Json::parse(item.trajectory_json);
    t["label"] = item.label;
    t["status"] = item.status;
    t["blob_starts_s"] = item.blob_starts_s;
    Json markers = Json::array();
    for (const Marker& m : markersOf(item)) {
      markers.push_back({{"kind", m.kind}, {"label", m.label}, {"time_s", m.time_s}, {"position", vec(m.position_W)}});
    }
    t["markers"] = markers;
    t["duration_s"] = item.trajectory.duration_s();
    // One trajectory is coloured by speed; several each in a colour of their own.
    t["colour"] = in.items.size() > 1 ? Json(trajectoryColour(static_cast<std::size_t>(&item - in.items.data()))) : Json(nullptr);
    trajectories.push_back(t);
    Json c = Json::array();
    for (const auto& chk : item.report.checks) c.push_back(checkJson(chk));
    checks.push_back(c);
  }
  doc["trajectories"] = trajectories;
  doc["checks"] = checks;
  doc["frame"] = frameJson(frameOf(in));
  Json colours = Json::object();
  for (const Meaning& m : meanings()) colours[m.key] = m.colour;
  Json stops = Json::array();
  for (int k = 0; k <= 16; ++k) stops.push_back(speedColour(k / 16.0));
  doc["palette"] = {{"meanings", colours}, {"speed", stops}, {"speed_limit_mps", speedLimit(in)}};
  if (in.simulation) {
    const SimulationTrace& sim = *in.simulation;
    Json flown = Json::array();
    for (const auto& p : sim.flown_W) flown.push_back(vec(p));
    doc["simulation"] = {{"controller", sim.controller},
                         {"status", sim.status},
                         {"max_position_error_m", sim.max_position_error_m},
                         {"rms_position_error_m", sim.rms_position_error_m},
                         {"tolerance_m", sim.tolerance_m},
                         {"t_s", sim.t_s},
                         {"flown", flown},
                         {"position_error_m", sim.position_error_m}};
  } else {
    doc["simulation"] = nullptr;
  }
  // Invalid UTF-8 in an id or a file name is replaced, not thrown on.
  const std::string json = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Inside <script>, "</script", "<!--" and "<script" change how the browser reads what
  // follows (the element may never end). JSON has "<" only inside strings, where "\u003c"
  // is the same string.
  std::string text;
  text.reserve(json.size());
  for (char c : json) {
    if (c == '<') text += "\\u003c";
    else text += c;
  }
  return text;
}

namespace {

const char* const kObstacleColour = "#9E9E9E";
const char* const kRouteColour = "#888888";
const char* const kFlownColour = "#333333";
const char* const kLegColour = "#AA4499";  // the exact curves of legs (dashed in the SVG)

std::string legendHtml(const ReportInput& in) {
  std::ostringstream o;
  o << "<div id=\"legend\">\n<p class=\"hint\">Drag to rotate, wheel to zoom, hover for names. The slider (or hovering over a "
       "profile) moves the position marker and the profiles' cursors. Grid and ticks in metres, one scale for x, y and z.</p>\n";
  o << "<ul class=\"legend-meanings\">";
  for (const Meaning& m : presentMeanings(in)) {
    o << "<li class=\"legend-entry\" data-meaning=\"" << m.key << "\" data-colour=\"" << m.colour << "\"><span class=\"swatch\" style=\"background:"
      << m.colour << "\"></span>" << escapeXml(m.label) << "</li>";
  }
  o << "</ul>\n<ul class=\"legend-lines\">";
  auto lineEntry = [&](const char* key, const char* colour, const char* text) {
    o << "<li class=\"legend-line\" data-meaning=\"" << key << "\" data-colour=\"" << colour << "\"><span class=\"swatch line\" style=\"background:"
      << colour << "\"></span>" << text << "</li>";
  };
  if (!in.scene.obstacles.empty()) lineEntry("obstacle", kObstacleColour, "obstacle");
  if (in.scene.workspace) lineEntry("workspace", "#888888", "workspace (box), floor grid");
  if (in.scene.route_W.size() > 1) lineEntry("route", kRouteColour, "collision-free route");
  if (!in.scene.legs.empty()) lineEntry("leg", kLegColour, "legs' exact curves (the flight keeps within their certified bound)");
  if (in.simulation && in.simulation->flown_W.size() > 1) lineEntry("flown", kFlownColour, "simulated flight");
  o << "</ul>\n";
  if (in.items.size() == 1) {
    o << "<div class=\"legend-speed\"><span class=\"legend-trajectory\" data-colour=\"speed\">" << escapeXml(in.items.front().label)
      << "</span>: <span class=\"status-" << escapeXml(in.items.front().status) << "\">" << escapeXml(in.items.front().status)
      << "</span>, coloured by speed<br>" << speedBarSvg(speedLimit(in), "id=\"speed-bar\"") << "</div>\n";
  } else if (!in.items.empty()) {
    o << "<ul class=\"legend-files\">";
    for (std::size_t i = 0; i < in.items.size(); ++i) {
      const Item& item = in.items[i];
      o << "<li class=\"legend-file\" data-status=\"" << escapeXml(item.status) << "\"><span class=\"legend-trajectory\" style=\"color:"
        << trajectoryColour(i) << "\" data-colour=\"" << trajectoryColour(i) << "\">\u25a0 " << escapeXml(item.label) << "</span>: <a href=\"#item-" << i
        << "\" class=\"status-" << escapeXml(item.status) << "\">" << escapeXml(item.status) << "</a></li>";
    }
    o << "</ul>\n";
  }
  o << "</div>\n";
  return o.str();
}

}  // namespace

std::string htmlReport(const ReportInput& in) {
  std::ostringstream o;
  int feasible = 0;
  double longest = 0.0;
  for (const auto& item : in.items) {
    feasible += item.status == "feasible" ? 1 : 0;
    longest = std::max(longest, item.trajectory.duration_s());
  }
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escapeXml(in.title) << "</title>\n"
    << "<style>\n"
       "body{font-family:sans-serif;margin:0 1.5em 2em;color:#222}\n"
       "h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.6em}\n"
       "#scene{width:100%;height:560px;border:1px solid #ccc;background:#f7f7f7;position:relative}\n"
       "#layers label{margin-right:1em;font-size:.9em}\n"
       "#timebar{display:flex;align-items:center;gap:.6em;margin:.4em 0;font-size:.9em}#time-slider{flex:1}\n"
       "#time-readout{font-family:monospace;min-width:32em}\n"
       ".profiles{display:flex;flex-wrap:wrap;gap:8px}\n"
       "table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ddd;padding:2px 8px;text-align:right}\n"
       "td:first-child,th:first-child{text-align:left}.violated{color:#b00;font-weight:bold}.indeterminate{color:#a60}\n"
       ".status-feasible{color:#060}.status-infeasible,.status-error,.status-lost,.status-crashed{color:#b00}\n"
       "#legend{font-size:.85em;color:#444}#legend ul{list-style:none;padding:0;margin:.3em 0;display:flex;flex-wrap:wrap;gap:.3em 1.2em}\n"
       ".swatch{display:inline-block;width:.9em;height:.9em;border-radius:50%;border:1px solid #333;margin-right:.35em;vertical-align:-.1em}\n"
       ".swatch.line{border-radius:0;height:.25em;vertical-align:.2em;border:0}\n"
       "#tooltip{position:fixed;pointer-events:none;background:#222;color:#fff;padding:2px 6px;border-radius:3px;font-size:12px;z-index:10;"
       "white-space:pre}\n"
       "</style>\n</head>\n<body data-cfplan-rendered=\"no\">\n";
  o << "<h1>" << escapeXml(in.title) << "</h1>\n<p>" << in.items.size() << " trajector" << (in.items.size() == 1 ? "y" : "ies") << ", "
    << feasible << " feasible; vehicle " << escapeXml(in.vehicle.preset) << ", heading " << headingName(in.vehicle.heading) << ".</p>\n";
  o << "<div id=\"layers\"></div>\n<div id=\"scene\"></div>\n";
  o << "<div id=\"timebar\"><label for=\"time-slider\">time</label><input type=\"range\" id=\"time-slider\" min=\"0\" max=\"" << precise(longest)
    << "\" step=\"any\" value=\"0\"><output id=\"time-readout\" for=\"time-slider\">t = 0 s</output></div>\n";
  o << legendHtml(in);
  o << "<div id=\"tooltip\" hidden></div>\n";
  for (std::size_t i = 0; i < in.items.size(); ++i) {
    const Item& item = in.items[i];
    o << "<h2 id=\"item-" << i << "\">";
    if (in.items.size() > 1) o << "<span style=\"color:" << trajectoryColour(i) << "\">\u25a0</span> ";
    o << escapeXml(item.label) << ": <span class=\"status-" << escapeXml(item.status) << "\">" << escapeXml(item.status) << "</span> ("
      << item.trajectory.size() << " pieces, " << num(item.trajectory.duration_s()) << " s)</h2>\n";
    o << "<table><tr><th>check</th><th>verdict</th><th>certified</th><th>attained</th><th>limit</th><th>unit</th><th>at t (s)</th></tr>\n";
    for (const auto& c : item.report.checks) {
      o << "<tr><td>" << escapeXml(c.name) << "</td><td class=\"" << verdictName(c.verdict) << "\">" << verdictName(c.verdict)
        << "</td><td>" << num(c.peak) << "</td><td>" << num(c.attained) << "</td><td>" << num(c.limit) << "</td><td>"
        << escapeXml(c.unit) << "</td><td>" << num(c.time_s) << "</td></tr>\n";
    }
    o << "</table>\n<div class=\"profiles\">\n";
    if (!item.trajectory.empty()) {
      for (const Chart& c : profiles(item, item.vehicle.value_or(in.vehicle), item.limits.value_or(in.limits))) {
        o << chartSvg(c, 420, 200, CursorSlot{i}) << "\n";
      }
    }
    if (i == 0 && in.simulation) {
      const SimulationTrace& sim = *in.simulation;
      Series e{"position error", "#D7191C", {}};
      for (std::size_t k = 0; k < sim.t_s.size() && k < sim.position_error_m.size(); ++k) e.points.emplace_back(sim.t_s[k], sim.position_error_m[k]);
      Chart c{"tracking error", "tracking error, " + sim.controller + " (" + sim.status + ")", "m", {e}, sim.tolerance_m, std::nullopt, {}, false};
      o << chartSvg(c, 420, 200, CursorSlot{i}) << "\n";
    }
    o << "</div>\n";
  }
  o << "<script type=\"application/json\" id=\"cfplan-data\">" << dataIsland(in) << "</script>\n";
  o << "<script>" << threeJs() << "</script>\n";
  o << "<script>" << reportPageJs() << "</script>\n";
  o << "</body>\n</html>\n";
  return o.str();
}

std::string svgPicture(const ReportInput& in) {
  // Two projections of the scene (top: x-y, side: x-z) at one scale, with the grid and
  // ticks in metres; the legend (meanings, files and their verdicts, the speed colours);
  // then the profiles in two columns (several files overlaid, a colour each).
  const double view_w = 460, view_h = 340, chart_w = 460, chart_h = 190, gap = 10;
  const Frame f = frameOf(in);
  const double pl = 46, pr = 12, pt = 22, pb = 34;  // plot margins inside a view
  const double span_x = f.hi.x() - f.lo.x(), span_y = f.hi.y() - f.lo.y(), span_z = f.hi.z() - f.lo.z();
  const double scale = std::min({(view_w - pl - pr) / span_x, (view_h - pt - pb) / span_y, (view_h - pt - pb) / span_z});
  const std::vector<Meaning> present = presentMeanings(in);
  std::vector<Chart> charts;
  if (in.items.size() == 1 && !in.items.front().trajectory.empty()) {
    const Item& first = in.items.front();
    charts = profiles(first, first.vehicle.value_or(in.vehicle), first.limits.value_or(in.limits));
  } else if (in.items.size() > 1) {
    charts = mergedProfiles(in);
  }
  // The legend's entries, laid out in rows.
  struct Entry {
    std::string colour, text, cls;
    bool line = false, square = false;
  };
  std::vector<Entry> entries;
  for (const Meaning& m : present) {
    if (m.key != "position") entries.push_back({m.colour, m.label, "legend-entry", false, m.key == "start" || m.key == "finish"});
  }
  if (!in.scene.obstacles.empty()) entries.push_back({kObstacleColour, "obstacle", "legend-line", false, true});
  if (in.scene.route_W.size() > 1) entries.push_back({kRouteColour, "collision-free route", "legend-line", true});
  if (!in.scene.legs.empty()) entries.push_back({kLegColour, "legs' exact curves", "legend-line", true});
  if (in.simulation && in.simulation->flown_W.size() > 1) entries.push_back({kFlownColour, "simulated flight", "legend-line", true});
  if (in.items.size() > 1) {
    for (std::size_t i = 0; i < in.items.size(); ++i) entries.push_back({trajectoryColour(i), in.items[i].label + ": " + in.items[i].status, "legend-file", true});
  }
  const double width = 2 * view_w + 3 * gap, row_h = 16;
  std::vector<std::pair<double, double>> at;  // each entry's place, relative to the legend's top left
  double lx = 0, ly = 0;
  for (const Entry& e : entries) {
    const double w = 24 + textWidth(e.text, 11);
    if (lx > 0 && lx + w > width - 2 * gap) {
      lx = 0;
      ly += row_h;
    }
    at.emplace_back(lx, ly);
    lx += w + 8;
  }
  const double legend_top = 30 + view_h + gap;
  double legend_h = entries.empty() ? 0 : ly + row_h;
  const bool speed_coloured = in.items.size() == 1 && !in.items.front().trajectory.empty();
  if (speed_coloured) legend_h += 48;
  const double charts_top = legend_top + legend_h + gap;
  const double rows = std::ceil(static_cast<double>(charts.size()) / 2.0);
  const double height = charts_top + rows * (chart_h + gap);
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  o << "<text x=\"10\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" << escapeXml(in.title) << "</text>\n";
  const double limit = speedLimit(in);
  for (int view = 0; view < 2; ++view) {
    const int a = 0, b = view == 0 ? 1 : 2;  // x-y, then x-z
    const double ox = gap + view * (view_w + gap), oy = 30;
    const double px0 = ox + pl, py1 = oy + view_h - pb;
    // Centred in the plot area at the common scale.
    const double cx = px0 + 0.5 * ((view_w - pl - pr) - (f.hi[a] - f.lo[a]) * scale);
    const double cy = py1 - 0.5 * ((view_h - pt - pb) - (f.hi[b] - f.lo[b]) * scale);
    auto X = [&](double v) { return cx + (v - f.lo[a]) * scale; };
    auto Y = [&](double v) { return cy - (v - f.lo[b]) * scale; };
    auto P = [&](const Eigen::Vector3d& p) { return std::pair{X(p[a]), Y(p[b])}; };
    o << "<g class=\"view\" data-view=\"" << (view == 0 ? "top" : "side") << "\" data-scale=\"" << num(scale) << "\"><rect x=\"" << num(ox) << "\" y=\""
      << num(oy) << "\" width=\"" << num(view_w) << "\" height=\"" << num(view_h) << "\" fill=\"#f7f7f7\" stroke=\"#ccc\"/><text x=\"" << num(ox + 6)
      << "\" y=\"" << num(oy + 14) << "\" font-size=\"11\">" << (view == 0 ? "top (x-y)" : "side (x-z)") << ", one scale for both views</text>\n";
    const auto& ha = f.ticks[static_cast<std::size_t>(a)];
    const auto& vb = f.ticks[static_cast<std::size_t>(b)];
    const double step_a = ha.size() > 1 ? ha[1] - ha[0] : f.step, step_b = vb.size() > 1 ? vb[1] - vb[0] : f.step;
    const double gy0 = Y(f.lo[b]), gy1 = Y(f.hi[b]), gx0 = X(f.lo[a]), gx1 = X(f.hi[a]);
    for (double v : ha) {
      o << "<line x1=\"" << num(X(v)) << "\" x2=\"" << num(X(v)) << "\" y1=\"" << num(gy1) << "\" y2=\"" << num(gy0 + 3)
        << "\" stroke=\"#e0e0e0\"/><text class=\"tick\" x=\"" << num(X(v)) << "\" y=\"" << num(gy0 + 13) << "\" font-size=\"9\" text-anchor=\"middle\">"
        << tickLabel(v, step_a) << "</text>\n";
    }
    for (double v : vb) {
      o << "<line x1=\"" << num(gx0 - 3) << "\" x2=\"" << num(gx1) << "\" y1=\"" << num(Y(v)) << "\" y2=\"" << num(Y(v))
        << "\" stroke=\"#e0e0e0\"/><text class=\"tick\" x=\"" << num(gx0 - 5) << "\" y=\"" << num(Y(v) + 3) << "\" font-size=\"9\" text-anchor=\"end\">"
        << tickLabel(v, step_b) << "</text>\n";
    }
    o << "<text class=\"axis-label\" x=\"" << num((gx0 + gx1) / 2) << "\" y=\"" << num(gy0 + 25) << "\" font-size=\"10\" text-anchor=\"middle\">x (m)</text>"
      << "<text class=\"axis-label\" transform=\"translate(" << num(ox + 12) << "," << num((gy0 + gy1) / 2)
      << ") rotate(-90)\" font-size=\"10\" text-anchor=\"middle\">" << (view == 0 ? "y" : "z") << " (m)</text>\n";
    if (view == 1) {
      o << "<line class=\"floor\" x1=\"" << num(gx0) << "\" x2=\"" << num(gx1) << "\" y1=\"" << num(Y(f.floor_z)) << "\" y2=\"" << num(Y(f.floor_z))
        << "\" stroke=\"#666\" stroke-width=\"2\"><title>floor, z = " << num(f.floor_z) << " m</title></line>\n";
    }
    if (in.scene.workspace) {
      const auto [x0, y0] = P(in.scene.workspace->min_W);
      const auto [x1, y1] = P(in.scene.workspace->max_W);
      o << "<rect x=\"" << num(std::min(x0, x1)) << "\" y=\"" << num(std::min(y0, y1)) << "\" width=\"" << num(std::abs(x1 - x0))
        << "\" height=\"" << num(std::abs(y1 - y0)) << "\" fill=\"none\" stroke=\"#888\" stroke-dasharray=\"4 3\"><title>workspace</title></rect>\n";
    }
    for (const auto& obs : in.scene.obstacles) {
      if ((obs.kind == "sphere" || (obs.kind == "cylinder" && view == 0))) {
        const auto [x, y] = P(obs.center_W);
        o << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(obs.radius_m * scale) << "\"";
      } else {
        std::vector<std::pair<double, double>> pts;
        for (const auto& p : outlinePoints(obs)) pts.push_back(P(p));
        o << "<polygon points=\"";
        for (const auto& [x, y] : hull(pts)) o << num(x) << "," << num(y) << " ";
        o << "\"";
      }
      o << " fill=\"" << kObstacleColour << "\" fill-opacity=\"0.5\" stroke=\"#777\"><title>" << escapeXml(obs.id) << "</title>"
        << (obs.kind == "sphere" || (obs.kind == "cylinder" && view == 0) ? "</circle>\n" : "</polygon>\n");
    }
    if (in.scene.route_W.size() > 1) {
      o << "<polyline fill=\"none\" stroke=\"" << kRouteColour << "\" stroke-dasharray=\"3 3\" points=\"";
      for (const auto& p : in.scene.route_W) o << num(P(p).first) << "," << num(P(p).second) << " ";
      o << "\"><title>collision-free route</title></polyline>\n";
    }
    for (const auto& leg : in.scene.legs) {
      o << "<polyline class=\"leg-exact\" fill=\"none\" stroke=\"" << kLegColour << "\" stroke-width=\"2.4\" stroke-dasharray=\"6 3\" points=\"";
      for (const auto& p : leg.exact_W) o << num(P(p).first) << "," << num(P(p).second) << " ";
      o << "\"><title>leg " << escapeXml(leg.id) << " (" << escapeXml(leg.kind) << "), exact";
      if (leg.deviation_bound_m > 0) o << "; the flight keeps within " << num(leg.deviation_bound_m * 1000) << " mm";
      o << "</title></polyline>\n";
    }
    for (std::size_t i = 0; i < in.items.size(); ++i) {
      const Trajectory& tr = in.items[i].trajectory;
      if (tr.empty()) continue;
      const int n = std::clamp(static_cast<int>(tr.duration_s() * 30.0), 100, 3000);
      const std::string title = "<title>" + escapeXml(in.items[i].label) + " (" + escapeXml(in.items[i].status) + ")</title>";
      if (!speed_coloured) {
        o << "<polyline class=\"trajectory\" fill=\"none\" stroke=\"" << trajectoryColour(i) << "\" stroke-width=\"1.6\" points=\"";
        for (int k = 0; k <= n; ++k) {
          const auto [x, y] = P(tr.state(tr.duration_s() * k / n).position_W);
          o << num(x) << "," << num(y) << " ";
        }
        o << "\">" << title << "</polyline>\n";
        continue;
      }
      // Coloured by speed: one path a colour bin, a subpath a run of samples in it (a
      // stop-and-go flight of 1000 pieces switches colour at almost every sample).
      const int bins = 16;
      std::vector<std::string> paths(static_cast<std::size_t>(bins));
      int previous_bin = -1;
      std::string previous_point;
      for (int k = 0; k <= n; ++k) {
        const FlatState s = tr.state(tr.duration_s() * k / n);
        const auto [x, y] = P(s.position_W);
        const std::string point = num(x) + "," + num(y);
        const int bin = std::min(bins - 1, static_cast<int>(std::floor(std::clamp(s.velocity_W.norm() / limit, 0.0, 1.0) * bins)));
        if (k > 0) {
          std::string& d = paths[static_cast<std::size_t>(bin)];
          if (bin != previous_bin) d += (d.empty() ? "M" : " M") + previous_point;
          d += " " + point;
        }
        previous_bin = bin;
        previous_point = point;
      }
      o << "<g class=\"trajectory\" fill=\"none\" stroke-width=\"2\" stroke-linecap=\"round\">" << title;
      for (int bin = 0; bin < bins; ++bin) {
        const std::string& d = paths[static_cast<std::size_t>(bin)];
        if (!d.empty()) o << "<path stroke=\"" << speedColour((bin + 0.5) / bins) << "\" d=\"" << d << "\"/>";
      }
      o << "</g>\n";
    }
    if (in.simulation && in.simulation->flown_W.size() > 1) {
      o << "<polyline fill=\"none\" stroke=\"" << kFlownColour << "\" stroke-width=\"0.8\" points=\"";
      for (const auto& p : in.simulation->flown_W) o << num(P(p).first) << "," << num(P(p).second) << " ";
      o << "\"><title>simulated flight</title></polyline>\n";
    }
    for (const auto& w : in.scene.waypoints) {
      const auto [x, y] = P(w.position_W);
      o << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"3\" fill=\"" << meaningColour(priorityKey(w.priority))
        << "\" stroke=\"#fff\" stroke-width=\"0.6\"><title>" << escapeXml(w.id) << " (priority " << w.priority << ")</title></circle>\n";
    }
    auto square = [&](const Eigen::Vector3d& p, const char* key, const char* what) {
      const auto [x, y] = P(p);
      o << "<rect x=\"" << num(x - 4) << "\" y=\"" << num(y - 4) << "\" width=\"8\" height=\"8\" fill=\"" << meaningColour(key) << "\"><title>" << what
        << "</title></rect>\n";
    };
    if (in.scene.start_W) square(*in.scene.start_W, "start", "start");
    if (in.scene.finish_W) square(*in.scene.finish_W, "finish", "finish");
    for (const auto& item : in.items) {
      for (const Marker& m : markersOf(item)) {
        const auto [x, y] = P(m.position_W);
        o << "<circle class=\"marker\" cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << (m.kind == "violation" ? "5" : "4") << "\" fill=\""
          << meaningColour(m.kind) << "\" stroke=\"#000\" stroke-width=\"0.6\"><title>" << escapeXml(item.label) << ": " << escapeXml(m.label)
          << "</title></circle>\n";
      }
    }
    o << "</g>\n";
  }
  o << "<g class=\"legend\" transform=\"translate(" << num(gap) << "," << num(legend_top) << ")\" font-size=\"11\">\n";
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto [x, y] = at[k];
    const Entry& e = entries[k];
    o << "<g class=\"" << e.cls << "\" data-colour=\"" << e.colour << "\">";
    if (e.line) {
      o << "<line x1=\"" << num(x) << "\" x2=\"" << num(x + 18) << "\" y1=\"" << num(y + 8) << "\" y2=\"" << num(y + 8) << "\" stroke=\"" << e.colour
        << "\" stroke-width=\"3\"/>";
    } else if (e.square) {
      o << "<rect x=\"" << num(x + 5) << "\" y=\"" << num(y + 4) << "\" width=\"8\" height=\"8\" fill=\"" << e.colour << "\"/>";
    } else {
      o << "<circle cx=\"" << num(x + 9) << "\" cy=\"" << num(y + 8) << "\" r=\"4.5\" fill=\"" << e.colour << "\" stroke=\"#000\" stroke-width=\"0.6\"/>";
    }
    o << "<text x=\"" << num(x + 22) << "\" y=\"" << num(y + 12) << "\">" << escapeXml(e.text) << "</text></g>\n";
  }
  if (speed_coloured) {
    o << "<g transform=\"translate(0," << num(legend_h - 46) << ")\">" << speedBarSvg(limit, "class=\"speed-bar\"") << "</g>\n";
  }
  o << "</g>\n";
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const double x = gap + static_cast<double>(k % 2) * (chart_w + gap), y = charts_top + std::floor(static_cast<double>(k) / 2) * (chart_h + gap);
    o << "<g transform=\"translate(" << num(x) << "," << num(y) << ")\">" << chartSvg(charts[k], chart_w, chart_h) << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace cfplan::report
