#include "solvers/tsp_mission.hpp"

#include <string>

#include "core/error.hpp"

namespace cfplan::solvers {

std::vector<Eigen::Vector3d> missionPoints(const Mission& mission) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(mission.waypoints.size() + 2);
  p.push_back(mission.start.position_W);
  for (const auto& w : mission.waypoints) p.push_back(w.position_W);
  if (mission.finish.mode == FinishMode::kFixed) p.push_back(mission.finish.pose.position_W);
  return p;
}

TspProblem missionProblem(const Mission& mission, DistanceMatrix distances) {
  const std::size_t n = mission.waypoints.size();
  const bool fixed = mission.finish.mode == FinishMode::kFixed;
  if (distances.size() != n + 1 + (fixed ? 1 : 0)) {
    throw InputError("distance matrix has " + std::to_string(distances.size()) + " points, the mission needs " +
                     std::to_string(n + 1 + (fixed ? 1 : 0)));
  }
  TspProblem p;
  p.distances = std::move(distances);
  p.start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.waypoints.push_back(i + 1);
    p.priorities.push_back(mission.waypoints[i].priority);
  }
  switch (mission.finish.mode) {
    case FinishMode::kStart: p.end = RouteEnd::kReturnToStart; break;
    case FinishMode::kLast: p.end = RouteEnd::kOpen; break;
    case FinishMode::kFixed:
      p.end = RouteEnd::kFixedFinish;
      p.finish = n + 1;
      break;
  }
  return p;
}

TspProblem missionProblem(const Mission& mission) {
  const auto pts = missionPoints(mission);
  return missionProblem(mission, DistanceMatrix::fromPoints(pts));
}

TspOptions missionOptions(const Mission& mission) {
  const TspSettings& s = mission.solver.tsp;
  TspOptions o;
  o.seed = mission.solver.seed;
  o.time_limit_s = s.time_limit_s;
  o.population = s.population;
  o.max_generations = s.max_generations;
  o.stagnation_generations = s.stagnation_generations;
  return o;
}

}  // namespace cfplan::solvers
