#include "server/service/planner_requests.h"

#include <string>

#include "common/rpc/validate.h"

namespace save::planner {
namespace {

using rpc::CheckInRange;
using rpc::InvalidField;

/* A "0 = default" probability-like field: 0 keeps `*out`, otherwise it must lie in (lo, hi). */
grpc::Status OptionalOpen(const std::string& field, double value, double lo, double hi, double* out) {
  if (value == 0.0) return grpc::Status::OK;
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite(field, value));
  if (value <= lo || value >= hi) {
    return InvalidField(field, "must be in (" + std::to_string(lo) + ", " + std::to_string(hi) +
                                   ") or 0 for the default (got " + std::to_string(value) + ")");
  }
  *out = value;
  return grpc::Status::OK;
}

template <size_t N>
grpc::Status CheckName(const std::string& field, const std::string& name, const char* const (&known)[N]) {
  if (name.empty()) return grpc::Status::OK;
  std::string list;
  for (const char* k : known) {
    if (name == k) return grpc::Status::OK;
    list += (list.empty() ? "" : ", ") + std::string(k);
  }
  return InvalidField(field, "unknown name " + rpc::Quote(name) + " (known: " + list + ")");
}

grpc::Status CheckCount(const std::string& field, uint32_t value, uint32_t max) {
  if (value > max) {
    return InvalidField(field, "must be at most " + std::to_string(max) + " (got " + std::to_string(value) + ")");
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status ResolveSessionConfig(const v1::CreateSessionRequest& request, SessionConfig* config) {
  SessionConfig c;
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("session_id", request.session_id(), true));
  if (request.resolution_m() != 0.0) {
    SAVE_RETURN_IF_ERROR(CheckInRange("resolution_m", request.resolution_m(), 0.01, 1.0));
    c.resolution_m = request.resolution_m();
  }
  const v1::SensorModel& sm = request.sensor_model();
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.prob_hit", sm.prob_hit(), 0.5, 1.0, &c.sensor_model.prob_hit));
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.prob_miss", sm.prob_miss(), 0.0, 0.5, &c.sensor_model.prob_miss));
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.clamp_min", sm.clamp_min(), 0.0, 0.5, &c.sensor_model.clamp_min));
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.clamp_max", sm.clamp_max(), 0.5, 1.0, &c.sensor_model.clamp_max));
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.occupied_threshold", sm.occupied_threshold(), 0.0, 1.0,
                                    &c.sensor_model.occupied_threshold));
  c.sensor_model.free_threshold = c.sensor_model.occupied_threshold;
  SAVE_RETURN_IF_ERROR(OptionalOpen("sensor_model.free_threshold", sm.free_threshold(), 0.0, 1.0,
                                    &c.sensor_model.free_threshold));
  if (c.sensor_model.free_threshold > c.sensor_model.occupied_threshold) {
    return InvalidField("sensor_model.free_threshold", "must not exceed occupied_threshold");
  }
  if (c.sensor_model.clamp_min > c.sensor_model.prob_miss || c.sensor_model.clamp_max < c.sensor_model.prob_hit) {
    return InvalidField("sensor_model.clamp_min", "clamping must enclose [prob_miss, prob_hit]");
  }
  SAVE_RETURN_IF_ERROR(rpc::ResolveRobot("robot", request.robot(), &c.robot));
  SAVE_RETURN_IF_ERROR(rpc::ResolveCamera("camera", request.camera(), &c.camera));
  c.sensor_model.max_range_m = c.camera.range_max_m;
  if (sm.max_range_m() != 0.0) {
    SAVE_RETURN_IF_ERROR(CheckInRange("sensor_model.max_range_m", sm.max_range_m(), 0.1, 100.0));
    c.sensor_model.max_range_m = sm.max_range_m();
  }
  // Rays longer than 2,000 voxels make one cloud cost minutes (and its marks gigabytes).
  if (c.sensor_model.max_range_m / c.resolution_m > 2000.0) {
    return InvalidField("sensor_model.max_range_m", "max_range_m / resolution_m must be at most 2000 (" +
                                                        std::to_string(c.sensor_model.max_range_m) + " m at " +
                                                        std::to_string(c.resolution_m) + " m)");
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
  rpc::ToProto(config.robot, response->mutable_robot());
  rpc::ToProto(config.camera, response->mutable_camera());
}

grpc::Status CheckNextBestView(const v1::NextBestViewRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("session_id", request.session_id(), false));
  SAVE_RETURN_IF_ERROR(rpc::CheckPose2D("robot_pose", request.has_robot_pose(), request.robot_pose(), true));
  SAVE_RETURN_IF_ERROR(CheckName("strategy", request.strategy(), kStrategyNames));
  SAVE_RETURN_IF_ERROR(CheckName("gain_metric", request.gain_metric(), kGainMetricNames));
  const v1::NextBestViewParameters& p = request.parameters();
  SAVE_RETURN_IF_ERROR(CheckCount("parameters.num_candidates", p.num_candidates(), 256));
  SAVE_RETURN_IF_ERROR(rpc::CheckEnum("parameters.layout", p.layout(), v1::CandidateLayout_IsValid, false));
  SAVE_RETURN_IF_ERROR(CheckCount("parameters.sphere_rings", p.sphere_rings(), 16));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.sphere_max_pitch_rad", p.sphere_max_pitch_rad(), 0.0, 1.5));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.offset_m", p.offset_m(), 0.0, 5.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.clearance_m", p.clearance_m(), 0.0, 10.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.dmax_m", p.dmax_m(), 0.0, 20.0));
  SAVE_RETURN_IF_ERROR(CheckCount("parameters.gain_rays_h", p.gain_rays_h(), 4096));
  SAVE_RETURN_IF_ERROR(CheckCount("parameters.gain_rays_v", p.gain_rays_v(), 4096));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.gain_threshold", p.gain_threshold(), 0.0, 1e12));
  SAVE_RETURN_IF_ERROR(CheckCount("parameters.views_per_object", p.views_per_object(), 1000));
  SAVE_RETURN_IF_ERROR(CheckInRange("parameters.box_inflation_m", p.box_inflation_m(), 0.0, 2.0));
  const v1::FrontierParameters& f = request.frontier();
  SAVE_RETURN_IF_ERROR(CheckCount("frontier.min_cluster_cells", f.min_cluster_cells(), 100000));
  SAVE_RETURN_IF_ERROR(CheckInRange("frontier.min_distance_m", f.min_distance_m(), 0.0, 10.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("frontier.weight_distance", f.weight_distance(), 0.0, 10.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("frontier.weight_heading", f.weight_heading(), 0.0, 10.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("frontier.weight_clearance", f.weight_clearance(), 0.0, 10.0));
  SAVE_RETURN_IF_ERROR(CheckCount("frontier.look_around_turns", f.look_around_turns(), 16));
  SAVE_RETURN_IF_ERROR(CheckInRange("frontier.look_around_turn_rad", f.look_around_turn_rad(), 0.0, 3.14159));
  SAVE_RETURN_IF_ERROR(CheckCount("frontier.max_reached", f.max_reached(), 100));
  SAVE_RETURN_IF_ERROR(CheckInRange("budget.max_sim_time_s", request.budget().max_sim_time_s(), 0.0, 1e9));
  SAVE_RETURN_IF_ERROR(CheckInRange("budget.max_path_length_m", request.budget().max_path_length_m(), 0.0, 1e9));
  SAVE_RETURN_IF_ERROR(CheckInRange("planning_time_limit_s", request.planning_time_limit_s(), 0.0, 600.0));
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
