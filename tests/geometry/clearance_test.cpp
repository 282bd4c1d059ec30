#include "geometry/clearance.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace cfplan::geometry {
namespace {

// Exact signed distances of the primitives, written here independently of world.cpp.
double sphereDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double r) { return (p - c).norm() - r; }

double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw) {
  const Eigen::Vector3d local = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * (p - c);
  const Eigen::Vector3d q = local.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double cylinderDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double r, double height) {
  const double radial = std::hypot(p.x() - c.x(), p.y() - c.y()) - r;
  const double axial = std::abs(p.z() - c.z()) - height / 2;
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
}

struct Scene {
  CollisionWorld world;
  double exact(const Eigen::Vector3d& p) const {
    return std::min({sphereDistance(p, {0, 0, 1}, 0.4), boxDistance(p, {1.5, 0, 1}, {0.3, 0.5, 0.4}, 0.4),
                     cylinderDistance(p, {-1.5, 0, 1}, 0.25, 1.5)});
  }
  Scene() {
    world.addSphere({{0, 0, 1}, 0.4}, "ball");
    BoxShape box;
    box.center_W = {1.5, 0, 1};
    box.size = {0.6, 1.0, 0.8};
    box.rotation_rpy = {0, 0, 0.4};
    world.addBox(box, "box");
    world.addCylinder({{-1.5, 0, 1}, 0.25, 1.5}, "post");
  }
};

Segment line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double duration) {
  Segment s;
  s.duration_s = duration;
  for (int k = 0; k < 3; ++k) s.axes[static_cast<std::size_t>(k)] = Polynomial::fromCoefficients({a[k], (b[k] - a[k]) / duration});
  return s;
}

/// A random degree-7 segment starting at `from`, wandering about the obstacles.
Segment randomSegment(std::mt19937& rng, const Eigen::Vector3d& from, double duration) {
  std::normal_distribution<double> n(0.0, 1.0);
  Segment s;
  s.duration_s = duration;
  for (int k = 0; k < 3; ++k) {
    Polynomial& p = s.axes[static_cast<std::size_t>(k)];
    p.c[0] = from[k];
    for (int j = 1; j <= 7; ++j) p.c[static_cast<std::size_t>(j)] = 0.6 * n(rng) / std::pow(duration, j);
  }
  return s;
}

double sampledMinimum(const Trajectory& traj, const Scene& scene, double* at = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const int samples = 4000;
    for (int k = 0; k <= samples; ++k) {
      const double t = traj.segment(i).duration_s * k / samples;
      const double d = scene.exact(traj.segment(i).position(t));
      if (d < best) {
        best = d;
        if (at) *at = traj.startTime(i) + t;
      }
    }
  }
  return best;
}

TEST(ClearanceCertificate, AgreesWithDenseSamplingOfTheExactPrimitiveDistances) {
  const Scene scene;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.2, 2.2);
  const double required = 0.12;
  int satisfied = 0, violated = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Segment> segments;
    Eigen::Vector3d p(u(rng), u(rng) * 0.4, 1.0 + 0.3 * u(rng));
    for (int k = 0; k < 3; ++k) {
      segments.push_back(randomSegment(rng, p, 1.5));
      p = segments.back().position(1.5);
    }
    const Trajectory traj(segments);
    const LimitCheck check = certifyClearance(traj, scene.world, required);
    const double sampled = sampledMinimum(traj, scene);
    ASSERT_NE(check.verdict, Verdict::kIndeterminate) << trial;
    EXPECT_EQ(check.name, "clearance");
    EXPECT_EQ(check.unit, "m");
    EXPECT_EQ(check.limit, required);
    if (check.verdict == Verdict::kSatisfied) {
      ++satisfied;
      // Certified: no sample of the curve may be nearer than the requirement.
      EXPECT_GE(sampled, required - 1e-6) << trial;
      EXPECT_GE(check.peak, sampled - 1e-9) << trial;  // the minimum found is a value on the curve
    } else {
      ++violated;
      // The witness is a real violation, measured with the exact formulas.
      const Eigen::Vector3d w = traj.state(check.time_s).position_W;
      EXPECT_LT(scene.exact(w), required) << trial;
      EXPECT_NEAR(scene.exact(w), check.peak, 1e-9) << trial;
    }
    // And the other way: sampling that finds a violation means the certificate must too.
    if (sampled < required - 1e-6) {
      EXPECT_EQ(check.verdict, Verdict::kViolated) << trial;
    }

    const auto minimum = minimumClearance(traj, scene.world, 1e-4);
    ASSERT_TRUE(minimum);
    EXPECT_TRUE(minimum->converged);
    EXPECT_LE(minimum->lower_bound_m, sampled + 1e-9) << trial;
    EXPECT_LE(minimum->distance_m, sampled + 1e-4) << trial;  // within the tolerance asked for
    EXPECT_NEAR(minimum->distance_m, sampled, 2e-3) << trial;
    EXPECT_NEAR(scene.exact(traj.state(minimum->time_s).position_W), minimum->distance_m, 1e-9);
  }
  EXPECT_GT(satisfied, 5);
  EXPECT_GT(violated, 5);
}

