// average-entropy: over the rays that end on an occupied voxel in the box, the mean H(p)
// of their in-box voxels.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct AverageEntropy {
  static constexpr bool kNeedsEntropy = true;
  double ray_sum = 0.0, sum = 0.0;
  int ray_count = 0, count = 0;
  void InBox(const InBoxVoxel& v, const SemanticMap&) {
    ray_sum += v.h;
    ++ray_count;
  }
  void EndRay(const RayOutcome& ray) {
    if (ray.ended_occupied) {
      sum += ray_sum;
      count += ray_count;
    }
    ray_sum = 0.0;
    ray_count = 0;
  }
  double Result() const { return count ? sum / count : 0.0; }
};

}  // namespace

GainMetricInfo AverageEntropyGain() {
  return GainMetricOf<AverageEntropy>("average-entropy",
                                      "mean H(p) of the in-box voxels of the rays that end on the object");
}

}  // namespace save::planner
