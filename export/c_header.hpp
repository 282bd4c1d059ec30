#pragma once
// A C header a firmware app can compile in: the poly4d bytes of a trajectory, ready to be
// copied into the trajectory memory, with its piece count and duration.
#include <string>

#include "core/trajectory.hpp"
#include "export/json_trajectory.hpp"

namespace cfplan::firmware {

/// C99 text (compiles as C and C++): `static const uint8_t <symbol>_poly4d[]`, and macros
/// `<SYMBOL>_PIECE_COUNT`, `<SYMBOL>_DURATION_S`, `<SYMBOL>_BYTES`, with a comment naming
/// the mission, the vehicle and the cfplan version. `symbol` is reduced to a C identifier.
std::string writeCHeader(const Trajectory& trajectory, const TrajectoryMetadata& metadata,
                         const std::string& symbol = "cfplan_trajectory");

/// `name` made into a C identifier: other characters become '_', a leading digit gets '_'.
std::string cIdentifier(const std::string& name);

}  // namespace cfplan::firmware
