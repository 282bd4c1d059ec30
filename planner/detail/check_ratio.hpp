#pragma once
// How the stretch search reads one limit check (shared by the certified and the firmware
// tables' oracles).
#include <algorithm>

#include "core/feasibility.hpp"

namespace cfplan::planner::detail {

// The peak-to-limit ratio of one check as the stretch search reads it; `stretchable`
// checks improve when the trajectory is played slower.
inline double checkRatio(const LimitCheck& c, bool continuity_stretchable) {
  double ratio = 0.0;
  if (c.name == "workspace" || (c.name == "continuity" && !continuity_stretchable)) {
    ratio = c.ok() ? 0.0 : 1e6;  // the path itself, not its timing: stretching cannot help
  } else if (c.lowerBound()) {
    ratio = c.peak > 0 ? c.limit / c.peak : 1e6;
  } else {
    ratio = c.limit > 0 ? c.peak / c.limit : 1e6;
  }
  if (c.verdict == Verdict::kSatisfied) return std::min(ratio, 1.0);
  return std::max(ratio, 1.0 + 1e-6);
}

}  // namespace cfplan::planner::detail
