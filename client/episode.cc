#include "client/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "client/csv.h"
#include "client/metrics.h"
#include "client/relay.h"
#include "common/rpc/status_name.h"
#include "common/voxel_key.h"

namespace save::client {
namespace {

// A decision's planning time: longer than any decision of the five worlds takes on a
// loaded machine (the slowest, s-ave-plus in phd_office, takes a few seconds), shorter
// than the call's deadline.
constexpr double kDecisionTimeLimitS = 100.0;

std::unique_ptr<grpc::ClientContext> Context(int seconds = 120) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

}  // namespace

class Episode {
 public:
  Episode(v1::Planner::Stub& planner, v1::Simulator::Stub& sim, const EpisodeOptions& options, EpisodeResult* result,
          std::string* error)
      : planner_(planner), sim_(sim), options_(options), result_(*result), error_(*error) {}

  bool Begin() {
    result_ = {};
    result_.world = options_.world;
    result_.strategy = options_.strategy;
    return Start();
  }

  bool Run(const std::function<void(const TimelineRow&)>& progress) {
    if (!Begin()) return false;
    // Look around first: the camera sees the floor only from 1.4 m on, what stands around
    // the robot is seen in the turn.
    v1::ExecutePathRequest spin;
    for (const double turn : {1.57, 3.14, -1.57, 0.0}) {
      v1::Pose2D* p = spin.add_path();
      *p = pose_;
      p->set_yaw(pose_.yaw() + turn);
    }
    v1::MotionResult motion;
    if (!Execute(spin, &motion) || !Capture() || !Measure(progress)) return false;
    for (int step = 0; step < options_.max_steps; ++step) {
      if (Stopped()) return Finish();
      v1::NextBestViewRequest request;
      request.set_session_id(options_.session_id);
      *request.mutable_robot_pose() = pose_;
      request.set_strategy(options_.strategy);
      // The planner's own 5 s default is a wall-clock limit: on a busy machine it would end
      // decisions that an idle one finishes. The call's deadline (120 s) bounds it instead.
      request.set_planning_time_limit_s(kDecisionTimeLimitS);
      request.mutable_budget()->set_max_sim_time_s(options_.budget_sim_s);
      if (options_.views_per_object > 0) request.mutable_parameters()->set_views_per_object(options_.views_per_object);
      request.set_request_id("decision-" + std::to_string(step));
      v1::NextBestViewResponse decision;
      if (!Check(Planner([&](grpc::ClientContext* c) { return planner_.NextBestView(c, request, &decision); }),
                 "NextBestView")) {
        return false;
      }
      RecordUnreachable(decision);
      if (decision.done()) {
        result_.end_reason = v1::DoneReason_Name(decision.done_reason());
        result_.end_detail = decision.done_detail();
        for (const v1::FrontierLeft& f : decision.frontiers_left()) {
          result_.map.frontiers_left.push_back({f.x(), f.y(), f.cells(), FrontierWhy(f.why())});
        }
        return Finish();
      }
      const double asked_at = result_.timeline.back().sim_time_s;
      v1::ExecutePathRequest path;
      for (const v1::Pose2D& p : decision.path()) *path.add_path() = p;
      if (options_.budget_sim_s > 0) {   // the budget is a hard stop, also in the middle of a path
        const double left = options_.budget_sim_s - result_.timeline.back().sim_time_s;
        path.set_timeout_sim_s(std::max(left, 0.01));
      }
      if (!Execute(path, &motion)) return false;
      if (Stopped()) return Finish();
      if (options_.budget_sim_s > 0 && motion.outcome() == v1::MOTION_OUTCOME_ABORTED &&
          motion.sim_time_s() >= options_.budget_sim_s - 0.1) {
        // Stopped by the budget, not by the goal: not a failure to report against it, but
        // the decision under way is the episode's last row.
        if (!Capture() || !Measure(progress)) return false;
        Record(decision, motion, asked_at);
        result_.end_reason = v1::DoneReason_Name(v1::DONE_REASON_BUDGET_EXHAUSTED);
        result_.end_detail = "the sim-time budget ran out while driving to a goal";
        return Finish();
      }
      v1::ReportOutcomeRequest report;
      report.set_session_id(options_.session_id);
      report.set_decision_id(decision.decision_id());
      // A collision says so: the planner then keeps its paths off the spot ahead.
      report.set_outcome(motion.outcome() == v1::MOTION_OUTCOME_REACHED     ? v1::OUTCOME_REACHED
                         : motion.outcome() == v1::MOTION_OUTCOME_COLLISION ? v1::OUTCOME_COLLISION
                                                                            : v1::OUTCOME_FAILED);
      report.set_travelled_m(motion.travelled_m());
      report.set_sim_time_s(motion.sim_time_s());
      *report.mutable_final_pose() = motion.final_pose();
      v1::ReportOutcomeResponse ack;
      if (!Check(Planner([&](grpc::ClientContext* c) { return planner_.ReportOutcome(c, report, &ack); }), "ReportOutcome")) {
        return false;
      }
      if (!Capture() || !Measure(progress)) return false;
      Record(decision, motion, asked_at);
    }
    result_.end_reason = "MAX_STEPS";
    result_.end_detail = std::to_string(options_.max_steps) + " decisions without DONE";
    return Finish();
  }

