// Validation of Planner requests that is more than a field check: every rule of the API
// documentation for CreateSession and NextBestView, in one place.
#pragma once

#include <grpcpp/support/status.h>

#include "save/v1/planner.pb.h"
#include "server/session/session.h"

namespace save::planner {

/* Checks everything but the session id's availability and fills `config` with the
   defaults applied. */
grpc::Status ResolveSessionConfig(const v1::CreateSessionRequest& request, SessionConfig* config);
void ToProto(const SessionConfig& config, v1::CreateSessionResponse* response);
/* The request's shape: the session id, the pose, the layout, the planning time. Its
   names and tunables are checked by ResolveNbvRequest (nbv_messages.h), against the
   core's rules. */
grpc::Status CheckNextBestView(const v1::NextBestViewRequest& request);
grpc::Status CheckReportOutcome(const v1::ReportOutcomeRequest& request);

}  // namespace save::planner
