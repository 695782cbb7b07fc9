// visible-surface: the distinct unknown voxels of the box that the view's rays meet first
// (each ray, through free voxels, to its first voxel in the box that is not free). A ray
// reveals at most one surface point, so this counts the surface a view can add, in voxels,
// rather than the depth of unknown air behind it; an object's hidden interior, shut in
// by its seen surface, adds nothing. An occupied voxel that a ray crosses beside the box
// of the points that hit it does not stop the ray (PassesBesideHits): under a desk, the
// voxels of the aprons and of the top's underside hold their surface in part of their
// height, and the rays that pass below it are what a view from under the overhang sees. s-ave-plus judges saturation on it. In a header of its
// own so that the benchmark's OctoMap baseline scores with the very same code
// (MetricScorer<VisibleSurface>), as for unobserved-voxel. In an unnamed namespace: each
// file that includes it has its own, and the walk instantiated for an internal type is
// inlined and laid out as one file's code (with external linkage S-AvE+'s gain time was
// 14 % longer).
#pragma once

#include <cstdint>

#include "server/map/key_set.h"
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct VisibleSurface {
  static constexpr bool kNeedsEntropy = false;
  static constexpr bool kPassesBesideHits = true;
  bool ray_done = false;
  // The distinct voxels met, in a flat table: most rays meet a voxel another ray met
  // before, and a node-based set's lookups and allocations were a sixth of S-AvE+'s gain
  // time.
  KeySet voxels;
  uint32_t count = 0;
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    if (ray_done || v.state == VoxelState::kFree) return;
    ray_done = true;   // the first voxel that is not free ends what this ray can reveal
    if (v.state == VoxelState::kUnknown) count += voxels.Insert(v.key.Pack(), count) == count;
  }
  bool RayDone() const { return ray_done; }   // the walk stops there: what follows scores nothing
  void EndRay(const RayOutcome&) { ray_done = false; }
  double Result() const { return static_cast<double>(count); }
};

}  // namespace
}  // namespace save::planner
