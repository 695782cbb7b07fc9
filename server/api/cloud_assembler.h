// CloudAssembler checks the chunks of one IntegrateScan stream as they arrive and joins
// them into a LabelledCloud. Any problem yields a status naming the field; nothing is
// applied to a map until Finish() has returned OK, so a rejected stream changes nothing.
//
// Not thread-safe: one assembler per call.
//
//   CloudAssembler assembler(max_points);
//   while (reader->Read(&request)) { status = assembler.Add(request); if (!ok) return status; }
//   status = assembler.Finish(&cloud);
#pragma once

#include <string>

#include <grpcpp/support/status.h>

#include "save/v1/planner.pb.h"
#include "server/model/labelled_cloud.h"

namespace save::planner {

class CloudAssembler {
 public:
  static constexpr size_t kMaxChunkBytes = 1 << 20;   // xyz + instance_ids of one chunk
  static constexpr uint32_t kMaxChunks = 4096;

  /* @param max_points the largest cloud accepted; beyond it RESOURCE_EXHAUSTED. */
  explicit CloudAssembler(size_t max_points) : max_points_(max_points) {}

  grpc::Status Add(const v1::IntegrateScanRequest& request);
  /* The session id every chunk named (valid after the first successful Add). */
  const std::string& session_id() const { return session_id_; }
  /* The client's scan id, empty when it gave none. */
  const std::string& scan_id() const { return scan_id_; }
  /* The cloud the first chunk announces, in points: its own times the chunk count (the
     chunks before the last are equally full), at most max_points. 0 before it arrived. */
  size_t announced_points() const { return announced_points_; }
  static constexpr size_t kBytesPerPoint = 16;   // xyz and an instance id
  /* Reserves the announced cloud, so the later chunks are copied into place instead of
     growing the buffers into fresh pages. The caller charges it to its memory budget
     first: the announcement is the client's word, not bytes that arrived. */
  void ReserveAnnounced();
  /* OK when all announced chunks arrived; moves the cloud out. */
  grpc::Status Finish(LabelledCloud* cloud);

 private:
  size_t max_points_;
  uint32_t received_ = 0;
  uint32_t num_chunks_ = 0;
  size_t announced_points_ = 0;
  std::string session_id_;
  std::string scan_id_;
  LabelledCloud cloud_;
};

}  // namespace save::planner
