// A mission's waypoint-ordering problem: node layout, finish modes and GA settings.
#include <gtest/gtest.h>

#include "core/mission.hpp"
#include "solvers/tsp.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::solvers {
namespace {

Mission threeWaypoints(FinishMode finish) {
  Mission m;
  m.start.position_W = {0, 0, 1};
  m.finish.mode = finish;
  m.finish.pose.position_W = {5, 0, 1};
  for (int i = 0; i < 3; ++i) {
    Waypoint w;
    w.id = std::string(1, 'w');
    w.id += std::to_string(i);
    w.position_W = {1.0 + i, 0, 1};
    w.priority = 3 - i;  // the farthest first
    m.waypoints.push_back(w);
  }
  return m;
}

TEST(TspMission, NodesAreStartThenWaypointsThenTheFixedFinish) {
  const auto m = threeWaypoints(FinishMode::kFixed);
  const auto pts = missionPoints(m);
  ASSERT_EQ(pts.size(), 5u);
  EXPECT_EQ(pts[0], m.start.position_W);
  EXPECT_EQ(pts[2], m.waypoints[1].position_W);
  EXPECT_EQ(pts[4], m.finish.pose.position_W);
  const auto p = missionProblem(m);
  EXPECT_EQ(p.end, RouteEnd::kFixedFinish);
  EXPECT_EQ(p.finish, 4u);
  EXPECT_EQ(p.waypoints, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(p.priorities, (std::vector<int>{3, 2, 1}));
}

TEST(TspMission, PrioritiesDecideTheOrderInEveryFinishMode) {
  // Priorities force w2 (x = 3), w1, w0 (x = 1): 3 + 1 + 1 = 5 m, then the finish leg.
  const double final_leg[] = {1.0, 0.0, 4.0};
  int k = 0;
  for (FinishMode f : {FinishMode::kStart, FinishMode::kLast, FinishMode::kFixed}) {
    const auto m = threeWaypoints(f);
    const auto s = solveTsp(missionProblem(m), missionOptions(m));
    EXPECT_EQ(s.order, (std::vector<std::size_t>{3, 2, 1}));
    EXPECT_NEAR(s.length_m, 5.0 + final_leg[k], 1e-12);
    EXPECT_NEAR(s.final_leg_m, final_leg[k], 1e-12);
    ++k;
  }
}

TEST(TspMission, OptionsComeFromTheMissionSolverSettings) {
  auto m = threeWaypoints(FinishMode::kStart);
  m.solver.seed = 99;
  m.solver.tsp.time_limit_s = 0.5;
  m.solver.tsp.population = 40;
  m.solver.tsp.max_generations = 12;
  m.solver.tsp.stagnation_generations = 7;
  const auto o = missionOptions(m);
  EXPECT_EQ(o.seed, 99u);
  EXPECT_DOUBLE_EQ(o.time_limit_s, 0.5);
  EXPECT_EQ(o.population, 40);
  EXPECT_EQ(o.max_generations, 12);
  EXPECT_EQ(o.stagnation_generations, 7);
}

TEST(TspMission, RejectsAMatrixOfTheWrongSize) {
  const auto m = threeWaypoints(FinishMode::kFixed);
  EXPECT_THROW(missionProblem(m, DistanceMatrix(4)), std::exception);
}

}  // namespace
}  // namespace cfplan::solvers
