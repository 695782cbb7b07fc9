// occlusion-aware: the sum of P_v H(p) over all voxels in the box.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct OcclusionAware {
  static constexpr bool kNeedsEntropy = true;
  double ray = 0.0, total = 0.0;
  void InBox(const InBoxVoxel& v, const SemanticMap&) { ray += v.visibility * v.h; }
  void EndRay(const RayOutcome&) {
    total += ray;
    ray = 0.0;
  }
  double Result() const { return total; }
};

}  // namespace

GainMetricInfo OcclusionAwareGain() {
  return GainMetricOf<OcclusionAware>("occlusion-aware", "sum of P_v H(p) over every voxel in the box");
}

}  // namespace save::planner
