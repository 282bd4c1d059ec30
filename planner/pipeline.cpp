#include "planner/pipeline.hpp"

#include <chrono>

#include "core/error.hpp"
#include "planner/knots.hpp"
#include "planner/order.hpp"
#include "planner/repair.hpp"
#include "planner/verify.hpp"
#include "planner/world.hpp"

namespace cfplan::planner {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

std::vector<Eigen::Vector3d> Plan::routeW() const {
  std::vector<Eigen::Vector3d> route;
  for (const solvers::Knot& k : optimised.knots.knots) route.push_back(k.position_W);
  return route;
}

Plan planMission(const Mission& mission, const PlanOptions& options) {
  const auto t_total = Clock::now();
  Plan plan;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };

  auto t0 = Clock::now();
  say("building the collision world and routes");
  const MissionWorld world = prepareWorld(mission, options.seed.value_or(mission.solver.seed));
  plan.warnings = world.warnings;
  plan.times.routes_s = since(t0);

  say("ordering waypoints");
  plan.ordering = orderWaypoints(mission, world, options.seed);
  plan.warnings.insert(plan.warnings.end(), plan.ordering.warnings.begin(), plan.ordering.warnings.end());
  plan.times.order_s = since(t0);
  refuseImpossibleFlight(mission, plan.ordering);

  t0 = Clock::now();
  plan.optimised = optimiseTrajectory(mission, planKnots(mission, plan.ordering, world), world, options.progress);
  plan.warnings.insert(plan.warnings.end(), plan.optimised.warnings.begin(), plan.optimised.warnings.end());
  plan.times.trajectory_s = since(t0);

  t0 = Clock::now();
  say("verifying");
  plan.certificate = certifyPlan(mission, plan.optimised.trajectory, world);
  plan.times.verify_s = since(t0);
  plan.times.total_s = since(t_total);
  if (!plan.certificate.report.feasible()) {
    throw PlanningError(mission.file + ": no certified feasible" + std::string(world.world ? ", collision-free" : "") +
                        " trajectory was found within the budget: " + failedChecks(plan.certificate.report) +
                        ". Raise the limits (e.g. limits.velocity, limits.motor_thrust_fraction), move the waypoints or obstacles");
  }
  return plan;
}

}  // namespace cfplan::planner
