#include "server/api/cloud_assembler.h"

#include <algorithm>
#include <cstring>

#include "common/rpc/validate.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the API packs little-endian floats and ints; this copies them as they are");

namespace save::planner {

using rpc::CheckIdentifier;
using rpc::InvalidField;

grpc::Status CloudAssembler::Add(const v1::IntegrateScanRequest& request) {
  const v1::LabelledCloudChunk& chunk = request.chunk();
  if (received_ == 0) {
    SAVE_RETURN_IF_ERROR(CheckIdentifier("session_id", request.session_id(), false));
    SAVE_RETURN_IF_ERROR(CheckIdentifier("scan_id", request.scan_id(), true));
    if (chunk.chunk_index() != 0) {
      return InvalidField("chunk.chunk_index", "expected 0, got " + std::to_string(chunk.chunk_index()) +
                                                   " (out of order or missing)");
    }
    if (chunk.frame_id().empty()) return InvalidField("chunk.frame_id", "is required");
    if (chunk.frame_id().size() > 256) return InvalidField("chunk.frame_id", "must be at most 256 characters");
    if (chunk.num_chunks() == 0 || chunk.num_chunks() > kMaxChunks) {
      return InvalidField("chunk.num_chunks", "must be in [1, " + std::to_string(kMaxChunks) + "] (got " +
                                                  std::to_string(chunk.num_chunks()) + ")");
    }
    SAVE_RETURN_IF_ERROR(rpc::CheckPose("chunk.sensor_pose", chunk.has_sensor_pose(), chunk.sensor_pose(), true));
    SAVE_RETURN_IF_ERROR(rpc::CheckInRange("chunk.sim_time_s", chunk.sim_time_s(), 0.0, 1e9));
    session_id_ = request.session_id();
    scan_id_ = request.scan_id();
    num_chunks_ = chunk.num_chunks();
    cloud_.frame_id = chunk.frame_id();
    const v1::Pose& pose = chunk.sensor_pose();
    cloud_.p_WS = {pose.position().x(), pose.position().y(), pose.position().z()};
    if (pose.has_orientation()) {
      const v1::Quaternion& q = pose.orientation();
      cloud_.R_WS = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
    }
    cloud_.sim_time_s = chunk.sim_time_s();
  } else {
    if (request.session_id() != session_id_) {
      return InvalidField("session_id", "changed within the stream (" + rpc::Quote(session_id_) + ", then " +
                                            rpc::Quote(request.session_id()) + ")");
    }
    if (!request.scan_id().empty() && request.scan_id() != scan_id_) {
      return InvalidField("scan_id", "changed within the stream (" + rpc::Quote(scan_id_) + ", then " +
                                         rpc::Quote(request.scan_id()) + ")");
    }
    if (chunk.frame_id() != cloud_.frame_id) {
      return InvalidField("chunk.frame_id", "changed within the stream (" + rpc::Quote(cloud_.frame_id) + ", then " +
                                                rpc::Quote(chunk.frame_id()) + ")");
    }
    if (chunk.num_chunks() != num_chunks_) {
      return InvalidField("chunk.num_chunks", "changed within the stream (" + std::to_string(num_chunks_) +
                                                  ", then " + std::to_string(chunk.num_chunks()) + ")");
    }
  }
  if (chunk.chunk_index() != received_) {
    const std::string what = chunk.chunk_index() < received_ ? "duplicated" : "out of order or missing";
    return InvalidField("chunk.chunk_index", "expected " + std::to_string(received_) + ", got " +
                                                 std::to_string(chunk.chunk_index()) + " (" + what + ")");
  }
  if (received_ >= num_chunks_) {
    return InvalidField("chunk.chunk_index", "more chunks than num_chunks (" + std::to_string(num_chunks_) + ")");
  }
  const size_t payload = chunk.xyz().size() + chunk.instance_ids().size();
  SAVE_RETURN_IF_ERROR(rpc::CheckPayloadSize("chunk", payload, kMaxChunkBytes));
  if (chunk.xyz().size() % 12 != 0) {
    return InvalidField("chunk.xyz", "length must be a multiple of 12 bytes (got " +
                                         std::to_string(chunk.xyz().size()) + ")");
  }
  const size_t points = chunk.xyz().size() / 12;
  if (chunk.instance_ids().size() != 4 * points) {
    return InvalidField("chunk.instance_ids", "must hold 4 bytes per point: " + std::to_string(points) +
                                                  " points need " + std::to_string(4 * points) + " bytes, got " +
                                                  std::to_string(chunk.instance_ids().size()));
  }
  if (cloud_.size() + points > max_points_) {
    return rpc::FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "chunk.xyz",
                           "the cloud exceeds the limit of " + std::to_string(max_points_) + " points");
  }
  for (const auto& [id, name] : chunk.instance_classes()) {
    if (name.empty() || name.size() > 64) {
      return InvalidField("chunk.instance_classes[" + std::to_string(id) + "]", "must be 1-64 characters");
    }
  }
  // All checks passed: only now does the chunk become part of the cloud.
  const size_t old_size = cloud_.size();
  if (received_ == 0) announced_points_ = std::min<size_t>(max_points_, size_t{num_chunks_} * points);
  if (points > 0) {   // memcpy may not take the null data() of an empty vector, even for 0 bytes
    cloud_.xyz_W.resize(3 * (old_size + points));
    cloud_.instance_ids.resize(old_size + points);
    std::memcpy(cloud_.xyz_W.data() + 3 * old_size, chunk.xyz().data(), chunk.xyz().size());
    std::memcpy(cloud_.instance_ids.data() + old_size, chunk.instance_ids().data(), chunk.instance_ids().size());
  }
  for (const auto& [id, name] : chunk.instance_classes()) cloud_.classes[id] = name;
  ++received_;
  return grpc::Status::OK;
}

void CloudAssembler::ReserveAnnounced() {
  cloud_.xyz_W.reserve(3 * announced_points_);
  cloud_.instance_ids.reserve(announced_points_);
}

grpc::Status CloudAssembler::Finish(LabelledCloud* cloud) {
  if (received_ == 0) return InvalidField("chunk", "the stream carried no chunk");
  if (received_ != num_chunks_) {
    return InvalidField("chunk.num_chunks", "the stream ended after " + std::to_string(received_) + " of " +
                                                std::to_string(num_chunks_) + " chunks");
  }
  // Every id a point carries needs its class (id 0 none): the registry must not hold an
  // object without one. Runs of one id are checked once.
  uint32_t last_named = 0;
  for (size_t i = 0; i < cloud_.instance_ids.size(); ++i) {
    const uint32_t id = cloud_.instance_ids[i];
    if (id == 0 || id == last_named) continue;
    if (cloud_.classes.count(id) == 0) {
      return InvalidField("chunk.instance_classes", "has no class for instance id " + std::to_string(id) +
                                                        ", which point " + std::to_string(i) + " carries");
    }
    last_named = id;
  }
  *cloud = std::move(cloud_);
  return grpc::Status::OK;
}

}  // namespace save::planner