  bool Stopped() {
    if (!options_.stop_requested || !options_.stop_requested()) return false;
    if (result_.end_reason.empty()) {
      result_.end_reason = "INTERRUPTED";
      result_.end_detail = "stopped on request";
    }
    return true;
  }

  /* A planner call, retried while the planner is away (options_.planner_retry). */
  grpc::Status Planner(const std::function<grpc::Status(grpc::ClientContext*)>& call, int seconds = 120) {
    return CallWithRetry(options_.planner_retry, std::chrono::seconds(seconds), call);
  }

  /* The next capture's scan id: the episode's own count, so a retry names the same one. */
  std::string NextScanId() { return "scan-" + std::to_string(++scans_sent_); }

  bool Check(const grpc::Status& s, const std::string& what) {
    if (s.ok()) return true;
    error_ = what + ": " + s.error_message() + " (" + rpc::StatusCodeName(s.error_code()) + ")";
    result_.end_reason = "ERROR";
    result_.end_detail = error_;
    return false;
  }

  bool Start() {
    truth_.clear();
    query_keys_.clear();
    visible_.clear();
    v1::LoadWorldRequest load;
    load.set_world(options_.world);
    load.set_seed(options_.seed);
    if (options_.depth_noise_m > 0) load.mutable_camera()->set_depth_noise_stddev_m(options_.depth_noise_m);
    if (options_.camera_width_px > 0) {
      load.mutable_camera()->set_width_px(options_.camera_width_px);
      load.mutable_camera()->set_height_px(options_.camera_width_px * 3 / 4);
    }
    v1::LoadWorldResponse loaded;
    if (!Check(sim_.LoadWorld(Context().get(), load, &loaded), "LoadWorld")) return false;
    v1::DeleteSessionRequest del;
    del.set_session_id(options_.session_id);
    v1::DeleteSessionResponse deleted;
    const grpc::Status removed = Planner([&](grpc::ClientContext* c) { return planner_.DeleteSession(c, del, &deleted); });
    if (removed.error_code() != grpc::StatusCode::NOT_FOUND && !Check(removed, "DeleteSession")) return false;
    v1::CreateSessionRequest create;
    create.set_session_id(options_.session_id);
    create.set_resolution_m(options_.resolution_m);
    *create.mutable_sensor_model() = options_.sensor_model;
    v1::CreateSessionResponse created;
    bool retried = false;
    grpc::Status status = Planner([&](grpc::ClientContext* c) {
      const grpc::Status s = planner_.CreateSession(c, create, &created);
      retried = retried || s.error_code() == grpc::StatusCode::UNAVAILABLE;
      return s;
    });
    // A create that reached the planner before it went away: the session is ours if it is
    // as new as the one just created (no scan, no decision), not an older one's.
    if (retried && status.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
      v1::GetSessionStatsRequest stats_request;
      stats_request.set_session_id(options_.session_id);
      v1::SessionStats stats;
      status = Planner([&](grpc::ClientContext* c) { return planner_.GetSessionStats(c, stats_request, &stats); });
      if (status.ok() && (stats.scans_integrated() > 0 || stats.decisions() > 0)) {
        status = grpc::Status(grpc::StatusCode::ALREADY_EXISTS, "session '" + options_.session_id +
                                                                    "' exists with another episode's map");
      }
    }
    if (!Check(status, "CreateSession") || !StartShadows()) return false;
    scans_sent_ = 0;
    v1::GetGroundTruthRequest truth_request;
    truth_request.set_resolution_m(options_.resolution_m);
    truth_request.set_include_keys(true);
    v1::GetGroundTruthResponse truth;
    if (!Check(sim_.GetGroundTruth(Context().get(), truth_request, &truth), "GetGroundTruth")) return false;
    for (const v1::ObjectTruth& t : truth.objects()) {
      std::vector<VoxelKey> keys;
      if (!UnpackKeys(t.keys(), &keys, &error_)) return false;
      truth_.emplace_back(t.instance_id(), std::move(keys));
      query_keys_ += t.keys();
      result_.names.push_back(t.name());
      result_.classes.push_back(t.class_name());
    }
    result_.objects_total = static_cast<uint32_t>(truth_.size());
    if (!options_.visible.empty()) UseOracle();
    start_ = std::chrono::steady_clock::now();
    return Capture();
  }

