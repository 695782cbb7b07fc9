// rear-side-voxel: the number of rays ending on an occupied in-box voxel right after an
// unknown one.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct RearSideVoxel {
  static constexpr bool kNeedsEntropy = false;
  double ray = 0.0, total = 0.0;
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    if (v.state == VoxelState::kOccupied && v.previous_unknown) ray += 1.0;
  }
  void EndRay(const RayOutcome&) {
    total += ray;
    ray = 0.0;
  }
  double Result() const { return total; }
};

}  // namespace

GainMetricInfo RearSideVoxelGain() {
  return GainMetricOf<RearSideVoxel>("rear-side-voxel", "rays that end on the object right after an unknown voxel");
}

}  // namespace save::planner
