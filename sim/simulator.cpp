#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "core/flatness.hpp"
#include "sim/commander.hpp"

namespace cfplan::sim {

const char* flightStatusName(FlightStatus s) {
  switch (s) {
    case FlightStatus::kTracked: return "tracked";
    case FlightStatus::kLost: return "lost";
    case FlightStatus::kCrashed: return "crashed";
  }
  return "?";
}

namespace {

constexpr double kTick_s = 1e-3;          // the firmware's main loop, 1 kHz
constexpr int kCommanderDivider = 10;     // high-level commander at 100 Hz
constexpr int kControllerDivider = 2;     // Mellinger and Lee at 500 Hz
constexpr double kTakeOffHeight_m = 0.05; // above the floor by this much: airborne
constexpr double kDivergedMin_m = 1.0;    // beyond max(this, 10 x tolerance) the flight is not worth simulating on

// splitmix64 and Box-Muller: the same numbers on every platform and standard library
// (std::normal_distribution's are implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double normal() {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  Eigen::Vector3d normal3() { return {normal(), normal(), normal()}; }

 private:
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

std::string at(double t) {
  std::ostringstream s;
  s.precision(4);
  s << t;
  return s.str();
}

}  // namespace

SimulationResult simulate(const Trajectory& trajectory, const Vehicle& vehicle, const SimulationConfig& config) {
  if (trajectory.empty()) throw InputError("simulation: the trajectory has no pieces");
  if (config.physics_substeps < 1) throw InputError("simulation: physics_substeps must be at least 1");
  if (!(config.tolerance_m > 0)) throw InputError("simulation: the tolerance must be positive");
  ModelParameters model_parameters = config.model;
  model_parameters.floor_z_m = config.floor_z_m;
  const QuadrotorModel model(vehicle, model_parameters);
  const HighLevelCommander commander(trajectory);
  // The controllers believe ctrlMel.mass / ctrlLee.mass, not the body's mass.
  Vehicle believed = vehicle;
  believed.mass_kg = vehicle.controllerMass_kg();
  std::unique_ptr<Controller> controller = makeController(config.controller, believed);
  const Perturbations& pert = config.perturbations;
  Rng rng(pert.seed);

  SimulationResult r;
  const FlatState start = trajectory.state(0.0);
  BodyState x;
  x.p_W = start.position_W;
  if (pert.initial_position_error_m > 0) {
    Eigen::Vector3d dir = rng.normal3();
    x.p_W += pert.initial_position_error_m * dir.normalized();
  }
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(start.yaw_rad, Eigen::Vector3d::UnitZ()));
  // In the air the flight starts on the trajectory's state (a Crazyswarm figure-8 starts
  // moving), in its flatness attitude, rates and motor thrusts; on the floor, at rest with
  // the motors idle.
  bool airborne = x.p_W.z() > config.floor_z_m + kTakeOffHeight_m;
  x.p_W.z() = std::max(x.p_W.z(), config.floor_z_m);
  x.motor_thrust_N.setZero();  // on the floor the motors are off
  if (airborne) {
    Vehicle body = vehicle;
    body.mass_kg *= model_parameters.mass_scale;
    const FlatnessOutputs f = flatnessMap(start, body);
    x.v_W = start.velocity_W;
    if (f.defined) {
      x.q_WB = f.q_WB;
      x.omega_B = f.omega_B;
      for (int i = 0; i < 4; ++i) x.motor_thrust_N[i] = motorOutput_N(f.motor_thrust_N[i], vehicle);
    }
  }
  x.motor_lag_N = x.motor_thrust_N;

  const double end_s = trajectory.duration_s() + config.hold_after_s;
  const long ticks = static_cast<long>(std::ceil(end_s / kTick_s - 1e-9));
  const double diverged_m = std::max(kDivergedMin_m, 10.0 * config.tolerance_m);
  const double substep_s = kTick_s / config.physics_substeps;
  const float uptime0 = static_cast<float>(config.uptime_at_start_s);

