#pragma once
// The uav_trajectories / Crazyswarm CSV layout: one header line, then one row per piece,
// `duration, x^0..x^7, y^0..y^7, z^0..z^7, yaw^0..yaw^7` (ascending, local seconds, m, rad).
#include <string>
#include <string_view>

#include "core/trajectory.hpp"

namespace cfplan::firmware {

inline constexpr int kCsvColumns = 33;

/// Header `duration,x^0,...,yaw^7` and rows in the shortest form that reads back to the
/// same double (never fewer digits than a float32 round trip needs).
std::string writeCsv(const Trajectory& trajectory);

/// Accepts the header variants in use (`duration,...`, `Duration,...` from genTrajectory,
/// `# duration,...` from numpy), trailing commas, blank lines, `#` comment lines and
/// single-row files. Errors name `source`, the line, the column and its byte offset.
Trajectory readCsv(std::string_view text, const std::string& source);

}  // namespace cfplan::firmware
