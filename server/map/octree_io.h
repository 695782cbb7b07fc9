// The planner map as OctoMap files: .bt (maximum-likelihood occupancy) and .ot (log-odds
// per voxel) that octomap's own readers and tools load, and back. Only this file and its
// .cc include OctoMap.
#pragma once

#include <memory>
#include <string>

#include "server/map/semantic_map.h"

namespace octomap {
class OcTree;
}

namespace save::planner {

/* The map's occupancy as an octomap::OcTree (the map's sensor model and thresholds set). */
std::unique_ptr<octomap::OcTree> BuildOcTree(const SemanticMap& map);

enum class OctreeFormat { kBinary, kFull };   // .bt, .ot

/* The map's occupancy as an octomap::OcTree file, with the map's sensor model and
   thresholds set on the tree. */
std::string ExportOctree(const SemanticMap& map, OctreeFormat format);

/* The most leaf voxels an imported map may expand to (a pruned leaf counts for all the
   voxels it stands for). */
inline constexpr double kMaxImportVoxels = 5e7;

/* Reads a .bt or .ot file (told apart by its header) into `map`, which must be empty and
   have the file's resolution. false with `error` set otherwise; `map` is then unchanged. */
bool ImportOctree(const std::string& bytes, SemanticMap* map, std::string* error);

}  // namespace save::planner
