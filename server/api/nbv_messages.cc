#include "server/api/nbv_messages.h"

#include "common/rpc/proto_convert.h"
#include "common/rpc/validate.h"

#include <algorithm>
#include <limits>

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

namespace {

/* A request's count, saturated into an int (the core's range check refuses what is too big). */
int Count(uint32_t value) { return static_cast<int>(std::min<uint32_t>(value, std::numeric_limits<int>::max())); }

}  // namespace

grpc::Status ResolveNbvRequest(const v1::NextBestViewRequest& request, NbvRequest* out) {
  NbvRequest r;
  r.robot = {request.robot_pose().x(), request.robot_pose().y(), request.robot_pose().yaw()};
  const StrategyEntry* strategy = StrategyRegistry::Global().Find(request.strategy());
  if (strategy == nullptr) {
    return rpc::InvalidField("strategy", "unknown name " + rpc::Quote(request.strategy()) + " (known: " +
                                             StrategyRegistry::Global().Names() + ")");
  }
  r.strategy = strategy->strategy.get();
  r.strategy_name = strategy->info.name;
  r.metric = FindGainMetric(request.gain_metric().empty() ? r.strategy->DefaultMetric() : request.gain_metric());
  if (r.metric == nullptr) {
    return rpc::InvalidField("gain_metric", "unknown name " + rpc::Quote(request.gain_metric()) + " (known: " +
                                                GainMetrics().Names() + ")");
  }
  const v1::NextBestViewParameters& in = request.parameters();
  NbvParameters& p = r.parameters;
  r.strategy->SetDefaults(&p);
  rpc::SetIfGiven(Count(in.num_candidates()), &p.num_candidates);
  p.sphere = in.layout() == v1::CANDIDATE_LAYOUT_SPHERE;
  rpc::SetIfGiven(Count(in.sphere_rings()), &p.sphere_rings);
  rpc::SetIfGiven(in.sphere_max_pitch_rad(), &p.sphere_max_pitch_rad);
  rpc::SetIfGiven(in.offset_m(), &p.ave.offset_m);
  rpc::SetIfGiven(in.clearance_m(), &p.ave.clearance_m);
  rpc::SetIfGiven(in.dmax_m(), &p.dmax_m);
  rpc::SetIfGiven(Count(in.gain_rays_h()), &p.gain_rays_h);
  rpc::SetIfGiven(Count(in.gain_rays_v()), &p.gain_rays_v);
  rpc::SetIfGiven(in.gain_threshold(), &p.gain_threshold);
  rpc::SetIfGiven(Count(in.views_per_object()), &p.views_per_object);
  p.unknown_is_obstacle = in.unknown_is_obstacle();
  rpc::SetIfGiven(in.box_inflation_m(), &p.box_inflation_m);
  rpc::SetIfGiven(in.coverage_share(), &p.coverage_share);
  const v1::FrontierParameters& f = request.frontier();
  FrontierParams& fp = r.frontier;
  rpc::SetIfGiven(f.min_cluster_cells(), &fp.min_cluster_cells);
  rpc::SetIfGiven(f.min_distance_m(), &fp.min_distance_m);
  rpc::SetIfGiven(f.weight_distance(), &fp.weight_distance);
  rpc::SetIfGiven(f.weight_heading(), &fp.weight_heading);
  rpc::SetIfGiven(f.weight_clearance(), &fp.weight_clearance);
  rpc::SetIfGiven(Count(f.look_around_turns()), &fp.look_around_turns);
  rpc::SetIfGiven(f.look_around_turn_rad(), &fp.look_around_turn_rad);
  rpc::SetIfGiven(Count(f.max_reached()), &fp.max_reached);
  r.budget = {request.budget().max_sim_time_s(), request.budget().max_views(), request.budget().max_path_length_m()};
  r.target_id = request.target_instance_id();
  FieldError error;
  if (!r.IsValid(&error)) return rpc::ToStatus(error);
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
      case DoneReason::kExplored: out->set_done_reason(v1::DONE_REASON_EXPLORED); break;
      case DoneReason::kCoverageSaturated: out->set_done_reason(v1::DONE_REASON_COVERAGE_SATURATED); break;
      case DoneReason::kNone: break;
    }
    out->set_done_detail(d.done_detail);
    for (const FrontierLeft& f : d.frontiers_left) {
      v1::FrontierLeft* left = out->add_frontiers_left();
      left->set_x(f.centroid.x());
      left->set_y(f.centroid.y());
      left->set_cells(static_cast<uint32_t>(f.cells));
      switch (f.why) {
        case FrontierLeft::Why::kBlacklisted: left->set_why(v1::FrontierLeft::WHY_BLACKLISTED); break;
        case FrontierLeft::Why::kNoViewpoint: left->set_why(v1::FrontierLeft::WHY_NO_VIEWPOINT); break;
        case FrontierLeft::Why::kNoRobotFits: left->set_why(v1::FrontierLeft::WHY_NO_ROBOT_FITS); break;
        case FrontierLeft::Why::kNoPath: left->set_why(v1::FrontierLeft::WHY_NO_PATH); break;
      }
    }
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
    candidate->set_utility(c.utility);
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

void ToProto(const PlannerListing& listing, v1::ListStrategiesResponse* out) {
  for (const ListedStrategy& s : listing.strategies) {
    v1::StrategyInfo* info = out->add_strategies();
    info->set_name(s.name);
    info->set_label(s.label);
    info->set_description(s.description);
    for (const std::string& p : s.parameters) info->add_parameters(p);
  }
  for (const ListedGainMetric& g : listing.gain_metrics) {
    v1::GainMetricInfo* info = out->add_gain_metrics();
    info->set_name(g.name);
    info->set_description(g.description);
  }
  for (const ListedTunable& t : listing.tunables) {
    v1::TunableInfo* info = out->add_tunables();
    info->set_field(t.field);
    info->set_min(t.min);
    info->set_max(t.max);
    info->set_default_value(t.default_value);
    info->set_meaning(t.meaning);
  }
}

void ToProto(const ObjectProgress& progress, v1::ObjectInfo* info) {
  info->set_state(progress.processed ? v1::OBJECT_STATE_PROCESSED : v1::OBJECT_STATE_UNPROCESSED);
  info->set_processed_reason(progress.reason);
  info->set_views_reached(progress.views_reached);
  info->set_views_failed(progress.views_failed);
}

}  // namespace save::planner
