#include "server/service/nbv_messages.h"

#include "common/rpc/proto_convert.h"
#include "common/rpc/validate.h"

namespace save::planner {

namespace {

using rpc::ToProto;   // the shared overloads next to the local ones

v1::Reachability ToProto(Reach r) {
  switch (r) {
    case Reach::kReachable: return v1::REACHABILITY_REACHABLE;
    case Reach::kGoalInCollision: return v1::REACHABILITY_GOAL_IN_COLLISION;
    case Reach::kGoalInUnknown: return v1::REACHABILITY_GOAL_IN_UNKNOWN;
    case Reach::kNoPath: return v1::REACHABILITY_NO_PATH;
    case Reach::kOutsideMap: return v1::REACHABILITY_OUTSIDE_MAP;
    case Reach::kUnchecked: break;
  }
  return v1::REACHABILITY_UNSPECIFIED;
}

}  // namespace

grpc::Status ResolveNbvRequest(const v1::NextBestViewRequest& request, NbvRequest* out) {
  NbvRequest r;
  r.robot = {request.robot_pose().x(), request.robot_pose().y(), request.robot_pose().yaw()};
  r.frontier_only = request.strategy() == "frontier";
  r.strategy = FindViewStrategy(r.frontier_only ? "s-ave" : request.strategy());
  if (r.strategy == nullptr) return rpc::InvalidField("strategy", "unknown name " + rpc::Quote(request.strategy()));
  if (r.frontier_only && request.target_instance_id() != 0) {
    return rpc::InvalidField("target_instance_id", "the frontier strategy does not plan views of objects; leave it 0");
  }
  if (!ParseGainMetric(request.gain_metric(), &r.metric)) {
    return rpc::InvalidField("gain_metric", "unknown name " + rpc::Quote(request.gain_metric()));
  }
  const v1::NextBestViewParameters& in = request.parameters();
  NbvParameters& p = r.parameters;
  if (in.num_candidates() != 0) {
    if (in.num_candidates() < 3) {
      return rpc::InvalidField("parameters.num_candidates",
                               "needs at least 3 views around an object (got " + std::to_string(in.num_candidates()) + ")");
    }
    p.num_candidates = static_cast<int>(in.num_candidates());
  }
  p.sphere = in.layout() == v1::CANDIDATE_LAYOUT_SPHERE;
  if (in.sphere_rings() != 0) p.sphere_rings = static_cast<int>(in.sphere_rings());
  if (in.sphere_max_pitch_rad() != 0) p.sphere_max_pitch_rad = in.sphere_max_pitch_rad();
  if (in.offset_m() != 0) p.ave.offset_m = in.offset_m();
  if (in.clearance_m() != 0) p.ave.clearance_m = in.clearance_m();
  if (in.dmax_m() != 0) p.dmax_m = in.dmax_m();
  if (in.gain_rays_h() != 0) p.gain_rays_h = static_cast<int>(in.gain_rays_h());
  if (in.gain_rays_v() != 0) p.gain_rays_v = static_cast<int>(in.gain_rays_v());
  if (in.gain_threshold() != 0) p.gain_threshold = in.gain_threshold();
  if (in.views_per_object() != 0) p.views_per_object = static_cast<int>(in.views_per_object());
  p.unknown_is_obstacle = in.unknown_is_obstacle();
  if (in.box_inflation_m() != 0) p.box_inflation_m = in.box_inflation_m();
  // The gain work of one object: candidates x rings x rays. 50 M rays (about 25 s on this
  // hardware) is far beyond any useful setting and bounds what one call can demand.
  const double rays = double(p.num_candidates) * (p.sphere ? p.sphere_rings : 1) * p.gain_rays_h * p.gain_rays_v;
  if (rays > 5e7) {
    return rpc::FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "parameters",
                           "num_candidates x sphere_rings x gain_rays_h x gain_rays_v = " + std::to_string(int64_t(rays)) +
                               " rays per object exceed the limit of 50,000,000");
  }
  if (request.planning_time_limit_s() != 0 && request.planning_time_limit_s() < 0.01) {
    return rpc::InvalidField("planning_time_limit_s", "must be at least 0.01 s (or 0 for the default of 5 s)");
  }
  const v1::FrontierParameters& f = request.frontier();
  FrontierParams& fp = r.frontier;
  if (f.min_cluster_cells() != 0) fp.min_cluster_cells = f.min_cluster_cells();
  if (f.min_distance_m() != 0) fp.min_distance_m = f.min_distance_m();
  if (f.weight_distance() != 0) fp.weight_distance = f.weight_distance();
  if (f.weight_heading() != 0) fp.weight_heading = f.weight_heading();
  if (f.weight_clearance() != 0) fp.weight_clearance = f.weight_clearance();
  if (f.look_around_turns() != 0) fp.look_around_turns = static_cast<int>(f.look_around_turns());
  if (f.look_around_turn_rad() != 0) fp.look_around_turn_rad = f.look_around_turn_rad();
  if (f.max_reached() != 0) fp.max_reached = static_cast<int>(f.max_reached());
  r.budget = {request.budget().max_sim_time_s(), request.budget().max_views(), request.budget().max_path_length_m()};
  r.target_id = request.target_instance_id();
  *out = std::move(r);
  return grpc::Status::OK;
}

