// occlusion-aware: the sum of P_v H(p) over all voxels in the box.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct OcclusionAware : SumOverRays {
  static constexpr bool kNeedsEntropy = true;
  void InBox(const InBoxVoxel& v, const SemanticMap&) { ray += v.visibility * v.h; }
};

}  // namespace

GainMetricInfo OcclusionAwareGain() {
  return GainMetricOf<OcclusionAware>("occlusion-aware", "sum of P_v H(p) over every voxel in the box");
}

}  // namespace save::planner
