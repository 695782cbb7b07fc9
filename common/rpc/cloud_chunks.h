// Splitting a labelled cloud into the LabelledCloudChunk messages of the API: at most
// kPointsPerChunk points (1 MiB of payload) per chunk, packed little-endian.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "save/v1/common.pb.h"

namespace save::rpc {

inline constexpr size_t kPointsPerChunk = 65536;   // 12 + 4 bytes each = 1 MiB

/* @param xyz_W 3 floats per point, world frame.
   @param instance_ids one per point.
   Always returns at least one chunk (an empty cloud is one empty chunk). */
std::vector<v1::LabelledCloudChunk> SplitCloud(const std::string& frame_id, const v1::Pose& sensor_pose,
                                               double sim_time_s, const float* xyz_W,
                                               const uint32_t* instance_ids, size_t num_points,
                                               const std::map<uint32_t, std::string>& classes);

}  // namespace save::rpc
