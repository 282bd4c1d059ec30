#include "cli/flight_advice.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/text.hpp"
#include "sim/controllers.hpp"

namespace cfplan::cli {
namespace {

// The advice's numbers: three significant digits.
std::string num(double v, int precision = 3) { return fmt(v, precision); }

// x rounded up to 3 significant digits, as the double nearest to its decimal text (what a
// user types after reading it).
double roundUp3(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2.0);
  return std::stod(num(std::ceil(x / unit) * unit, 3));
}

double nextUp3(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2.0);
  return std::stod(num(x + unit, 3));
}

bool certifiedAt(const Trajectory& t, double s, const Vehicle& v, const Limits& l, const std::optional<FlightVolume>& volume) {
  FeasibilityOptions o;
  o.refine_peaks = false;  // verdicts only: the same verdicts, sooner
  return checkFeasibility(s == 1.0 ? t : t.stretched(s), v, l, volume, o).feasible();
}

// Why slowing cannot fix a failed check, or nothing when it can.
std::optional<std::string> unfixable(const LimitCheck& c, const Vehicle& v, const Limits& l) {
  const std::string kind = limitKind(c.name);
  if (kind == "mission") {
    if (c.name == "workspace") return std::string("the path leaves the workspace, and a timescale moves no point of it");
    if (c.name == "clearance") return std::string("the path comes too close to an obstacle, and a timescale moves no point of it");
    if (c.name == "continuity") return std::string("the table jumps between pieces, and a timescale joins no piece");
    return c.name + " fails, which a timescale does not fix";
  }
  const double hover_N = v.hoverMotorThrust_N();
  if (c.name == "motor_thrust_max" && !(hover_N < l.motor_thrust_fraction * v.motor_thrust_max_N)) {
    return "hovering needs " + num(hover_N) + " N per motor, at or above the limit " + num(l.motor_thrust_fraction * v.motor_thrust_max_N) +
           " N: slowing brings the motors towards hover, not below it";
  }
  if (c.name == "motor_thrust_min" && !(hover_N > v.motor_thrust_min_N)) {
    return "hovering needs " + num(hover_N) + " N per motor, at or below the thrust floor " + num(v.motor_thrust_min_N) +
           " N: slowing brings the motors towards hover, not above it";
  }
  return std::nullopt;
}

// The largest speed and acceleration at 65 instants of every piece: values the flight
// reaches, so witnesses as good as a check's.
std::pair<double, double> sampledSpeedAndAcceleration(const Trajectory& t) {
  // Horner on the derivatives' coefficients, differentiated once per piece (evaluating
  // each derivative from the piece at every sample cost more than the check it serves).
  auto horner = [](const Polynomial& p, int n, double at) {
    double r = 0.0;
    for (int k = n - 1; k >= 0; --k) r = r * at + p.c[static_cast<std::size_t>(k)];
    return r;
  };
  double speed2 = 0.0, acceleration2 = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Segment& s = t.segment(i);
    std::array<Polynomial, 3> v, a;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      v[axis] = s.axes[axis].derivative(1);
      a[axis] = s.axes[axis].derivative(2);
    }
    for (int k = 0; k <= 64; ++k) {
      const double at = s.duration_s * k / 64.0;
      double sv = 0.0, sa = 0.0;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const double va = horner(v[axis], kPolynomialDegree, at), aa = horner(a[axis], kPolynomialDegree - 1, at);
        sv += va * va;
        sa += aa * aa;
      }
      speed2 = std::max(speed2, sv);
      acceleration2 = std::max(acceleration2, sa);
    }
  }
  return {std::sqrt(speed2), std::sqrt(acceleration2)};
}

