// Frontiers of the navigation grid: free cells next to unknown ones, where exploring can
// reveal more, grouped into 8-connected clusters.
//
// FrontierTracker keeps the set of frontier cells up to date from the cells each scan
// changed (a cell's membership depends on itself and its 8 neighbours, so only those are
// re-examined); Clusters() groups the current set. FindFrontiers() computes the same set
// from scratch over every known cell (the reference, and the benchmark's baseline).
//
// Not thread-safe; owned by a SemanticMap.
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "server/map/nav_grid.h"

namespace save::planner {

struct FrontierCluster {
  std::vector<uint32_t> cells;          // NavGrid::PackCell keys
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();   // mean of the cells' centres, metres
  size_t size() const { return cells.size(); }
};

/* Whether (kx, ky) is a frontier cell: free, with an unknown 8-neighbour. */
bool IsFrontier(const NavGrid& grid, uint16_t kx, uint16_t ky);

/* Every frontier cell, from scratch. */
std::unordered_set<uint32_t> FindFrontiers(const NavGrid& grid);

/* The 8-connected clusters of `cells` with at least `min_size` cells, largest first. */
std::vector<FrontierCluster> ClusterFrontiers(const std::unordered_set<uint32_t>& cells, const KeyMath& math,
                                              size_t min_size);

class FrontierTracker {
 public:
  /* Re-examines the changed cells and their neighbours. */
  void Update(const NavGrid& grid, const std::vector<uint32_t>& changed_cells);
  const std::unordered_set<uint32_t>& cells() const { return cells_; }

 private:
  std::unordered_set<uint32_t> cells_;
};

}  // namespace save::planner
