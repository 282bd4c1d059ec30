#pragma once
// Reads a mission file (YAML, format v1; interface.md section 1) into a Mission and
// collects every problem in the file, each with line, column and key path.
#include <optional>
#include <string>

#include "core/diagnostics.hpp"
#include "core/mission.hpp"

namespace cfplan::cli {

struct MissionReadResult {
  std::optional<Mission> mission;  ///< set only when there is no error
  Diagnostics diagnostics;         ///< errors and warnings, in file order
  std::size_t mesh_triangles = 0;  ///< triangles in all mesh obstacles (read to check them)
};

/// Reads and validates `path`. Never throws for a bad file: problems go to diagnostics.
MissionReadResult readMission(const std::string& path);

/// Parses mission text as if it came from `path` (paths inside resolve against its folder).
MissionReadResult parseMission(const std::string& text, const std::string& path);

/// The mission or an InputError whose message lists every problem.
Mission loadMissionOrThrow(const std::string& path);

}  // namespace cfplan::cli
