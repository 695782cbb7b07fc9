#include "server/service/planner_service.h"

#include <atomic>
#include <chrono>
#include <functional>

#include "common/log.h"
#include "common/memory.h"
#include "common/voxel_key.h"
#include "common/rpc/stream_writer.h"
#include "common/rpc/validate.h"
#include "server/map/octree_io.h"
#include "server/api/cloud_assembler.h"
#include "server/api/map_messages.h"
#include "server/api/nbv_messages.h"
#include "server/api/planner_requests.h"

namespace save::planner {

using rpc::CheckIdentifier;
using rpc::FieldError;

namespace {

/* FNV-1a of the request's bytes: a retry sends the same bytes. */
uint64_t RequestHash(const google::protobuf::Message& request) {
  uint64_t h = 1469598103934665603ull;
  for (const char c : request.SerializeAsString()) h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ull;
  return h;
}

/* The data dir's error goes to the log; the client learns that, not the server's paths. */
grpc::Status NotDurable(const std::string& error) {
  SAVE_LOG(kError) << "data dir: " << error;
  return grpc::Status(grpc::StatusCode::INTERNAL,
                      "the planner could not store the change on disk (its log says why); nothing changed");
}

/* IntegrateScan: reads the chunks as they arrive (each read armed with the idle limit),
   and integrates on the pool once the client has closed its side cleanly. */
class IntegrateScanReactor final : public grpc::ServerReadReactor<v1::IntegrateScanRequest> {
 public:
  IntegrateScanReactor(PlannerService* service, grpc::CallbackServerContext* context,
                       v1::IntegrateScanResponse* response, std::string principal)
      : service_(service),
        calls_(service->calls()),
        context_(context),
        response_(response),
        principal_(std::move(principal)),
        assembler_(service->limits().max_scan_points) {
    ReadNext();
  }

  void OnReadDone(bool ok) override {
    calls_.watchdog->Disarm(timer_);
    if (finished()) return;
    if (!ok) {
      // The client closed its side, or the call broke (cancelled, deadline, connection):
      // the worker tells them apart before anything is integrated.
      if (!calls_.pool->Submit([this] { IntegrateOnPool(); })) End(calls_.pool->BusyStatus());
      return;
    }
    // The budget is charged for the bytes that arrived, beyond what a reserve at the first
    // chunk charged already.
    received_ += request_.chunk().xyz().size() + request_.chunk().instance_ids().size();
    if (received_ > reserved_) {
      if (!service_->ReserveScanBytes(received_ - reserved_)) {
        return End(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                "the planner buffers its limit of " +
                                    std::to_string(service_->limits().max_buffered_scan_bytes >> 20) +
                                    " MiB of scans still arriving (planner.max_buffered_scan_mib); retry later"));
      }
      reserved_ = received_;
    }
    grpc::Status status = assembler_.Add(request_);
    if (status.ok() && session_ == nullptr) {
      status = service_->FindSession(principal_, "session_id", assembler_.session_id(), &session_);
      // A stream for a session that exists: the whole announced cloud is reserved at once
      // when the budget takes it, else the chunks grow the buffers as they come.
      const size_t announced = assembler_.announced_points() * CloudAssembler::kBytesPerPoint;
      if (status.ok() && announced > reserved_ && service_->ReserveScanBytes(announced - reserved_)) {
        reserved_ = announced;
        assembler_.ReserveAnnounced();
      }
    }
    if (!status.ok()) return End(status);
    ReadNext();
  }

  void OnDone() override {
    calls_.watchdog->Disarm(timer_);
    service_->ReleaseScanBytes(reserved_);
    delete this;
  }
  /* gRPC may report a cancel after the failed read it caused: the integration looks at
     this too, last thing before it changes the map. */
  void OnCancel() override { cancelled_ = true; }

