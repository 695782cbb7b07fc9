// rear-side-entropy: per ray ending on an occupied in-box voxel right after an unknown
// one, the sum of P_v H(p) over the run of unknown voxels before it, plus its own.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct RearSideEntropy : SumOverRays {
  static constexpr bool kNeedsEntropy = true;
  double run = 0.0;   // P_v H(p) of the current run of unknown voxels
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    if (v.state == VoxelState::kUnknown) {
      run += v.visibility * v.h;
    } else if (v.state == VoxelState::kOccupied) {
      if (v.previous_unknown) ray += run + v.visibility * v.h;
    } else {
      run = 0.0;
    }
  }
  void EndRay(const RayOutcome& ray_outcome) {
    SumOverRays::EndRay(ray_outcome);
    run = 0.0;
  }
};

}  // namespace

GainMetricInfo RearSideEntropyGain() {
  return GainMetricOf<RearSideEntropy>("rear-side-entropy",
                                       "P_v H(p) of the unknown run before the object, on rays that end on it");
}

}  // namespace save::planner