// A first guess from the peaks: velocity and the rates scale as 1/s, acceleration as 1/s^2.
double guess(const FeasibilityReport& report, double s0) {
  double factor = 1.0;
  for (const LimitCheck& c : report.checks) {
    if (c.ok() || !(c.limit > 0) || !std::isfinite(c.peak)) continue;
    const double ratio = c.peak / c.limit;
    if (c.name == "velocity" || c.name == "roll_pitch_rate" || c.name == "yaw_rate") factor = std::max(factor, ratio);
    else if (c.name == "acceleration") factor = std::max(factor, std::sqrt(ratio));
  }
  return s0 * factor;
}

}  // namespace

TimescaleAdvice minTimescale(const Trajectory& trajectory, const Vehicle& vehicle, const Limits& limits,
                             const std::optional<FlightVolume>& volume, const FeasibilityReport& report, double checked_timescale) {
  TimescaleAdvice out;
  if (report.feasible() || trajectory.empty()) return out;
  for (const LimitCheck& c : report.checks) {
    if (c.ok()) continue;
    if (auto why = unfixable(c, vehicle, limits)) {
      out.why_none = "no timescale makes it feasible: " + *why;
      return out;
    }
  }
  // Velocity scales exactly as 1/s and acceleration as 1/s^2: a value the check found at the
  // checked timescale is reached, scaled, at every other. Where that scaled value is clearly
  // above the limit (by far more than rounding and the check's tolerance), no check at s can
  // certify (its bounds are sound), so the check is skipped: the same answer as running it,
  // without the work. Every timescale called feasible is still certified by a full check.
  // (value over what the check accepts at the checked timescale, power of 1/s)
  std::vector<std::pair<double, int>> witnesses;
  const double tolerance = FeasibilityOptions{}.relative_tolerance;  // certifiedAt's
  std::optional<std::pair<double, double>> sampled;
  for (const LimitCheck& c : report.checks) {
    const int power = c.name == "velocity" ? 1 : c.name == "acceleration" ? 2 : 0;
    if (power == 0) continue;
    const double accept = c.limit + tolerance * std::max(c.limit, 1e-9);  // as certifyMaximum's (scale floor 1e-9)
    double attained = std::isfinite(c.attained) ? c.attained : 0.0;
    // A check with --fast stops at its verdict, so the value it found may lie well below
    // the peak: then the samples too (at timescale 1, scaled to the checked one).
    if (!(c.peak - attained <= 1e-3 * c.limit)) {
      if (!sampled) sampled = sampledSpeedAndAcceleration(trajectory);
      attained = std::max(attained, (power == 1 ? sampled->first : sampled->second) / std::pow(checked_timescale, power));
    }
    if (c.limit > 0 && attained > 0) witnesses.emplace_back(attained / accept, power);
  }
  auto certified = [&](double s) {
    for (const auto& [ratio, power] : witnesses) {
      const double shrink = checked_timescale / s;
      if (ratio * (power == 1 ? shrink : shrink * shrink) > 1.0 + 1e-6) return false;  // surely violated at s
    }
    return certifiedAt(trajectory, s, vehicle, limits, volume);
  };
  constexpr double kLargest = 1000.0;
  double lo = checked_timescale;  // not feasible (the report says so)
  // Below the timescale where the witnesses reach the limit nothing certifies, so every
  // printed value below the first one above it fails: where that one (or one of the next
  // few) certifies, it is the answer, after one check instead of a bisection's dozen.
  double witnessed = lo;
  for (const auto& [ratio, power] : witnesses) {
    witnessed = std::max(witnessed, checked_timescale * std::pow(ratio / (1.0 + 1e-6), 1.0 / power));
  }
  if (witnessed > lo && witnessed < kLargest) {
    double s = roundUp3(witnessed);
    for (int k = 0; k < 3; ++k, s = nextUp3(s)) {
      if (!(s > lo)) continue;
      if (certified(s)) {
        out.min_timescale = s;
        return out;
      }
      lo = s;
    }
  }
  double hi = std::max(lo * 1.001, guess(report, checked_timescale));
  while (!certified(hi)) {
    lo = hi;
    hi *= 2.0;
    if (hi > kLargest) {
      out.why_none = "no timescale up to " + num(kLargest) + " makes it feasible";
      return out;
    }
  }
  // Bisection: lo is never certified, hi always is. The answer is hi rounded up to three
  // digits, which is the same for every value in (lo, hi] once lo and hi share a decade and
  // their rounding (roundUp3 is monotone within a decade): the remaining steps cannot change
  // it, so they run only if the rounded value fails below and its message needs hi itself.
  auto bisect = [&](bool to_the_end) {
    while (hi - lo > 1e-4 * hi) {
      if (!to_the_end && std::floor(std::log10(lo)) == std::floor(std::log10(hi)) && roundUp3(lo) == roundUp3(hi)) return;
      const double mid = 0.5 * (lo + hi);
      if (certified(mid)) hi = mid;
      else lo = mid;
    }
  };
  bisect(false);
  // Rounded up, and certified at the value printed (feasibility need not be monotone in s
  // in every digit: step up until it is).
  double s = roundUp3(hi);
  // (true only from a full check: the printed value is certified)
  bool ok = certified(s);
  for (int k = 0; k < 20 && !ok; ++k) {
    s = nextUp3(s);
    ok = certified(s);
  }
  if (!ok) {
    bisect(true);
    out.why_none = "the bisection's timescale " + num(hi, 6) + " could not be certified once rounded";
    return out;
  }
  out.min_timescale = s;
  return out;
}

