// End-to-end `cfplan solve` pipeline (routes, order, optimise, certify; export is timed by
// the CLI's --json report): the bundled missions, and a stress mission of 100 waypoints
// among 50 mesh obstacles with more than 100,000 triangles. Prints per-stage times, the
// flight time against the route length / speed limit, and the certified peaks.
//   build/bench/bench_solve [--skip-stress]
//   build/bench/bench_solve --fleet K --warehouse N   K drones share the warehouse (cfplan solve)
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/app.hpp"
#include "cli/mission_reader.hpp"
#include "planner/pipeline.hpp"
#include "core/error.hpp"
#include "geometry/mesh.hpp"

namespace {

using namespace cfplan;

// A lower bound on the flight time of the route (issue 27): a point mass under the speed and
// acceleration limits, flying each run between the rests the mission requires (start,
// take-off and landing columns, holds, the ends of legs) along the route's polyline as if
// it were straight (corners only cost time), with a trapezoidal profile: L / v + v / a, or
// 2 sqrt(L / a) when the run is too short to reach v. Holds add their time. Rests the
// planner adds for blob hand-overs are not counted.
double pointMassBound_s(const planner::Plan& plan, const Mission& m) {
  const double v = m.limits.velocity_mps, a = m.limits.acceleration_mps2;
  auto run = [&](double length) { return length >= v * v / a ? length / v + v / a : 2.0 * std::sqrt(length / a); };
  const auto& knots = plan.optimised.knots.knots;
  double total = 0.0, length = 0.0;
  for (std::size_t k = 0; k < knots.size(); ++k) {
    if (k > 0) length += (knots[k].position_W - knots[k - 1].position_W).norm();
    total += knots[k].hold_s;
    const bool required = k + 1 == knots.size() || knots[k].hold_s > 0.0 || (knots[k].rest && knots[k].mission_point);
    if (k > 0 && required) {
      total += run(length);
      length = 0.0;
    }
  }
  return total;
}

void writeObj(const std::string& path, const geometry::TriangleMesh& mesh) {
  std::ofstream f(path);
  for (const auto& v : mesh.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

// 50 icospheres of 2,560 triangles (128,000 in all) on a 10 x 5 grid in a 20 x 12 x 4 m
// hall, 100 waypoints between them in three priority classes.
std::string stressMission(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "meshes");
  const geometry::TriangleMesh ball = geometry::icosphere({0, 0, 0}, 0.5, 3);
  writeObj((dir / "meshes" / "ball.obj").string(), ball);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::ofstream m(dir / "stress.yaml");
  m << "cfplan: 1\nname: stress\nvehicle: cf21\nlimits: {velocity: 1.5, acceleration: 2.5}\n"
    << "workspace: {min: [-1, -1, 0], max: [21, 13, 4]}\nstart: {position: [0, 0, 1]}\nwaypoints:\n";
  int k = 0;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      // between the balls (centres at x = 2 + 2i, y = 1.55 + 2.2j, z = 1.1): at least 0.2 m from them
      const double x = 1.0 + 2.0 * i + jitter(rng), y = 1.0 + 1.1 * j + jitter(rng) * 0.3;
      const double z = 0.8 + 0.25 * (j % 4);
      m << "  - {id: w" << k << ", position: [" << x << ", " << y << ", " << z << "], priority: " << 1 + k % 3 << "}\n";
      ++k;
    }
  }
  m << "obstacles:\n";
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 5; ++j) {
      m << "  - {mesh: meshes/ball.obj, position: [" << 2.0 + 2.0 * i << ", " << 1.55 + 2.2 * j << ", 1.1]}\n";
    }
  }
  m << "solver: {seed: 1, tsp: {time_limit: 3.0}}\n";
  return (dir / "stress.yaml").string();
}

// An obstacle-free zigzag of eight 3 m legs at 0.3 m spacing, each corner a near-reversal,
// with two holds and two yaw targets, flown in the given order and back to the start.
std::string zigzagMission(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream m(dir / "zigzag.yaml");
  m << "cfplan: 1\nname: zigzag\nvehicle: cf21\nlimits: {velocity: 1.5, acceleration: 2.5}\n"
    << "workspace: {min: [-1, -1, 0], max: [5, 5, 3]}\nstart: {position: [0, 0, 1]}\nwaypoints:\n";
  for (int k = 0; k < 8; ++k) {
    m << "  - {id: z" << k << ", position: [" << (k % 2 == 0 ? 3 : 0) << ", " << 0.3 * (k + 1) << ", " << (k % 3 == 1 ? 1.2 : 1.0) << "]"
      << (k == 1 ? ", hold: 1.0" : k == 4 ? ", hold: 0.5" : "") << (k == 2 ? ", yaw: 1.57" : k == 5 ? ", yaw: 0" : "") << "}\n";
  }
  m << "solver: {seed: 1, order: as_given}\n";
  return (dir / "zigzag.yaml").string();
}

