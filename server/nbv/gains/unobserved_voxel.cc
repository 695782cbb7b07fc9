#include "server/nbv/gains/unobserved_voxel.h"

namespace save::planner {

GainMetricInfo UnobservedVoxelGain() {
  return GainMetricOf<UnobservedVoxel>("unobserved-voxel", "sum of P_v over the unknown voxels in the box (the paper's)");
}

}  // namespace save::planner