  /* Takes the oracle's visible sets when they were computed for this very ground truth. */
  void UseOracle() {
    const auto& v = options_.visible;
    bool same = v.size() == truth_.size();
    for (size_t i = 0; same && i < v.size(); ++i) {
      same = v[i].instance_id == truth_[i].first && v[i].truth_voxels == truth_[i].second.size();
    }
    if (!same) {
      result_.oracle_note = "the visibility oracle was computed for other ground truth than the simulator's (another "
                            "world file?); ori_achievable is unknown";
      return;
    }
    for (const VisibleVoxels& o : v) {
      visible_.push_back(&o.keys);
      for (const VoxelKey& k : o.keys) AppendPackedKey(k, &query_keys_);
    }
  }

  bool Capture() {
    std::vector<v1::CaptureResponse> capture;
    if (!Check(TakeCapture(sim_, &capture), "Capture")) return false;
    if (capture.empty()) return Check(grpc::Status(grpc::StatusCode::INTERNAL, "the stream ended without a chunk"), "Capture");
    pose_ = capture.front().robot_pose();
    Drove(pose_);
    v1::IntegrateScanResponse r;
    const std::string scan_id = NextScanId();
    for (size_t i = 0; i < options_.shadow_maps.size(); ++i) {
      if (!Check(IntegrateCapture(planner_, ShadowSession(i), &capture, scan_id, &r, options_.planner_retry),
                 "IntegrateScan (shadow map)")) {
        return false;
      }
    }
    return Check(IntegrateCapture(planner_, options_.session_id, &capture, scan_id, &r, options_.planner_retry),
                 "IntegrateScan");
  }

  /* Drives the path, integrating the captures streamed on the way. */
  bool Execute(v1::ExecutePathRequest request, v1::MotionResult* result) {
    request.set_capture_rate_hz(options_.capture_rate_hz);
    auto context = Context(600);
    auto reader = sim_.ExecutePath(context.get(), request);
    v1::ExecutePathProgress progress;
    std::vector<v1::CaptureResponse> capture;
    bool got_result = false, cancelled = false;
    *result = {};
    // The planner integrates each capture while the simulator renders the next.
    IntegrationQueue integration(planner_, options_.session_id, options_.planner_retry);
    std::vector<std::unique_ptr<IntegrationQueue>> shadows;
    for (size_t i = 0; i < options_.shadow_maps.size(); ++i) {
      shadows.push_back(std::make_unique<IntegrationQueue>(planner_, ShadowSession(i), options_.planner_retry));
    }
    while (reader->Read(&progress)) {
      if (!cancelled && Stopped()) {
        context->TryCancel();
        cancelled = true;
      }
      if (progress.has_capture()) {
        const uint32_t num_chunks = progress.capture().chunk().num_chunks();
        capture.emplace_back().Swap(progress.mutable_capture());
        if (capture.size() == num_chunks) {
          const std::string scan_id = NextScanId();
          for (const auto& shadow : shadows) shadow->Push(capture, scan_id);
          integration.Push(std::move(capture), scan_id);
          capture.clear();
        }
      }
      if (progress.has_pose()) Drove(progress.pose());
      if (progress.has_result()) {
        *result = progress.result();
        got_result = true;
      }
    }
    const grpc::Status status = reader->Finish();
    grpc::Status integrated = integration.Drain();
    for (const auto& shadow : shadows) {
      if (const grpc::Status s = shadow->Drain(); integrated.ok() && !s.ok()) integrated = s;
    }
    if (cancelled) return true;   // the loop sees Stopped() next
    if (!Check(status, "ExecutePath") || !Check(integrated, "IntegrateScan")) return false;
    if (!got_result) {
      error_ = "ExecutePath: the stream ended without a motion result";
      result_.end_reason = "ERROR";
      result_.end_detail = error_;
      return false;
    }
    pose_ = result->final_pose();
    Drove(pose_);
    return true;
  }

  /* A pose the robot passed through, for map.png's path (repeats left out). */
  void Drove(const v1::Pose2D& p) {
    std::vector<Pose2D>& path = result_.map.trajectory;
    if (!path.empty() && std::hypot(path.back().x - p.x(), path.back().y - p.y()) < 1e-3 &&
        std::abs(path.back().yaw - p.yaw()) < 1e-3) {
      return;
    }
    path.push_back({p.x(), p.y(), p.yaw()});
  }

