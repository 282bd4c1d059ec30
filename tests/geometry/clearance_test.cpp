#include "geometry/clearance.hpp"

#include <cmath>
#include <numbers>
#include <functional>
#include <random>
#include <string>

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
    // The certified bound is below every point of the curve; the minimum reported is a
    // value on the curve, the deepest within the tolerance, violated or not.
    EXPECT_LE(check.peak, sampled + 1e-12) << trial;
    EXPECT_LE(check.peak, check.attained) << trial;
    EXPECT_GE(check.peak, check.attained - 1.1e-4) << trial;
    EXPECT_NEAR(check.attained, sampled, 1e-3) << trial;
    EXPECT_NEAR(scene.exact(traj.state(check.time_s).position_W), check.attained, 1e-9) << trial;
    if (check.verdict == Verdict::kSatisfied) {
      ++satisfied;
      // Certified: no sample of the curve may be nearer than the requirement.
      EXPECT_GE(sampled, required - 1e-6) << trial;
    } else {
      ++violated;
      EXPECT_LT(check.attained, required) << trial;  // a real violation, by the exact formulas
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
  // Not the first witness on the way in: the deepest point, the ball's centre.
  EXPECT_NEAR(check.attained, -0.4, 1e-4);
  EXPECT_NEAR(check.time_s, 4.0, 1e-3);
  EXPECT_LE(check.peak, -0.4);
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
  EXPECT_LE(check.peak, 0.15);
  EXPECT_GE(check.peak, 0.15 - 1.1e-4);
  EXPECT_NEAR(check.attained, 0.15, 1e-4);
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

// Exact distance from a point to a triangle (closest point by Voronoi regions, Ericson's
// "Real-Time Collision Detection" 5.1.5), to judge the mesh distances independently of FCL.
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// One obstacle of each kind, alone, with its exact signed distance.
struct Single {
  std::string name;
  CollisionWorld world;
  std::function<double(const Eigen::Vector3d&)> exact;
  Eigen::Vector3d center;
  double reach;  // a passing line at this offset from the centre misses it
};

std::vector<Single> singles() {
  std::vector<Single> out;
  const Eigen::Vector3d c(0, 0, 1);
  {
    Single s{"sphere", {}, [c](const Eigen::Vector3d& p) { return sphereDistance(p, c, 0.3); }, c, 0.3};
    s.world.addSphere({c, 0.3}, "ball");
    out.push_back(std::move(s));
  }
  {
    Single s{"box", {}, [c](const Eigen::Vector3d& p) { return boxDistance(p, c, {0.2, 0.3, 0.25}, 0.5); }, c, 0.36};
    BoxShape box;
    box.center_W = c;
    box.size = {0.4, 0.6, 0.5};
    box.rotation_rpy = {0, 0, 0.5};
    s.world.addBox(box, "box");
    out.push_back(std::move(s));
  }
  {
    Single s{"cylinder", {}, [c](const Eigen::Vector3d& p) { return cylinderDistance(p, c, 0.25, 1.2); }, c, 0.25};
    s.world.addCylinder({c, 0.25, 1.2}, "post");
    out.push_back(std::move(s));
  }
  {
    const TriangleMesh mesh = icosphere(c, 0.35, 2);
    // Outside, the distance to a closed surface is the distance to its nearest triangle;
    // inside it is minus that.
    auto exact = [mesh](const Eigen::Vector3d& p) {
      double d = std::numeric_limits<double>::infinity();
      bool inside = true;  // the icosphere is convex: inside = behind every face's plane
      for (const auto& t : mesh.triangles) {
        const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
        const Eigen::Vector3d& cc = mesh.vertices[static_cast<std::size_t>(t[2])];
        d = std::min(d, pointTriangleDistance(p, a, b, cc));
        inside = inside && (p - a).dot((b - a).cross(cc - a)) < 0;
      }
      return inside ? -d : d;
    };
    Single s{"mesh", {}, exact, c, 0.35};
    s.world.addMesh(mesh, "icosphere");
    out.push_back(std::move(s));
  }
  return out;
}

TEST(ClearanceCertificate, ReportsTrueLowerBoundsAndMinimaThroughAndPastEveryKindOfObstacle) {
  for (const Single& s : singles()) {
    // Offsets from the centre: through it, through off-centre, grazing outside, well past.
    for (double offset : {0.0, 0.12, s.reach + 0.02, s.reach + 0.21}) {
      for (double required : {0.05, 0.12}) {
        const Trajectory traj({line(s.center + Eigen::Vector3d(offset, -1.5, 0.03), s.center + Eigen::Vector3d(offset, 1.5, -0.02), 3.0)});
        double dense = std::numeric_limits<double>::infinity(), at = 0.0;
        for (int k = 0; k <= 30000; ++k) {
          const double t = 3.0 * k / 30000;
          const double d = s.exact(traj.state(t).position_W);
          if (d < dense) {
            dense = d;
            at = t;
          }
        }
        const LimitCheck check = certifyClearance(traj, s.world, required);
        const std::string where = s.name + " offset " + std::to_string(offset) + " required " + std::to_string(required);
        EXPECT_LE(check.peak, dense + 1e-9) << where;       // a true lower bound
        EXPECT_NEAR(check.attained, dense, 1e-3) << where;  // the real minimum, violated or not
        EXPECT_NEAR(check.time_s, at, 0.05) << where;
        EXPECT_EQ(check.verdict, dense < required ? Verdict::kViolated : Verdict::kSatisfied) << where;
        const auto minimum = minimumClearance(traj, s.world, 1e-4);
        ASSERT_TRUE(minimum);
        EXPECT_LE(minimum->lower_bound_m, dense + 1e-9) << where;
        EXPECT_NEAR(minimum->distance_m, dense, 1e-3) << where;
      }
    }
  }
}

TEST(ClearanceCertificate, MeshDistancesAgreeWithExactPointTriangleDistances) {
  // What kDistanceErrorBound_m rests on for meshes: FCL against the brute-force distance.
  const Single mesh = std::move(singles()[3]);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p = mesh.center + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const auto d = mesh.world.nearest(p, 0.0);
    ASSERT_TRUE(d);
    worst = std::max(worst, std::abs(d->distance_m - mesh.exact(p)));
  }
  EXPECT_LT(worst, kDistanceErrorBound_m);
}

}  // namespace
}  // namespace cfplan::geometry
