#pragma once
// Crazyswarm CSV trajectories for the CLI tests, written by hand: each row a rest-to-rest
// degree-7 move along x (the minimum-snap shape 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7, peak speed
// 2.1875 length / duration) at a fixed height, or a hover.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace cfplan::testing {

struct XMove {
  double duration_s = 1.0;
  double from_x_m = 0.0;
  double length_m = 0.0;  ///< 0: a hover at from_x_m
  double z_m = 1.0;
};

inline std::string restToRestCsv(const std::vector<XMove>& moves) {
  const double k[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  std::ostringstream s;
  s.precision(17);
  s << "duration";
  for (const char* a : {"x", "y", "z", "yaw"})
    for (int i = 0; i < 8; ++i) s << "," << a << "^" << i;
  s << "\n";
  for (const XMove& m : moves) {
    s << m.duration_s;
    // A hover writes plain zeros (0 x -84 would print as -0).
    for (int i = 0; i < 8; ++i) {
      s << "," << (i == 0 ? m.from_x_m : m.length_m == 0.0 ? 0.0 : m.length_m * k[i] / std::pow(m.duration_s, i));
    }
    for (int i = 0; i < 8; ++i) s << ",0";
    s << "," << m.z_m;
    for (int i = 1; i < 8; ++i) s << ",0";
    for (int i = 0; i < 8; ++i) s << ",0";
    s << "\n";
  }
  return s.str();
}

}  // namespace cfplan::testing
