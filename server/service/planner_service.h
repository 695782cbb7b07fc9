// The save.v1.Planner service: validates each request, calls the planner core, and maps
// its results and errors to gRPC statuses. It holds no planning logic of its own.
#pragma once

#include <grpcpp/grpcpp.h>

#include "save/v1/planner.grpc.pb.h"
#include "server/core/session_store.h"
#include "server/ontology/ontology.h"

namespace save::planner {

/* Limits of one planner process; the `planner:` section of its --config file. */
struct PlannerLimits {
  int max_sessions = 16;
  size_t max_scan_points = 2'000'000;   // points per IntegrateScan cloud
  size_t max_query_keys = 4'194'304;    // keys per QueryVoxels call (24 MiB of request)
};

class PlannerService final : public v1::Planner::Service {
 public:
  /* @param ontology typical object sizes for S-AvE (not owned; outlives the service). */
  PlannerService(PlannerLimits limits, const Ontology* ontology);

  grpc::Status CreateSession(grpc::ServerContext* context, const v1::CreateSessionRequest* request,
                             v1::CreateSessionResponse* response) override;
  grpc::Status DeleteSession(grpc::ServerContext* context, const v1::DeleteSessionRequest* request,
                             v1::DeleteSessionResponse* response) override;
  grpc::Status IntegrateScan(grpc::ServerContext* context, grpc::ServerReader<v1::IntegrateScanRequest>* reader,
                             v1::IntegrateScanResponse* response) override;
  grpc::Status NextBestView(grpc::ServerContext* context, const v1::NextBestViewRequest* request,
                            v1::NextBestViewResponse* response) override;
  grpc::Status ReportOutcome(grpc::ServerContext* context, const v1::ReportOutcomeRequest* request,
                             v1::ReportOutcomeResponse* response) override;
  grpc::Status ListObjects(grpc::ServerContext* context, const v1::ListObjectsRequest* request,
                           v1::ListObjectsResponse* response) override;
  grpc::Status ExportMap(grpc::ServerContext* context, const v1::ExportMapRequest* request,
                         grpc::ServerWriter<v1::ExportMapChunk>* writer) override;
  grpc::Status GetSessionStats(grpc::ServerContext* context, const v1::GetSessionStatsRequest* request,
                               v1::SessionStats* response) override;
  grpc::Status QueryVoxels(grpc::ServerContext* context, const v1::QueryVoxelsRequest* request,
                           v1::QueryVoxelsResponse* response) override;

 private:
  /* The session named by `id`, or NOT_FOUND naming `field`. */
  grpc::Status FindSession(const std::string& field, const std::string& id, std::shared_ptr<Session>* session) const;

  const PlannerLimits limits_;
  const Ontology* ontology_;
  SessionStore sessions_;
};

}  // namespace save::planner
