#include "server/service/planner_service.h"

#include <chrono>

#include "common/packed_keys.h"
#include "common/rpc/validate.h"
#include "server/map/octree_io.h"
#include "server/service/cloud_assembler.h"
#include "server/service/map_messages.h"
#include "server/service/nbv_messages.h"
#include "server/service/planner_requests.h"

namespace save::planner {

using rpc::CheckIdentifier;
using rpc::FieldError;

PlannerService::PlannerService(PlannerLimits limits, const Ontology* ontology)
    : limits_(limits), ontology_(ontology), sessions_(limits.max_sessions) {}

grpc::Status PlannerService::FindSession(const std::string& field, const std::string& id,
                                         std::shared_ptr<Session>* session) const {
  SAVE_RETURN_IF_ERROR(CheckIdentifier(field, id, false));
  *session = sessions_.Find(id);
  if (*session == nullptr) return FieldError(grpc::StatusCode::NOT_FOUND, field, "no session '" + id + "'");
  return grpc::Status::OK;
}

grpc::Status PlannerService::CreateSession(grpc::ServerContext*, const v1::CreateSessionRequest* request,
                                           v1::CreateSessionResponse* response) {
  SessionConfig config;
  SAVE_RETURN_IF_ERROR(ResolveSessionConfig(*request, &config));
  auto session = std::make_shared<Session>(config);
  if (request->has_resume() && !request->resume().octree().empty()) {
    // Built completely before the session becomes visible: a bad file creates nothing.
    std::string error;
    if (!ImportOctree(request->resume().octree(), &session->map(), &error)) {
      return rpc::InvalidField("resume.octree", error);
    }
    v1::SemanticLayer layer;
    if (!layer.ParseFromString(request->resume().semantic_layer())) {
      return rpc::InvalidField("resume.semantic_layer", "is not a serialized save.v1.SemanticLayer");
    }
    if (!RestoreSemanticLayer(layer, &session->map(), &error)) return rpc::InvalidField("resume.semantic_layer", error);
    session->counters().scans_integrated = layer.scans_integrated();
  }
  const SessionStore::CreateResult created = sessions_.Add(request->session_id(), session);
  switch (created.error) {
    case SessionStore::CreateError::kAlreadyExists:
      return FieldError(grpc::StatusCode::ALREADY_EXISTS, "session_id", "'" + request->session_id() + "' exists");
    case SessionStore::CreateError::kFull:
      return FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "session_id",
                        "the server holds its maximum of " + std::to_string(sessions_.max_sessions()) +
                            " sessions; delete one first");
    case SessionStore::CreateError::kNone:
      break;
  }
  response->set_session_id(created.session->id());
  ToProto(created.session->config(), response);
  return grpc::Status::OK;
}

grpc::Status PlannerService::DeleteSession(grpc::ServerContext*, const v1::DeleteSessionRequest* request,
                                           v1::DeleteSessionResponse*) {
  SAVE_RETURN_IF_ERROR(CheckIdentifier("session_id", request->session_id(), false));
  if (!sessions_.Erase(request->session_id())) {
    return FieldError(grpc::StatusCode::NOT_FOUND, "session_id", "no session '" + request->session_id() + "'");
  }
  return grpc::Status::OK;
}

grpc::Status PlannerService::IntegrateScan(grpc::ServerContext* context,
                                           grpc::ServerReader<v1::IntegrateScanRequest>* reader,
                                           v1::IntegrateScanResponse* response) {
  CloudAssembler assembler(limits_.max_scan_points);
  v1::IntegrateScanRequest request;
  std::shared_ptr<Session> session;
  while (reader->Read(&request)) {
    if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
    SAVE_RETURN_IF_ERROR(assembler.Add(request));
    if (session == nullptr) SAVE_RETURN_IF_ERROR(FindSession("session_id", assembler.session_id(), &session));
  }
  LabelledCloud cloud;
  SAVE_RETURN_IF_ERROR(assembler.Finish(&cloud));
  std::lock_guard<std::mutex> lock(session->mutex());
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result;
  std::string error;
  size_t bad_point = 0;
  if (!session->map().Integrate(cloud, &result, &error, &bad_point)) {
    return rpc::FieldError(grpc::StatusCode::OUT_OF_RANGE,
                           bad_point == static_cast<size_t>(-1) ? "chunk.sensor_pose" : "chunk.xyz",
                           error + "; nothing was integrated");
  }
  SessionCounters& counters = session->counters();
  ++counters.scans_integrated;
  counters.points_integrated += result.points_integrated;
  counters.points_skipped += result.points_skipped;
  counters.last_sim_time_s = std::max(counters.last_sim_time_s, cloud.sim_time_s);
  response->set_points_integrated(result.points_integrated);
  response->set_points_skipped(result.points_skipped);
  response->set_voxels_changed(result.voxels_changed);
  for (const uint32_t id : result.new_objects) response->add_new_object_ids(id);
  response->set_integrate_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return grpc::Status::OK;
}

