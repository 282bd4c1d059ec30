#pragma once
// Resolution-complete search for routes through narrow passages, the fallback of the
// roadmap (routes.cpp) when sampling leaves mission points apart.
//
// Cells of an octree over the routes' region are classified by one distance query at their
// centre (the distance is 1-Lipschitz): *free* when every point of the cell has room for the
// sphere (clearance at the centre >= half diagonal + a margin), *blocked* when no point has
// (clearance < -half diagonal), *mixed* otherwise. A* runs over free and mixed cells joined
// across shared faces; the mixed cells on the path it finds are split and the search runs
// again, until the path's legs between cell centres are certified (found) or no path is
// left. Work concentrates
// where it decides something: along the current best path, not over every surface.
//
// What the answer means:
// - found: a polyline through cells whose centres are free, every leg certified by the
//   roadmap's own edge test (the caller adds them as roadmap edges after the same test);
// - no passage: no chain of cells that are not blocked joins the points within the region.
//   Blocked cells hold no free point, so this is a proof (reported only when no undecided
//   cell at the stage's floor and no failed leg was left out);
// - below floor: none found down to the floor; a passage, if any, is narrower than the
//   floor resolves (see RouteOptions::passage_floor_m);
// - budget: the cell budget ran out first.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace cfplan::geometry::detail {

struct PassageOptions {
  /// Cells are not split below this edge length (the finest cells have edges in [floor, 2 floor)).
  double floor_m = 5e-4;
  /// Free cells keep this much room beyond their half diagonal, so that every leg inside one
  /// has at least this clearance (the roadmap's edge test needs half its resolution).
  double margin_m = 6e-4;
  /// Before the first search every undecided cell is split down to this edge (0.7 of the
  /// inflation: a wall of any thickness is then sealed by blocked cells), so that the
  /// path-directed splitting that follows only has openings left to decide.
  double seal_edge_m = 0.08;
  /// Cells created over all searches of one map (about 100 bytes and one distance query each).
  std::size_t max_cells = 400000;
  /// Cells expanded by A* over all searches (about 1 us each): bounds the time where the
  /// region is large and every candidate fails (a closed wall across it).
  std::size_t max_expansions = 3000000;
};

enum class PassageOutcome {
  kFound,
  kNoPassage,     ///< proven: no free point connects them
  kBelowFloor,    ///< none at the floor resolution: cells of the floor size were left undecided
  kBudget,        ///< the cell budget ran out
};

struct PassageResult {
  PassageOutcome outcome = PassageOutcome::kNoPassage;
  std::vector<Eigen::Vector3d> line;  ///< from ... to when found
};

class PassageSearch {
 public:
  /// Clearance beyond the inflation at a point (distance to the nearest obstacle minus the
  /// sphere's radius), allowed to return `cap` when it is at least `cap`.
  using Clearance = std::function<double(const Eigen::Vector3d& p, double cap)>;
  /// Whether the straight leg a-b is free (the roadmap's edge test).
  using Certify = std::function<bool(const Eigen::Vector3d& a, const Eigen::Vector3d& b)>;

  /// The region (the workspace interior, or the roadmap's sampling box) must have a positive
  /// extent on every axis.
  PassageSearch(Clearance clearance, Certify certify, const Eigen::Vector3d& region_lo, const Eigen::Vector3d& region_hi,
                const PassageOptions& options = {});

  /// A route from `from` to `to` (both free points of the region) through cells whose
  /// centres are free, every leg certified. Cells split by one search stay split for the next.
  PassageResult connect(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

  std::size_t cellCount() const { return cells_.size(); }
  std::size_t searches() const { return searches_; }
  std::size_t iterations() const { return iterations_; }
  std::size_t expansions() const { return expansions_; }

 private:
  enum class State : std::uint8_t { kFree, kMixed, kBlocked };
  struct Cell {
    std::array<std::int64_t, 3> index{};  ///< in cells of its level
    int level = 0;
    State state = State::kMixed;
    float room = 0;                 ///< clearance at the centre (capped)
    std::uint32_t first_child = 0;  ///< 0: a leaf (the roots come first, so no child has index 0)
  };

  std::uint32_t addCell(int level, const std::array<std::int64_t, 3>& index);
  void split(std::uint32_t cell);
  bool splittable(const Cell& c) const;
  Eigen::Vector3d size(int level) const;
  Eigen::Vector3d lower(const Cell& c) const;
  Eigen::Vector3d centre(const Cell& c) const { return lower(c) + 0.5 * size(c.level); }
  std::uint32_t locate(const Eigen::Vector3d& p) const;
  /// Leaves sharing a face patch with leaf `c` across its face (axis, side -1 or +1).
  void faceNeighbours(const Cell& c, int axis, int side, std::vector<std::uint32_t>& out) const;
  void collectFace(std::uint32_t cell, int axis, int bit, std::vector<std::uint32_t>& out) const;
  /// Centre of the face patch that leaves a and b share.
  Eigen::Vector3d patchCentre(const Cell& a, const Cell& b) const;
  std::vector<std::uint32_t> cheapestPath(std::uint32_t start, std::uint32_t goal, const Eigen::Vector3d& target,
                                          bool* floor_left_out);
  void seal();
  /// The legs of a cell path: `from`, the inner cells' centres (with the shared patch's
  /// centre between two free cells), `to`; leg k ends at a point of cell owner[k].
  void legs(const std::vector<std::uint32_t>& path, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
            std::vector<Eigen::Vector3d>& line, std::vector<std::uint32_t>& owner) const;

  Clearance clearance_;
  Certify certify_;
  Eigen::Vector3d lo_, root_size_;
  std::array<std::int64_t, 3> roots_{};
  int max_level_ = 0;
  PassageOptions o_;
  std::vector<Cell> cells_;
  std::unordered_map<std::uint64_t, std::uint32_t> by_key_;
  std::size_t searches_ = 0, iterations_ = 0, expansions_ = 0;
  bool sealed_ = false;
  int split_level_ = 0;  ///< cells of this level are not split in the current stage
  // A* buffers, kept between searches: entries are valid where stamp_ == the search's stamp.
  std::vector<double> cost_;
  std::vector<std::uint32_t> prev_, stamp_;
  std::uint32_t current_stamp_ = 0;
  /// Neighbouring cells whose leg failed and neither of which can be split in this stage.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> dead_;
};

}  // namespace cfplan::geometry::detail
