#include "sim/commander.hpp"

#include <cmath>

#include "core/vehicle.hpp"

namespace cfplan::sim {

HighLevelCommander::HighLevelCommander(const Trajectory& trajectory) : duration_s_(trajectory.duration_s()) {
  for (const Segment& s : trajectory.segments()) {
    Piece p;
    p.duration_s = static_cast<float>(s.duration_s);
    for (int a = 0; a < 4; ++a) {
      for (int k = 0; k < 8; ++k) p.c[a][k] = static_cast<float>(s.axes[static_cast<std::size_t>(a)].c[static_cast<std::size_t>(k)]);
    }
    pieces_.push_back(p);
  }
}

namespace {

// Value and derivatives 1..3 of an ascending degree-7 polynomial, Horner in float32.
void evalFloat(const float c[8], float t, float out[4]) {
  for (int d = 0; d < 4; ++d) {
    float acc = 0.0f;
    for (int k = 7; k >= d; --k) {
      float factor = 1.0f;
      for (int m = 0; m < d; ++m) factor *= static_cast<float>(k - m);
      acc = acc * t + factor * c[k];
    }
    out[d] = acc;
  }
}

}  // namespace

Setpoint HighLevelCommander::evaluate(float t_s) const {
  Setpoint sp;
  if (pieces_.empty()) return sp;
  // Walk the pieces as the firmware does: subtract each duration until t falls in one.
  std::size_t i = 0;
  float t = t_s < 0.0f ? 0.0f : t_s;
  bool past_end = false;
  while (t > pieces_[i].duration_s) {
    t -= pieces_[i].duration_s;
    if (++i == pieces_.size()) {
      past_end = true;
      i = pieces_.size() - 1;
      t = pieces_[i].duration_s;
      break;
    }
  }
  float v[4][4];
  for (int a = 0; a < 4; ++a) evalFloat(pieces_[i].c[a], t, v[a]);
  for (int a = 0; a < 3; ++a) {
    sp.position_W[a] = v[a][0];
    if (!past_end) {
      sp.velocity_W[a] = v[a][1];
      sp.acceleration_W[a] = v[a][2];
      sp.jerk_W[a] = v[a][3];
    }
  }
  sp.yaw_rad = v[3][0];
  if (!past_end) sp.yaw_rate_radps = v[3][1];

  // pptraj.c's rates, in float32: z_B from the thrust direction, y_B = z_B x x_C,
  // h_w = (j - (z_B.j) z_B) / |a + g|, omega = (-h_w.y_B, h_w.x_B, psi' z_B.z_W).
  using V = Eigen::Vector3f;
  const V thrust = sp.acceleration_W.cast<float>() + V(0.0f, 0.0f, static_cast<float>(kGravity_mps2));
  const float c = thrust.norm();
  if (c > 0.0f) {
    const V z_B = thrust / c;
    const V x_C(std::cos(static_cast<float>(sp.yaw_rad)), std::sin(static_cast<float>(sp.yaw_rad)), 0.0f);
    V y_B = z_B.cross(x_C);
    if (y_B.norm() > 0.0f) {
      y_B.normalize();
      const V x_B = y_B.cross(z_B);
      const V j = sp.jerk_W.cast<float>();
      const V h_w = (j - z_B.dot(j) * z_B) / c;
      sp.omega_B = Eigen::Vector3d(-h_w.dot(y_B), h_w.dot(x_B), static_cast<float>(sp.yaw_rate_radps) * z_B.z());
    }
  }
  return sp;
}

}  // namespace cfplan::sim
