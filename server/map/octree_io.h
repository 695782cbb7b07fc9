// The planner map as OctoMap files: .bt (maximum-likelihood occupancy) and .ot (log-odds
// per voxel) that octomap's own readers and tools load, and back. Only this file and its
// .cc include OctoMap.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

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

/* One leaf of an OctoMap file: the cube of 2^(16 - depth) voxels per edge whose smallest
   key is `key`, all with log-odds `log_odds`. */
struct OctreeLeaf {
  VoxelKey key;
  uint8_t depth = 16;
  float log_odds = 0.0f;
};

struct ParsedOctree {
  double resolution_m = 0.0;
  std::vector<OctreeLeaf> leaves;   // in the file's order
  double voxels = 0.0;              // the leaf voxels they expand to
};

/* Decodes a .bt or .ot file (told apart by its first line) without trusting it. OctoMap's
   own readers follow the node bits wherever they lead and can recurse without end on a
   few hostile bytes, so this is a reader of its own: it walks the nodes with an explicit
   stack no deeper than the tree's 16 levels and checks that every byte it reads is there,
   so its time follows the input (at most one leaf per 5 bytes of .ot, eight per 2 bytes of
   .bt), never what the header claims; it keeps the leaves, and refuses a file whose leaves
   expand to more than `max_voxels`. .bt leaves take
   OctoMap's default clamping log-odds (free -2.00003, occupied 3.51098), as
   octomap::OcTree's readBinary gives them. false with `error` saying what and where (a byte offset). */
bool ParseOctree(std::string_view bytes, double max_voxels, ParsedOctree* out, std::string* error);

/* What an import may build: voxels, and bytes of voxel blocks (the map's memory). */
struct ImportLimits {
  double max_voxels = kMaxImportVoxels;
  size_t max_bytes = ~size_t{0};
};

/* Reads a .bt or .ot file into `map`, which must be empty and have the file's
   resolution. It walks the file twice and keeps no leaves: first counting the voxels
   and the 16^3 voxel blocks the leaves expand to, refusing a file beyond `limits` before
   anything is built — a few bytes of .bt can name a voxel in a block of 16 KiB of its
   own, so the bytes are what bound the memory, not the voxels — then building it. Time
   follows the input and the voxels it expands to (at most `limits.max_voxels`), memory
   the blocks (at most `limits.max_bytes`). false with `error` set otherwise; `map` is
   then unchanged. */
bool ImportOctree(std::string_view bytes, SemanticMap* map, std::string* error, const ImportLimits& limits = {});

}  // namespace save::planner
