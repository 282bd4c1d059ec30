#pragma once
// What `cfplan info` reports about a trajectory: shape, continuity at the joins, and how
// it fits each output format and the firmware's trajectory memory.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "export/compressed.hpp"
#include "export/manifest.hpp"
#include "export/memory_plan.hpp"

namespace cfplan::firmware {

/// How one output format holds the trajectory.
struct FormatFootprint {
  OutputFormat format = OutputFormat::kPoly4d;
  std::optional<std::size_t> bytes;  ///< one file with every piece; nothing when the format cannot hold it
  std::string problem;               ///< why not, when bytes is empty (or why compressed would be refused)
  bool firmware = false;             ///< poly4d or compressed: subject to the memory budget
  bool fits = true;                  ///< firmware formats: within one budget
  std::size_t blobs = 1;             ///< firmware formats: blobs needed (0: cannot be split)
};

/// The worst jump of one derivative order over the joins.
struct JumpSummary {
  double max_jump = 0.0;
  std::optional<std::size_t> join;  ///< between piece join and join + 1; nothing without joins
};

struct TrajectoryInfo {
  std::size_t pieces = 0;
  double duration_s = 0.0;
  std::array<int, 4> max_degree{};   ///< x, y, z, yaw over all pieces (terms below 1e-12 ignored)
  std::array<int, 4> min_degree{};
  std::array<JumpSummary, 4> jumps{};  ///< C0..C3: position, velocity, acceleration, jerk (max over axes)
  std::vector<JoinContinuity> joins;
  std::vector<FormatFootprint> formats;  ///< every format, in allOutputFormats() order
  std::optional<double> compressed_position_bound_m;
  std::optional<double> compressed_yaw_bound_rad;
  bool compressed_within_tolerance = false;
  MemoryPlanOptions memory;
  CompressedOptions compressed;
  /// Set when the flight fits one compressed blob but not one poly4d blob: the sentence
  /// that says so (solve and info print it).
  std::optional<std::string> format_advice;
  /// Set when the file read was a blob manifest: the sequence as it will be flown.
  std::optional<ManifestFlight> manifest;
};

/// The degree of `p` over a piece of length `duration_s`: the highest k whose term
/// |c_k| duration^k exceeds 1e-12 (so float noise in zero coefficients does not count).
int effectiveDegree(const Polynomial& p, double duration_s);

TrajectoryInfo computeInfo(const Trajectory& trajectory, const MemoryPlanOptions& memory = {},
                           const CompressedOptions& compressed = {});

/// formatAdvice of the footprints: fits one compressed blob (within its tolerance) but needs
/// several poly4d blobs, or none.
std::optional<std::string> formatAdvice(const std::vector<FormatFootprint>& formats, bool compressed_within_tolerance);

/// `{"file", "pieces", "duration_s", "degree": {...}, "continuity": {...}, "formats": [...],
/// "format_advice", ..., "manifest": {...} (manifests only)}`.
std::string infoJson(const TrajectoryInfo& info, const std::string& file);

/// The human-readable summary `cfplan info` prints.
std::string infoText(const TrajectoryInfo& info, const std::string& file);

}  // namespace cfplan::firmware
