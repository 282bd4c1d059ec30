#include "core/segment.hpp"

#include <cmath>

namespace cfplan {

const char* axisName(Axis axis) {
  switch (axis) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
    case Axis::kYaw: return "yaw";
  }
  return "?";
}

Eigen::Vector3d Segment::position(double t, int order) const {
  return {axes[0].evaluate(t, order), axes[1].evaluate(t, order), axes[2].evaluate(t, order)};
}

FlatState Segment::state(double t) const {
  FlatState s;
  s.position_W = position(t, 0);
  s.velocity_W = position(t, 1);
  s.acceleration_W = position(t, 2);
  s.jerk_W = position(t, 3);
  s.snap_W = position(t, 4);
  const Polynomial& yaw = axes[3];
  s.yaw_rad = yaw.evaluate(t, 0);
  s.yaw_rate_radps = yaw.evaluate(t, 1);
  s.yaw_acceleration_radps2 = yaw.evaluate(t, 2);
  s.yaw_jerk_radps3 = yaw.evaluate(t, 3);
  s.yaw_snap_radps4 = yaw.evaluate(t, 4);
  return s;
}

Segment Segment::stretched(double scale) const {
  Segment out;
  out.duration_s = duration_s * scale;
  for (int a = 0; a < kAxisCount; ++a) out.axes[static_cast<std::size_t>(a)] = axes[static_cast<std::size_t>(a)].stretched(scale);
  return out;
}

bool Segment::isFinite() const {
  if (!std::isfinite(duration_s)) return false;
  for (const auto& p : axes) {
    if (!p.isFinite()) return false;
  }
  return true;
}

}  // namespace cfplan
