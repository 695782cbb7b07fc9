#include "server/nbv/occlusion_grid.h"

#include <algorithm>
#include <cmath>

namespace save::planner {

OcclusionGrid::OcclusionGrid(const SemanticMap& map)
    : math_(map.keys()),
      cell_m_(map.resolution() * (1 << kCellBits)),
      spacing_m_(kSpacingOfGrowth * 2.0 * kGrowVoxels * map.resolution()) {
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

double OcclusionGrid::ClearUntil(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const {
  if (!usable_) return 0.0;
  if (flags_.empty()) return length;
  // Every point within half a sample spacing of a clear sample lies less than kGrowVoxels
  // voxels from it on every axis, so in a voxel at most kGrowVoxels keys from the sample's,
  // none of which is occupied when the sample's cell is clear. The samples a spacing apart
  // leave no point of the segment farther than that from one.
  //
  // A segment that leaves the map's key range is known clear nowhere (the range is a box:
  // its two ends tell). The samples' cells are computed in doubles, the cell coordinate
  // x / cell + kTreeMax / 2 floored as KeyMath does it: where rounding puts a sample on a
  // boundary in the neighbouring cell, that cell certifies it as well, the point being
  // nearer to it than the tenth of a voxel the spacing leaves to spare.
  VoxelKey first, last;
  const Eigen::Vector3d end = origin + length * direction;
  if (!math_.ToKey(origin.x(), origin.y(), origin.z(), &first) || !math_.ToKey(end.x(), end.y(), end.z(), &last)) {
    return 0.0;
  }
  const double spacing = spacing_m_;
  const double per_cell = 1.0 / cell_m_;
  constexpr double kCellOffset = KeyMath::kTreeMax >> kCellBits;
  // The sample's cell, relative to the grid, on each axis: o + t d in cell units.
  const Eigen::Vector3d u0 = origin * per_cell + Eigen::Vector3d::Constant(kCellOffset) -
                             Eigen::Vector3d(x0_, y0_, z0_);
  const Eigen::Vector3d du = direction * per_cell;
  const int samples = static_cast<int>(length / spacing) + 1;   // the last at `length`
  for (int i = 0; i <= samples; ++i) {
    const double t = std::min(length, i * spacing);
    // Both ends on the map: u >= -x0 > -2^15. Offset by 2^16 before the cast, which then floors.
    const int cx = static_cast<int>(u0.x() + t * du.x() + 65536.0) - 65536;
    const int cy = static_cast<int>(u0.y() + t * du.y() + 65536.0) - 65536;
    const int cz = static_cast<int>(u0.z() + t * du.z() + 65536.0) - 65536;
    const bool inside = static_cast<unsigned>(cx) < static_cast<unsigned>(nx_) &&
                        static_cast<unsigned>(cy) < static_cast<unsigned>(ny_) &&
                        static_cast<unsigned>(cz) < static_cast<unsigned>(nz_);
    if (inside && flags_[(static_cast<size_t>(cz) * ny_ + cy) * nx_ + cx] != 0) {
      return i == 0 ? 0.0 : std::min(length, (i - 0.5) * spacing);
    }
    if (t >= length) break;
  }
  return length;
}

}  // namespace save::planner
