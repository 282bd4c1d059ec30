#include "cli/limit_option.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "core/error.hpp"

namespace cfplan::cli {

void applyLimit(Limits& l, const std::string& key, double value) {
  if (key == "velocity") l.velocity_mps = value;
  else if (key == "acceleration") l.acceleration_mps2 = value;
  else if (key == "roll_pitch_rate") l.roll_pitch_rate_radps = value;
  else if (key == "yaw_rate") l.yaw_rate_radps = value;
  else if (key == "tilt") l.tilt_rad = value;
  else if (key == "motor_thrust_fraction") l.motor_thrust_fraction = value;
}

std::pair<std::string, double> parseLimit(const std::string& text) {
  const auto eq = text.find('=');
  const std::vector<std::string> keys = {"velocity", "acceleration", "roll_pitch_rate", "yaw_rate", "tilt", "motor_thrust_fraction"};
  if (eq == std::string::npos) throw InputError("--limit " + text + ": expected KEY=VALUE, e.g. --limit velocity=1.5");
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
    throw InputError("--limit " + text + ": unknown limit '" + key +
                     "', expected velocity, acceleration, roll_pitch_rate, yaw_rate, tilt or motor_thrust_fraction");
  }
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty() || !std::isfinite(v) || v <= 0) {
    throw InputError("--limit " + text + ": expected a positive number after '='");
  }
  if (key == "motor_thrust_fraction" && v > 1) throw InputError("--limit " + text + ": expected a fraction in (0, 1]");
  if (key == "tilt" && v >= 1.5707963267948966) throw InputError("--limit " + text + ": expected a tilt below pi/2 rad");
  return {key, v};
}

}  // namespace cfplan::cli
