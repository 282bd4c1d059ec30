// `cfplan simulate`'s engine on every bundled mission, solved as `cfplan solve` does, flown
// from its poly4d table under Mellinger and Lee with the mission's floor and obstacles:
// tracking figures and the speed against real time (the goal: at least 200x).
//   build/bench/bench_simulate
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/mission_reader.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/pipeline.hpp"
#include "cli/simulation_run.hpp"
#include "core/error.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace cfplan;

void run(const std::string& path) {
  try {
    Mission mission = cli::loadMissionOrThrow(path);
    const planner::Plan plan = planner::planMission(mission, {});
    const Trajectory flown = planner::asFlown(plan.trajectory(), OutputFormat::kPoly4d, mission);
    std::shared_ptr<const geometry::CollisionWorld> world;
    if (!mission.obstacles.empty()) world = std::make_shared<const geometry::CollisionWorld>(geometry::CollisionWorld::fromMission(mission));
    for (sim::ControllerKind k : {sim::ControllerKind::kMellinger, sim::ControllerKind::kLee}) {
      sim::SimulationConfig config;
      config.controller = k;
      cli::applyMission(config, mission, world, mission.vehicle.radius_m);
      const auto t0 = std::chrono::steady_clock::now();
      const sim::SimulationResult r = sim::simulate(flown, mission.vehicle, config);
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char clearance[32] = "-";
      if (r.min_clearance_m) std::snprintf(clearance, sizeof clearance, "%.4f", *r.min_clearance_m);
      std::printf("%-12s %-9s %-8s %7.2f %8.4f %8.4f %7.4f %7.4f %7.4f %6.3f %8s %7.3f %7.3f %7.0fx\n", mission.name.c_str(),
                  sim::controllerName(k), sim::flightStatusName(r.status), flown.duration_s(), r.max_position_error_m,
                  r.rms_position_error_m, r.max_attitude_error_rad, r.max_yaw_error_rad, r.max_motor_thrust_N, r.motor_capped_s,
                  clearance, r.min_height_m, wall_s, r.simulated_s / wall_s);
    }
  } catch (const Error& e) {
    std::printf("%-12s failed: %s\n", path.c_str(), e.what());
  }
}

}  // namespace

int main() {
  std::printf("%-12s %-9s %-8s %7s %8s %8s %7s %7s %7s %6s %8s %7s %7s %8s\n", "mission", "control", "status", "fly s", "max m",
              "rms m", "att rad", "yaw rad", "motor N", "cap s", "clear m", "min z", "wall s", "speed");
  for (const char* name : {"figure8", "photo_tour", "narrow_gap", "demo", "inventory"}) {
    run(std::string(CFPLAN_SOURCE_DIR) + "/missions/" + name + ".yaml");
  }
  return 0;
}
