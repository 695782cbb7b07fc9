// Two worlds' objects side by side (`save world compare`): a replica against the Gazebo
// world it was built from, matched by object name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/world/world_spec.h"

namespace save::sim {

struct ObjectComparison {
  std::string name;
  std::string class_a, class_b;
  uint64_t truth_a = 0, truth_b = 0;   // ground-truth surface voxels at the resolution
  // The footprints' intersection over union: a footprint is the set of floor cells
  // (resolution x resolution) under the object's truth voxels.
  double footprint_iou = 0.0;
  double centre_offset_m = 0.0;        // between the footprints' centroids
};

struct WorldComparison {
  std::vector<ObjectComparison> matched;   // in a's order
  std::vector<std::string> only_a, only_b;
};

WorldComparison CompareWorlds(const WorldSpec& a, const WorldSpec& b, double resolution_m);

}  // namespace save::sim
