#include "client/metrics.h"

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

double Oni(const std::vector<ObjectScore>& objects) {
  if (objects.empty()) return 0.0;
  size_t detected = 0;
  for (const ObjectScore& o : objects) detected += o.detected ? 1 : 0;
  return static_cast<double>(detected) / static_cast<double>(objects.size());
}

}  // namespace save::client
