#include "client/metrics.h"

namespace save::client {

bool UnpackKeys(const std::string& packed, std::vector<VoxelKey>* keys, std::string* error) {
  if (packed.size() % 6 != 0) {
    *error = "packed keys of " + std::to_string(packed.size()) + " bytes are not whole uint16 triples";
    return false;
  }
  keys->clear();
  keys->reserve(packed.size() / 6);
  const auto u16 = [&](size_t i) {
    return static_cast<uint16_t>(static_cast<uint8_t>(packed[i]) | static_cast<uint8_t>(packed[i + 1]) << 8);
  };
  for (size_t i = 0; i < packed.size(); i += 6) keys->push_back({u16(i), u16(i + 2), u16(i + 4)});
  return true;
}

double ObjectScore::Reconstruction() const {
  return truth_voxels == 0 ? 0.0 : static_cast<double>(perceived_voxels) / static_cast<double>(truth_voxels);
}

double ObjectScore::AchievableReconstruction() const {
  return visible_voxels == 0 ? 0.0 : static_cast<double>(perceived_visible) / static_cast<double>(visible_voxels);
}

uint64_t CountPerceived(const std::vector<VoxelKey>& truth, const std::function<bool(const VoxelKey&)>& occupied) {
  uint64_t n = 0;
  for (const VoxelKey& k : truth) n += occupied(k) ? 1 : 0;
  return n;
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
