#include "geometry/mission_check.hpp"

#include <gtest/gtest.h>

namespace cfplan::geometry {
namespace {

Mission roomWithAPillar() {
  Mission m;
  m.file = "room.yaml";
  m.vehicle = *Vehicle::fromPreset("cf21");  // radius 0.07
  m.clearance_m = 0.05;
  m.start.position_W = {0, -2, 0.3};
  Obstacle pillar;
  pillar.id = "pillar";
  pillar.shape = CylinderShape{{0, 0, 1.5}, 0.25, 3.0};
  m.obstacles.push_back(pillar);
  Obstacle ball;
  ball.id = "ball";
  ball.shape = SphereShape{{2, 0, 1}, 0.3};
  m.obstacles.push_back(ball);
  for (const auto& [id, p] : {std::pair{"a", Eigen::Vector3d(-2, 0, 1)}, std::pair{"b", Eigen::Vector3d(2, 2, 1)}}) {
    Waypoint w;
    w.id = id;
    w.position_W = p;
    w.where = {"room.yaml", 10 + static_cast<int>(m.waypoints.size()), 5};
    m.waypoints.push_back(w);
  }
  return m;
}

TEST(MissionPoints, AreAcceptedWhenEveryPointHasRoom) {
  const Mission m = roomWithAPillar();
  const CollisionWorld world = CollisionWorld::fromMission(m);
  EXPECT_TRUE(checkMissionPoints(m, world).empty());
}

TEST(MissionPoints, StartInsideAnObstacleIsAnErrorNamingBoth) {
  Mission m = roomWithAPillar();
  m.start.position_W = {0.1, 0, 0.3};
  const Diagnostics d = checkMissionPoints(m, CollisionWorld::fromMission(m));
  ASSERT_EQ(d.errorCount(), 1u);
  const Diagnostic& e = d.items().front();
  EXPECT_EQ(e.key_path, "start.position");
  EXPECT_EQ(e.where.file, "room.yaml");
  EXPECT_NE(e.message.find("the start"), std::string::npos);
  EXPECT_NE(e.message.find("inside obstacle 'pillar'"), std::string::npos) << e.message;
}

TEST(MissionPoints, WaypointWithinClearanceIsAnErrorAtItsLocation) {
  Mission m = roomWithAPillar();
  m.waypoints[1].position_W = {2, 0.3 + 0.1, 1};  // 0.1 m from the ball: needs 0.07 + 0.05
  const Diagnostics d = checkMissionPoints(m, CollisionWorld::fromMission(m));
  ASSERT_EQ(d.errorCount(), 1u);
  const Diagnostic& e = d.items().front();
  EXPECT_EQ(e.key_path, "waypoints[1].position");
  EXPECT_EQ(e.where.line, 11);
  EXPECT_EQ(e.where.column, 5);
  EXPECT_NE(e.message.find("waypoint 'b'"), std::string::npos);
  EXPECT_NE(e.message.find("obstacle 'ball'"), std::string::npos);
  EXPECT_NE(e.message.find("0.120 m"), std::string::npos) << e.message;
}

TEST(MissionPoints, AFixedFinishIsCheckedButTheDefaultReturnHomeIsNotTwice) {
  Mission m = roomWithAPillar();
  m.finish.mode = FinishMode::kFixed;
  m.finish.pose.position_W = {2, 0, 1.25};  // inside the ball
  Diagnostics d = checkMissionPoints(m, CollisionWorld::fromMission(m));
  ASSERT_EQ(d.errorCount(), 1u);
  EXPECT_EQ(d.items().front().key_path, "finish.position");
  m.finish.mode = FinishMode::kStart;
  EXPECT_TRUE(checkMissionPoints(m, CollisionWorld::fromMission(m)).empty());
}

TEST(MissionPoints, InsideAClosedMeshIsAnErrorAndNearAnOpenMeshAWarning) {
  Mission m = roomWithAPillar();
  CollisionWorld world = CollisionWorld::fromMission(m);
  world.addMesh(boxMesh({-2, 0, 1}, {0.5, 0.5, 0.5}), "crate");
  TriangleMesh open = boxMesh({2, 2, 1}, {1, 1, 1});
  open.triangles.resize(open.triangles.size() - 2);  // no top face
  world.addMesh(open, "bin");
  const Diagnostics d = checkMissionPoints(m, world);
  ASSERT_EQ(d.errorCount(), 1u);
  EXPECT_NE(d.items().front().message.find("waypoint 'a' is inside obstacle 'crate'"), std::string::npos);
  ASSERT_EQ(d.items().size(), 2u);
  EXPECT_EQ(d.items()[1].severity, Severity::kWarning);
  EXPECT_NE(d.items()[1].message.find("open mesh"), std::string::npos);
}

}  // namespace
}  // namespace cfplan::geometry
