// The visibility oracle behind `ori_achievable` (docs/metrics.md): computed from the world
// file with sim/truth/visibility_oracle and cached on disk, once per world,
// resolution and fingerprint (the world's geometry, camera, robot and the sampling
// options), so that `save explore` and `save benchmark` pay for it once.
//
//   OracleRequest request{.world = "prof_office"};
//   OracleAnswer answer;
//   if (!LoadOrComputeOracle(request, nullptr, &answer, &error)) ...
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/truth/visibility_oracle.h"
#include "sim/world/world_loader.h"

namespace save::client {

/* The directory of the world files shipped with the project (the simulator's default). */
std::string DefaultWorldsDir();
/* $XDG_CACHE_HOME/save/oracle, else $HOME/.cache/save/oracle, else /tmp/save-oracle. */
std::string DefaultOracleCacheDir();

struct OracleRequest {
  std::string world;
  std::string worlds_dir;    // empty = DefaultWorldsDir()
  sim::WorldLoadOptions world_options;   // for a Gazebo world: as the simulator's --model-path, --stand-in-boxes
  std::string cache_dir;     // empty = DefaultOracleCacheDir()
  double resolution_m = 0.05;
  sim::VisibilityOptions options;
  bool recompute = false;    // ignore a cached result (and replace it)
  bool with_surfaces = false;   // also fill OracleAnswer::surfaces (0.1-0.4 s and 20-45 MB a world)
};

struct OracleAnswer {
  sim::VisibilityResult result;
  std::string cache_path;
  bool from_cache = false;
  double seconds = 0.0;      // wall time of the computation (0 when cached)
  std::map<uint32_t, std::string> labels;   // instance id -> "name (class)", from the world file
  std::string cache_warning;                // set when the result could not be cached (it is still valid)
  // With OracleRequest::with_surfaces, every surface voxel of the world (floor, walls,
  // objects) at the resolution: the truth of the map precision metric
  // (sim::WorldSurfaceVoxels; computed each time, not cached).
  std::vector<VoxelKey> surfaces;
};

/* Finds the world by name in the world directory, then reads the cache or computes and
   writes it (atomically: concurrent runs never see half a file). `progress` as
   ComputeVisibility's. False with `error` when the world is unknown or does not load; a
   cache that cannot be written only sets `cache_warning`. */
bool LoadOrComputeOracle(const OracleRequest& request, const std::function<void(uint64_t, uint64_t)>& progress,
                         OracleAnswer* answer, std::string* error);

}  // namespace save::client
