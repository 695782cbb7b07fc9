// The save.v1.Planner service: authenticates and validates each request, calls the planner
// core, and maps its results and errors to gRPC statuses. It holds no planning logic of its
// own.
//
// It serves gRPC's callback API: a handler checks its request on gRPC's thread and hands
// the work to the host's CallPool, so no call holds a thread while its client is slow or
// silent. IntegrateScan reads its chunks as they come (each read may wait at most the
// stream idle limit) and integrates the cloud only once the client closed its side of the
// stream cleanly; ExportMap writes under the same limit without holding the session.
#pragma once

#include <functional>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/rpc/call_context.h"
#include "save/v1/planner.grpc.pb.h"
#include "server/session/session_store.h"
#include "server/ontology/ontology.h"
#include "server/store/data_dir.h"

namespace save::planner {

/* Limits of one planner process; the `planner:` section of its --config file. */
struct PlannerLimits {
  int max_sessions = 16;
  size_t max_scan_points = 2'000'000;          // points per IntegrateScan cloud
  size_t max_query_keys = 4'194'304;           // keys per QueryVoxels call (24 MiB of request)
  size_t max_session_memory_bytes = size_t{1} << 30;   // one session's map
  size_t max_memory_bytes = size_t{8} << 30;           // all sessions' maps together
  size_t max_buffered_scan_bytes = size_t{1} << 30;    // chunks of unfinished IntegrateScan streams
};

class PlannerService final : public v1::Planner::CallbackService {
 public:
  /* @param ontology typical object sizes for S-AvE (not owned; outlives the service).
     @param calls the host's pool, watchdog, idle limit and tokens.
     @param data_dir where sessions are kept across restarts; null = in memory only. Its
            sessions must have been restored into the service with Adopt() first. */
  PlannerService(PlannerLimits limits, const Ontology* ontology, const rpc::CallContext& calls, DataDir* data_dir);

  /* Takes the sessions a data dir restored (before serving). */
  void Adopt(const std::vector<std::shared_ptr<Session>>& sessions);

  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* context, const v1::CreateSessionRequest* request,
                                          v1::CreateSessionResponse* response) override;
  grpc::ServerUnaryReactor* DeleteSession(grpc::CallbackServerContext* context, const v1::DeleteSessionRequest* request,
                                          v1::DeleteSessionResponse* response) override;
  grpc::ServerReadReactor<v1::IntegrateScanRequest>* IntegrateScan(grpc::CallbackServerContext* context,
                                                                    v1::IntegrateScanResponse* response) override;
  grpc::ServerUnaryReactor* NextBestView(grpc::CallbackServerContext* context, const v1::NextBestViewRequest* request,
                                         v1::NextBestViewResponse* response) override;
  grpc::ServerUnaryReactor* ReportOutcome(grpc::CallbackServerContext* context, const v1::ReportOutcomeRequest* request,
                                          v1::ReportOutcomeResponse* response) override;
  grpc::ServerUnaryReactor* ListObjects(grpc::CallbackServerContext* context, const v1::ListObjectsRequest* request,
                                        v1::ListObjectsResponse* response) override;
  grpc::ServerWriteReactor<v1::ExportMapChunk>* ExportMap(grpc::CallbackServerContext* context,
                                                          const v1::ExportMapRequest* request) override;
  grpc::ServerUnaryReactor* GetSessionStats(grpc::CallbackServerContext* context, const v1::GetSessionStatsRequest* request,
                                            v1::SessionStats* response) override;
  grpc::ServerUnaryReactor* QueryVoxels(grpc::CallbackServerContext* context, const v1::QueryVoxelsRequest* request,
                                        v1::QueryVoxelsResponse* response) override;
  grpc::ServerUnaryReactor* ListStrategies(grpc::CallbackServerContext* context, const v1::ListStrategiesRequest* request,
                                           v1::ListStrategiesResponse* response) override;

  /* The session named by `id` if `principal` owns it: NOT_FOUND, or PERMISSION_DENIED for
     another principal's, naming `field`. */
  grpc::Status FindSession(const std::string& principal, const std::string& field, const std::string& id,
                           std::shared_ptr<Session>* session) const;
  /* IntegrateScan's work once its stream completed: the cloud into the session, unless
     `gone` (the call's state, asked once the session is locked) says otherwise. */
  grpc::Status Integrate(Session& session, const LabelledCloud& cloud, const std::string& scan_id,
                         v1::IntegrateScanResponse* response, const std::function<grpc::Status()>& gone);
  const PlannerLimits& limits() const { return limits_; }
  /* Chunks of streams still arriving are buffered until their cloud is whole: false when
     `bytes` more would exceed max_buffered_scan_bytes. Release what was reserved. */
  bool ReserveScanBytes(size_t bytes);
  void ReleaseScanBytes(size_t bytes) { buffered_scan_bytes_ -= bytes; }
  const rpc::CallContext& calls() const { return calls_; }

 private:
  grpc::Status Create(const std::string& principal, const v1::CreateSessionRequest& request,
                      v1::CreateSessionResponse* response);
  grpc::Status Decide(const std::string& principal, grpc::CallbackServerContext* context,
                      const v1::NextBestViewRequest& request, v1::NextBestViewResponse* response);
  grpc::Status Report(const std::string& principal, const v1::ReportOutcomeRequest& request);
  /* The memory a session may hold: its own budget, cut to what the server's leaves. */
  size_t MemoryLimitFor(const Session& session) const;

  const PlannerLimits limits_;
  const Ontology* ontology_;
  const rpc::CallContext calls_;
  DataDir* const data_dir_;
  SessionStore sessions_;
  std::atomic<size_t> buffered_scan_bytes_{0};
  std::mutex create_mutex_;   // serialises CreateSession and DeleteSession (ids, the data dir)
};

}  // namespace save::planner
