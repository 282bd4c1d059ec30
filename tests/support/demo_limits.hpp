#pragma once
// Crazyflie-like limits of the demo-like indoor missions, shared by the time-allocation
// tests and bench_minsnap.
#include "solvers/time_allocation.hpp"

namespace cfplan::testing {

inline solvers::FastestOptions demoLimits() {
  solvers::FastestOptions options;
  options.limits.speed_mps = 1.0;
  options.limits.acceleration_mps2 = 2.0;
  options.limits.tilt_rad = 0.7;
  options.limits.thrust_min_mps2 = 2.0;
  options.limits.thrust_max_mps2 = 20.0;
  options.limits.roll_pitch_rate_radps = 6.0;
  return options;
}

}  // namespace cfplan::testing