  /* Every candidate of a decision that failed a reachability check, for map.png. */
  void RecordUnreachable(const v1::NextBestViewResponse& d) {
    for (const v1::Candidate& c : d.candidates()) {
      const v1::Reachability r = c.reachability();
      if (r == v1::REACHABILITY_UNSPECIFIED || r == v1::REACHABILITY_REACHABLE) continue;
      result_.map.unreachable.push_back({c.base_pose().x(), c.base_pose().y(), c.base_pose().yaw()});
    }
  }

  static std::string FrontierWhy(v1::FrontierLeft::Why why) {
    switch (why) {
      case v1::FrontierLeft::WHY_BLACKLISTED: return "blacklisted";
      case v1::FrontierLeft::WHY_NO_VIEWPOINT: return "no viewpoint";
      case v1::FrontierLeft::WHY_NO_ROBOT_FITS: return "no robot fits";
      case v1::FrontierLeft::WHY_NO_PATH: return "no path";
      default: return "?";
    }
  }

  void Record(const v1::NextBestViewResponse& d, const v1::MotionResult& motion, double asked_at) {
    DecisionRow row;
    row.sim_time_s = asked_at;
    row.goal_kind = v1::GoalKind_Name(d.goal_kind());
    row.target_instance_id = d.target_instance_id();
    row.target_class = d.target_class();
    row.goal_x = d.goal().x();
    row.goal_y = d.goal().y();
    row.goal_yaw = d.goal().yaw();
    row.candidates = static_cast<uint32_t>(d.candidates_size());
    // The candidates are ranked by the strategy's utility: the best gain need not be first.
    row.best_gain = 0.0;
    for (const v1::Candidate& c : d.candidates()) row.best_gain = std::max(row.best_gain, c.gain());
    if (d.has_correction()) {
      const v1::TargetCorrection& c = d.correction();
      row.ontology_used = c.ontology_used();
      row.radius_m = c.radius_m();
      row.distance_m = c.distance_m();
      row.centre_x = c.centre().x();
      row.centre_y = c.centre().y();
      row.observed_x = c.observed_size().x();
      row.observed_y = c.observed_size().y();
      row.observed_z = c.observed_size().z();
    }
    row.outcome = v1::MotionOutcome_Name(motion.outcome());
    if (motion.outcome() == v1::MOTION_OUTCOME_REACHED) {
      (d.goal_kind() == v1::GOAL_KIND_FRONTIER ? result_.map.frontier_goals : result_.map.object_views)
          .push_back({motion.final_pose().x(), motion.final_pose().y(), motion.final_pose().yaw()});
    }
    row.outcome_detail = motion.detail();
    row.final_x = motion.final_pose().x();
    row.final_y = motion.final_pose().y();
    row.final_yaw = motion.final_pose().yaw();
    row.travelled_m = motion.travelled_m();
    row.ori_after = result_.timeline.back().ori;
    row.gain_ms = d.timings().gain_ms();
    row.reachability_ms = d.timings().reachability_ms();
    row.total_ms = d.timings().total_ms();
    result_.decisions.push_back(row);
  }

  /* A velocity command for `duration_s` of sim time (no captures on the way). */
  bool Drive(double v, double w, double duration_s, v1::MotionResult* motion) {
    v1::DriveRequest request;
    request.set_linear_mps(v);
    request.set_angular_radps(w);
    request.set_duration_s(duration_s);
    v1::DriveResponse response;
    if (!Check(sim_.Drive(Context().get(), request, &response), "Drive")) return false;
    *motion = response.result();
    pose_ = motion->final_pose();
    Drove(pose_);   // teleop's path: one pose per command
    driven_m_ += motion->travelled_m();
    return true;
  }

  std::string Export(v1::MapFormat format) {
    v1::ExportMapRequest request;
    request.set_session_id(options_.session_id);
    request.set_format(format);
    std::string bytes;
    const grpc::Status status = Planner([&](grpc::ClientContext* c) {
      auto reader = planner_.ExportMap(c, request);
      v1::ExportMapChunk chunk;
      bytes.clear();
      while (reader->Read(&chunk)) bytes += chunk.data();
      return reader->Finish();
    });
    return Check(status, "ExportMap") ? bytes : std::string();
  }

