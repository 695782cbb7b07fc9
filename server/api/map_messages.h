// Conversions between the planner map and save.v1 messages: object records, and the
// semantic layer that ExportMap writes and CreateSession's resume reads.
#pragma once

#include <string>

#include "save/v1/planner.pb.h"
#include "server/map/semantic_map.h"

namespace save::planner {

void ToProto(const ObjectRecord& record, v1::ObjectInfo* info);
v1::SemanticLayer ToSemanticLayer(const SemanticMap& map);
/* Restores labels and objects into `map` (already holding the octree's voxels). false with
   `error` when the layer does not fit the map (resolution, keys). */
bool RestoreSemanticLayer(const v1::SemanticLayer& layer, SemanticMap* map, std::string* error);

}  // namespace save::planner