std::string timescaleAdviceText(const TimescaleAdvice& advice, bool compressed, bool blob_sequence) {
  if (!advice.min_timescale) return advice.why_none;
  const std::string s = num(*advice.min_timescale);
  if (compressed) {
    return "feasible from timescale " + s + ", but the firmware starts compressed tables at timescale 1 only: export it as poly4d and fly "
           "it with startTrajectory(..., timescale=" + s + "), or re-plan it slower";
  }
  return "fly it with startTrajectory(..., timescale=" + s + ") or check --timescale " + s + " (the smallest uniform timescale, certified" +
         (blob_sequence ? "; every blob started at it, the manifest's start times multiplied by it)" : ")");
}

std::string limitKindSummary(const FeasibilityReport& report) {
  std::vector<const LimitCheck*> failed[3];  // planning, physical, mission
  auto index = [](const std::string& name) {
    const std::string k = limitKind(name);
    return k == "planning" ? 0 : k == "physical" ? 1 : 2;
  };
  for (const LimitCheck& c : report.checks) {
    if (!c.ok()) failed[index(c.name)].push_back(&c);
  }
  if (failed[0].empty() && failed[1].empty() && failed[2].empty()) return "";
  auto list = [](const std::vector<const LimitCheck*>& checks) {
    std::string s;
    for (const LimitCheck* c : checks) {
      if (!s.empty()) s += ", ";
      const double value = c->verdict == Verdict::kViolated ? c->attained : c->peak;
      s += c->name + " " + num(value) + (c->lowerBound() ? " < " : " > ") + num(c->limit) + " " + c->unit;
      if (c->verdict != Verdict::kViolated) s += " (not certified)";
    }
    return s;
  };
  std::string out;
  if (!failed[1].empty()) out = "physical limits exceeded (the vehicle's): " + list(failed[1]);
  if (!failed[0].empty()) {
    if (!out.empty()) out += "; ";
    out += (failed[1].empty() && failed[2].empty() ? "planning limits only (the ones chosen in limits: or --limit): "
                                                   : "planning limits (the ones chosen): ") +
           list(failed[0]);
  }
  if (!failed[2].empty()) {
    if (!out.empty()) out += "; ";
    out += "mission: " + list(failed[2]);
  }
  if (failed[1].empty()) {
    // What the vehicle itself still has to spare.
    std::string margins;
    auto add = [&](const char* name, const char* label) {
      const LimitCheck* c = report.find(name);
      if (!c) return;
      if (!margins.empty()) margins += ", ";
      margins += std::string(label) + " " + num(c->peak) + " of " + num(c->limit) + " " + c->unit;
    };
    add("motor_thrust_max", "motors");
    add("tilt", "tilt");
    add("roll_pitch_rate", "roll/pitch rate");
    if (!margins.empty()) out += "; the vehicle's physical limits hold: " + margins;
  }
  return out;
}

