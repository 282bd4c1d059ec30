// Each stage of planner/ on its own, on missions built in code (no YAML).
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "export/memory_plan.hpp"
#include "planner/candidates.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/knots.hpp"
#include "planner/order.hpp"
#include "planner/pipeline.hpp"
#include "planner/repair.hpp"
#include "planner/verify.hpp"
#include "planner/world.hpp"

namespace cfplan::planner {
namespace {

Waypoint at(const std::string& id, double x, double y, double z, int priority = 1) {
  Waypoint w;
  w.id = id;
  w.position_W = {x, y, z};
  w.priority = priority;
  return w;
}

// Six points in a 4 x 3 m room, two priority classes, no obstacles.
Mission room() {
  Mission m;
  m.vehicle = *Vehicle::fromPreset("cf21");
  m.file = "room.yaml";
  m.name = "room";
  m.workspace = Workspace{{-1, -1, 0}, {4, 3, 2.5}};
  m.start.position_W = {0, 0, 0};  // on the floor: a pad
  m.waypoints = {at("a", 3, 2, 1, 1), at("b", 0, 2, 1.5, 2), at("c", 3, 0, 1, 1),
                 at("d", 1.5, 1, 2, 2), at("e", 0.5, 0.5, 1, 1), at("f", 2, 2.5, 1.2, 2)};
  m.solver.tsp.time_limit_s = 0.5;
  return m;
}

TEST(Order, VisitsEveryPriorityClassBeforeTheNext) {
  const Mission m = room();
  const Ordering o = orderWaypoints(m, prepareWorld(m, 1), std::nullopt);
  ASSERT_EQ(o.order.size(), m.waypoints.size());
  for (std::size_t i = 1; i < o.order.size(); ++i) {
    EXPECT_LE(m.waypoints[o.order[i - 1]].priority, m.waypoints[o.order[i]].priority);
  }
  // The length is that of the straight route start -> order -> start.
  double length = 0.0;
  Eigen::Vector3d p = m.start.position_W;
  for (std::size_t w : o.order) {
    length += (m.waypoints[w].position_W - p).norm();
    p = m.waypoints[w].position_W;
  }
  length += (m.start.position_W - p).norm();
  EXPECT_NEAR(o.length_m, length, 1e-9);
}

TEST(Order, RefusesAFlightLongerThanADay) {
  Mission m = room();
  m.limits.velocity_mps = 1e-5;
  const Ordering o = orderWaypoints(m, prepareWorld(m, 1), std::nullopt);
  EXPECT_THROW(refuseImpossibleFlight(m, o), PlanningError);
  m.limits.velocity_mps = 1.0;
  EXPECT_NO_THROW(refuseImpossibleFlight(m, o));
}

TEST(Knots, TakeOffAlongThePadNormalAndRestAtBothEnds) {
  const Mission m = room();
  const Ordering o = orderWaypoints(m, prepareWorld(m, 1), std::nullopt);
  const KnotPlan k = planKnots(m, o, prepareWorld(m, 1));
  ASSERT_GE(k.knots.size(), m.waypoints.size() + 4);
  EXPECT_TRUE(k.knots.front().rest);
  EXPECT_TRUE(k.knots.back().rest);
  // The second knot is straight above the pad, at the first height with room.
  const Eigen::Vector3d exit = k.knots[1].position_W;
  EXPECT_DOUBLE_EQ(exit.x(), 0.0);
  EXPECT_DOUBLE_EQ(exit.y(), 0.0);
  EXPECT_NEAR(exit.z(), m.requiredClearance_m(), 1e-12);
  EXPECT_TRUE(k.knots[1].rest);
  EXPECT_EQ(k.handover_stops, 0u);  // one table holds it
}

TEST(Knots, MergeCoincidentAddsHoldsAndKeepsRests) {
  std::vector<solvers::Knot> knots(4);
  knots[0].position_W = {0, 0, 1};
  knots[1].position_W = {1, 0, 1};
  knots[1].hold_s = 2.0;
  knots[2].position_W = {1, 0, 1 + 1e-9};
  knots[2].hold_s = 1.5;
  knots[2].rest = true;
  knots[3].position_W = {2, 0, 1};
  const std::vector<solvers::Knot> merged = mergeCoincident(knots);
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_DOUBLE_EQ(merged[1].hold_s, 3.5);
  EXPECT_TRUE(merged[1].rest);
}

TEST(Knots, HandOverStopsCutEveryBlobWithinARegion) {
  std::vector<solvers::Knot> knots;
  for (int i = 0; i < 100; ++i) {
    solvers::Knot k;
    k.position_W = {0.3 * i, (i % 2) * 0.3, 1.0};
    k.mission_point = i % 3 == 0;
    knots.push_back(k);
  }
  knots.front().rest = knots.back().rest = true;
  const std::size_t region = 15;
  const std::size_t added = addHandOverStops(knots, region, 31, room().limits);
  EXPECT_GT(added, 0u);
  // Walk the rests: no stretch between consecutive stops is longer than a region.
  std::size_t last = 0;
  for (std::size_t i = 1; i < knots.size(); ++i) {
    if (!knots[i].stops()) continue;
    EXPECT_LE(i - last, region) << "between knots " << last << " and " << i;
    last = i;
  }
  // Fewer pieces than the whole memory holds: nothing changes.
  std::vector<solvers::Knot> few(knots.begin(), knots.begin() + 20);
  for (auto& k : few) k.rest = false;
  EXPECT_EQ(addHandOverStops(few, region, 31, room().limits), 0u);
}

// What a stop costs, per knot: a point mass on a straight line from rest to rest reaches
// sqrt(2 a s) at s from either end, a right-angle corner between 1 m legs is rounded on a
// 0.5 m arc (sqrt(0.5 a)), a reversal and a turn on the spot are stops.
TEST(Knots, ThroughSpeedsOfAPointMass) {
  Limits limits;
  limits.velocity_mps = 1.5;
  limits.acceleration_mps2 = 2.0;
  std::vector<solvers::Knot> line;
  for (int i = 0; i <= 10; ++i) {
    solvers::Knot k;
    k.position_W = {0.2 * i, 0, 1};
    line.push_back(k);
  }
  line.front().rest = line.back().rest = true;
  const std::vector<double> v = throughSpeeds_mps(line, limits);
  for (int i = 0; i <= 10; ++i) {
    const double s = 0.2 * std::min(i, 10 - i);
    EXPECT_NEAR(v[i], std::min(1.5, std::sqrt(2.0 * 2.0 * s)), 1e-12) << i;
  }
  auto knotsAt = [](const std::vector<Eigen::Vector3d>& points) {
    std::vector<solvers::Knot> out;
    for (const auto& p : points) {
      solvers::Knot k;
      k.position_W = p;
      out.push_back(k);
    }
    return out;
  };
  // Long approaches (10 m) so that only the corner limits.
  const auto corner = throughSpeeds_mps(knotsAt({{-10, 0, 1}, {-1, 0, 1}, {0, 0, 1}, {0, 1, 1}, {0, 10, 1}}), limits);
  EXPECT_NEAR(corner[2], std::sqrt(0.5 * 2.0), 1e-9);
  const auto reversal = throughSpeeds_mps(knotsAt({{-10, 0, 1}, {0, 0, 1}, {-10, 0, 1}}), limits);
  EXPECT_EQ(reversal[1], 0.0);
  const auto spot = throughSpeeds_mps(knotsAt({{-10, 0, 1}, {0, 0, 1}, {0, 0, 1}, {10, 0, 1}}), limits);
  EXPECT_EQ(spot[1], 0.0);
  EXPECT_EQ(spot[2], 0.0);
}

// Straight aisles of nine pieces joined by reversals: the cuts go to the reversals, where
// the flight stops anyway, not to the furthest knot (mid-aisle, at full speed).
TEST(Knots, HandOverStopsGoWhereTheFlightIsSlow) {
  Limits limits;
  limits.velocity_mps = 1.5;
  limits.acceleration_mps2 = 2.5;
  std::vector<solvers::Knot> knots;
  for (int aisle = 0; aisle < 8; ++aisle) {
    for (int i = 0; i < 9; ++i) {
      solvers::Knot k;
      const int along = aisle % 2 == 0 ? i : 9 - i;
      k.position_W = {0.5 * along, 0.01 * aisle, 1.0};  // a reversal: the next aisle runs back
      knots.push_back(k);
    }
  }
  knots.front().rest = knots.back().rest = true;
  const std::vector<double> speed = throughSpeeds_mps(knots, limits);
  const std::size_t added = addHandOverStops(knots, 15, 31, limits);
  EXPECT_GT(added, 0u);
  std::size_t last = 0;
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    if (!knots[i].rest) continue;
    EXPECT_EQ(i % 9, 0u) << "a stop at knot " << i << ", " << speed[i] << " m/s, not at a reversal";
    EXPECT_LE(i - last, 15u);
    last = i;
  }
  EXPECT_LE(knots.size() - 1 - last, 15u);
}

// Against every choice of cuts on small flights (random zigzags, some knots already rests):
// the chosen cuts cost the least, each blob within a region and, but for the last, at least
// half of one.
TEST(Knots, HandOverStopsCostTheLeastOfAllCuts) {
  Limits limits;
  limits.velocity_mps = 1.5;
  limits.acceleration_mps2 = 2.5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<solvers::Knot> knots(14);
    for (std::size_t i = 0; i < knots.size(); ++i) {
      knots[i].position_W = {0.8 * static_cast<double>(i), u(rng), 1.0 + 0.3 * u(rng)};
      knots[i].rest = i > 0 && u(rng) > 0.85;
    }
    knots.front().rest = knots.back().rest = true;
    const std::size_t region = 4, pieces = knots.size() - 1;
    const std::vector<double> speed = throughSpeeds_mps(knots, limits);
    auto cost = [&](const std::vector<std::size_t>& cuts) {
      double c = 0.0;
      for (std::size_t k : cuts) c += knots[k].rest ? 0.0 : speed[k] / limits.acceleration_mps2;
      return c;
    };
    auto valid = [&](const std::vector<std::size_t>& cuts) {
      std::size_t from = 0;
      for (std::size_t k : cuts) {
        if (k - from > region || k - from < region / 2) return false;
        from = k;
      }
      return pieces - from <= region;
    };
    double best = INFINITY;
    for (unsigned mask = 0; mask < (1u << (pieces - 1)); ++mask) {
      std::vector<std::size_t> cuts;
      for (std::size_t k = 1; k < pieces; ++k) {
        if (mask & (1u << (k - 1))) cuts.push_back(k);
      }
      if (valid(cuts)) best = std::min(best, cost(cuts));
    }
    std::vector<solvers::Knot> cut = knots;
    addHandOverStops(cut, region, 0, limits);
    // The blobs as the export would cut them: at the furthest rest within a region.
    std::vector<std::size_t> chosen;
    for (std::size_t k = 1; k < pieces; ++k) {
      if (cut[k].rest && !knots[k].rest) chosen.push_back(k);
    }
    double c = 0.0;
    for (std::size_t k : chosen) c += speed[k] / limits.acceleration_mps2;
    EXPECT_NEAR(c, best, 1e-5) << "trial " << trial;  // ties go to fewer blobs (1e-6 s each)
    std::size_t from = 0;
    for (std::size_t k = 1; k <= pieces; ++k) {
      if (!cut[k].rest) continue;
      EXPECT_LE(k - from, region) << "trial " << trial;
      from = k;
    }
  }
}

