#include "sim_server/service/simulator_service.h"

#include "common/rpc/validate.h"

namespace save::sim {
namespace {

using rpc::CheckInRange;
using rpc::InvalidField;

constexpr size_t kMaxPathPoses = 100'000;

grpc::Status NotYet(const std::string& what) {
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, what + " is not implemented yet");
}

}  // namespace

grpc::Status CheckLoadWorld(const v1::LoadWorldRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("world", request.world(), false));
  RobotModel robot;
  CameraModel camera;
  LaserModel laser;
  SAVE_RETURN_IF_ERROR(rpc::ResolveRobot("robot", request.robot(), &robot));
  SAVE_RETURN_IF_ERROR(rpc::ResolveCamera("camera", request.camera(), &camera));
  return rpc::ResolveLaser("laser", request.laser(), &laser);
}

grpc::Status CheckExecutePath(const v1::ExecutePathRequest& request) {
  if (request.path().empty()) return InvalidField("path", "needs at least one pose");
  if (static_cast<size_t>(request.path_size()) > kMaxPathPoses) {
    return rpc::FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "path",
                           std::to_string(request.path_size()) + " poses exceed the limit of " +
                               std::to_string(kMaxPathPoses));
  }
  for (int i = 0; i < request.path_size(); ++i) {
    SAVE_RETURN_IF_ERROR(rpc::CheckPose2D("path[" + std::to_string(i) + "]", true, request.path(i), true));
  }
  SAVE_RETURN_IF_ERROR(CheckInRange("capture_rate_hz", request.capture_rate_hz(), 0.0, 100.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("pose_rate_hz", request.pose_rate_hz(), 0.0, 1000.0));
  return CheckInRange("timeout_sim_s", request.timeout_sim_s(), 0.0, 1e7);
}

grpc::Status CheckDrive(const v1::DriveRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("linear_mps", request.linear_mps()));
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("angular_radps", request.angular_radps()));
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("duration_s", request.duration_s()));
  if (request.duration_s() <= 0.0 || request.duration_s() > 10.0) {
    return InvalidField("duration_s", "must be in (0, 10] (got " + std::to_string(request.duration_s()) + ")");
  }
  return grpc::Status::OK;
}

grpc::Status CheckGetGroundTruth(const v1::GetGroundTruthRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("resolution_m", request.resolution_m()));
  if (request.resolution_m() < 0.01 || request.resolution_m() > 1.0) {
    return InvalidField("resolution_m", "must be in [0.01, 1] (got " + std::to_string(request.resolution_m()) + ")");
  }
  return grpc::Status::OK;
}

SimulatorService::SimulatorService(SimulatorSettings settings) : settings_(std::move(settings)) {}

grpc::Status SimulatorService::ListWorlds(grpc::ServerContext*, const v1::ListWorldsRequest*,
                                          v1::ListWorldsResponse*) {
  return NotYet("listing worlds");
}

grpc::Status SimulatorService::LoadWorld(grpc::ServerContext*, const v1::LoadWorldRequest* request,
                                         v1::LoadWorldResponse*) {
  SAVE_RETURN_IF_ERROR(CheckLoadWorld(*request));
  return NotYet("loading worlds");
}

grpc::Status SimulatorService::Reset(grpc::ServerContext*, const v1::ResetRequest*, v1::ResetResponse*) {
  return NotYet("Reset");
}

grpc::Status SimulatorService::Capture(grpc::ServerContext*, const v1::CaptureRequest*,
                                       grpc::ServerWriter<v1::CaptureResponse>*) {
  return NotYet("Capture");
}

grpc::Status SimulatorService::ExecutePath(grpc::ServerContext*, const v1::ExecutePathRequest* request,
                                           grpc::ServerWriter<v1::ExecutePathProgress>*) {
  SAVE_RETURN_IF_ERROR(CheckExecutePath(*request));
  return NotYet("ExecutePath");
}

grpc::Status SimulatorService::Drive(grpc::ServerContext*, const v1::DriveRequest* request, v1::DriveResponse*) {
  SAVE_RETURN_IF_ERROR(CheckDrive(*request));
  return NotYet("Drive");
}

grpc::Status SimulatorService::GetGroundTruth(grpc::ServerContext*, const v1::GetGroundTruthRequest* request,
                                              v1::GetGroundTruthResponse*) {
  SAVE_RETURN_IF_ERROR(CheckGetGroundTruth(*request));
  return NotYet("GetGroundTruth");
}

}  // namespace save::sim