void ToProto(const NbvDecision& d, const CameraModel& camera, const std::string& strategy, v1::NextBestViewResponse* out) {
  out->set_strategy(strategy);
  v1::StageTimings* t = out->mutable_timings();
  t->set_candidates_ms(d.candidates_ms);
  t->set_gain_ms(d.gain_ms);
  t->set_reachability_ms(d.reachability_ms);
  t->set_total_ms(d.total_ms);
  if (d.done) {
    out->set_done(true);
    switch (d.done_reason) {
      case DoneReason::kAllObjectsProcessed: out->set_done_reason(v1::DONE_REASON_ALL_OBJECTS_PROCESSED_AND_NO_FRONTIER); break;
      case DoneReason::kNoReachableFrontier: out->set_done_reason(v1::DONE_REASON_NO_REACHABLE_FRONTIER); break;
      case DoneReason::kBudgetExhausted: out->set_done_reason(v1::DONE_REASON_BUDGET_EXHAUSTED); break;
      case DoneReason::kNone: break;
    }
    out->set_done_detail(d.done_detail);
    return;
  }
  out->set_decision_id(d.decision_id);
  out->set_goal_kind(d.frontier_goal ? v1::GOAL_KIND_FRONTIER : v1::GOAL_KIND_OBJECT_VIEW);
  ToProto(Pose2D{d.goal.x, d.goal.y, d.goal.yaw}, out->mutable_goal());
  ToProto(d.goal.X_WC, out->mutable_goal_camera_pose());
  for (const Pose2D& p : d.path) ToProto(p, out->add_path());
  out->set_target_instance_id(d.target_id);
  out->set_target_class(d.target_class);
  for (const ScoredCandidate& c : d.candidates) {
    v1::Candidate* candidate = out->add_candidates();
    ToProto(Pose2D{c.view.x, c.view.y, c.view.yaw}, candidate->mutable_base_pose());
    ToProto(c.view.X_WC, candidate->mutable_camera_pose());
    candidate->set_gain(c.gain);
    candidate->set_reachability(ToProto(c.reach));
    candidate->set_detail(c.detail);
  }
  if (d.frontier_goal) return;
  v1::TargetCorrection* correction = out->mutable_correction();
  correction->set_ontology_used(d.circle.ontology_used);
  correction->set_note(d.circle.note);
  ToProto(d.circle.typical_size, correction->mutable_typical_size());
  ToProto(d.circle.observed_size, correction->mutable_observed_size());
  ToProto(Eigen::Vector3d(d.circle.centre.x(), d.circle.centre.y(), camera.height_m), correction->mutable_centre());
  correction->set_radius_m(d.circle.radius_m);
  correction->set_distance_m(d.circle.distance_m);
}

void ToProto(const ObjectProgress& progress, v1::ObjectInfo* info) {
  info->set_state(progress.processed ? v1::OBJECT_STATE_PROCESSED : v1::OBJECT_STATE_UNPROCESSED);
  info->set_processed_reason(progress.reason);
  info->set_views_reached(progress.views_reached);
  info->set_views_failed(progress.views_failed);
}

}  // namespace save::planner