  /* The planner's state of every packed key of `keys`, one byte each, asked in batches
     of at most 512 Ki keys (3 MiB: under any message limit a server may have). */
  bool QueryStates(const std::string& keys, std::string* states) { return QueryStates(options_.session_id, keys, states); }
  bool QueryStates(const std::string& session, const std::string& keys, std::string* states) {
    constexpr size_t kBatchBytes = 6 * 512 * 1024;
    states->clear();
    for (size_t offset = 0; offset < keys.size(); offset += kBatchBytes) {
      v1::QueryVoxelsRequest query;
      query.set_session_id(session);
      query.set_keys(keys.substr(offset, kBatchBytes));
      v1::QueryVoxelsResponse answer;
      if (!Check(Planner([&](grpc::ClientContext* c) { return planner_.QueryVoxels(c, query, &answer); }), "QueryVoxels")) {
        return false;
      }
      if (answer.states().size() != query.keys().size() / 6) {
        return Check(grpc::Status(grpc::StatusCode::INTERNAL, std::to_string(answer.states().size()) + " states for " +
                                                                  std::to_string(query.keys().size() / 6) + " keys"),
                     "QueryVoxels");
      }
      *states += answer.states();
    }
    return true;
  }

  /* One timeline row: ORI from the states of the truth voxels in the planner's map, ONI
     from the planner's objects. */
  bool Measure(const std::function<void(const TimelineRow&)>& progress) {
    std::string states;
    if (!QueryStates(query_keys_, &states)) return false;
    std::set<uint32_t> known;
    uint32_t processed = 0;
    if (!ReadObjects(&known, &processed)) return false;
    const std::vector<ObjectScore> scores = ScoresOf(states, &known);
    v1::SessionStats stats;
    if (!Stats(options_.session_id, &stats)) return false;
    TimelineRow row;
    row.sim_time_s = stats.last_sim_time_s();
    row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    row.ori = Ori(scores);
    row.oni = Oni(scores);
    if (!visible_.empty()) row.ori_achievable = OriAchievable(scores);
    result_.objects = scores;
    for (const ObjectScore& s : scores) row.objects_detected += s.detected ? 1 : 0;
    row.objects_processed = processed;
    row.views_reached = stats.views_reached();
    row.path_length_m = stats.path_length_m() + driven_m_;
    result_.views_failed = stats.views_failed();
    result_.timeline.push_back(row);
    if (progress) progress(row);
    return true;
  }

  /* Per object of truth_, its counts from `states`, the planner's states of query_keys_
     (which line up: every object's truth keys, then with the oracle every object's
     visible keys); detected when `known` (null: all) holds its id. */
  std::vector<ObjectScore> ScoresOf(const std::string& states, const std::set<uint32_t>* known) const {
    size_t next = 0;
    const auto count_of = [&](size_t count, v1::VoxelState state) {
      return static_cast<uint64_t>(std::count(states.begin() + next, states.begin() + next + count, static_cast<char>(state)));
    };
    const auto occupied_of = [&](size_t count) {
      const uint64_t n = count_of(count, v1::VOXEL_STATE_OCCUPIED);
      next += count;
      return n;
    };
    std::vector<ObjectScore> scores;
    for (const auto& [id, keys] : truth_) {
      scores.push_back({id, keys.size(), occupied_of(keys.size()), known == nullptr || known->count(id) > 0});
    }
    for (size_t i = 0; i < visible_.size(); ++i) {
      scores[i].visible_voxels = visible_[i]->size();
      scores[i].visible_free = count_of(visible_[i]->size(), v1::VOXEL_STATE_FREE);
      scores[i].perceived_visible = occupied_of(visible_[i]->size());
    }
    return scores;
  }

  /* GetSessionStats of `session`. */
  bool Stats(const std::string& session, v1::SessionStats* stats) {
    v1::GetSessionStatsRequest request;
    request.set_session_id(session);
    return Check(Planner([&](grpc::ClientContext* c) { return planner_.GetSessionStats(c, request, stats); }),
                 "GetSessionStats");
  }

  /* The planner's objects: which it knows, how many it processed, and per object of
     truth_ why it was processed (result_.processed). */
  bool ReadObjects(std::set<uint32_t>* known, uint32_t* processed) {
    v1::ListObjectsRequest list;
    list.set_session_id(options_.session_id);
    v1::ListObjectsResponse objects;
    if (!Check(Planner([&](grpc::ClientContext* c) { return planner_.ListObjects(c, list, &objects); }), "ListObjects")) {
      return false;
    }
    std::map<uint32_t, std::string> reasons;
    *processed = 0;
    for (const auto& o : objects.objects()) {
      known->insert(o.instance_id());
      reasons[o.instance_id()] = o.processed_reason();
      *processed += o.state() == v1::OBJECT_STATE_PROCESSED ? 1 : 0;
    }
    result_.processed.clear();
    for (const auto& [id, keys] : truth_) result_.processed.push_back(reasons.count(id) ? reasons[id] : "");
    return true;
  }