 private:
  void ReadNext() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      timer_ = calls_.watchdog->Arm(std::chrono::steady_clock::now() + calls_.stream_idle, [this] {
        End(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                         "no chunk arrived for " + rpc::IdleLimitText(calls_.stream_idle) + "; nothing was integrated"));
      });
    }
    StartRead(&request_);
  }

  /* The client's side is closed, or the call broke: a cancelled call (by gRPC's word or
     by OnCancel) integrates nothing. */
  grpc::Status Gone() const {
    grpc::Status status = rpc::ClientGone(context_);
    if (status.ok() && cancelled_) status = grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
    if (status.ok()) return status;
    return grpc::Status(status.error_code(), status.error_message() + "; nothing was integrated");
  }

  void IntegrateOnPool() {
    grpc::Status status = Gone();
    LabelledCloud cloud;
    if (status.ok()) status = assembler_.Finish(&cloud);
    if (status.ok()) status = service_->Integrate(*session_, cloud, assembler_.scan_id(), response_, [this] { return Gone(); });
    End(status);
  }

  bool finished() {
    std::lock_guard<std::mutex> lock(mutex_);
    return finished_;
  }
  void End(const grpc::Status& status) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      finished_ = true;
    }
    Finish(status);
  }

  PlannerService* const service_;
  const rpc::CallContext& calls_;
  grpc::CallbackServerContext* const context_;
  v1::IntegrateScanResponse* const response_;
  const std::string principal_;
  CloudAssembler assembler_;
  v1::IntegrateScanRequest request_;
  std::shared_ptr<Session> session_;
  rpc::Watchdog::Id timer_ = 0;
  std::atomic<bool> cancelled_{false};
  size_t reserved_ = 0;   // of the service's buffered scan bytes; touched by one callback at a time
  size_t received_ = 0;   // payload bytes of the chunks read so far
  std::mutex mutex_;   // guards finished_
  bool finished_ = false;
};

}  // namespace

PlannerService::PlannerService(PlannerLimits limits, const Ontology* ontology, const rpc::CallContext& calls,
                               DataDir* data_dir)
    : limits_(limits), ontology_(ontology), calls_(calls), data_dir_(data_dir), sessions_(limits.max_sessions) {}

void PlannerService::Adopt(const std::vector<std::shared_ptr<Session>>& sessions) {
  for (const auto& session : sessions) {
    if (sessions_.Add(session) != SessionStore::AddError::kNone) {
      SAVE_LOG(kWarning) << "restored session '" << session->id() << "' does not fit (max_sessions "
                         << limits_.max_sessions << "); it stays on disk, unserved";
    }
  }
}

grpc::Status PlannerService::FindSession(const std::string& principal, const std::string& field, const std::string& id,
                                         std::shared_ptr<Session>* session) const {
  SAVE_RETURN_IF_ERROR(CheckIdentifier(field, id, false));
  *session = sessions_.Find(id);
  if (*session == nullptr) return FieldError(grpc::StatusCode::NOT_FOUND, field, "no session '" + id + "'");
  if ((*session)->owner() != principal) {
    session->reset();
    return FieldError(grpc::StatusCode::PERMISSION_DENIED, field, "session '" + id + "' belongs to another principal");
  }
  return grpc::Status::OK;
}

bool PlannerService::ReserveScanBytes(size_t bytes) {
  if (buffered_scan_bytes_.fetch_add(bytes) + bytes <= limits_.max_buffered_scan_bytes) return true;
  buffered_scan_bytes_ -= bytes;
  return false;
}

size_t PlannerService::MemoryLimitFor(const Session& session) const {
  const size_t others = sessions_.memory_bytes() - std::min(sessions_.memory_bytes(), session.memory_bytes());
  const size_t server_left = limits_.max_memory_bytes > others ? limits_.max_memory_bytes - others : 0;
  return std::min(limits_.max_session_memory_bytes, server_left);
}

grpc::ServerUnaryReactor* PlannerService::CreateSession(grpc::CallbackServerContext* context,
                                                        const v1::CreateSessionRequest* request,
                                                        v1::CreateSessionResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) { return Create(principal, *request, response); });
}

