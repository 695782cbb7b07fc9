#include "server/api/planner_requests.h"

#include <algorithm>
#include <string>

#include "common/rpc/validate.h"

namespace save::planner {
namespace {

using rpc::CheckInRange;
using rpc::InvalidField;

}  // namespace

grpc::Status ResolveSessionConfig(const v1::CreateSessionRequest& request, SessionConfig* config) {
  SessionConfig c;
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("session_id", request.session_id(), true));
  rpc::SetIfGiven(request.resolution_m(), &c.resolution_m);
  const v1::SensorModel& sm = request.sensor_model();
  rpc::SetIfGiven(sm.prob_hit(), &c.sensor_model.prob_hit);
  rpc::SetIfGiven(sm.prob_miss(), &c.sensor_model.prob_miss);
  rpc::SetIfGiven(sm.clamp_min(), &c.sensor_model.clamp_min);
  rpc::SetIfGiven(sm.clamp_max(), &c.sensor_model.clamp_max);
  rpc::SetIfGiven(sm.occupied_threshold(), &c.sensor_model.occupied_threshold);
  c.sensor_model.free_threshold = c.sensor_model.occupied_threshold;   // unless given
  rpc::SetIfGiven(sm.free_threshold(), &c.sensor_model.free_threshold);
  SAVE_RETURN_IF_ERROR(rpc::ResolveRobot("robot", request.robot(), &c.robot));
  SAVE_RETURN_IF_ERROR(rpc::ResolveCamera("camera", request.camera(), &c.camera));
  c.sensor_model.max_range_m = c.camera.range_max_m;   // unless given
  rpc::SetIfGiven(sm.max_range_m(), &c.sensor_model.max_range_m);
  c.sensor_model.endpoint_guard_voxels = static_cast<int>(std::min<uint32_t>(sm.endpoint_guard_voxels(), 1000));
  c.sensor_model.labelled_prob_miss = sm.labelled_prob_miss();
  FieldError error;
  if (!c.IsValid(&error)) {
    if (error.field == "sensor_model.max_range_m" && sm.max_range_m() == 0.0) {   // the range came from the camera
      error.field = "camera.range_max_m";
      error.problem += " (sensor_model.max_range_m is unset and takes the camera's range)";
    }
    return rpc::ToStatus(error);
  }
  if (request.has_resume()) {
    if (request.resume().octree().empty() != request.resume().semantic_layer().empty()) {
      return InvalidField("resume", "needs both octree and semantic_layer, or neither");
    }
  }
  *config = c;
  return grpc::Status::OK;
}

void ToProto(const SessionConfig& config, v1::CreateSessionResponse* response) {
  response->set_resolution_m(config.resolution_m);
  v1::SensorModel* sm = response->mutable_sensor_model();
  sm->set_prob_hit(config.sensor_model.prob_hit);
  sm->set_prob_miss(config.sensor_model.prob_miss);
  sm->set_clamp_min(config.sensor_model.clamp_min);
  sm->set_clamp_max(config.sensor_model.clamp_max);
  sm->set_occupied_threshold(config.sensor_model.occupied_threshold);
  sm->set_free_threshold(config.sensor_model.free_threshold);
  sm->set_max_range_m(config.sensor_model.max_range_m);
  sm->set_endpoint_guard_voxels(static_cast<uint32_t>(config.sensor_model.endpoint_guard_voxels));
  sm->set_labelled_prob_miss(config.sensor_model.labelled_prob_miss);
  rpc::ToProto(config.robot, response->mutable_robot());
  rpc::ToProto(config.camera, response->mutable_camera());
}

grpc::Status CheckNextBestView(const v1::NextBestViewRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("session_id", request.session_id(), false));
  SAVE_RETURN_IF_ERROR(rpc::CheckPose2D("robot_pose", request.has_robot_pose(), request.robot_pose(), true));
  SAVE_RETURN_IF_ERROR(rpc::CheckEnum("parameters.layout", request.parameters().layout(), v1::CandidateLayout_IsValid, false));
  SAVE_RETURN_IF_ERROR(CheckInRange("planning_time_limit_s", request.planning_time_limit_s(), 0.0, 600.0));
  if (request.planning_time_limit_s() != 0 && request.planning_time_limit_s() < 0.01) {
    return InvalidField("planning_time_limit_s", "must be at least 0.01 s (or 0 for the default of 5 s)");
  }
  return grpc::Status::OK;
}

grpc::Status CheckReportOutcome(const v1::ReportOutcomeRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("session_id", request.session_id(), false));
  if (request.decision_id() == 0) return InvalidField("decision_id", "is required");
  SAVE_RETURN_IF_ERROR(rpc::CheckEnum("outcome", request.outcome(), v1::Outcome_IsValid, true));
  SAVE_RETURN_IF_ERROR(rpc::CheckPose2D("final_pose", request.has_final_pose(), request.final_pose(), false));
  if (request.outcome() == v1::OUTCOME_COLLISION && !request.has_final_pose()) {
    return InvalidField("final_pose", "is required with OUTCOME_COLLISION: the obstacle lies ahead of it");
  }
  SAVE_RETURN_IF_ERROR(CheckInRange("travelled_m", request.travelled_m(), 0.0, 1e7));
  return CheckInRange("sim_time_s", request.sim_time_s(), 0.0, 1e9);
}

}  // namespace save::planner
