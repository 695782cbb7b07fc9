#include "server/map/octree_io.h"

#include <cmath>
#include <memory>
#include <sstream>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

namespace save::planner {
std::unique_ptr<octomap::OcTree> BuildOcTree(const SemanticMap& map) {
  auto tree = std::make_unique<octomap::OcTree>(map.resolution());
  const SensorModel& s = map.sensor();
  tree->setProbHit(s.prob_hit);
  tree->setProbMiss(s.prob_miss);
  tree->setClampingThresMin(s.clamp_min);
  tree->setClampingThresMax(s.clamp_max);
  tree->setOccupancyThres(s.occupied_threshold);
  map.store().ForEachKnown([&](const VoxelKey& k, float log_odds) {
    tree->setNodeValue(octomap::OcTreeKey(k.x, k.y, k.z), log_odds, /*lazy_eval=*/true);
  });
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

std::string ExportOctree(const SemanticMap& map, OctreeFormat format) {
  const auto tree = BuildOcTree(map);
  std::ostringstream out;
  if (format == OctreeFormat::kBinary) {
    tree->writeBinaryConst(out);
  } else {
    tree->write(out);
  }
  return out.str();
}

bool ImportOctree(const std::string& bytes, SemanticMap* map, std::string* error) {
  std::istringstream in(bytes);
  std::unique_ptr<octomap::OcTree> tree;
  if (bytes.rfind("# Octomap OcTree binary file", 0) == 0) {
    tree = std::make_unique<octomap::OcTree>(map->resolution());
    if (!tree->readBinary(in)) {
      *error = "the .bt data could not be read";
      return false;
    }
  } else if (bytes.rfind("# Octomap OcTree file", 0) == 0) {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    tree.reset(dynamic_cast<octomap::OcTree*>(any.get()));
    if (!tree) {
      *error = any ? "the .ot file holds a '" + any->getTreeType() + "', not an OcTree" : "the .ot data could not be read";
      return false;
    }
    any.release();
  } else {
    *error = "neither a .bt nor a .ot file (no OctoMap header)";
    return false;
  }
  if (std::abs(tree->getResolution() - map->resolution()) > 1e-9) {
    *error = "the map's resolution is " + std::to_string(tree->getResolution()) + " m, the session's " +
             std::to_string(map->resolution()) + " m";
    return false;
  }
  // A pruned leaf stands for 2^(16 - depth) voxels per axis with one value: count them all
  // before expanding any, so a tiny file cannot demand billions of voxels.
  double voxels = 0.0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    voxels += std::pow(8.0, tree->getTreeDepth() - it.getDepth());
    if (voxels > kMaxImportVoxels) {
      *error = "the map expands to more than " + std::to_string(int64_t(kMaxImportVoxels)) + " voxels";
      return false;
    }
  }
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey base = it.getIndexKey();
    const int span = 1 << (tree->getTreeDepth() - it.getDepth());
    for (int dz = 0; dz < span; ++dz) {
      for (int dy = 0; dy < span; ++dy) {
        for (int dx = 0; dx < span; ++dx) {
          map->RestoreVoxel({static_cast<uint16_t>(base[0] + dx), static_cast<uint16_t>(base[1] + dy),
                             static_cast<uint16_t>(base[2] + dz)},
                            it->getLogOdds());
        }
      }
    }
  }
  return true;
}

}  // namespace save::planner