TEST(Knots, LongLegsGetPassThroughKnotsOnTheirChord) {
  Mission m = room();
  std::vector<solvers::Knot> knots(2);
  knots[0].position_W = {0, 0, 1};
  knots[1].position_W = {10, 0, 1};
  knots[0].rest = knots[1].rest = true;
  const std::vector<solvers::Knot> split = splitLongLegs(knots, m);
  ASSERT_GT(split.size(), 2u);
  for (const auto& k : split) EXPECT_NEAR(k.position_W.y(), 0.0, 1e-12);
  for (std::size_t i = 1; i < split.size(); ++i) {
    EXPECT_LE((split[i].position_W - split[i - 1].position_W).norm(), m.limits.velocity_mps * 0.7 + 1e-9);
  }
}

// The spare pieces of one poly4d table go to the longest pieces first: with room for six
// pieces, a 10 m leg and a 2 m leg become five pieces of 2 m and the 2 m leg.
TEST(Knots, SparePiecesSplitTheLongestPiecesFirst) {
  Mission m = room();
  m.output.memory_bytes = 6 * 132;
  std::vector<solvers::Knot> knots(3);
  knots[0].position_W = {0, 0, 1};
  knots[1].position_W = {10, 0, 1};
  knots[2].position_W = {10, 2, 1};
  const std::vector<solvers::Knot> split = splitLongLegs(knots, m);
  ASSERT_EQ(split.size(), 7u);
  for (std::size_t i = 1; i < split.size(); ++i) {
    EXPECT_NEAR((split[i].position_W - split[i - 1].position_W).norm(), 2.0, 1e-12) << "piece " << i - 1;
  }
  EXPECT_EQ(split[5].position_W, knots[1].position_W);
  // No spare piece, no split.
  m.output.memory_bytes = 2 * 132;
  EXPECT_EQ(splitLongLegs(knots, m).size(), 3u);
}

