#include "client/map_profiles.h"

namespace save::client {
namespace {

v1::SensorModel Model(double prob_miss, uint32_t guard, double labelled_prob_miss) {
  v1::SensorModel m;
  m.set_prob_miss(prob_miss);
  m.set_endpoint_guard_voxels(guard);
  m.set_labelled_prob_miss(labelled_prob_miss);
  return m;
}

}  // namespace

const std::vector<MapProfile>& MapProfiles() {
  static const std::vector<MapProfile> profiles = {
      {"keep-thin",
       "OctoMap's model with a miss probability of 0.49: a voxel hit once takes 21 misses to clear, so thin surfaces "
       "seen at grazing angles stay (the best of the options measured)",
       Model(0.49, 0, 0)},
      {"octomap", "OctoMap's model, as the paper: hit 0.7, miss 0.4, clamping 0.12-0.97", v1::SensorModel()},
      {"miss-0.45", "OctoMap's with a gentler miss probability, 0.45", Model(0.45, 0, 0)},
      {"guard-1", "OctoMap's, the voxels within 1 of a ray's endpoint spared its free update", Model(0.4, 1, 0)},
      {"guard-2", "OctoMap's, the voxels within 2 of a ray's endpoint spared its free update", Model(0.4, 2, 0)},
      {"sticky-0.45", "OctoMap's, an object's occupied voxels taking a miss of 0.45", Model(0.4, 0, 0.45)},
      {"sticky-0.49", "OctoMap's, an object's occupied voxels taking a miss of 0.49", Model(0.4, 0, 0.49)},
      {"miss-0.495", "OctoMap's with a miss probability of 0.495: 42 misses clear a hit", Model(0.495, 0, 0)},
      {"thin-guard-1", "keep-thin's, the voxels within 1 of a ray's endpoint spared its free update", Model(0.49, 1, 0)},
      {"thin-sticky-0.495", "keep-thin's, an object's occupied voxels taking a miss of 0.495", Model(0.49, 0, 0.495)},
  };
  return profiles;
}

const MapProfile* FindMapProfile(const std::string& name) {
  for (const MapProfile& p : MapProfiles()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string MapProfileNames() {
  std::string names;
  for (const MapProfile& p : MapProfiles()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

}  // namespace save::client
