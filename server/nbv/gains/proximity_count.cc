// proximity-count: the unknown in-box voxels next to (6-neighbour) an occupied voxel,
// weighted by P_v: unknown space just behind seen surfaces.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct ProximityCount {
  static constexpr bool kNeedsEntropy = false;
  double ray = 0.0, total = 0.0;
  void InBox(const InBoxVoxel& v, const SemanticMap& map) {
    if (v.state == VoxelState::kUnknown && NextToOccupied(map, v.key)) ray += v.visibility;
  }
  void EndRay(const RayOutcome&) {
    total += ray;
    ray = 0.0;
  }
  double Result() const { return total; }
};

}  // namespace

GainMetricInfo ProximityCountGain() {
  return GainMetricOf<ProximityCount>("proximity-count", "P_v of the unknown in-box voxels next to an occupied one");
}

}  // namespace save::planner
