#pragma once
// cfplan's own trajectory file (interface.md section 3): pieces with ascending
// coefficients in local time at full double precision, plus optional metadata.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/limits.hpp"
#include "core/trajectory.hpp"
#include "core/vehicle.hpp"

namespace cfplan::firmware {

/// Where a trajectory came from. Every field is optional on read; writers stamp
/// `cfplan_version` with the running cfplan's version.
struct TrajectoryMetadata {
  std::optional<std::string> mission_name;
  std::optional<std::string> vehicle_preset;
  /// The vehicle as planned, overrides and heading convention included ("vehicle_parameters").
  std::optional<Vehicle> vehicle;
  std::optional<Limits> limits;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> cfplan_version;  ///< of the program that wrote the file
};

/// `{"format": "cfplan-trajectory", "version": 1, ...metadata, "duration_s", "pieces": [...]}`.
/// Doubles are printed in their shortest round-trip form, so reading gives back the same bits.
std::string writeJsonTrajectory(const Trajectory& trajectory, const TrajectoryMetadata& metadata);

struct JsonTrajectory {
  Trajectory trajectory;
  TrajectoryMetadata metadata;
};

/// Reads a cfplan JSON trajectory. Axes may list 1 to 8 coefficients (missing high ones
/// are zero); more than 8 (degree above 7) are refused. Unknown top-level keys are
/// ignored (later versions may add metadata). Errors name `source`, the byte offset for
/// syntax errors and the key path (`pieces[3].x[2]`) for the rest.
JsonTrajectory readJsonTrajectory(std::string_view text, const std::string& source);

}  // namespace cfplan::firmware
