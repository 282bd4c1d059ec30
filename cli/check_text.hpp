#pragma once
// How a limit check reads in the human text (cli/ only). JSON keeps the checks as computed.
#include <iomanip>
#include <sstream>
#include <string>

#include "core/feasibility.hpp"
#include "core/vehicle.hpp"

namespace cfplan::cli {

/// The check as the text prints it. `thrust_min` is certified on the collective thrust per
/// unit mass, |a + g e3| in m/s^2 (what JSON reports); its name promises a thrust, so the
/// text prints the thrust itself, mass x that, in newtons. Every other check as it is.
inline LimitCheck forDisplay(const LimitCheck& c, const Vehicle& vehicle) {
  LimitCheck d = c;
  if (c.name == "thrust_min" && c.unit == "m/s^2" && vehicle.mass_kg > 0) {
    d.peak *= vehicle.mass_kg;
    d.attained *= vehicle.mass_kg;
    d.limit *= vehicle.mass_kg;
    d.unit = "N";
  }
  return d;
}

/// One line saying what the workspace figure means: the largest excursion out of the volume
/// the vehicle's centre may use (the workspace less radius + clearance, and the pads'
/// columns); negative is a distance inside it.
inline std::string workspaceNote(const LimitCheck& c) {
  std::ostringstream s;
  s << std::setprecision(4);
  if (c.peak <= 0) {
    s << "workspace: " << c.peak << " m is a distance inside: the centre stays " << -c.peak
      << " m within the workspace less radius + clearance";
  } else {
    s << "workspace: the centre leaves the workspace less radius + clearance by up to " << c.peak << " m (allowed " << c.limit
      << " m, the tables' rounding)";
  }
  return s.str();
}

}  // namespace cfplan::cli