std::optional<std::string> relativeStartWarning(const Trajectory& flown, double floor_z_m, const std::optional<Eigen::Vector3d>& mission_start_W) {
  if (flown.empty()) return std::nullopt;
  const Eigen::Vector3d start = flown.state(0.0).position_W;
  if (start.z() > floor_z_m) return std::nullopt;
  if (mission_start_W && (start - *mission_start_W).norm() <= 0.01) return std::nullopt;  // planned from a floor pad
  double lowest = start.z();
  for (std::size_t i = 0; i < flown.size(); ++i) {
    const double t0 = flown.startTime(i), T = flown.segment(i).duration_s;
    for (int k = 1; k <= 50; ++k) lowest = std::min(lowest, flown.state(t0 + T * k / 50.0).position_W.z());
  }
  // The suggestion: the start 1 m above the floor (a Crazyswarm take-off height), and the
  // whole flight at least 0.3 m above it.
  const double lift = std::ceil(100.0 * std::max(floor_z_m + 1.0 - start.z(), floor_z_m + 0.3 - lowest)) / 100.0;
  std::ostringstream s;
  s << "it starts at z = " << num(start.z(), 4) << " m, at or below the floor (z = " << num(floor_z_m, 4)
    << " m): this looks relative: fly it with --offset X,Y,Z (e.g. --offset 0,0," << num(lift, 4) << " puts its start "
    << num(start.z() + lift - floor_z_m, 4) << " m above the floor), as startTrajectory(..., relative=True) flies it from the take-off point";
  return s.str();
}

std::optional<std::string> controllerMassAdvice(const Vehicle& v) {
  const double m = v.mass_kg, m_c = v.controllerMass_kg();
  if (std::abs(m - m_c) <= 1e-9) return std::nullopt;
  const bool is_default = std::abs(m_c - v.firmware_controller_mass_kg) <= 1e-9;
  const double percent = std::abs(m / m_c - 1.0) * 100.0;
  const double lee = sim::steadyHoverOffset_m(sim::ControllerKind::kLee, v);
  const double mellinger = sim::steadyHoverOffset_m(sim::ControllerKind::kMellinger, v);
  auto offset = [](double e) {
    if (std::abs(e) < 5e-4) return std::string("none");
    return num(std::abs(e) * 100.0, 3) + " cm " + (e > 0 ? "low" : "high");
  };
  std::ostringstream s;
  s << "set ctrlMel.mass = " << num(m, 4) << " (or ctrlLee.mass) on board; "
    << (is_default ? "the firmware default " : "the controller mass ") << num(m_c, 4) << " kg"
    << (is_default ? "" : " (vehicle.controller_mass)") << " is " << num(percent, 2) << " % " << (m_c < m ? "light" : "heavy")
    << ": Lee tracks " << offset(lee) << " (a steady hover offset: it has no position integral), Mellinger " << offset(mellinger);
  if (!is_default) s << "; then state vehicle.controller_mass: " << num(m, 4) << " in the mission";
  return s.str();
}

Json controllerMassJson(const Vehicle& v) {
  const std::optional<std::string> advice = controllerMassAdvice(v);
  if (!advice) return nullptr;
  return {{"mass_kg", v.mass_kg},
          {"controller_mass_kg", v.controllerMass_kg()},
          {"firmware_default_kg", v.firmware_controller_mass_kg},
          {"set", {{"ctrlMel.mass", v.mass_kg}, {"ctrlLee.mass", v.mass_kg}}},
          {"lee_offset_m", sim::steadyHoverOffset_m(sim::ControllerKind::kLee, v)},
          {"mellinger_offset_m", sim::steadyHoverOffset_m(sim::ControllerKind::kMellinger, v)},
          {"advice", *advice}};
}

}  // namespace cfplan::cli
