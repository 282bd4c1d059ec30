#include "planner/firmware_tables.hpp"

#include "core/error.hpp"
#include "core/feasibility.hpp"
#include "export/memory_plan.hpp"
#include "export/trajectory_io.hpp"
#include "planner/detail/check_ratio.hpp"

namespace cfplan::planner {

Trajectory asFlown(const Trajectory& trajectory, OutputFormat format, const Mission& mission) {
  // Blob by blob, as written: each compressed blob has its own start point and grid.
  firmware::MemoryPlanOptions memory;
  memory.memory_bytes = mission.output.memory_bytes;
  memory.source = mission.file;
  const firmware::MemoryPlan plan = firmware::planMemory(trajectory, format, memory);
  std::vector<Segment> flown;
  for (const firmware::Blob& b : plan.blobs) {
    const std::string bytes(b.bytes.begin(), b.bytes.end());
    const Trajectory part = firmware::parseTrajectory(bytes, format, formatName(format)).trajectory;
    flown.insert(flown.end(), part.segments().begin(), part.segments().end());
  }
  return Trajectory(std::move(flown));
}

// The firmware tables the mission writes, decoded and certified against the mission's own
// limits. Rounding (float32, compressed millimetres and milliseconds) moves derivatives by
// amounts that grow as 1/T^k on short pieces, so slower playing helps, continuity included.
solvers::FeasibilityOracle firmwareOracle(const Mission& m) {
  return [&m, volume = m.flightVolume()](const Trajectory& t) {
    double worst = 0.0;
    for (OutputFormat f : m.output.formats) {
      if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
      Trajectory flown;
      try {
        flown = asFlown(t, f, m);
      } catch (const InputError&) {
        return 1e6;  // the format cannot hold it (range, piece length): the export will say why
      }
      FeasibilityOptions o;
      o.refine_peaks = false;
      for (const auto& c : checkFeasibility(flown, m.vehicle, m.limits, volume, o).checks) worst = std::max(worst, detail::checkRatio(c, true));
    }
    return worst;
  };
}

std::vector<double> firmwareFailureTimes(const Trajectory& trajectory, const Mission& mission) {
  std::vector<double> times;
  const std::optional<FlightVolume> volume = mission.flightVolume();
  for (OutputFormat f : mission.output.formats) {
    if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
    FeasibilityOptions o;
    o.refine_peaks = false;
    const FeasibilityReport r = checkFeasibility(asFlown(trajectory, f, mission), mission.vehicle, mission.limits, volume, o);
    for (const LimitCheck& c : r.per_segment) {
      if (!c.ok()) times.push_back(c.time_s);
    }
  }
  return times;
}

}  // namespace cfplan::planner