TEST(Candidates, ShortestFirstAndEachCertified) {
  const Mission m = room();
  const MissionWorld world = prepareWorld(m, 1);
  const KnotPlan k = planKnots(m, orderWaypoints(m, world, std::nullopt), world);
  const solvers::MinSnapProblem snap(k.knots);
  std::vector<std::string> warnings;
  const std::vector<Candidate> c = trajectoryCandidates(m, snap, certifiedOracle(m), {}, warnings);
  ASSERT_GE(c.size(), 3u);  // refined min-snap, stop at every knot, NLP
  for (std::size_t i = 1; i < c.size(); ++i) {
    EXPECT_LE(c[i - 1].result.trajectory.duration_s(), c[i].result.trajectory.duration_s());
  }
  for (const Candidate& candidate : c) {
    EXPECT_TRUE(checkFeasibility(candidate.result.trajectory, m.vehicle, m.limits, m.flightVolume()).feasible()) << candidate.name;
  }
  EXPECT_TRUE(warnings.empty());
}

TEST(Candidates, SkippingTheNlpIsAWarning) {
  Mission m = room();
  m.solver.trajectory.nlp_max_knots = 0;
  const MissionWorld world = prepareWorld(m, 1);
  const KnotPlan k = planKnots(m, orderWaypoints(m, world, std::nullopt), world);
  std::vector<std::string> warnings;
  trajectoryCandidates(m, solvers::MinSnapProblem(k.knots), certifiedOracle(m), {}, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("nlp_max_knots"), std::string::npos) << warnings[0];
}

