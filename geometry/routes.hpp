#pragma once
// Obstacle-aware shortest routes between mission points: one roadmap for all of them, one
// Dijkstra search per point, then line-of-sight shortcutting. They give the ordering its
// distance matrix and the optimiser its initial route.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/mission.hpp"
#include "geometry/world.hpp"

namespace cfplan::geometry {

struct RouteOptions {
  /// Offsets the quasi-random (Halton) sequence that places the free-space nodes; the same
  /// seed and input give the same routes.
  std::uint64_t seed = 1;
  /// Nodes spread over the region (the workspace, or the bounds of points and obstacles).
  int free_samples = 1000;
  /// Each node is joined to this many nearest nodes (mission points to twice as many).
  int neighbours = 10;
  /// Nodes on every edge of each obstacle's inflated bounding box, at most this far apart:
  /// the routes around obstacles and through gaps between them run through these.
  double bounds_spacing_m = 0.4;
  /// Bounding-box nodes sit this far outside the inflated box.
  double bounds_margin_m = 0.02;
  /// Segment checks: a stretch shorter than this that cannot be shown free counts as blocked.
  double resolution_m = 1e-3;
  /// Extra sampling rounds around mission points that are not yet connected to the first.
  int repair_rounds = 4;
  int repair_samples = 200;
  /// Passes that pull each shortcut route taut around the obstacles. 0 keeps the bends at
  /// roadmap nodes: routes a few per cent longer, but each pass costs about as much as the
  /// whole matrix without it (stress world: 4 s -> 20 s for 3 passes), so it is off for
  /// the all-pairs matrix; worth a few passes on small missions.
  int relax_passes = 0;
  /// Vertices moved by the relaxation keep this room beyond the inflation (keeps their legs
  /// cheap to certify; costs about this much length per bend).
  double relax_margin_m = 0.01;
  /// Worker threads for the searches and shortcuts (0 = one per core); results do not depend on it.
  int threads = 0;
  /// Passage search: where mission points are still apart after the repair rounds, an octree
  /// over the region is refined along the cheapest candidate path until the path runs
  /// through cells that are wholly free, or no candidate is left (geometry/detail/
  /// passage_search.hpp). Its cells are not split below `passage_floor_m` (the finest have
  /// edges in [floor, 2 floor)). With the default 0.5 mm and resolution_m = 1 mm, a
  /// passage whose centres have room for a ball of 2.4 mm radius all along the way (walls
  /// 2 inflation + 4.7 mm apart, in any orientation; 3.9 mm for walls along the axes of
  /// the region) is found, unless `passage_max_cells` runs out first (about 100 bytes a cell; 0
  /// turns the search off).
  double passage_floor_m = 5e-4;
  std::size_t passage_max_cells = 400000;
};

struct RouteStats {
  std::size_t nodes = 0;
  std::size_t edges = 0;          ///< roadmap edges shown free
  std::size_t segment_checks = 0;
  std::size_t distance_queries = 0;
  std::size_t roadmap_queries = 0;  ///< of distance_queries, those spent building the roadmap
  std::size_t passage_searches = 0;   ///< pairs of roadmap components the passage search tried to join
  std::size_t passages_found = 0;
  std::size_t passages_disproven = 0;  ///< shown not to exist (no free point joins them)
  std::size_t passage_cells = 0;      ///< octree cells it classified (one distance query each)
};

class RouteMap {
 public:
  /// Number of mission points.
  std::size_t size() const { return static_cast<std::size_t>(distances_.rows()); }
  /// Length of the route from point i to point j in metres; +inf when unreachable, 0 for i == j.
  double distance(std::size_t i, std::size_t j) const { return distances_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)); }
  /// Every distance(i, j); symmetric.
  const Eigen::MatrixXd& distances() const { return distances_; }
  /// The route from point i to point j, both included, as a collision-free polyline for a
  /// sphere of the inflation radius; empty when unreachable, the point itself when i == j. path(j, i) is path(i, j) reversed.
  std::vector<Eigen::Vector3d> path(std::size_t i, std::size_t j) const;
  bool reachable(std::size_t i, std::size_t j) const;
  /// The points with no route from `origin` (in ascending order).
  std::vector<std::size_t> unreachableFrom(std::size_t origin = 0) const;
  const RouteStats& stats() const { return stats_; }

 private:
  friend RouteMap buildRoutes(const CollisionWorld&, std::vector<Eigen::Vector3d>, double, std::optional<Workspace>,
                              const RouteOptions&);
  std::vector<Eigen::Vector3d> points_;
  Eigen::MatrixXd distances_;
  std::vector<std::vector<Eigen::Vector3d>> paths_;  // i < j at i * n + j
  RouteStats stats_;
};

/// Routes for a sphere of radius `inflation_m` (vehicle radius + clearance) between every
/// pair of `points`, staying inside `workspace` when given. A point inside an obstacle or
/// nearer than the inflation is unreachable.
RouteMap buildRoutes(const CollisionWorld& world, std::vector<Eigen::Vector3d> points, double inflation_m,
                     std::optional<Workspace> workspace, const RouteOptions& options = {});

/// Whether a sphere of radius `inflation_m` moving along the segment a-b stays clear of every
/// obstacle (certified by covering the segment with balls free of obstacles).
bool segmentFree(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double inflation_m,
                 double resolution_m = 1e-3);

}  // namespace cfplan::geometry
