// Ground truth for the reconstruction metrics: per object, the voxels its geometry's
// surface passes through at a resolution, as OctoMap keys (docs/metrics.md).
//
// The surface of every part (box faces, cylinder side and caps, mesh triangles) is sampled
// on a grid no coarser than a quarter voxel, and each sample is turned into a key exactly
// as octomap::OcTree::coordToKey does: floor(coordinate * (1 / resolution)) + 32768.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim/world/world_spec.h"

namespace save::sim {

using VoxelKey = std::array<uint16_t, 3>;

/* OctoMap's key of a coordinate; `inverse_resolution` must be computed as 1.0 / resolution. */
inline uint16_t CoordToKey(double coordinate, double inverse_resolution) {
  return static_cast<uint16_t>(static_cast<int>(std::floor(inverse_resolution * coordinate)) + 32768);
}

struct ObjectSurface {
  uint32_t instance_id = 0;
  std::vector<VoxelKey> keys;   // sorted, unique
};

/* The surface voxels of the objects whose ids are in `ids` (all when empty), by ascending
   id. Unknown ids are skipped. Requires resolution > 0. */
std::vector<ObjectSurface> SurfaceVoxels(const WorldSpec& world, double resolution, const std::vector<uint32_t>& ids);

}  // namespace save::sim
