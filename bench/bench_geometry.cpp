// Geometry stages on a stress world: 50 mesh obstacles (25 icospheres of 5,120 triangles and
// 25 boxes tessellated into 1,200) = 158,000 triangles in a 20 x 20 x 4 m hall, and 100
// waypoints. Times building the world, the routes / distance matrix (roadmap, 100 Dijkstra
// searches, 4,950 shortcut routes) and the certified clearance of a trajectory along the
// routes through the first 20 waypoints, then prints a per-stage table. Also the time to
// build routes through each narrow passage of tests/geometry/passage_scenes.hpp.
//   build/bench/bench_geometry
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "geometry/clearance.hpp"
#include "geometry/passage_scenes.hpp"  // tests/geometry/
#include "geometry/routes.hpp"
#include "geometry/world.hpp"

namespace {

using namespace cfplan;
using namespace cfplan::geometry;

constexpr double kInflation = 0.12;  // cf21 radius + default clearance
const Workspace kHall{{0, 0, 0}, {20, 20, 4}};

std::vector<TriangleMesh> stressMeshes() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6), size(0.6, 1.4), height(0.5, 3.5);
  std::vector<TriangleMesh> meshes;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d centre(2.0 + 4.0 * (k % 5) + jitter(rng) + (k / 5 % 2) * 1.0, 1.0 + 2.0 * (k / 5) + jitter(rng), height(rng));
    if (k % 2 == 0) {
      meshes.push_back(icosphere(centre, 0.5 * size(rng), 4));
    } else {
      meshes.push_back(boxMesh(Eigen::Vector3d(centre.x(), centre.y(), 2.0), Eigen::Vector3d(size(rng), size(rng), 4.0), 10));
    }
  }
  return meshes;
}

CollisionWorld buildWorld(const std::vector<TriangleMesh>& meshes) {
  CollisionWorld world;
  for (std::size_t k = 0; k < meshes.size(); ++k) world.addMesh(meshes[k], "mesh-" + std::to_string(k));
  return world;
}

std::vector<Eigen::Vector3d> stressPoints(const CollisionWorld& world) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> x(0.3, 19.7), z(0.3, 3.7);
  std::vector<Eigen::Vector3d> points;
  while (points.size() < 100) {
    const Eigen::Vector3d p(x(rng), x(rng), z(rng));
    if (world.pointDistance(p, 1.0) > kInflation + 0.1) points.push_back(p);
  }
  return points;
}

