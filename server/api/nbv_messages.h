// NextBestView's request and answer between save.v1 and the planner core.
#pragma once

#include <grpcpp/support/status.h>

#include "save/v1/planner.pb.h"
#include "server/model/exploration_state.h"
#include "server/nbv/next_best_view.h"

namespace save::planner {

/* Strategy, metric, parameters (defaults filled in), budget and target of a request that
   CheckNextBestView accepted. The deadline and cancellation are the service's. */
grpc::Status ResolveNbvRequest(const v1::NextBestViewRequest& request, NbvRequest* out);
void ToProto(const PlannerListing& listing, v1::ListStrategiesResponse* out);
void ToProto(const NbvDecision& decision, const CameraModel& camera, const std::string& strategy,
             v1::NextBestViewResponse* response);
void ToProto(const ObjectProgress& progress, v1::ObjectInfo* info);

}  // namespace save::planner
