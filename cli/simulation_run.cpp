#include "cli/simulation_run.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace cfplan::cli {

void applyMission(sim::SimulationConfig& config, const Mission& mission, std::shared_ptr<const geometry::CollisionWorld> world,
                  double vehicle_radius_m) {
  config.floor_z_m = mission.workspace ? mission.workspace->min_W.z() : 0.0;
  if (world && !world->empty()) {
    config.clearance = [world, vehicle_radius_m](const Eigen::Vector3d& p) {
      const auto d = world->nearest(p, vehicle_radius_m);
      return sim::Clearance{d->distance_m, world->id(d->obstacle)};
    };
  }
}

Json simulationFigures(const sim::SimulationResult& r) {
  return {{"status", sim::flightStatusName(r.status)},
          {"message", r.message},
          {"simulated_s", r.simulated_s},
          {"max_position_error_m", r.max_position_error_m},
          {"max_position_error_time_s", r.max_position_error_time_s},
          {"rms_position_error_m", r.rms_position_error_m},
          {"samples_over_tolerance_fraction", r.samples_over_tolerance_fraction},
          {"max_attitude_error_rad", r.max_attitude_error_rad},
          {"max_yaw_error_rad", r.max_yaw_error_rad},
          {"max_motor_thrust_N", r.max_motor_thrust_N},
          {"motor_capped_s", r.motor_capped_s},
          {"min_clearance_m", r.min_clearance_m ? Json(*r.min_clearance_m) : Json(nullptr)},
          {"min_height_m", r.min_height_m}};
}

std::string simulationLogCsv(const sim::SimulationResult& r) {
  std::ostringstream s;
  s << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qw,qx,qy,qz,wx_radps,wy_radps,wz_radps,"
       "sp_x_m,sp_y_m,sp_z_m,sp_vx_mps,sp_vy_mps,sp_vz_mps,sp_yaw_rad,ref_x_m,ref_y_m,ref_z_m,"
       "m1_N,m2_N,m3_N,m4_N\n";
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    s << buf;
  };
  for (const sim::LogSample& l : r.log) {
    std::snprintf(buf, sizeof buf, "%.3f", l.t_s);
    s << buf;
    for (int k = 0; k < 3; ++k) put(l.state.p_W[k]);
    for (int k = 0; k < 3; ++k) put(l.state.v_W[k]);
    put(l.state.q_WB.w());
    put(l.state.q_WB.x());
    put(l.state.q_WB.y());
    put(l.state.q_WB.z());
    for (int k = 0; k < 3; ++k) put(l.state.omega_B[k]);
    for (int k = 0; k < 3; ++k) put(l.setpoint.position_W[k]);
    for (int k = 0; k < 3; ++k) put(l.setpoint.velocity_W[k]);
    put(l.setpoint.yaw_rad);
    for (int k = 0; k < 3; ++k) put(l.reference_W[k]);
    for (int k = 0; k < 4; ++k) put(l.command_N[k]);
    s << "\n";
  }
  return s.str();
}

std::string simulationSummaryLine(const sim::SimulationResult& r, double tolerance_m) {
  std::ostringstream s;
  s << std::setprecision(4) << "position error max " << r.max_position_error_m << " m at t = " << r.max_position_error_time_s
    << " s, rms " << r.rms_position_error_m << " m, " << 100.0 * r.samples_over_tolerance_fraction << " % of samples above "
    << tolerance_m << " m";
  return s.str();
}

}  // namespace cfplan::cli
