// OcclusionGrid: where an occupied voxel might be, coarsely — one byte per cell of 2 x 2 x 2
// voxels (10 cm at 5 cm), set for every cell that holds a voxel within two keys of an
// occupied one on every axis (the occupied voxels grown by two voxels). A sample point in a
// clear cell has no occupied voxel within two voxels of it, so a segment whose sample
// points, 0.95 of four voxels apart (every point of it within 1.9 voxels of one), all fall
// in clear cells cannot pass through an occupied voxel, with a tenth of a voxel to spare
// for the DDA's rounding. The gain walk skips the clear start of the stretch before the
// target's box (ForEachRayKey's skip_until), which leaves the scores unchanged.
//
// The flags follow the surfaces closely: the first clear cell above an occupied voxel
// begins 10–15 cm over its top face, where cells of four voxels grown by a cell began
// 20–35 cm over it, and most rays to an object's lower half pass that close to the floor.
//
// The bytes span the occupied voxels' bounding box, at most kMaxCells of them (32 MiB: a
// box of 160 x 100 x 2 m). A map spread wider (two far ends of a long path) gets no grid,
// and its gain walks skip nothing: the same gains, walked in full.
//
// Built from one state of a map; immutable after, so any number of threads may query it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "server/map/semantic_map.h"

namespace save::planner {

class OcclusionGrid {
 public:
  explicit OcclusionGrid(const SemanticMap& map);
  /* How far along the segment from `origin` along unit `direction` for `length` metres
     no occupied voxel can be: `length` when it is all clear, else up to half a spacing
     past the last clear sample before the first that may hold one (0 when that is the
     first, when the map holds occupied voxels and the segment leaves its key range, or when
     the map is too wide for a grid). */
  double ClearUntil(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const;

 private:
  static constexpr int kCellBits = 1;     // 2 voxels per cell edge
  static constexpr int kGrowVoxels = 2;   // the occupied voxels grown by this many on each side
  // The samples' spacing, as a share of twice the growth: half a spacing is less than the
  // growth by a tenth of a voxel.
  static constexpr double kSpacingOfGrowth = 0.95;
  static constexpr size_t kMaxCells = size_t{1} << 25;

  KeyMath math_;
  double cell_m_;
  double spacing_m_;
  int x0_ = 0, y0_ = 0, z0_ = 0, nx_ = 0, ny_ = 0, nz_ = 0;   // the cells held, in cell units
  std::vector<uint8_t> flags_;
  bool usable_ = true;   // false: the cells would pass kMaxCells, and none were made
};

}  // namespace save::planner
