// Ground truth for the reconstruction metrics: per object, the voxels its geometry's
// surface passes through at a resolution, as OctoMap keys (docs/metrics.md).
//
// The surface of every part (box faces, cylinder side and caps, mesh triangles) is sampled
// on a grid no coarser than a quarter voxel, and each sample is turned into a key exactly
// as octomap::OcTree::coordToKey does, by KeyMath (common/voxel_key.h); a sample outside
// the key range has no key and is left out.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/voxel_key.h"
#include "sim/world/world_spec.h"

namespace save::sim {

struct ObjectSurface {
  uint32_t instance_id = 0;
  std::vector<VoxelKey> keys;   // sorted, unique
};

/* The surface voxels of the objects whose ids are in `ids` (all when empty), by ascending
   id. Unknown ids are skipped. Requires resolution > 0. */
std::vector<ObjectSurface> SurfaceVoxels(const WorldSpec& world, double resolution, const std::vector<uint32_t>& ids);

/* The surface voxels of everything in the world: the floor, the walls and every object,
   sorted and unique (the truth of the map precision metric, docs/metrics.md). */
std::vector<VoxelKey> WorldSurfaceVoxels(const WorldSpec& world, double resolution);

}  // namespace save::sim
