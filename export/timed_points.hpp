#pragma once
// The timed-point CSV that `cfplan fit` reads: `t,x,y,z[,yaw]` with a header, as
// uav_trajectories' generate_trajectory takes and Blender or motion-capture exports give.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/timed_point.hpp"

namespace cfplan::firmware {

/// The most points one file may hold (over 30 minutes at 100 Hz).
inline constexpr std::size_t kMaxTimedPoints = 200000;
/// Coordinates beyond this (metres) are no Crazyflie flight (a file in millimetres?).
inline constexpr double kMaxTimedPointCoordinate_m = 1e4;

struct TimedPoints {
  std::vector<TimedPoint> points;
  bool has_yaw = false;               ///< a yaw column was given (else yaw is 0)
  std::vector<std::string> ignored;   ///< header names of the columns not read
};

/// Parses the text of a timed-point file. `source` names it in messages.
///
/// - The first non-blank line is the header; names are matched without regard to case,
///   spaces, quotes, '_', '-', '.' and a unit in brackets or after '_' (`time (s)`, `x[m]`,
///   `pos_x`, `yaw_rad`): time is t, time, timestamp; x is x, px, posx, positionx (y, z alike);
///   yaw is yaw, psi, heading. Other columns are ignored. Without a header (a first line of
///   4 or 5 numbers) the columns are t, x, y, z[, yaw].
/// - The separator is the header's: ',' if it has one, else ';', else tabs or spaces.
/// - A UTF-8 byte-order mark, CRLF line ends, blank lines and lines starting with '#' are
///   skipped; a trailing separator is allowed.
/// - Times strictly increase (by at least 1 us), span at most kMaxFlightDuration_s; every
///   value is a finite number; at least 2 points, at most kMaxTimedPoints.
/// Throws InputError naming source:line, the field and the value.
TimedPoints readTimedPoints(std::string_view text, const std::string& source);

}  // namespace cfplan::firmware
