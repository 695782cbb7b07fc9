// Map profiles: named occupancy models a planner session is created with (its
// CreateSessionRequest.sensor_model). Every strategy of a benchmark maps with the same
// one, so their ORIs compare; "octomap" is OctoMap's and the paper's own model.
// docs/metrics.md ("Map profiles") gives the measurements behind the default.
#pragma once

#include <string>
#include <vector>

#include "save/v1/planner.pb.h"

namespace save::client {

struct MapProfile {
  std::string name;
  std::string description;
  v1::SensorModel sensor_model;   // unset fields: the planner's defaults (OctoMap's)
};

/* Every profile, the default first. */
const std::vector<MapProfile>& MapProfiles();
/* The profile of that name, or null. */
const MapProfile* FindMapProfile(const std::string& name);
/* "keep-thin, octomap, ...". */
std::string MapProfileNames();
/* The default's name. */
inline const std::string& DefaultMapProfile() { return MapProfiles().front().name; }

}  // namespace save::client