TEST(Candidates, AboveNlpMaxKnotsTheNlpRunsInWindowsCloseToTheWholeNlp) {
  Mission m = room();
  m.solver.trajectory.nlp_max_knots = 4;
  const MissionWorld world = prepareWorld(m, 1);
  const KnotPlan k = planKnots(m, orderWaypoints(m, world, std::nullopt), world);
  ASSERT_GT(k.knots.size(), 4u);
  std::vector<std::string> warnings;
  const std::vector<Candidate> c = trajectoryCandidates(m, solvers::MinSnapProblem(k.knots), certifiedOracle(m), {}, warnings);
  ASSERT_FALSE(c.empty());
  EXPECT_NE(c.front().name.find("in windows"), std::string::npos) << c.front().name;
  EXPECT_TRUE(checkFeasibility(c.front().result.trajectory, m.vehicle, m.limits, m.flightVolume()).feasible());
  // The whole-flight plan of the same mission is a little faster or equal, never much.
  Mission whole = room();
  const Plan plan = planMission(whole, {});
  EXPECT_LT(c.front().result.trajectory.duration_s(), 1.15 * plan.trajectory().duration_s());
}

// Above nlp_max_knots, a candidate stretched in parts (its path changes near the parts'
// joins) is an extra candidate, only where it is shorter, with the plain stretch behind it.
TEST(Candidates, AStretchInPartsComesWithItsPlainStretchBehindIt) {
  Mission m = room();
  m.solver.trajectory.nlp_max_knots = 4;
  m.output.formats = {OutputFormat::kCsv};  // no blob hand-overs: one run between the ends
  const MissionWorld world = prepareWorld(m, 1);
  const KnotPlan k = planKnots(m, orderWaypoints(m, world, std::nullopt), world);
  const solvers::MinSnapProblem snap(k.knots);
  ASSERT_GT(snap.pieceCount(), 8u);
  std::vector<std::string> warnings;
  const std::vector<Candidate> c = trajectoryCandidates(m, snap, certifiedOracle(m), {}, warnings);
  int in_parts = 0;
  for (const Candidate& candidate : c) {
    EXPECT_TRUE(checkFeasibility(candidate.result.trajectory, m.vehicle, m.limits, m.flightVolume()).feasible()) << candidate.name;
    if (!candidate.in_parts) continue;
    ++in_parts;
    EXPECT_TRUE(candidate.name.ends_with(kStretchedInParts)) << candidate.name;
    const auto behind = std::find_if(c.begin(), c.end(), [&](const Candidate& o) {
      return !o.in_parts && o.name + kStretchedInParts == candidate.name;
    });
    ASSERT_NE(behind, c.end()) << candidate.name;
    EXPECT_LT(candidate.result.trajectory.duration_s(), behind->result.trajectory.duration_s()) << candidate.name;
    // The same knots, joined as smoothly as inside a piece.
    EXPECT_LT(candidate.result.trajectory.maxContinuityError(3), 1e-8) << candidate.name;
  }
  EXPECT_GE(in_parts, 1);
}

