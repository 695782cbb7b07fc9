#include "server/nbv/occlusion_grid.h"

#include <algorithm>
#include <cmath>

namespace save::planner {

OcclusionGrid::OcclusionGrid(const SemanticMap& map)
    : math_(map.keys()), spacing_m_(kSpacingOfGrowth * 2.0 * kGrowVoxels * map.resolution()) {
  std::vector<VoxelKey> occupied;
  int lo[3] = {1 << 30, 1 << 30, 1 << 30}, hi[3] = {-(1 << 30), -(1 << 30), -(1 << 30)};
  // Occupied: at or above the threshold, as SemanticMap::StateOf.
  map.store().ForEachAtLeast(map.occupied_log_odds(), [&](const VoxelKey& k, float) {
    occupied.push_back(k);
    const int c[3] = {k.x, k.y, k.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], (c[i] - kGrowVoxels) >> kCellBits);
      hi[i] = std::max(hi[i], (c[i] + kGrowVoxels) >> kCellBits);
    }
  });
  if (occupied.empty()) return;
  x0_ = lo[0];
  y0_ = lo[1];
  z0_ = lo[2];
  nx_ = hi[0] - lo[0] + 1;
  ny_ = hi[1] - lo[1] + 1;
  nz_ = hi[2] - lo[2] + 1;
  if (static_cast<size_t>(nx_) * ny_ * nz_ > kMaxCells) {
    usable_ = false;   // a map spread too far for its box of cells: nothing is skipped
    return;
  }
  flags_.assign(static_cast<size_t>(nx_) * ny_ * nz_, 0);
  // Each occupied voxel grown by kGrowVoxels: the cells that block touches.
  for (const VoxelKey& k : occupied) {
    const int x_lo = ((k.x - kGrowVoxels) >> kCellBits) - x0_, x_hi = ((k.x + kGrowVoxels) >> kCellBits) - x0_;
    const int y_lo = ((k.y - kGrowVoxels) >> kCellBits) - y0_, y_hi = ((k.y + kGrowVoxels) >> kCellBits) - y0_;
    const int z_lo = ((k.z - kGrowVoxels) >> kCellBits) - z0_, z_hi = ((k.z + kGrowVoxels) >> kCellBits) - z0_;
    for (int cz = z_lo; cz <= z_hi; ++cz) {
      for (int cy = y_lo; cy <= y_hi; ++cy) {
        for (int cx = x_lo; cx <= x_hi; ++cx) flags_[(static_cast<size_t>(cz) * ny_ + cy) * nx_ + cx] = 1;
      }
    }
  }
}

bool OcclusionGrid::MayOcclude(const Eigen::Vector3d& p) const {
  if (flags_.empty()) return false;
  VoxelKey k;
  if (!math_.ToKey(float(p.x()), float(p.y()), float(p.z()), &k)) return true;   // off the map: say yes, to be safe
  const int cx = (k.x >> kCellBits) - x0_, cy = (k.y >> kCellBits) - y0_, cz = (k.z >> kCellBits) - z0_;
  if (cx < 0 || cy < 0 || cz < 0 || cx >= nx_ || cy >= ny_ || cz >= nz_) return false;
  return flags_[(static_cast<size_t>(cz) * ny_ + cy) * nx_ + cx] != 0;
}

double OcclusionGrid::ClearUntil(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const {
  if (!usable_) return 0.0;
  // Every point within half a sample spacing of a clear sample lies less than kGrowVoxels
  // voxels from it on every axis, so in a voxel at most kGrowVoxels keys from the sample's,
  // none of which is occupied when the sample's cell is clear. The samples a spacing apart
  // leave no point of the segment farther than that from one.
  const double spacing = spacing_m_;
  const int samples = static_cast<int>(std::ceil(length / spacing));
  for (int i = 0; i <= samples; ++i) {
    if (MayOcclude(origin + std::min(length, i * spacing) * direction)) {
      return i == 0 ? 0.0 : std::min(length, (i - 0.5) * spacing);
    }
  }
  return length;
}

}  // namespace save::planner