  Setpoint sp;
  MotorCommand cmd;
  double sum_sq = 0.0;
  long samples = 0, over = 0;
  double min_height = std::numeric_limits<double>::infinity();
  bool stop = false;
  for (long k = 0; k <= ticks && !stop; ++k) {
    const double t = static_cast<double>(k) * kTick_s;
    if (k % kCommanderDivider == 0) {
      // The firmware's float32 clock: uptime in seconds minus the start time.
      const float now = static_cast<float>(config.uptime_at_start_s + t - pert.setpoint_latency_s);
      sp = commander.evaluate(now - uptime0);
    }
    if (k % kControllerDivider == 0) {
      EstimatedState est{x.p_W, x.v_W, x.q_WB, x.omega_B};
      if (pert.position_noise_m > 0) est.p_W += pert.position_noise_m * rng.normal3();
      if (pert.velocity_noise_mps > 0) est.v_W += pert.velocity_noise_mps * rng.normal3();
      cmd = controller->update(sp, est, kControllerDivider * kTick_s);
      r.max_motor_thrust_N = std::max(r.max_motor_thrust_N, cmd.thrust_N.maxCoeff());
      if (cmd.capped) r.motor_capped_s += kControllerDivider * kTick_s;

      // Tracking figures against the trajectory itself (double precision, at t).
      const FlatState ref = trajectory.state(t);
      const double err = (x.p_W - ref.position_W).norm();
      sum_sq += err * err;
      ++samples;
      if (err > config.tolerance_m) ++over;
      if (err > r.max_position_error_m) {
        r.max_position_error_m = err;
        r.max_position_error_time_s = t;
      }
      const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
      const FlatnessOutputs f = flatnessMap(ref, vehicle);
      if (f.defined) {
        const double c = std::clamp((f.R_WB.transpose() * R).trace() * 0.5 - 0.5, -1.0, 1.0);
        r.max_attitude_error_rad = std::max(r.max_attitude_error_rad, std::acos(c));
      }
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      r.max_yaw_error_rad = std::max(r.max_yaw_error_rad, std::abs(wrapAngle(yaw - ref.yaw_rad)));
      if (err > config.tolerance_m && r.status == FlightStatus::kTracked) {
        r.status = FlightStatus::kLost;
        r.message = "position error " + at(err) + " m above the tolerance " + at(config.tolerance_m) + " m at t = " + at(t) + " s";
      }
      if (!std::isfinite(err) || err > diverged_m) {
        // NaN passes no comparison above: a state that is not a number is lost, never tracked.
        if (!std::isfinite(err)) {
          r.max_position_error_m = std::numeric_limits<double>::infinity();
          r.max_position_error_time_s = t;
        }
        if (r.status == FlightStatus::kTracked) r.status = FlightStatus::kLost;
        r.message += (r.message.empty() ? "" : "; ") + std::string("diverged (") + at(err) + " m off) at t = " + at(t) + " s";
        stop = true;
      }
    }
    if (k % kCommanderDivider == 0) {
      if (config.clearance) {
        const Clearance c = config.clearance(x.p_W);
        if (!r.min_clearance_m || c.distance_m < *r.min_clearance_m) r.min_clearance_m = c.distance_m;
        if (c.distance_m < 0) {
          r.status = FlightStatus::kCrashed;
          r.message = "hit " + c.obstacle + " at t = " + at(t) + " s (" + at(-c.distance_m) + " m into it)";
          stop = true;
        }
      }
      if (config.record_log) r.log.push_back({t, x, sp, trajectory.state(t).position_W, cmd.thrust_N});
    }
    if (airborne) min_height = std::min(min_height, x.p_W.z() - config.floor_z_m);
    if (airborne && x.p_W.z() < config.floor_z_m) {
      if (trajectory.state(std::min(t, trajectory.duration_s())).position_W.z() <= config.floor_z_m + kTakeOffHeight_m) {
        airborne = false;  // touching down where the plan lands (a pad on the floor): the floor holds it
      } else {
        r.status = FlightStatus::kCrashed;
        r.message = "hit the floor (z = " + at(config.floor_z_m) + " m) at t = " + at(t) + " s";
        stop = true;
      }
    }
    r.simulated_s = t;
    if (stop || k == ticks) break;
    for (int s = 0; s < config.physics_substeps; ++s) x = model.step(x, cmd.thrust_N, substep_s);
    if (!airborne && x.p_W.z() <= config.floor_z_m) {
      // Resting on the floor before take-off: the floor holds the vehicle up.
      x.p_W.z() = config.floor_z_m;
      x.v_W.setZero();
      x.omega_B.setZero();
      const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
      x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(R(1, 0), R(0, 0)), Eigen::Vector3d::UnitZ()));
    }
    if (!airborne && x.p_W.z() > config.floor_z_m + kTakeOffHeight_m) airborne = true;
  }
  r.rms_position_error_m = samples > 0 ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  r.samples_over_tolerance_fraction = samples > 0 ? static_cast<double>(over) / static_cast<double>(samples) : 0.0;
  r.min_height_m = std::isfinite(min_height) ? min_height : x.p_W.z() - config.floor_z_m;
  return r;
}

}  // namespace cfplan::sim
