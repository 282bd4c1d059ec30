#pragma once
// A C header a firmware app can compile in: the poly4d bytes of a trajectory, one array per
// blob, each ready to be copied to its region of the trajectory memory, with the ids,
// offsets and start times a firmware app needs to define and start them in sequence.
#include <string>

#include "core/trajectory.hpp"
#include "export/json_trajectory.hpp"
#include "export/memory_plan.hpp"

namespace cfplan::firmware {

/// C99 text (compiles as C and C++), one `static const uint8_t` array per blob of the
/// poly4d memory plan (planMemory with `memory`), each to be copied to its offset:
/// - one blob: `<symbol>_poly4d`, with `<SYMBOL>_PIECE_COUNT`, `_DURATION_S`, `_BYTES`;
/// - double-buffered: `<symbol>_poly4d_<k>`, with the totals `<SYMBOL>_PIECE_COUNT` and
///   `_DURATION_S`, `_REGION_BYTES` and per blob `<SYMBOL>_BLOB<k>_TRAJECTORY_ID`, `_OFFSET`,
///   `_PIECE_COUNT`, `_BYTES`, `_START_TIME_S`, `_DURATION_S` (the manifest's values).
/// Both have `<SYMBOL>_BLOB_COUNT`, `<SYMBOL>_MEMORY_BYTES` and the per-blob macros of blob 0
/// and a comment naming the mission, the vehicle and the cfplan version. `symbol` is
/// reduced to a C identifier. Throws InputError as planMemory does.
std::string writeCHeader(const Trajectory& trajectory, const TrajectoryMetadata& metadata,
                         const std::string& symbol = "cfplan_trajectory", const MemoryPlanOptions& memory = {});

/// `name` made into a C identifier: other characters become '_', a leading digit gets '_'.
std::string cIdentifier(const std::string& name);

}  // namespace cfplan::firmware
