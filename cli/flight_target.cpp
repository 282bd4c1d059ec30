#include "cli/flight_target.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "export/firmware_target.hpp"

namespace cfplan::cli {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

TimescaleUse timescaleFor(const firmware::LoadedTrajectory& loaded, double flag, bool flag_given) {
  TimescaleUse use;
  if (loaded.manifest) use.manifest_timescale = loaded.manifest->timescale;
  if (flag_given) {
    use.timescale = flag;
    use.source = "--timescale";
  } else if (use.manifest_timescale) {
    use.timescale = *use.manifest_timescale;
    use.source = "manifest";
  }
  if (flag_given && use.manifest_timescale && flag != *use.manifest_timescale) {
    use.warning = loaded.manifest->path + ": --timescale " + fmt(flag) + " differs from the manifest's recorded timescale " +
                  fmt(*use.manifest_timescale) + ": its start_time_s and upload windows are flight times at " +
                  fmt(*use.manifest_timescale) + ". A host that follows them at " + fmt(flag) +
                  " starts blobs at the wrong moments; run scripts/fly_manifest.py --timescale " + fmt(flag) +
                  " (it scales every time), or export the manifest again with --timescale " + fmt(flag);
  }
  return use;
}

void addTimescaleJson(Json& file, const TimescaleUse& use) {
  file["timescale"] = use.timescale;
  file["timescale_source"] = use.source;
  file["manifest_timescale"] = use.manifest_timescale ? Json(*use.manifest_timescale) : Json(nullptr);
  if (!use.warning.empty()) file["warnings"].push_back(use.warning);
}

std::string timescaleLine(const TimescaleUse& use) {
  std::string s = "timescale " + fmt(use.timescale);
  if (use.source == "manifest") return s + " (the manifest's recorded timescale)";
  if (use.source == "--timescale") {
    if (!use.manifest_timescale) return s + " (--timescale)";
    if (*use.manifest_timescale == use.timescale) return s + " (--timescale, the manifest's too)";
    return s + " (--timescale; the manifest's times are for " + fmt(*use.manifest_timescale) + ")";
  }
  return s + " (default)";
}

FirmwareUse firmwareFor(const firmware::LoadedTrajectory& loaded, const std::optional<FirmwareVersion>& target) {
  FirmwareUse use;
  use.required = firmware::requiredFirmware(loaded.trajectory, loaded.format);
  if (!use.required) return use;
  const firmware::YawUse yaw = firmware::yawUse(loaded.trajectory);
  use.note = firmware::requirementNote(*use.required, yaw);
  if (!target) return use;
  if (const auto problem = firmware::firmwareProblem(loaded.trajectory, loaded.format, *target)) {
    LimitCheck c;
    c.name = "firmware_yaw";
    c.verdict = Verdict::kViolated;
    c.peak = c.attained = yaw.largest_rad * kOldCompressedYawFactor;  // what that release commands
    c.limit = 0.0;  // only a compressed yaw of 0 reads the same before 2026.08
    c.time_s = yaw.time_s;
    c.unit = "rad";
    use.failed = c;
    use.problem = *problem;
  }
  return use;
}

}  // namespace cfplan::cli

namespace cfplan::cli {

void refuseUnflyableMission(const Mission& m) {
  if (!m.output.writes(OutputFormat::kCompressed) || decodesCompressedYaw(m.output.firmware)) return;
  std::string where;
  double yaw = 0.0;
  auto note = [&](const std::string& key, double value) {
    if (value == 0.0 || !where.empty()) return;
    where = key;
    yaw = value;
  };
  note("start.yaw", m.start.yaw_rad);
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    if (m.waypoints[i].yaw_rad) note("waypoints[" + std::to_string(i) + "].yaw", *m.waypoints[i].yaw_rad);
  }
  if (m.finish.mode == FinishMode::kFixed) note("finish.yaw", m.finish.pose.yaw_rad);
  if (where.empty()) return;
  throw InputError(m.file + ": output.firmware " + m.output.firmware.text() + ": " + where + " is " + fmt(yaw) +
                   " rad, but the output.formats include compressed, and releases before " + kCompressedYawFirmware.text() +
                   " read each stored compressed yaw unit (0.1 degree) as 10 rad (yaw scale 0.1 instead of 1800/pi, crazyflie-firmware #1659): they would "
                   "command " + fmt(yaw * kOldCompressedYawFactor) + " rad. Drop compressed from output.formats (poly4d flies "
                   "yaw on every release), keep yaw at 0, or target firmware " + kCompressedYawFirmware.text() + " or later");
}

}  // namespace cfplan::cli