grpc::Status PlannerService::Create(const std::string& principal, const v1::CreateSessionRequest& request,
                                    v1::CreateSessionResponse* response) {
  SessionConfig config;
  SAVE_RETURN_IF_ERROR(ResolveSessionConfig(request, &config));
  // ResolveSessionConfig checked that resume has both parts, or neither.
  const bool resume = request.has_resume() && !request.resume().octree().empty();
  const std::string id = request.session_id().empty() ? SessionStore::RandomId() : request.session_id();
  // Built completely before the session becomes visible, and outside the creation lock (a
  // large map takes a while): a bad file creates nothing and holds up no one.
  auto session = std::make_shared<Session>(id, principal, config);
  if (resume) {
    ImportLimits limits;
    const size_t used = sessions_.memory_bytes();
    limits.max_bytes = std::min(limits_.max_session_memory_bytes,
                                limits_.max_memory_bytes > used ? limits_.max_memory_bytes - used : size_t{0});
    std::string error;
    if (!ImportOctree(request.resume().octree(), &session->map_for_restore(), &error, limits)) {
      const bool budget = error.find("MiB of voxel blocks") != std::string::npos;
      return FieldError(budget ? grpc::StatusCode::RESOURCE_EXHAUSTED : grpc::StatusCode::INVALID_ARGUMENT,
                        "resume.octree",
                        error + (budget ? " (planner.max_session_memory_mib, planner.max_memory_mib)" : ""));
    }
    v1::SemanticLayer layer;
    if (!layer.ParseFromString(request.resume().semantic_layer())) {
      return rpc::InvalidField("resume.semantic_layer", "is not a serialized save.v1.SemanticLayer");
    }
    if (!RestoreSemanticLayer(layer, &session->map_for_restore(), &error)) {
      return rpc::InvalidField("resume.semantic_layer", error);
    }
    session->counters_for_restore().scans_integrated = layer.scans_integrated();
    session->RestoreDone();
  }
  std::lock_guard<std::mutex> creating(create_mutex_);
  if (sessions_.Find(id) != nullptr) {
    return FieldError(grpc::StatusCode::ALREADY_EXISTS, "session_id", "'" + id + "' exists");
  }
  if (static_cast<int>(sessions_.size()) >= sessions_.max_sessions()) {
    return FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "session_id",
                      "the server holds its maximum of " + std::to_string(sessions_.max_sessions()) +
                          " sessions (planner.max_sessions); delete one first");
  }
  if (data_dir_ != nullptr) {
    std::string error;
    if (!data_dir_->AddSession(session.get(), &error)) return NotDurable(error);
  }
  sessions_.Add(session);   // cannot fail: checked above, under create_mutex_
  response->set_session_id(id);
  ToProto(session->config(), response);
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* PlannerService::DeleteSession(grpc::CallbackServerContext* context,
                                                        const v1::DeleteSessionRequest* request,
                                                        v1::DeleteSessionResponse*) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) {
    std::shared_ptr<Session> session;
    SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request->session_id(), &session));
    std::lock_guard<std::mutex> deleting(create_mutex_);
    // A retry of this delete may have run while this one waited, and a new session (maybe
    // another principal's) may hold the id by now: delete only the session this call found.
    if (sessions_.Find(session->id()) != session) {
      return FieldError(grpc::StatusCode::NOT_FOUND, "session_id", "no session '" + session->id() + "'");
    }
    if (data_dir_ != nullptr) {
      std::string error;
      if (!data_dir_->RemoveSession(session.get(), &error)) return NotDurable(error);
    }
    sessions_.Erase(session->id());
    // The map's memory goes back to the system, not just to the allocator (which the
    // servers tell to keep what they free, for speed: common/memory.h).
    FreeAndReleaseMemory(&session);
    return grpc::Status::OK;
  });
}

grpc::ServerReadReactor<v1::IntegrateScanRequest>* PlannerService::IntegrateScan(grpc::CallbackServerContext* context,
                                                                                 v1::IntegrateScanResponse* response) {
  std::string principal;
  const grpc::Status auth = calls_.Authenticate(*context, &principal);
  if (!auth.ok()) {
    // A reactor that only says no: gRPC still needs one to finish the call.
    class Refusal final : public grpc::ServerReadReactor<v1::IntegrateScanRequest> {
     public:
      explicit Refusal(const grpc::Status& status) { Finish(status); }
      void OnDone() override { delete this; }
    };
    return new Refusal(auth);
  }
  return new IntegrateScanReactor(this, context, response, principal);
}