TEST(Repair, AddsKnotsUntilTheCurveClearsAnObstacle) {
  // A pillar between two points: the route bends around it, and the certificate holds.
  Mission m;
  m.vehicle = *Vehicle::fromPreset("cf21");
  m.file = "pillar.yaml";
  m.workspace = Workspace{{-1, -2, 0}, {5, 2, 2.5}};
  m.start.position_W = {0, 0, 1};
  m.waypoints = {at("far", 4, 0, 1)};
  m.finish.mode = FinishMode::kLast;
  Obstacle pillar;
  pillar.id = "pillar";
  pillar.shape = CylinderShape{{2, 0, 1.25}, 0.3, 2.5};
  m.obstacles = {pillar};
  const MissionWorld world = prepareWorld(m, 1);
  ASSERT_TRUE(world.world);
  const OptimisedTrajectory t = optimiseTrajectory(m, planKnots(m, orderWaypoints(m, world, std::nullopt), world), world, {});
  const Certificate c = certifyPlan(m, t.trajectory, world);
  EXPECT_TRUE(c.report.feasible()) << failedChecks(c.report);
  ASSERT_TRUE(c.min_clearance_m);
  EXPECT_GE(*c.min_clearance_m, m.clearance_m);
  EXPECT_EQ(c.min_clearance_obstacle, "pillar");
}

TEST(FirmwareTables, DecodedPoly4dIsTheCurveToFloat32) {
  const Mission m = room();
  const Plan plan = planMission(m, {});
  const Trajectory flown = asFlown(plan.trajectory(), OutputFormat::kPoly4d, m);
  ASSERT_EQ(flown.size(), plan.trajectory().size());
  for (double t = 0.0; t < plan.trajectory().duration_s(); t += 0.05) {
    EXPECT_LT((flown.state(t).position_W - plan.trajectory().state(t).position_W).norm(), 1e-4) << t;
  }
  // What each table flies certifies as decoded: the shared flight as poly4d, and the
  // compressed table's flight (its own, slower one where its rounding needs it).
  for (const OutputFormat f : {OutputFormat::kPoly4d, OutputFormat::kCompressed}) {
    Mission one = m;
    one.output.formats = {f};
    EXPECT_LE(firmwareOracle(one)(plan.trajectoryFor(f)), 1.0) << formatName(f);
  }
}

TEST(Pipeline, SameMissionAndSeedGiveTheSameTrajectory) {
  const Mission m = room();
  const Plan a = planMission(m, {}), b = planMission(m, {});
  ASSERT_EQ(a.trajectory().size(), b.trajectory().size());
  for (std::size_t i = 0; i < a.trajectory().size(); ++i) {
    EXPECT_EQ(a.trajectory().segments()[i].duration_s, b.trajectory().segments()[i].duration_s);
    for (std::size_t ax = 0; ax < 4; ++ax) {
      EXPECT_EQ(a.trajectory().segments()[i].axes[ax].c, b.trajectory().segments()[i].axes[ax].c);
    }
  }
  EXPECT_EQ(a.ordering.order, b.ordering.order);
  EXPECT_TRUE(a.certificate.report.feasible());
}

}  // namespace
}  // namespace cfplan::planner
