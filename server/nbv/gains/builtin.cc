// The gain metrics that ship with the planner, in the order they are listed; the first
// is the default. Adding one: its file in this folder, its declaration below and its
// name in the list.
#include <cstdlib>
#include <iostream>

#include "server/nbv/info_gain.h"

namespace save::planner {

GainMetricInfo UnobservedVoxelGain();    // unobserved_voxel.cc
GainMetricInfo AverageEntropyGain();     // average_entropy.cc
GainMetricInfo OcclusionAwareGain();     // occlusion_aware.cc
GainMetricInfo RearSideVoxelGain();      // rear_side_voxel.cc
GainMetricInfo RearSideEntropyGain();    // rear_side_entropy.cc
GainMetricInfo ProximityCountGain();     // proximity_count.cc
GainMetricInfo AreaFactorGain();         // area_factor.cc
GainMetricInfo VisibleSurfaceGain();     // visible_surface.cc

void RegisterBuiltinGainMetrics(NamedRegistry<GainMetricInfo>* registry) {
  for (GainMetricInfo (*make)() : {UnobservedVoxelGain, AverageEntropyGain, OcclusionAwareGain, RearSideVoxelGain,
                                   RearSideEntropyGain, ProximityCountGain, AreaFactorGain,
                                   VisibleSurfaceGain}) {
    std::string error;
    if (!AddGainMetric(registry, make(), &error)) {
      std::cerr << "built-in gain metric refused: " << error << "\n";   // a programming error
      std::abort();
    }
  }
}

}  // namespace save::planner
