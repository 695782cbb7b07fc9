// proximity-count: the unknown in-box voxels next to (6-neighbour) an occupied voxel,
// weighted by P_v: unknown space just behind seen surfaces.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct ProximityCount : SumOverRays {
  static constexpr bool kNeedsEntropy = false;
  void InBox(const InBoxVoxel& v, const SemanticMap& map) {
    if (v.state == VoxelState::kUnknown && NextToOccupied(map, v.key)) ray += v.visibility;
  }
};

}  // namespace

GainMetricInfo ProximityCountGain() {
  return GainMetricOf<ProximityCount>("proximity-count", "P_v of the unknown in-box voxels next to an occupied one");
}

}  // namespace save::planner