// A warehouse of `n` waypoints: six shelf rows of 18 x 0.8 x 3 m in a 24 x 16 x 4 m hall,
// waypoints in the aisles at three heights, three priority classes, a take-off pad on the
// floor. Routes go round the rows' ends or over them (1 m below the ceiling).
std::string warehouseMission(const std::filesystem::path& dir, int n) {
  std::filesystem::create_directories(dir);
  std::mt19937 rng(static_cast<unsigned>(n));
  std::uniform_real_distribution<double> along(3.5, 20.5), unit(0.0, 1.0);
  const std::string name = "warehouse" + std::to_string(n);
  std::ofstream m(dir / (name + ".yaml"));
  m << "cfplan: 1\nname: " << name << "\nvehicle: cf21\nlimits: {velocity: 1.5, acceleration: 2.5}\n"
    << "workspace: {min: [0, 0, 0], max: [24, 16, 4]}\nstart: {position: [1, 1, 0]}\nwaypoints:\n";
  for (int k = 0; k < n; ++k) {
    const int aisle = static_cast<int>(unit(rng) * 7.0);  // 7 aisles around and between 6 rows
    const double y = 1.4 + 2.2 * aisle + 0.3 * (unit(rng) - 0.5);
    const double z = 0.8 + 0.8 * static_cast<int>(unit(rng) * 3.0);
    m << "  - {id: p" << k << ", position: [" << along(rng) << ", " << y << ", " << z << "], priority: " << 1 + k % 3 << "}\n";
  }
  m << "obstacles:\n";
  for (int r = 0; r < 6; ++r) m << "  - {id: row" << r << ", box: {center: [12, " << 2.5 + 2.2 * r << ", 1.5], size: [18, 0.8, 3]}}\n";
  m << "solver: {seed: 1}\n";
  return (dir / (name + ".yaml")).string();
}

// The warehouse flown by `k` drones from pads along the hall's south wall, 1 m apart, as
// `cfplan solve` plans a fleet mission (allocation, each flight certified, separation).
std::string fleetWarehouseMission(const std::filesystem::path& dir, int n, int k) {
  const std::string single = warehouseMission(dir, n);
  std::ifstream in(single);
  std::stringstream text;
  text << in.rdbuf();
  std::string m = text.str();
  const std::string pad = "start: {position: [1, 1, 0]}\n";
  std::ostringstream fleet;
  fleet << "fleet:\n  drones:\n";
  for (int d = 0; d < k; ++d) fleet << "    - {id: cf" << d + 1 << ", start: {position: [" << 1 + d << ", 0.6, 0]}}\n";
  m.replace(m.find(pad), pad.size(), fleet.str());
  m.replace(m.find("name: warehouse"), 15, "name: fleet" + std::to_string(k) + "-warehouse");
  const std::string path = (dir / ("fleet" + std::to_string(k) + "-warehouse" + std::to_string(n) + ".yaml")).string();
  std::ofstream(path) << m;
  return path;
}