/// Straight pieces at 1 m/s along the routes 0 -> 1 -> ... -> 20.
Trajectory routeTrajectory(const RouteMap& routes) {
  std::vector<Segment> segments;
  for (std::size_t i = 0; i + 1 <= 20 && i + 1 < routes.size(); ++i) {
    const auto line = routes.path(i, i + 1);
    for (std::size_t k = 1; k < line.size(); ++k) {
      const Eigen::Vector3d a = line[k - 1], b = line[k];
      const double T = std::max(1e-3, (b - a).norm());
      Segment s;
      s.duration_s = T;
      for (int d = 0; d < 3; ++d) s.axes[static_cast<std::size_t>(d)] = Polynomial::fromCoefficients({a[d], (b[d] - a[d]) / T});
      segments.push_back(s);
    }
  }
  return Trajectory(segments);
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void BM_BuildStressWorld(benchmark::State& state) {
  const auto meshes = stressMeshes();
  std::size_t triangles = 0;
  for (const auto& m : meshes) triangles += m.triangles.size();
  for (auto _ : state) benchmark::DoNotOptimize(buildWorld(meshes));
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_BuildStressWorld)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_StressRoutes(benchmark::State& state) {
  const CollisionWorld world = buildWorld(stressMeshes());
  const auto points = stressPoints(world);
  RouteOptions options;
  options.threads = static_cast<int>(state.range(0));
  RouteStats stats;
  for (auto _ : state) {
    RouteMap routes = buildRoutes(world, points, kInflation, kHall, options);
    stats = routes.stats();
    benchmark::DoNotOptimize(routes);
  }
  state.counters["nodes"] = static_cast<double>(stats.nodes);
  state.counters["edges"] = static_cast<double>(stats.edges);
  state.counters["queries"] = static_cast<double>(stats.distance_queries);
  state.counters["roadmap_queries"] = static_cast<double>(stats.roadmap_queries);
}
BENCHMARK(BM_StressRoutes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_StressClearanceCertificate(benchmark::State& state) {
  const CollisionWorld world = buildWorld(stressMeshes());
  const RouteMap routes = buildRoutes(world, stressPoints(world), kInflation, kHall);
  const Trajectory traj = routeTrajectory(routes);
  LimitCheck check;
  for (auto _ : state) {
    check = certifyClearance(traj, world, 0.9 * kInflation);
    benchmark::DoNotOptimize(check);
  }
  state.counters["pieces"] = static_cast<double>(traj.size());
  state.counters["satisfied"] = check.verdict == Verdict::kSatisfied;
}
BENCHMARK(BM_StressClearanceCertificate)->Unit(benchmark::kMillisecond)->Iterations(3);

std::vector<cfplan::testing::PassageScene> passageScenes() {
  std::vector<cfplan::testing::PassageScene> scenes;
  scenes.push_back(cfplan::testing::windowScene());
  scenes.push_back(cfplan::testing::doorScene());
  scenes.push_back(cfplan::testing::slotScene());
  scenes.push_back(cfplan::testing::corridorScene());
  scenes.push_back(cfplan::testing::mazeScene());
  scenes.push_back(cfplan::testing::millimetreScene(false));
  scenes.push_back(cfplan::testing::millimetreScene(true));
  return scenes;
}

/// Routes through each narrow passage (tests/geometry/passages_test.cpp), with the default
/// options and with a roadmap only the passage search can complete.
void BM_PassageRoutes(benchmark::State& state) {
  const auto scenes = passageScenes();
  const auto& scene = scenes[static_cast<std::size_t>(state.range(0))];
  RouteOptions options;
  if (state.range(1) == 1) {
    options.free_samples = 0;
    options.repair_rounds = 0;
    options.bounds_margin_m = 1.0;
  }
  RouteStats stats;
  bool reachable = false;
  for (auto _ : state) {
    RouteMap routes = buildRoutes(scene.world, scene.points, cfplan::testing::kPassageRequired, scene.workspace, options);
    stats = routes.stats();
    reachable = routes.reachable(0, 1);
  }
  state.SetLabel(scene.name + (state.range(1) == 1 ? ", starved" : ""));
  state.counters["reachable"] = reachable;
  state.counters["cells"] = static_cast<double>(stats.passage_cells);
  state.counters["queries"] = static_cast<double>(stats.distance_queries);
}
BENCHMARK(BM_PassageRoutes)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);

/// One pass through the stages with wall-clock times, as the solve pipeline would run them.
void printStageTable() {
  auto t0 = std::chrono::steady_clock::now();
  const auto meshes = stressMeshes();
  std::size_t triangles = 0;
  for (const auto& m : meshes) triangles += m.triangles.size();
  const double t_meshes = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const CollisionWorld world = buildWorld(meshes);
  const double t_world = seconds(t0);
  const auto points = stressPoints(world);
  t0 = std::chrono::steady_clock::now();
  const RouteMap routes = buildRoutes(world, points, kInflation, kHall);
  const double t_routes = seconds(t0);
  const Trajectory traj = routeTrajectory(routes);
  t0 = std::chrono::steady_clock::now();
  const LimitCheck check = certifyClearance(traj, world, 0.9 * kInflation);
  const double t_cert = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const auto minimum = minimumClearance(traj, world);
  const double t_min = seconds(t0);
  std::size_t unreachable = routes.unreachableFrom(0).size();
  std::printf("\nstress world: %zu meshes, %zu triangles, %zu points\n", meshes.size(), triangles, points.size());
  std::printf("  %-34s %8.3f s\n", "generate meshes", t_meshes);
  std::printf("  %-34s %8.3f s\n", "build world (BVHs, inside tests)", t_world);
  std::printf("  %-34s %8.3f s   (%zu nodes, %zu edges, %zu queries, %zu unreachable)\n", "routes + distance matrix", t_routes,
              routes.stats().nodes, routes.stats().edges, routes.stats().distance_queries, unreachable);
  std::printf("  %-34s %8.3f s   (%zu pieces, %s, min %.4f m)\n", "certified clearance", t_cert, traj.size(),
              verdictName(check.verdict), check.peak);
  std::printf("  %-34s %8.3f s   (%.4f m at %.2f s)\n", "minimum clearance (1 mm)", t_min, minimum ? minimum->distance_m : 0.0,
              minimum ? minimum->time_s : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printStageTable();
  return 0;
}
