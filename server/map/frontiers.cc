#include "server/map/frontiers.h"

#include <algorithm>

namespace save::planner {
namespace {

constexpr int kNeighbours[8][2] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};

}  // namespace

bool IsFrontier(const NavGrid& grid, uint16_t kx, uint16_t ky) {
  if (grid.State(kx, ky) != CellState::kFree) return false;
  for (const auto& [dx, dy] : kNeighbours) {
    if (grid.State(static_cast<uint16_t>(kx + dx), static_cast<uint16_t>(ky + dy)) == CellState::kUnknown) return true;
  }
  return false;
}

std::unordered_set<uint32_t> FindFrontiers(const NavGrid& grid) {
  std::unordered_set<uint32_t> cells;
  grid.ForEachKnown([&](uint16_t kx, uint16_t ky, CellState state) {
    if (state == CellState::kFree && IsFrontier(grid, kx, ky)) cells.insert(NavGrid::PackCell(kx, ky));
  });
  return cells;
}

std::vector<FrontierCluster> ClusterFrontiers(const std::unordered_set<uint32_t>& cells, const KeyMath& math,
                                              size_t min_size) {
  std::vector<FrontierCluster> clusters;
  std::unordered_set<uint32_t> seen;
  std::vector<uint32_t> stack;
  for (const uint32_t start : cells) {
    if (!seen.insert(start).second) continue;
    FrontierCluster cluster;
    stack.assign(1, start);
    while (!stack.empty()) {
      const uint32_t c = stack.back();
      stack.pop_back();
      cluster.cells.push_back(c);
      const uint16_t kx = static_cast<uint16_t>(c >> 16), ky = static_cast<uint16_t>(c & 0xFFFF);
      for (const auto& [dx, dy] : kNeighbours) {
        const uint32_t n = NavGrid::PackCell(static_cast<uint16_t>(kx + dx), static_cast<uint16_t>(ky + dy));
        if (cells.count(n) && seen.insert(n).second) stack.push_back(n);
      }
    }
    if (cluster.size() < min_size) continue;
    std::sort(cluster.cells.begin(), cluster.cells.end());
    for (const uint32_t c : cluster.cells) {
      cluster.centroid += Eigen::Vector2d(math.ToCoord(static_cast<uint16_t>(c >> 16)), math.ToCoord(static_cast<uint16_t>(c & 0xFFFF)));
    }
    cluster.centroid /= double(cluster.size());
    clusters.push_back(std::move(cluster));
  }
  std::sort(clusters.begin(), clusters.end(), [](const FrontierCluster& a, const FrontierCluster& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.cells.front() < b.cells.front();
  });
  return clusters;
}

void FrontierTracker::Update(const NavGrid& grid, const std::vector<uint32_t>& changed_cells) {
  std::unordered_set<uint32_t> examine;
  for (const uint32_t c : changed_cells) {
    const uint16_t kx = static_cast<uint16_t>(c >> 16), ky = static_cast<uint16_t>(c & 0xFFFF);
    examine.insert(c);
    for (const auto& [dx, dy] : kNeighbours) {
      examine.insert(NavGrid::PackCell(static_cast<uint16_t>(kx + dx), static_cast<uint16_t>(ky + dy)));
    }
  }
  for (const uint32_t c : examine) {
    if (IsFrontier(grid, static_cast<uint16_t>(c >> 16), static_cast<uint16_t>(c & 0xFFFF))) {
      cells_.insert(c);
    } else {
      cells_.erase(c);
    }
  }
}

}  // namespace save::planner