  /* The final map's precision (EpisodeResult::precision): its occupied voxels against
     the world's surfaces grown by a voxel. */
  bool MeasurePrecision(const std::string& session, uint64_t* near_surface, uint64_t* occupied,
                        std::vector<VoxelKey>* occupied_keys = nullptr) {
    if (near_surface_keys_.empty()) {
      near_surface_ = DilateOneVoxel(options_.surfaces);
      for (const VoxelKey& k : near_surface_) AppendPackedKey(k, &near_surface_keys_);
    }
    std::string states;
    if (!QueryStates(session, near_surface_keys_, &states)) return false;
    if (occupied_keys != nullptr) {
      for (size_t i = 0; i < near_surface_.size(); ++i) {
        if (states[i] == static_cast<char>(v1::VOXEL_STATE_OCCUPIED)) occupied_keys->push_back(near_surface_[i]);
      }
    }
    v1::SessionStats stats;
    if (!Stats(session, &stats)) return false;
    *near_surface =
        static_cast<uint64_t>(std::count(states.begin(), states.end(), static_cast<char>(v1::VOXEL_STATE_OCCUPIED)));
    *occupied = stats.occupied_voxels();
    return true;
  }

  /* The shadow sessions' names, one per EpisodeOptions::shadow_maps entry. */
  std::string ShadowSession(size_t i) const { return options_.session_id + "-shadow-" + std::to_string(i); }

  /* Replaces each shadow session with a new one of its occupancy model. */
  bool StartShadows() {
    for (size_t i = 0; i < options_.shadow_maps.size(); ++i) {
      v1::DeleteSessionRequest del;
      del.set_session_id(ShadowSession(i));
      v1::DeleteSessionResponse deleted;
      const grpc::Status removed = Planner([&](grpc::ClientContext* c) { return planner_.DeleteSession(c, del, &deleted); });
      if (removed.error_code() != grpc::StatusCode::NOT_FOUND && !Check(removed, "DeleteSession")) return false;
      v1::CreateSessionRequest create;
      create.set_session_id(ShadowSession(i));
      create.set_resolution_m(options_.resolution_m);
      *create.mutable_sensor_model() = options_.shadow_maps[i].second;
      v1::CreateSessionResponse created;
      if (!Check(Planner([&](grpc::ClientContext* c) { return planner_.CreateSession(c, create, &created); }),
                 "CreateSession (shadow map '" + options_.shadow_maps[i].first + "')")) {
        return false;
      }
    }
    return true;
  }

  /* Each shadow session's ORI, ORI achievable and precision now. */
  bool ScoreShadows() {
    result_.shadows.clear();
    for (size_t i = 0; i < options_.shadow_maps.size(); ++i) {
      std::string states;
      if (!QueryStates(ShadowSession(i), query_keys_, &states)) return false;
      const std::vector<ObjectScore> scores = ScoresOf(states, nullptr);
      EpisodeResult::ShadowScore score{options_.shadow_maps[i].first, Ori(scores), -1.0, -1.0};
      if (!visible_.empty()) score.ori_achievable = OriAchievable(scores);
      uint64_t near = 0, occupied = 0;
      if (!options_.surfaces.empty()) {
        if (!MeasurePrecision(ShadowSession(i), &near, &occupied)) return false;
        score.precision = MapPrecision(near, occupied);
      }
      result_.shadows.push_back(score);
    }
    return true;
  }

  bool Finish() {
    // The last decision (the one that answered DONE) may have processed objects after the
    // last measurement: their reasons are read again.
    std::set<uint32_t> known;
    uint32_t processed = 0;
    if (error_.empty() && !truth_.empty() && !ReadObjects(&known, &processed)) return false;
    if (error_.empty() && !options_.surfaces.empty()) {
      if (!MeasurePrecision(options_.session_id, &result_.near_surface, &result_.occupied_voxels, &result_.map.occupied)) {
        return false;
      }
      result_.precision = MapPrecision(result_.near_surface, result_.occupied_voxels);
    }
    if (error_.empty() && !truth_.empty() && !ScoreShadows()) return false;
    result_.map.resolution_m = options_.resolution_m;
    result_.map.objects.clear();
    for (size_t i = 0; i < truth_.size(); ++i) {
      EpisodeMap::Object o;
      o.reconstruction = i < result_.objects.size() ? result_.objects[i].Reconstruction() : 0.0;
      o.truth = truth_[i].second;
      result_.map.objects.push_back(std::move(o));
    }
    result_.map_ot = Export(v1::MAP_FORMAT_OT);
    return error_.empty();
  }

