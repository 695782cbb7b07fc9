// OcclusionGrid: where an occupied voxel might be, coarsely — one byte per cell of 4 x 4 x 4
// voxels (20 cm at 5 cm), set for every cell that holds an occupied voxel and for its 26
// neighbours. A segment whose sample points (a cell apart) all fall in clear cells cannot
// pass through an occupied voxel: every point of the segment lies within half a cell of a
// sample, so in its cell or a neighbour of it. The gain walk skips the clear start of the
// stretch before the target's box (ForEachRayKey's skip_until), which leaves the scores
// unchanged.
//
// Built from one state of a map; immutable after, so any number of threads may query it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "server/map/semantic_map.h"

namespace save::planner {

class OcclusionGrid {
 public:
  explicit OcclusionGrid(const SemanticMap& map);
  /* How far along the segment from `origin` along unit `direction` for `length` metres
     no occupied voxel can be: `length` when it is all clear, else up to half a cell past
     the last clear sample before the first that may hold one (0 when that is the first). */
  double ClearUntil(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const;

 private:
  static constexpr int kCellBits = 2;   // 4 voxels per cell edge
  bool MayOcclude(const Eigen::Vector3d& p) const;

  KeyMath math_;
  double cell_m_;
  int x0_ = 0, y0_ = 0, z0_ = 0, nx_ = 0, ny_ = 0, nz_ = 0;   // the cells held, in cell units
  std::vector<uint8_t> flags_;
};

}  // namespace save::planner