TEST(ClearanceCertificate, FindsTheWitnessWhereALineCrossesABall) {
  const Scene scene;
  const Trajectory traj({line({-0.7, -2, 1}, {-0.7, 2, 1}, 2.0), line({-0.7, 2, 1}, {0, 2, 1}, 1.0),
                         line({0, 2, 1}, {0, -2, 1}, 2.0)});
  const LimitCheck check = certifyClearance(traj, scene.world, 0.12);
  EXPECT_EQ(check.verdict, Verdict::kViolated);
  EXPECT_EQ(check.segment, 2u);
  EXPECT_LT(scene.exact(traj.state(check.time_s).position_W), 0.12);
  const auto per_segment = certifyClearanceBySegment(traj, scene.world, 0.12);
  ASSERT_EQ(per_segment.size(), 3u);
  EXPECT_EQ(per_segment[0].verdict, Verdict::kSatisfied);
  EXPECT_EQ(per_segment[1].verdict, Verdict::kSatisfied);
  EXPECT_EQ(per_segment[2].verdict, Verdict::kViolated);
  const auto minimum = minimumClearance(traj, scene.world, 1e-6);
  ASSERT_TRUE(minimum);
  EXPECT_NEAR(minimum->distance_m, -0.4, 1e-6);  // through the ball's centre
  EXPECT_NEAR(minimum->time_s, 4.0, 1e-4);
  EXPECT_EQ(scene.world.id(minimum->obstacle), "ball");
}

TEST(ClearanceCertificate, IsSatisfiedPassingJustOutsideTheRequirement) {
  const Scene scene;
  // Passes the ball's side at 0.4 + 0.15 from its centre: 0.15 m, required 0.149.
  const Trajectory traj({line({-0.55, -2, 1}, {-0.55, 2, 1}, 4.0)});
  const LimitCheck check = certifyClearance(traj, scene.world, 0.149);
  EXPECT_EQ(check.verdict, Verdict::kSatisfied);
  EXPECT_NEAR(check.peak, 0.15, 2e-3);
  const auto minimum = minimumClearance(traj, scene.world, 1e-6);
  ASSERT_TRUE(minimum);
  EXPECT_NEAR(minimum->distance_m, 0.15, 1e-6);
  EXPECT_NEAR(minimum->time_s, 2.0, 1e-3);
}

TEST(ClearanceCertificate, IsIndeterminateWhenTheQueryBudgetRunsOut) {
  const Scene scene;
  const Trajectory traj({line({-0.55, -2, 1}, {-0.55, 2, 1}, 4.0)});
  ClearanceOptions tight;
  tight.max_queries = 3;
  EXPECT_EQ(certifyClearance(traj, scene.world, 0.149, tight).verdict, Verdict::kIndeterminate);
}

TEST(ClearanceCertificate, IsSatisfiedWithoutObstacles) {
  const Trajectory traj({line({0, 0, 1}, {1, 0, 1}, 1.0)});
  const CollisionWorld empty;
  const LimitCheck check = certifyClearance(traj, empty, 0.12);
  EXPECT_EQ(check.verdict, Verdict::kSatisfied);
  EXPECT_TRUE(std::isinf(check.peak));
  EXPECT_FALSE(minimumClearance(traj, empty));
}

TEST(ClearanceCertificate, SeesTheInsideOfAMeshWithInvertedNormals) {
  CollisionWorld world;
  world.addMesh(flipped(icosphere({0, 0, 1}, 0.5, 3)), "inverted");
  const Trajectory inside({line({0, 0, 0.9}, {0, 0, 1.1}, 1.0)});  // never near the surface
  const LimitCheck check = certifyClearance(inside, world, 0.12);
  EXPECT_EQ(check.verdict, Verdict::kViolated);
  EXPECT_LT(check.peak, -0.3);
}

}  // namespace
}  // namespace cfplan::geometry
