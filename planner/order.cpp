#include "planner/order.hpp"

#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "solvers/distance_matrix.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::planner {
namespace {

// Longer flights are refused up front (exit 3): no battery lasts a day.
constexpr double kMaxFlight_s = 86400.0;

}  // namespace

solvers::TspProblem orderingProblem(const Mission& mission, const MissionWorld& mw) {
  if (!mw.routes) return solvers::missionProblem(mission);
  const geometry::RouteMap& routes = *mw.routes;
  return solvers::missionProblem(
      mission, solvers::DistanceMatrix::fromFunction(routes.size(), [&](std::size_t i, std::size_t j) { return routes.distance(i, j); }));
}

Ordering orderWaypoints(const Mission& mission, const MissionWorld& world, std::optional<std::uint64_t> seed) {
  const solvers::TspProblem problem = orderingProblem(mission, world);
  solvers::TspSummary tour;
  if (mission.solver.order == OrderMode::kAsGiven) {
    tour = solvers::summarizeOrder(problem, problem.waypoints);
  } else {
    solvers::TspOptions tsp = solvers::missionOptions(mission);
    if (seed) tsp.seed = *seed;
    tour = solvers::solveTsp(problem, tsp);
  }
  Ordering ordering;
  for (std::size_t node : tour.order) ordering.order.push_back(node - 1);
  ordering.length_m = tour.length_m;
  if (tour.termination == solvers::TspTermination::kTimeLimit) {
    std::ostringstream m;
    m << mission.file << ": solver.tsp.time_limit: the waypoint order was cut by the clock after " << tour.generations
      << " generations (" << mission.solver.tsp.time_limit_s
      << " s) before the search stagnated; another run may give another order. Raise the limit for reproducible outputs";
    ordering.warnings.push_back(m.str());
  }
  return ordering;
}

void refuseImpossibleFlight(const Mission& mission, const Ordering& ordering) {
  // Hovering must be possible at all, or no timing can help.
  {
    const double f_hover = mission.vehicle.hoverMotorThrust_N();
    const double f_max = mission.limits.motor_thrust_fraction * mission.vehicle.motor_thrust_max_N;
    if (f_hover >= f_max || f_hover <= mission.vehicle.motor_thrust_min_N) {
      std::ostringstream m;
      m << mission.file << ": motor_thrust_max: hovering needs " << f_hover << " N per motor, but the limits allow "
        << mission.vehicle.motor_thrust_min_N << " .. " << f_max << " N (motor_thrust_fraction " << mission.limits.motor_thrust_fraction
        << " x motor_thrust_max " << mission.vehicle.motor_thrust_max_N << " N): no trajectory can be feasible";
      throw PlanningError(m.str());
    }
  }

  // A flight that cannot take less than a day is a mistake in the limits (or units), and
  // planning it only runs for minutes before failing in the tables' number formats.
  {
    double holds_s = 0.0;
    for (const Waypoint& w : mission.waypoints) holds_s += w.hold_s;
    const double lower_bound_s = ordering.length_m / mission.limits.velocity_mps + holds_s;
    if (lower_bound_s > kMaxFlight_s) {
      std::ostringstream m;
      m << std::setprecision(6) << mission.file << ": limits.velocity: the route of " << ordering.length_m << " m at "
        << mission.limits.velocity_mps << " m/s plus " << holds_s << " s of holds takes at least " << lower_bound_s / 3600.0
        << " h, more than the " << kMaxFlight_s / 3600.0 << " h cfplan plans (a battery lasts minutes)";
      throw PlanningError(m.str());
    }
  }
}

}  // namespace cfplan::planner
