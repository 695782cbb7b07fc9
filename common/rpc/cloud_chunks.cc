#include "common/rpc/cloud_chunks.h"

#include <algorithm>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the API packs little-endian floats and ints; this copies them as they are");

namespace save::rpc {

std::vector<v1::LabelledCloudChunk> SplitCloud(const std::string& frame_id, const v1::Pose& sensor_pose,
                                               double sim_time_s, const float* xyz_W,
                                               const uint32_t* instance_ids, size_t num_points,
                                               const std::map<uint32_t, std::string>& classes) {
  const size_t num_chunks = std::max<size_t>(1, (num_points + kPointsPerChunk - 1) / kPointsPerChunk);
  std::vector<v1::LabelledCloudChunk> chunks(num_chunks);
  for (size_t c = 0; c < num_chunks; ++c) {
    v1::LabelledCloudChunk& chunk = chunks[c];
    chunk.set_frame_id(frame_id);
    chunk.set_chunk_index(static_cast<uint32_t>(c));
    chunk.set_num_chunks(static_cast<uint32_t>(num_chunks));
    const size_t begin = c * kPointsPerChunk;
    const size_t count = std::min(kPointsPerChunk, num_points - std::min(begin, num_points));
    chunk.set_xyz(reinterpret_cast<const char*>(xyz_W + 3 * begin), 12 * count);
    chunk.set_instance_ids(reinterpret_cast<const char*>(instance_ids + begin), 4 * count);
    if (c == 0) {
      *chunk.mutable_sensor_pose() = sensor_pose;
      chunk.set_sim_time_s(sim_time_s);
      for (const auto& [id, name] : classes) (*chunk.mutable_instance_classes())[id] = name;
    }
  }
  return chunks;
}

}  // namespace save::rpc