grpc::Status PlannerService::Integrate(Session& session, const LabelledCloud& cloud, const std::string& scan_id,
                                       v1::IntegrateScanResponse* response, const std::function<grpc::Status()>& gone) {
  std::lock_guard<std::mutex> lock(session.mutex());
  // Looked at again once the session is ours: a cancel that arrived while this call waited
  // for the session still stops it. One that arrives later can no longer; the client then
  // sees CANCELLED for a scan the session has, and a retry with its scan_id is answered
  // without integrating it twice.
  SAVE_RETURN_IF_ERROR(gone());
  const auto start = std::chrono::steady_clock::now();
  const Session::ScanAnswer answer = session.IntegrateScan(cloud, scan_id, MemoryLimitFor(session));
  using Status = Session::ScanAnswer::Status;
  switch (answer.status) {
    case Status::kBadPoint:
      return FieldError(grpc::StatusCode::OUT_OF_RANGE,
                        answer.bad_point == static_cast<size_t>(-1) ? "chunk.sensor_pose" : "chunk.xyz",
                        answer.error + "; nothing was integrated");
    case Status::kOverBudget:
      return FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "session_id",
                        "session '" + session.id() + "': " + answer.error +
                            " (planner.max_session_memory_mib, planner.max_memory_mib); nothing was integrated");
    case Status::kNotDurable:
      return NotDurable(answer.error);
    case Status::kIntegrated:
    case Status::kAlreadyApplied:
      break;
  }
  const IntegrationResult& result = answer.result;
  response->set_points_integrated(result.points_integrated);
  response->set_points_skipped(result.points_skipped);
  response->set_voxels_changed(result.voxels_changed);
  for (const uint32_t id : result.new_objects) response->add_new_object_ids(id);
  response->set_already_applied(answer.status == Status::kAlreadyApplied);
  response->set_integrate_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* PlannerService::NextBestView(grpc::CallbackServerContext* context,
                                                       const v1::NextBestViewRequest* request,
                                                       v1::NextBestViewResponse* response) {
  return rpc::Unary(calls_, context,
                    [=](const std::string& principal) { return Decide(principal, context, *request, response); });
}

grpc::Status PlannerService::Decide(const std::string& principal, grpc::CallbackServerContext* context,
                                    const v1::NextBestViewRequest& request, v1::NextBestViewResponse* response) {
  SAVE_RETURN_IF_ERROR(CheckNextBestView(request));
  SAVE_RETURN_IF_ERROR(CheckIdentifier("request_id", request.request_id(), true));
  NbvRequest nbv;
  SAVE_RETURN_IF_ERROR(ResolveNbvRequest(request, &nbv));
  // The planning budget: the request's limit, cut to the client's deadline less a margin
  // for the answer's way back.
  const double limit_s = request.planning_time_limit_s() > 0 ? request.planning_time_limit_s() : 5.0;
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
  SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request.session_id(), &session));
  std::lock_guard<std::mutex> lock(session->mutex());
  const uint64_t hash = RequestHash(request);
  bool conflict = false;
  if (const std::string* answer = session->AnswerFor(request.request_id(), hash, &conflict)) {
    response->ParseFromString(*answer);
    return grpc::Status::OK;
  }
  if (conflict) {
    return rpc::InvalidField("request_id", "was answered before for a different request; use a new id per request");
  }
  // Decided on a copy of the episode's state: a decision that fails, or whose client is
  // gone, leaves the session as it was.
  Session::DecideAnswer decided = session->Decide(nbv, *ontology_);
  switch (decided.status) {
    case Session::DecideAnswer::Status::kDecided: break;
    case Session::DecideAnswer::Status::kPoseOutsideMap:
      return rpc::FieldError(grpc::StatusCode::OUT_OF_RANGE, "robot_pose", decided.error);
    case Session::DecideAnswer::Status::kUnknownTarget:
      return rpc::FieldError(grpc::StatusCode::NOT_FOUND, "target_instance_id", decided.error);
  }
  const NbvDecision& decision = decided.decision;
  DecisionCommit commit;
  commit.exploration = std::move(decided.exploration);
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client; nothing changed");
  if (decision.timed_out) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        decision.done_detail +
                            "; nothing changed: raise planning_time_limit_s or the call's deadline, or lower gain_rays_*");
  }
  ToProto(decision, session->config().camera, nbv.strategy_name, response);
  commit.request_id = request.request_id();
  commit.request_hash = hash;
  if (!commit.request_id.empty()) commit.answer = response->SerializeAsString();
  std::string error;
  if (!session->CommitDecision(std::move(commit), &error)) {
    response->Clear();
    return NotDurable(error);
  }
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* PlannerService::ReportOutcome(grpc::CallbackServerContext* context,
                                                        const v1::ReportOutcomeRequest* request,
                                                        v1::ReportOutcomeResponse*) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) { return Report(principal, *request); });
}