grpc::Status PlannerService::NextBestView(grpc::ServerContext* context, const v1::NextBestViewRequest* request,
                                          v1::NextBestViewResponse* response) {
  SAVE_RETURN_IF_ERROR(CheckNextBestView(*request));
  NbvRequest nbv;
  SAVE_RETURN_IF_ERROR(ResolveNbvRequest(*request, &nbv));
  // The planning budget: the request's limit, cut to the client's deadline less a margin
  // for the answer's way back.
  const double limit_s = request->planning_time_limit_s() > 0 ? request->planning_time_limit_s() : 5.0;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<int64_t>(limit_s * 1e6));
  const auto client_left = context->deadline() - std::chrono::system_clock::now();
  if (context->deadline() != std::chrono::system_clock::time_point::max()) {
    if (client_left < std::chrono::milliseconds(20)) {
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "the call's deadline leaves less than 20 ms to plan");
    }
    deadline = std::min(deadline, std::chrono::steady_clock::now() +
                                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(client_left) -
                                      std::chrono::milliseconds(10));
  }
  nbv.deadline = deadline;
  nbv.cancelled = [context] { return context->IsCancelled(); };
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::lock_guard<std::mutex> lock(session->mutex());
  uint16_t key;
  if (!session->map().keys().ToKey(nbv.robot.x, &key) || !session->map().keys().ToKey(nbv.robot.y, &key)) {
    return rpc::FieldError(grpc::StatusCode::OUT_OF_RANGE, "robot_pose", "lies outside the map's key range");
  }
  if (nbv.target_id != 0 && session->map().objects().count(nbv.target_id) == 0) {
    return rpc::FieldError(grpc::StatusCode::NOT_FOUND, "target_instance_id",
                           "the session knows no object " + std::to_string(nbv.target_id));
  }
  const NbvDecision decision = DecideNextBestView(session->map(), session->config(), session->counters(), *ontology_,
                                                  &session->exploration(), nbv);
  if (context->IsCancelled()) {
    if (decision.decision_id != 0) session->exploration().decisions.erase(decision.decision_id);   // never delivered
    return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
  }
  if (decision.timed_out) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        decision.done_detail + "; raise planning_time_limit_s or the call's deadline, or lower gain_rays_*");
  }
  ++session->counters().decisions;
  ToProto(decision, session->config().camera, request->strategy().empty() ? "s-ave" : request->strategy(), response);
  return grpc::Status::OK;
}

grpc::Status PlannerService::ReportOutcome(grpc::ServerContext*, const v1::ReportOutcomeRequest* request,
                                           v1::ReportOutcomeResponse*) {
  SAVE_RETURN_IF_ERROR(CheckReportOutcome(*request));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::lock_guard<std::mutex> lock(session->mutex());
  if (!RecordOutcome(&session->exploration(), request->decision_id(), request->outcome() == v1::OUTCOME_REACHED)) {
    return FieldError(grpc::StatusCode::NOT_FOUND, "decision_id",
                      "no open decision " + std::to_string(request->decision_id()) + " in session '" +
                          request->session_id() + "' (unknown, or already reported)");
  }
  if (request->outcome() == v1::OUTCOME_COLLISION) {
    const v1::Pose2D& p = request->final_pose();
    session->map().MarkBump(p.x(), p.y(), p.yaw());
  }
  SessionCounters& c = session->counters();
  if (request->outcome() == v1::OUTCOME_REACHED) ++c.views_reached;
  else ++c.views_failed;
  c.path_length_m += request->travelled_m();
  c.last_sim_time_s = std::max(c.last_sim_time_s, request->sim_time_s());
  return grpc::Status::OK;
}

grpc::Status PlannerService::ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest* request,
                                         v1::ListObjectsResponse* response) {
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::lock_guard<std::mutex> lock(session->mutex());
  for (const auto& [id, record] : session->map().objects()) {
    v1::ObjectInfo* info = response->add_objects();
    ToProto(record, info);
    const auto progress = session->exploration().objects.find(id);
    if (progress != session->exploration().objects.end()) ToProto(progress->second, info);
  }
  return grpc::Status::OK;
}

