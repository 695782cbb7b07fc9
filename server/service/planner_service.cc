#include "server/service/planner_service.h"

#include "common/rpc/validate.h"
#include "server/service/cloud_assembler.h"
#include "server/service/planner_requests.h"

namespace save::planner {

using rpc::CheckIdentifier;
using rpc::FieldError;

PlannerService::PlannerService(PlannerLimits limits) : limits_(limits), sessions_(limits.max_sessions) {}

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
  if (request->has_resume() && !request->resume().octree().empty()) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "resuming a session from an exported map is not implemented yet");
  }
  const SessionStore::CreateResult created = sessions_.Create(request->session_id(), config);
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
                                           v1::IntegrateScanResponse*) {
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
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                      "the cloud is valid, but map integration is not implemented yet; nothing was changed");
}

grpc::Status PlannerService::NextBestView(grpc::ServerContext*, const v1::NextBestViewRequest* request,
                                          v1::NextBestViewResponse*) {
  SAVE_RETURN_IF_ERROR(CheckNextBestView(*request));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "next-best-view planning is not implemented yet");
}

grpc::Status PlannerService::ReportOutcome(grpc::ServerContext*, const v1::ReportOutcomeRequest* request,
                                           v1::ReportOutcomeResponse*) {
  SAVE_RETURN_IF_ERROR(CheckReportOutcome(*request));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  // No decision has been handed out yet (NextBestView is not implemented), so every id
  // is unknown.
  return FieldError(grpc::StatusCode::NOT_FOUND, "decision_id",
                    "no decision " + std::to_string(request->decision_id()) + " in session '" +
                        request->session_id() + "'");
}

grpc::Status PlannerService::ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest* request,
                                         v1::ListObjectsResponse*) {
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  // The registry fills as scans are integrated; until then a session knows no object.
  return grpc::Status::OK;
}

grpc::Status PlannerService::ExportMap(grpc::ServerContext*, const v1::ExportMapRequest* request,
                                       grpc::ServerWriter<v1::ExportMapChunk>*) {
  SAVE_RETURN_IF_ERROR(rpc::CheckEnum("format", request->format(), v1::MapFormat_IsValid, true));
  std::shared_ptr<Session> session;
  SAVE_RETURN_IF_ERROR(FindSession("session_id", request->session_id(), &session));
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "map export is not implemented yet");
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
  return grpc::Status::OK;
}

}  // namespace save::planner