grpc::Status PlannerService::Report(const std::string& principal, const v1::ReportOutcomeRequest& request) {
  SAVE_RETURN_IF_ERROR(CheckReportOutcome(request));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request.session_id(), &session));
  OutcomeReport report;
  report.decision_id = request.decision_id();
  report.kind = request.outcome() == v1::OUTCOME_REACHED   ? OutcomeReport::Kind::kReached
                : request.outcome() == v1::OUTCOME_FAILED  ? OutcomeReport::Kind::kFailed
                                                           : OutcomeReport::Kind::kCollision;
  report.final_pose = {request.final_pose().x(), request.final_pose().y(), request.final_pose().yaw()};
  report.travelled_m = request.travelled_m();
  report.sim_time_s = request.sim_time_s();
  std::lock_guard<std::mutex> lock(session->mutex());
  std::string error;
  switch (session->ReportOutcome(report, &error)) {
    case Session::OutcomeStatus::kRecorded:
    case Session::OutcomeStatus::kRepeated:
      return grpc::Status::OK;
    case Session::OutcomeStatus::kUnknownDecision:
      return FieldError(grpc::StatusCode::NOT_FOUND, "decision_id",
                        "no decision " + std::to_string(request.decision_id()) + " in session '" + request.session_id() +
                            "' (unknown, or forgotten: a session keeps its latest 1024)");
    case Session::OutcomeStatus::kConflict:
      return FieldError(grpc::StatusCode::FAILED_PRECONDITION, "outcome",
                        "decision " + std::to_string(request.decision_id()) + " was reported with another outcome already");
    case Session::OutcomeStatus::kNotDurable:
      return NotDurable(error);
  }
  return grpc::Status(grpc::StatusCode::INTERNAL, "unreachable");
}

grpc::ServerUnaryReactor* PlannerService::ListObjects(grpc::CallbackServerContext* context,
                                                      const v1::ListObjectsRequest* request,
                                                      v1::ListObjectsResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) {
    std::shared_ptr<Session> session;
    SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request->session_id(), &session));
    std::lock_guard<std::mutex> lock(session->mutex());
    for (const auto& [id, record] : session->map().objects()) {
      v1::ObjectInfo* info = response->add_objects();
      ToProto(record, info);
      const auto progress = session->exploration().objects.find(id);
      if (progress != session->exploration().objects.end()) ToProto(progress->second, info);
    }
    return grpc::Status::OK;
  });
}

grpc::ServerWriteReactor<v1::ExportMapChunk>* PlannerService::ExportMap(grpc::CallbackServerContext* context,
                                                                        const v1::ExportMapRequest* request) {
  using Writer = rpc::StreamWriter<v1::ExportMapChunk>;
  std::string principal;
  const grpc::Status auth = calls_.Authenticate(*context, &principal);
  if (!auth.ok()) return Writer::Refuse(auth);
  return Writer::Start(calls_.pool, calls_.watchdog, context, calls_.stream_idle,
                       [this, request, principal](Writer::Batch* batch) {
    SAVE_RETURN_IF_ERROR(rpc::CheckEnum("format", request->format(), v1::MapFormat_IsValid, true));
    std::shared_ptr<Session> session;
    SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request->session_id(), &session));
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
      v1::ExportMapChunk& chunk = batch->messages.emplace_back();
      chunk.set_data(bytes.substr(offset, kPiece));
      chunk.set_total_bytes(bytes.size());
      if (bytes.empty()) break;
    }
    batch->last = true;
    return grpc::Status::OK;
  });
}

grpc::ServerUnaryReactor* PlannerService::ListStrategies(grpc::CallbackServerContext* context,
                                                         const v1::ListStrategiesRequest*,
                                                         v1::ListStrategiesResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) {
    ToProto(ListPlanner(), response);
    return grpc::Status::OK;
  });
}

grpc::ServerUnaryReactor* PlannerService::GetSessionStats(grpc::CallbackServerContext* context,
                                                          const v1::GetSessionStatsRequest* request,
                                                          v1::SessionStats* response) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) {
    std::shared_ptr<Session> session;
    SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request->session_id(), &session));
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
  });
}

grpc::ServerUnaryReactor* PlannerService::QueryVoxels(grpc::CallbackServerContext* context,
                                                      const v1::QueryVoxelsRequest* request,
                                                      v1::QueryVoxelsResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string& principal) {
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
    SAVE_RETURN_IF_ERROR(FindSession(principal, "session_id", request->session_id(), &session));
    std::string states(n, '\0');
    uint64_t counts[3] = {0, 0, 0};
    {
      std::lock_guard<std::mutex> lock(session->mutex());
      const SemanticMap& map = session->map();
      for (size_t i = 0; i < n; ++i) {
        v1::VoxelState state = v1::VOXEL_STATE_UNKNOWN;
        switch (map.State(PackedKeyAt(keys, i))) {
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
  });
}

}  // namespace save::planner