void runFleet(const std::string& path, const std::filesystem::path& out_dir) {
  std::vector<std::string> args = {"cfplan", "solve", "--json", "--formats", "poly4d", path, "-o", out_dir.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const auto t0 = std::chrono::steady_clock::now();
  const int code = cli::runMain(static_cast<int>(argv.size()), argv.data(), out, err);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (code != 0) {
    std::printf("%s: exit %d: %s", path.c_str(), code, err.str().c_str());
    return;
  }
  const nlohmann::json doc = nlohmann::json::parse(out.str());
  std::size_t waypoints = 0;
  for (const auto& d : doc["drones"]) waypoints += d["order"].size();
  const double bound = doc["allocation"]["lower_bound"].get<double>();
  std::printf("%-24s %3zu drones %4zu wps  makespan %7.2f s  bound %7.2f s (%s)  ratio %.3f  separation %.3f (>= 2)  %.1f s\n",
              doc["mission"].get<std::string>().c_str(), doc["drones"].size(), waypoints, doc["makespan_s"].get<double>(), bound,
              doc["allocation"]["lower_bound_name"].get<std::string>().c_str(), doc["makespan_s"].get<double>() / bound,
              doc["separation"]["attained"].is_number() ? doc["separation"]["attained"].get<double>() : 0.0, seconds);
  for (const auto& d : doc["drones"]) {
    std::printf("%*s%-5s %4zu wps %7.2f s%s\n", 26, "", d["id"].get<std::string>().c_str(), d["order"].size(), d["duration_s"].get<double>(),
                d["start_delay_s"].get<double>() > 0 ? (", starts " + std::to_string(d["start_delay_s"].get<double>()) + " s late").c_str() : "");
  }
}

// With `csv_only`, the mission writes no firmware table, so no blob needs a hand-over at
// rest: the same knots without the stops, which shows what those cost.
double run(const std::string& path, bool csv_only = false) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Mission mission = cli::loadMissionOrThrow(path);
    if (csv_only) {
      mission.output.formats = {OutputFormat::kCsv};
      mission.name += " (csv)";
    }
    const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const planner::Plan plan = planner::planMission(mission, {});
    const auto& t = plan.times;
    const double ratio = plan.trajectory().duration_s() / (plan.ordering.length_m / mission.limits.velocity_mps);
    const double bound = plan.trajectory().duration_s() / pointMassBound_s(plan, mission);
    std::printf("%-16s %4zu %4zu %8.1f %7.2f %6.3f %6.3f %6.3f %6.3f %7.3f %6.3f %7.3f  %s\n", mission.name.c_str(),
                mission.waypoints.size(), plan.trajectory().size(), plan.trajectory().duration_s(), ratio, bound, read_s, t.routes_s,
                t.order_s - t.routes_s, t.trajectory_s, t.verify_s, read_s + t.total_s, plan.optimised.optimiser.c_str());
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);  // the process's peak so far: missions run smallest first
    std::printf("%*speak memory %.0f MB\n", 22, "", static_cast<double>(usage.ru_maxrss) / 1024.0);
    if (plan.optimised.knots.handover_stops > 0) std::printf("%*s%zu stops added for blob hand-overs at rest\n", 22, "", plan.optimised.knots.handover_stops);
    for (const auto& c : plan.certificate.report.checks) {
      if (c.name == "continuity" || c.name == "workspace") continue;
      std::printf("%*s%s %.4g %s %.4g %s\n", 22, "", c.name.c_str(), c.peak, c.lowerBound() ? ">=" : "<=", c.limit, c.unit.c_str());
    }
    return plan.trajectory().duration_s();
  } catch (const Error& e) {
    std::printf("%-16s failed: %s\n", path.c_str(), e.what());
  }
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  bool stress = true, bundled = true;
  int fleet = 0;
  std::vector<int> warehouses{50, 100, 200, 500, 1000};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    stress &= a != "--skip-stress";
    if (a == "--warehouse" && i + 1 < argc) {
      // Only these sizes (comma-separated), nothing else; e.g. --warehouse 200
      warehouses.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) warehouses.push_back(std::stoi(item));
      stress = bundled = false;
    }
    if (a == "--fleet" && i + 1 < argc) fleet = std::stoi(argv[++i]);
    if (a == "--emit" && i + 1 < argc) {
      // Writes the warehouse missions into a folder and exits (for `cfplan solve`).
      const std::string out = argv[++i];
      for (int n : warehouses) std::printf("%s\n", warehouseMission(out, n).c_str());
      return 0;
    }
  }
  if (fleet > 0) {
    // The makespan against the allocation's lower bound, the certified separation, the time.
    const auto dir = std::filesystem::temp_directory_path() / "cfplan-bench-fleet";
    for (int n : warehouses) runFleet(fleetWarehouseMission(dir, n, fleet), dir / "out");
    std::filesystem::remove_all(dir);
    return 0;
  }
  std::printf("%-16s %4s %4s %8s %7s %6s %6s %6s %6s %7s %6s %7s  %s\n", "mission", "wps", "pcs", "flight s", "ratio", "bound", "read", "routes",
              "order", "traj", "verify", "total s", "optimiser");
  std::printf("(ratio = flight time / (route length / speed limit), holds included in the flight time; bound = flight time /\n"
              " the point-mass bound: each run between required rests flown straight with a trapezoid under v and a)\n");
  const auto dir = std::filesystem::temp_directory_path() / "cfplan-bench-warehouse";
  for (int n : warehouses) run(warehouseMission(dir, n));
  // The largest once more as a CSV flight: no blob hand-overs, so no rest between the ends
  // (one run of every piece, which the run-by-run stretch must not slow as a whole).
  if (!warehouses.empty()) run(warehouseMission(dir, warehouses.back()), true);
  std::filesystem::remove_all(dir);
  if (!bundled) return 0;
  for (const char* name : {"figure8", "photo_tour", "narrow_gap", "forest", "demo"}) {
    run(std::string(CFPLAN_SOURCE_DIR) + "/missions/" + name + ".yaml");
  }
  {
    const auto zigzag_dir = std::filesystem::temp_directory_path() / "cfplan-bench-zigzag";
    run(zigzagMission(zigzag_dir));
    std::filesystem::remove_all(zigzag_dir);
  }
  // Blob sequences: the inventory needs six poly4d blobs, each hand-over a stop.
  const std::string inventory = std::string(CFPLAN_SOURCE_DIR) + "/missions/inventory.yaml";
  const double split = run(inventory);
  const double whole = run(inventory, true);
  if (split > 0 && whole > 0) {
    std::printf("hand-overs at rest cost %.1f s (%+.1f %%) of flight against the same knots without stops\n", split - whole,
                100.0 * (split - whole) / whole);
  }
  if (stress) {
    const auto dir = std::filesystem::temp_directory_path() / "cfplan-bench-stress";
    run(stressMission(dir));
    std::filesystem::remove_all(dir);
  }
  return 0;
}
