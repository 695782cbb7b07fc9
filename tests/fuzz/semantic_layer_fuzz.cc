// The semantic layer of a resume: a serialized save.v1.SemanticLayer restored into a map
// that holds a few voxels, then exported again.
#include <string>

#include "server/api/map_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace save::planner;
  save::v1::SemanticLayer layer;
  if (!layer.ParseFromArray(data, static_cast<int>(size))) return 0;
  // Half the inputs get the map's resolution, so the restore goes past that check.
  if (size > 0 && (data[0] & 1)) layer.set_resolution_m(0.05);
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  for (uint16_t i = 0; i < 8; ++i) map.RestoreVoxel({uint16_t(32768 + i), 32768, 32768}, 2.0f);
  std::string error;
  if (!RestoreSemanticLayer(layer, &map, &error)) return 0;
  map.objects();
  ToSemanticLayer(map).SerializeAsString();
  map.Checksum();
  return 0;
}
