#include "server/nbv/occlusion_grid.h"

#include <algorithm>
#include <cmath>

namespace save::planner {

OcclusionGrid::OcclusionGrid(const SemanticMap& map) : math_(map.keys()), cell_m_(map.resolution() * (1 << kCellBits)) {
  std::vector<VoxelKey> occupied;
  int lo[3] = {1 << 30, 1 << 30, 1 << 30}, hi[3] = {-(1 << 30), -(1 << 30), -(1 << 30)};
  // Occupied: at or above the threshold, as SemanticMap::StateOf.
  map.store().ForEachAtLeast(map.occupied_log_odds(), [&](const VoxelKey& k, float) {
    occupied.push_back(k);
    const int c[3] = {k.x >> kCellBits, k.y >> kCellBits, k.z >> kCellBits};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], c[i] - 1);
      hi[i] = std::max(hi[i], c[i] + 1);
    }
  });
  if (occupied.empty()) return;
  x0_ = lo[0];
  y0_ = lo[1];
  z0_ = lo[2];
  nx_ = hi[0] - lo[0] + 1;
  ny_ = hi[1] - lo[1] + 1;
  nz_ = hi[2] - lo[2] + 1;
  flags_.assign(static_cast<size_t>(nx_) * ny_ * nz_, 0);
  for (const VoxelKey& k : occupied) {
    const int cx = (k.x >> kCellBits) - x0_, cy = (k.y >> kCellBits) - y0_, cz = (k.z >> kCellBits) - z0_;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) flags_[(static_cast<size_t>(cz + dz) * ny_ + (cy + dy)) * nx_ + (cx + dx)] = 1;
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
  // Every point within half a sample spacing of a clear sample is within one cell index of
  // the sample's cell on every axis: the neighbours the flags include. The samples a
  // spacing apart leave no point of the segment farther than that from one.
  const double spacing = cell_m_;
  const int samples = static_cast<int>(std::ceil(length / spacing));
  for (int i = 0; i <= samples; ++i) {
    if (MayOcclude(origin + std::min(length, i * spacing) * direction)) {
      return i == 0 ? 0.0 : std::min(length, (i - 0.5) * spacing);
    }
  }
  return length;
}

}  // namespace save::planner
