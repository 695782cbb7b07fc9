#include "client/metrics.h"

#include <algorithm>

#include "common/voxel_key.h"

namespace save::client {

bool UnpackKeys(const std::string& packed, std::vector<VoxelKey>* keys, std::string* error) {
  if (packed.size() % 6 != 0) {
    *error = "packed keys of " + std::to_string(packed.size()) + " bytes are not whole uint16 triples";
    return false;
  }
  keys->clear();
  keys->reserve(packed.size() / 6);
  for (size_t i = 0; i < packed.size() / 6; ++i) keys->push_back(PackedKeyAt(packed, i));
  return true;
}

double ObjectScore::Reconstruction() const {
  return truth_voxels == 0 ? 0.0 : static_cast<double>(perceived_voxels) / static_cast<double>(truth_voxels);
}

double ObjectScore::AchievableReconstruction() const {
  return visible_voxels == 0 ? 0.0 : static_cast<double>(perceived_visible) / static_cast<double>(visible_voxels);
}

double Ori(const std::vector<ObjectScore>& objects) {
  if (objects.empty()) return 0.0;
  double sum = 0.0;
  for (const ObjectScore& o : objects) sum += o.Reconstruction();
  return sum / static_cast<double>(objects.size());
}

double OriAchievable(const std::vector<ObjectScore>& objects) {
  double sum = 0.0;
  size_t counted = 0;
  for (const ObjectScore& o : objects) {
    if (o.visible_voxels == 0) continue;
    sum += o.AchievableReconstruction();
    ++counted;
  }
  return counted == 0 ? 0.0 : sum / static_cast<double>(counted);
}

double OriBound(const std::vector<ObjectScore>& objects) {
  if (objects.empty()) return 0.0;
  double sum = 0.0;
  for (const ObjectScore& o : objects) {
    if (o.truth_voxels > 0) sum += static_cast<double>(o.visible_voxels) / static_cast<double>(o.truth_voxels);
  }
  return sum / static_cast<double>(objects.size());
}

double Oni(const std::vector<ObjectScore>& objects) {
  if (objects.empty()) return 0.0;
  size_t detected = 0;
  for (const ObjectScore& o : objects) detected += o.detected ? 1 : 0;
  return static_cast<double>(detected) / static_cast<double>(objects.size());
}

std::vector<VoxelKey> DilateOneVoxel(std::vector<VoxelKey> keys) {
  const auto unique = [](std::vector<VoxelKey>* v) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  };
  unique(&keys);
  for (uint16_t VoxelKey::*axis : {&VoxelKey::x, &VoxelKey::y, &VoxelKey::z}) {
    std::vector<VoxelKey> grown;
    grown.reserve(keys.size() * 3);
    for (const VoxelKey& k : keys) {
      grown.push_back(k);
      if (k.*axis > 0) {
        VoxelKey below = k;
        --(below.*axis);
        grown.push_back(below);
      }
      if (k.*axis < 0xFFFF) {
        VoxelKey above = k;
        ++(above.*axis);
        grown.push_back(above);
      }
    }
    unique(&grown);
    keys = std::move(grown);
  }
  return keys;
}

double MapPrecision(uint64_t near_surface, uint64_t occupied) {
  return occupied == 0 ? 1.0 : static_cast<double>(near_surface) / static_cast<double>(occupied);
}

}  // namespace save::client