  v1::Planner::Stub& planner_;
  v1::Simulator::Stub& sim_;
  const EpisodeOptions& options_;
  EpisodeResult& result_;
  std::string& error_;
  v1::Pose2D pose_;
  std::vector<std::pair<uint32_t, std::vector<VoxelKey>>> truth_;
  // The keys Measure asks the planner about: truth_'s in order, as the simulator packed
  // them, then the oracle's visible ones (UseOracle) in order.
  std::string query_keys_;
  std::vector<VoxelKey> near_surface_;   // the world's surfaces grown by a voxel (MeasurePrecision)
  std::string near_surface_keys_;        // the same, packed
  std::vector<const std::vector<VoxelKey>*> visible_;   // per object of truth_, when the oracle applies
  std::chrono::steady_clock::time_point start_;
  double driven_m_ = 0.0;   // by Drive(); paths driven for decisions are in the planner's stats
  uint64_t scans_sent_ = 0;  // captures sent to the planner this episode, for their scan ids
};

namespace {

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool RunEpisode(v1::Planner::Stub& planner, v1::Simulator::Stub& sim, const EpisodeOptions& options,
                const std::function<void(const TimelineRow&)>& progress, EpisodeResult* result, std::string* error) {
  error->clear();
  return Episode(planner, sim, options, result, error).Run(progress);
}

EpisodeRunner::EpisodeRunner(v1::Planner::Stub& planner, v1::Simulator::Stub& sim, const EpisodeOptions& options,
                             EpisodeResult* result, std::string* error)
    : episode_(std::make_unique<Episode>(planner, sim, options, result, error)) {}
EpisodeRunner::~EpisodeRunner() = default;
bool EpisodeRunner::Start() { return episode_->Begin(); }
bool EpisodeRunner::Capture() { return episode_->Capture(); }
bool EpisodeRunner::Drive(double v, double w, double duration_s, v1::MotionResult* motion) {
  return episode_->Drive(v, w, duration_s, motion);
}
bool EpisodeRunner::Measure(const std::function<void(const TimelineRow&)>& progress) { return episode_->Measure(progress); }
bool EpisodeRunner::Finish() { return episode_->Finish(); }
const v1::Pose2D& EpisodeRunner::pose() const { return episode_->pose_; }

bool WriteEpisodeFiles(const EpisodeResult& result, const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const std::filesystem::path base(dir);
  std::ofstream timeline(base / "timeline.csv");
  const auto achievable = [](double v) {
    std::ostringstream s;
    if (v >= 0) s << std::setprecision(6) << v;
    return s.str();
  };
  timeline << "sim_time_s,wall_time_s,ori,oni,objects_detected,views_reached,path_length_m,ori_achievable\n"
           << std::setprecision(6);
  for (const TimelineRow& r : result.timeline) {
    timeline << r.sim_time_s << ',' << r.wall_time_s << ',' << r.ori << ',' << r.oni << ',' << r.objects_detected << ','
             << r.views_reached << ',' << r.path_length_m << ',' << achievable(r.ori_achievable) << '\n';
  }
  const TimelineRow last = result.timeline.empty() ? TimelineRow{} : result.timeline.back();
  std::ofstream summary(base / "summary.json");
  summary << std::setprecision(6) << "{\n"
          << "  \"world\": " << JsonString(result.world) << ",\n"
          << "  \"strategy\": " << JsonString(result.strategy) << ",\n"
          << "  \"objects_total\": " << result.objects_total << ",\n"
          << "  \"objects_detected\": " << last.objects_detected << ",\n"
          << "  \"ori\": " << last.ori << ",\n"
          << "  \"oni\": " << last.oni << ",\n"
          << "  \"ori_achievable\": " << (last.ori_achievable >= 0 ? achievable(last.ori_achievable) : "null") << ",\n"
          << "  \"ori_bound\": " << (last.ori_achievable >= 0 ? achievable(OriBound(result.objects)) : "null") << ",\n"
          << "  \"precision\": " << (result.precision >= 0 ? achievable(result.precision) : "null") << ",\n"
          << "  \"occupied_voxels\": " << result.occupied_voxels << ",\n"
          << "  \"near_surface_voxels\": " << result.near_surface << ",\n"
          << "  \"sim_time_s\": " << last.sim_time_s << ",\n"
          << "  \"wall_time_s\": " << last.wall_time_s << ",\n"
          << "  \"views_reached\": " << last.views_reached << ",\n"
          << "  \"views_failed\": " << result.views_failed << ",\n"
          << "  \"path_length_m\": " << last.path_length_m << ",\n"
          << "  \"end_reason\": " << JsonString(result.end_reason) << ",\n"
          << "  \"end_detail\": " << JsonString(result.end_detail);
  if (!result.oracle_note.empty()) summary << ",\n  \"oracle_note\": " << JsonString(result.oracle_note);
  if (!result.shadows.empty()) {
    summary << ",\n  \"shadow_maps\": [";
    for (size_t i = 0; i < result.shadows.size(); ++i) {
      const EpisodeResult::ShadowScore& s = result.shadows[i];
      summary << (i ? ",\n" : "\n") << "    {\"name\": " << JsonString(s.name) << ", \"ori\": " << s.ori
              << ", \"ori_achievable\": " << (s.ori_achievable >= 0 ? achievable(s.ori_achievable) : "null")
              << ", \"precision\": " << (s.precision >= 0 ? achievable(s.precision) : "null") << "}";
    }
    summary << "\n  ]";
  }
  summary << "\n}\n";
  std::ofstream objects(base / "objects.csv");
  objects << "instance_id,name,class,truth_voxels,perceived_voxels,reconstruction,visible_voxels,perceived_visible,"
             "visible_free,achievable_reconstruction,detected,processed_reason\n"
          << std::setprecision(6);
  for (size_t i = 0; i < result.objects.size(); ++i) {
    const ObjectScore& o = result.objects[i];
    objects << o.instance_id << ',' << CsvField(i < result.names.size() ? result.names[i] : "") << ','
            << CsvField(i < result.classes.size() ? result.classes[i] : "") << ',' << o.truth_voxels << ','
            << o.perceived_voxels << ',' << o.Reconstruction() << ',' << o.visible_voxels << ',' << o.perceived_visible << ','
            << (o.visible_voxels ? std::to_string(o.visible_free) : "") << ','
            << (o.visible_voxels ? achievable(o.AchievableReconstruction()) : "") << ',' << (o.detected ? 1 : 0) << ','
            << CsvField(i < result.processed.size() ? result.processed[i] : "") << '\n';
  }
  std::ofstream decisions(base / "decisions.csv");
  decisions << "sim_time_s,goal_kind,target_instance_id,target_class,goal_x,goal_y,goal_yaw,best_gain,candidates,"
               "ontology_used,radius_m,distance_m,centre_x,centre_y,observed_x,observed_y,observed_z,outcome,travelled_m,"
               "ori_after,gain_ms,reachability_ms,total_ms,final_x,final_y,final_yaw,outcome_detail\n"
            << std::setprecision(6);
  for (const DecisionRow& d : result.decisions) {
    decisions << d.sim_time_s << ',' << d.goal_kind << ',' << d.target_instance_id << ',' << CsvField(d.target_class) << ',' << d.goal_x
              << ',' << d.goal_y << ',' << d.goal_yaw << ',' << d.best_gain << ',' << d.candidates << ','
              << (d.ontology_used ? 1 : 0) << ',' << d.radius_m << ',' << d.distance_m << ',' << d.centre_x << ','
              << d.centre_y << ',' << d.observed_x << ',' << d.observed_y << ',' << d.observed_z << ',' << d.outcome << ','
              << d.travelled_m << ',' << d.ori_after << ',' << d.gain_ms << ',' << d.reachability_ms << ',' << d.total_ms
              << ',' << d.final_x << ',' << d.final_y << ',' << d.final_yaw << ',' << CsvField(d.outcome_detail) << '\n';
  }
  std::ofstream map(base / "map.ot", std::ios::binary);
  map.write(result.map_ot.data(), static_cast<std::streamsize>(result.map_ot.size()));
  if (!timeline || !summary || !objects || !decisions || !map) {
    *error = "cannot write the episode files in " + dir;
    return false;
  }
  EpisodeMap picture = result.map;
  std::ostringstream title;
  title << std::fixed << std::setprecision(3) << result.world << ", " << result.strategy << ": ORI "
        << (result.timeline.empty() ? 0.0 : result.timeline.back().ori);
  if (!result.timeline.empty() && result.timeline.back().ori_achievable >= 0) {
    title << ", ORI achievable " << result.timeline.back().ori_achievable;
  }
  title << std::setprecision(0) << ", " << (result.timeline.empty() ? 0.0 : result.timeline.back().sim_time_s)
        << " s, " << result.end_reason;
  picture.title = title.str();
  return WriteEpisodeMap(picture, dir, error);
}

}  // namespace save::client
