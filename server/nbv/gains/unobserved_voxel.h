// unobserved-voxel (the paper's): the sum of P_v over the unknown voxels in the box. With
// p = 0.5 a ray adds 0.5 + 0.25 + ..., like the original's 0.5^k. In a header of its own
// so that the benchmark's OctoMap baseline scores with the very same code, called directly
// (MetricScorer<UnobservedVoxel>) rather than through RayScorer's virtual calls.
#pragma once

#include "server/nbv/gain_walk.h"

namespace save::planner {

struct UnobservedVoxel : SumOverRays {
  static constexpr bool kNeedsEntropy = false;
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    if (v.state == VoxelState::kUnknown) ray += v.visibility;
  }
};

}  // namespace save::planner
