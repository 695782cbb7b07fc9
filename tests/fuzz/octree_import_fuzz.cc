// Map import: .bt and .ot bytes as CreateSession's resume carries them, into a map.
#include <string>

#include "server/map/octree_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace save::planner;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ParsedOctree parsed;
  std::string error;
  // A million voxels at most: the service's 5e7 would make each run seconds long.
  constexpr double kMaxVoxels = 1e6;
  if (!ParseOctree(bytes, kMaxVoxels, &parsed, &error)) return 0;
  if (!(parsed.resolution_m >= 0.01 && parsed.resolution_m <= 1.0)) return 0;
  SemanticMap map(parsed.resolution_m, SensorModel{}, NavGridConfig{});
  ImportLimits limits;
  limits.max_voxels = kMaxVoxels;
  limits.max_bytes = size_t{256} << 20;
  if (!ImportOctree(bytes, &map, &error, limits)) return 0;
  map.FinishRestore(0);
  ExportOctree(map, OctreeFormat::kBinary);
  return 0;
}
