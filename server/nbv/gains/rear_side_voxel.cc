// rear-side-voxel: the number of rays ending on an occupied in-box voxel right after an
// unknown one.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct RearSideVoxel : SumOverRays {
  static constexpr bool kNeedsEntropy = false;
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    if (v.state == VoxelState::kOccupied && v.previous_unknown) ray += 1.0;
  }
};

}  // namespace

GainMetricInfo RearSideVoxelGain() {
  return GainMetricOf<RearSideVoxel>("rear-side-voxel", "rays that end on the object right after an unknown voxel");
}

}  // namespace save::planner
