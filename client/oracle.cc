#include "client/oracle.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/world/world_loader.h"

namespace save::client {

std::string DefaultWorldsDir() { return SAVE_DEFAULT_WORLDS_DIR; }

std::string DefaultOracleCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') return std::string(xdg) + "/save/oracle";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') return std::string(home) + "/.cache/save/oracle";
  return "/tmp/save-oracle";
}

bool LoadOrComputeOracle(const OracleRequest& request, const std::function<void(uint64_t, uint64_t)>& progress,
                         OracleAnswer* answer, std::string* error) {
  const std::string worlds_dir = request.worlds_dir.empty() ? DefaultWorldsDir() : request.worlds_dir;
  std::string two;
  const std::string path = sim::FindWorldFile(worlds_dir, request.world, &two);
  if (!two.empty()) {
    *error = two;
    return false;
  }
  if (path.empty()) {
    std::vector<std::string> scan_errors;
    std::string known;
    for (const sim::WorldEntry& entry : sim::ScanWorlds(worlds_dir, &scan_errors, request.world_options)) {
      known += (known.empty() ? "" : ", ") + entry.name;
    }
    *error = "no world '" + request.world + "' in " + worlds_dir + " (known: " + (known.empty() ? "none" : known) + ")";
    return false;
  }
  sim::WorldSpec world;
  try {
    world = sim::LoadWorldFile(path, request.world_options);
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  answer->labels.clear();
  for (const sim::ObjectSpec& o : world.objects) answer->labels[o.id] = o.name + " (" + o.class_name + ")";
  answer->surfaces.clear();
  if (request.with_surfaces) answer->surfaces = sim::WorldSurfaceVoxels(world, request.resolution_m);
  const uint64_t fingerprint = sim::VisibilityFingerprint(world, request.resolution_m, request.options);
  const std::string cache_dir = request.cache_dir.empty() ? DefaultOracleCacheDir() : request.cache_dir;
  char name[64];
  std::snprintf(name, sizeof name, "-%.4f-%016llx.visibility", request.resolution_m, static_cast<unsigned long long>(fingerprint));
  answer->cache_path = cache_dir + "/" + request.world + name;
  answer->from_cache = false;
  answer->seconds = 0.0;
  answer->cache_warning.clear();
  if (!request.recompute) {
    std::error_code size_error;
    const auto size = std::filesystem::file_size(answer->cache_path, size_error);
    std::ifstream in(answer->cache_path, std::ios::binary);
    if (in && !size_error && size < (256u << 20)) {   // a damaged huge file is recomputed, not read
      std::ostringstream text;
      text << in.rdbuf();
      std::string parse_error;
      if (sim::ParseVisibility(text.str(), fingerprint, &answer->result, &parse_error)) {
        answer->from_cache = true;
        return true;
      }
      // A damaged cache entry is recomputed and replaced.
    }
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    answer->result = sim::ComputeVisibility(world, request.resolution_m, request.options, progress);
  } catch (const std::exception& e) {
    *error = std::string("visibility of '") + request.world + "': " + e.what();
    return false;
  }
  answer->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  const std::string temp = answer->cache_path + ".tmp" + std::to_string(getpid());
  // The result stands even when it cannot be cached; the caller says so.
  {
    std::ofstream out(temp, std::ios::binary);
    out << sim::SerializeVisibility(answer->result, fingerprint);
    if (!out) {
      answer->cache_warning = "cannot write the oracle cache " + temp + " (give another cache directory)";
      std::filesystem::remove(temp, ec);
      return true;
    }
  }
  std::filesystem::rename(temp, answer->cache_path, ec);
  if (ec) {
    answer->cache_warning = "cannot write the oracle cache " + answer->cache_path + ": " + ec.message();
    std::filesystem::remove(temp, ec);
  }
  return true;
}

}  // namespace save::client
