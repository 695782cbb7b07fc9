// Validation of Planner requests that is more than a field check: every rule of the API
// documentation for CreateSession and NextBestView, in one place.
#pragma once

#include <grpcpp/support/status.h>

#include "save/v1/planner.pb.h"
#include "server/core/session.h"

namespace save::planner {

/* Strategy names NextBestView accepts; the empty name means the first. */
inline constexpr const char* kStrategyNames[] = {"s-ave", "ave", "frontier"};
/* Information-gain metric names; the empty name means the first. */
inline constexpr const char* kGainMetricNames[] = {"unobserved-voxel", "average-entropy", "occlusion-aware",
                                                   "rear-side-voxel",  "rear-side-entropy", "proximity-count",
                                                   "area-factor"};

/* Checks everything but the session id's availability and fills `config` with the
   defaults applied. */
grpc::Status ResolveSessionConfig(const v1::CreateSessionRequest& request, SessionConfig* config);
void ToProto(const SessionConfig& config, v1::CreateSessionResponse* response);
/* Checks every field except that the session exists. */
grpc::Status CheckNextBestView(const v1::NextBestViewRequest& request);
grpc::Status CheckReportOutcome(const v1::ReportOutcomeRequest& request);

}  // namespace save::planner