grpc::Status PlannerService::ExportMap(grpc::ServerContext*, const v1::ExportMapRequest* request,
                                       grpc::ServerWriter<v1::ExportMapChunk>* writer) {
  SAVE_RETURN_IF_ERROR(rpc::CheckEnum("format", request->format(), v1::MapFormat_IsValid, true));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::string bytes;
  {
    std::lock_guard<std::mutex> lock(session->mutex());
    switch (request->format()) {
      case v1::MAP_FORMAT_BT: bytes = ExportOctree(session->map(), OctreeFormat::kBinary); break;
      case v1::MAP_FORMAT_OT: bytes = ExportOctree(session->map(), OctreeFormat::kFull); break;
      default: bytes = ToSemanticLayer(session->map()).SerializeAsString(); break;
    }
  }
  constexpr size_t kPiece = 1 << 20;
  for (size_t offset = 0; offset < bytes.size() || offset == 0; offset += kPiece) {
    v1::ExportMapChunk chunk;
    chunk.set_data(bytes.substr(offset, kPiece));
    chunk.set_total_bytes(bytes.size());
    if (!writer->Write(chunk)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    if (bytes.empty()) break;
  }
  return grpc::Status::OK;
}

grpc::Status PlannerService::GetSessionStats(grpc::ServerContext*, const v1::GetSessionStatsRequest* request,
                                             v1::SessionStats* response) {
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::lock_guard<std::mutex> lock(session->mutex());
  const SessionCounters& c = session->counters();
  response->set_session_id(session->id());
  response->set_resolution_m(session->config().resolution_m);
  response->set_scans_integrated(c.scans_integrated);
  response->set_points_integrated(c.points_integrated);
  response->set_points_skipped(c.points_skipped);
  response->set_views_reached(c.views_reached);
  response->set_views_failed(c.views_failed);
  response->set_path_length_m(c.path_length_m);
  response->set_last_sim_time_s(c.last_sim_time_s);
  response->set_decisions(c.decisions);
  const SemanticMap& map = session->map();
  uint64_t occupied = 0, free = 0;
  map.CountStates(&occupied, &free);
  response->set_occupied_voxels(occupied);
  response->set_free_voxels(free);
  response->set_storage_blocks(map.store().num_blocks());
  response->set_memory_bytes(map.memory_bytes());
  response->set_objects_known(static_cast<uint32_t>(map.objects().size()));
  uint32_t processed = 0;
  for (const auto& [id, progress] : session->exploration().objects) processed += progress.processed;
  response->set_objects_processed(processed);
  response->set_map_checksum(map.Checksum());
  return grpc::Status::OK;
}

grpc::Status PlannerService::QueryVoxels(grpc::ServerContext*, const v1::QueryVoxelsRequest* request,
                                         v1::QueryVoxelsResponse* response) {
  const std::string& keys = request->keys();
  if (keys.size() % 6 != 0) {
    return rpc::InvalidField("keys", "must be packed uint16 triples, a multiple of 6 bytes (got " +
                                         std::to_string(keys.size()) + ")");
  }
  const size_t n = keys.size() / 6;
  if (n > limits_.max_query_keys) {
    return rpc::FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "keys",
                           std::to_string(n) + " keys, at most " + std::to_string(limits_.max_query_keys) + " per call");
  }
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  std::string states(n, '\0');
  uint64_t counts[3] = {0, 0, 0};
  {
    std::lock_guard<std::mutex> lock(session->mutex());
    const SemanticMap& map = session->map();
    for (size_t i = 0; i < n; ++i) {
      const PackedKey k = PackedKeyAt(keys, i);
      v1::VoxelState state = v1::VOXEL_STATE_UNKNOWN;
      switch (map.State({k[0], k[1], k[2]})) {
        case VoxelState::kUnknown: break;
        case VoxelState::kFree: state = v1::VOXEL_STATE_FREE; break;
        case VoxelState::kOccupied: state = v1::VOXEL_STATE_OCCUPIED; break;
      }
      states[i] = static_cast<char>(state);
      ++counts[state];
    }
  }
  response->set_states(std::move(states));
  response->set_unknown(counts[v1::VOXEL_STATE_UNKNOWN]);
  response->set_free(counts[v1::VOXEL_STATE_FREE]);
  response->set_occupied(counts[v1::VOXEL_STATE_OCCUPIED]);
  return grpc::Status::OK;
}

}  // namespace save::planner
