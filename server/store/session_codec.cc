#include "server/store/session_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "server/map/octree_io.h"
#include "server/api/map_messages.h"
#include "server/api/planner_requests.h"

namespace save::planner {
namespace {

void ToPose(const Pose2D& p, v1::Pose2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
  out->set_yaw(p.yaw);
}

Pose2D FromPose(const v1::Pose2D& p) { return {p.x(), p.y(), p.yaw()}; }

uint32_t KindCode(OutcomeReport::Kind kind) { return static_cast<uint32_t>(kind); }
OutcomeReport::Kind KindOf(uint32_t code) {
  return code == 1 ? OutcomeReport::Kind::kFailed : code == 2 ? OutcomeReport::Kind::kCollision : OutcomeReport::Kind::kReached;
}

}  // namespace

store::v1::Record RecordOfScan(const std::string& scan_id, const LabelledCloud& cloud) {
  store::v1::Record record;
  store::v1::Scan* scan = record.mutable_scan();
  scan->set_scan_id(scan_id);
  scan->set_frame_id(cloud.frame_id);
  scan->mutable_sensor_position()->set_x(cloud.p_WS.x());
  scan->mutable_sensor_position()->set_y(cloud.p_WS.y());
  scan->mutable_sensor_position()->set_z(cloud.p_WS.z());
  v1::Quaternion* q = scan->mutable_sensor_orientation();
  q->set_w(cloud.R_WS.w());
  q->set_x(cloud.R_WS.x());
  q->set_y(cloud.R_WS.y());
  q->set_z(cloud.R_WS.z());
  scan->set_sim_time_s(cloud.sim_time_s);
  scan->set_xyz(reinterpret_cast<const char*>(cloud.xyz_W.data()), cloud.xyz_W.size() * sizeof(float));
  scan->set_instance_ids(reinterpret_cast<const char*>(cloud.instance_ids.data()), cloud.instance_ids.size() * 4);
  for (const auto& [id, name] : cloud.classes) (*scan->mutable_instance_classes())[id] = name;
  return record;
}

LabelledCloud CloudOf(const store::v1::Scan& scan) {
  LabelledCloud cloud;
  cloud.frame_id = scan.frame_id();
  cloud.p_WS = {scan.sensor_position().x(), scan.sensor_position().y(), scan.sensor_position().z()};
  const v1::Quaternion& q = scan.sensor_orientation();
  cloud.R_WS = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  cloud.sim_time_s = scan.sim_time_s();
  const size_t points = scan.instance_ids().size() / 4;
  cloud.xyz_W.resize(std::min(3 * points, scan.xyz().size() / sizeof(float)));
  cloud.instance_ids.resize(cloud.xyz_W.size() / 3);
  // An empty vector's data() may be null, which memcpy may not take even for 0 bytes.
  if (!cloud.instance_ids.empty()) {
    std::memcpy(cloud.xyz_W.data(), scan.xyz().data(), cloud.xyz_W.size() * sizeof(float));
    std::memcpy(cloud.instance_ids.data(), scan.instance_ids().data(), cloud.instance_ids.size() * 4);
  }
  for (const auto& [id, name] : scan.instance_classes()) cloud.classes[id] = name;
  return cloud;
}

store::v1::Exploration ToRecord(const ExplorationState& state) {
  store::v1::Exploration out;
  for (const auto& [id, p] : state.objects) {
    store::v1::Exploration::Progress* o = out.add_objects();
    o->set_instance_id(id);
    o->set_processed(p.processed);
    o->set_reason(p.reason);
    o->set_views_reached(p.views_reached);
    o->set_views_failed(p.views_failed);
    for (const Pose2D& g : p.failed_goals) ToPose(g, o->add_failed_goals());
  }
  for (const FrontierRecord& f : state.frontiers) {
    store::v1::Exploration::Frontier* o = out.add_frontiers();
    o->set_x(f.x);
    o->set_y(f.y);
    o->set_failures(f.failures);
    o->set_reached(f.reached);
  }
  for (const auto& [id, d] : state.decisions) {
    store::v1::Exploration::Open* o = out.add_decisions();
    o->set_decision_id(id);
    o->set_target_id(d.target_id);
    ToPose(d.goal, o->mutable_goal());
    o->set_views_per_object(d.views_per_object);
    o->set_frontier(d.frontier);
    o->set_frontier_x(d.frontier_x);
    o->set_frontier_y(d.frontier_y);
  }
  out.set_next_decision_id(state.next_decision_id);
  return out;
}

ExplorationState FromRecord(const store::v1::Exploration& record) {
  ExplorationState state;
  for (const auto& o : record.objects()) {
    ObjectProgress& p = state.objects[o.instance_id()];
    p.processed = o.processed();
    p.reason = o.reason();
    p.views_reached = o.views_reached();
    p.views_failed = o.views_failed();
    for (const v1::Pose2D& g : o.failed_goals()) p.failed_goals.push_back(FromPose(g));
  }
  for (const auto& f : record.frontiers()) state.frontiers.push_back({f.x(), f.y(), f.failures(), f.reached()});
  for (const auto& o : record.decisions()) {
    DecisionRecord& d = state.decisions[o.decision_id()];
    d.target_id = o.target_id();
    d.goal = FromPose(o.goal());
    d.views_per_object = o.views_per_object();
    d.frontier = o.frontier();
    d.frontier_x = o.frontier_x();
    d.frontier_y = o.frontier_y();
  }
  state.next_decision_id = record.next_decision_id();
  return state;
}

store::v1::Record RecordOfDecision(const DecisionCommit& commit) {
  store::v1::Record record;
  store::v1::Decision* d = record.mutable_decision();
  d->set_request_id(commit.request_id);
  d->set_request_hash(commit.request_hash);
  *d->mutable_exploration() = ToRecord(commit.exploration);
  d->set_answer(commit.answer);
  return record;
}

DecisionCommit CommitOf(const store::v1::Decision& decision) {
  DecisionCommit commit;
  commit.request_id = decision.request_id();
  commit.request_hash = decision.request_hash();
  commit.exploration = FromRecord(decision.exploration());
  commit.answer = decision.answer();
  return commit;
}

store::v1::Record RecordOfOutcome(const OutcomeReport& report) {
  store::v1::Record record;
  store::v1::Outcome* o = record.mutable_outcome();
  o->set_decision_id(report.decision_id);
  o->set_kind(KindCode(report.kind));
  ToPose(report.final_pose, o->mutable_final_pose());
  o->set_travelled_m(report.travelled_m);
  o->set_sim_time_s(report.sim_time_s);
  return record;
}

OutcomeReport ReportOf(const store::v1::Outcome& outcome) {
  OutcomeReport report;
  report.decision_id = outcome.decision_id();
  report.kind = KindOf(outcome.kind());
  report.final_pose = FromPose(outcome.final_pose());
  report.travelled_m = outcome.travelled_m();
  report.sim_time_s = outcome.sim_time_s();
  return report;
}

store::v1::Snapshot SnapshotOf(const Session& session) {
  store::v1::Snapshot snapshot;
  snapshot.set_session_id(session.id());
  snapshot.set_owner(session.owner());
  v1::CreateSessionResponse effective;
  ToProto(session.config(), &effective);
  v1::CreateSessionRequest* config = snapshot.mutable_config();
  config->set_session_id(session.id());
  config->set_resolution_m(effective.resolution_m());
  *config->mutable_sensor_model() = effective.sensor_model();
  *config->mutable_robot() = effective.robot();
  *config->mutable_camera() = effective.camera();
  const SessionCounters& c = session.counters();
  store::v1::Counters* counters = snapshot.mutable_counters();
  counters->set_scans_integrated(c.scans_integrated);
  counters->set_points_integrated(c.points_integrated);
  counters->set_points_skipped(c.points_skipped);
  counters->set_views_reached(c.views_reached);
  counters->set_views_failed(c.views_failed);
  counters->set_decisions(c.decisions);
  counters->set_path_length_m(c.path_length_m);
  counters->set_last_sim_time_s(c.last_sim_time_s);
  snapshot.set_octree(ExportOctree(session.map(), OctreeFormat::kFull));
  snapshot.set_semantic_layer(ToSemanticLayer(session.map()).SerializeAsString());
  for (const uint32_t cell : session.map().nav_grid().BumpedCells()) {
    store::v1::Snapshot::Cell* bump = snapshot.add_bumps();
    bump->set_kx(cell >> 16);
    bump->set_ky(cell & 0xFFFF);
  }
  *snapshot.mutable_exploration() = ToRecord(session.exploration());
  const RetryMemory& retries = session.retries();
  for (const auto& [id, r] : retries.scans) {
    store::v1::Snapshot::AppliedScan* scan = snapshot.add_scans();
    scan->set_scan_id(id);
    scan->set_points_integrated(r.points_integrated);
    scan->set_points_skipped(r.points_skipped);
    scan->set_voxels_changed(r.voxels_changed);
    for (const uint32_t o : r.new_objects) scan->add_new_object_ids(o);
  }
  for (const RetryMemory::Answer& a : retries.answers) {
    store::v1::Decision* d = snapshot.add_answers();
    d->set_request_id(a.request_id);
    d->set_request_hash(a.request_hash);
    d->set_answer(a.answer);
  }
  for (const auto& [id, kind] : retries.reported) {
    store::v1::Snapshot::Reported* r = snapshot.add_reported();
    r->set_decision_id(id);
    r->set_kind(KindCode(kind));
  }
  return snapshot;
}

double OneCloudBlockBytes(const SessionConfig& config) {
  const double block_m = VoxelStore::kBlockSize * config.resolution_m;
  const double per_axis = std::ceil(2.0 * config.sensor_model.max_range_m / block_m) + 2.0;
  return per_axis * per_axis * per_axis * static_cast<double>(VoxelStore::kBytesPerBlock);
}

std::shared_ptr<Session> SessionOf(const store::v1::Snapshot& snapshot, size_t max_map_bytes, std::string* error) {
  SessionConfig config;
  const grpc::Status status = ResolveSessionConfig(snapshot.config(), &config);
  if (!status.ok()) {
    *error = "its settings: " + status.error_message();
    return nullptr;
  }
  auto session = std::make_shared<Session>(snapshot.session_id(), snapshot.owner(), config);
  SemanticMap& map = session->map_for_restore();
  v1::SemanticLayer layer;
  // The planner's own snapshot, checksummed: a session may hold more voxels than a resume
  // from a client is allowed to bring. Its blocks are bounded all the same: by what the
  // caller says a session may hold, and one cloud more, which the last scan before the
  // snapshot may have added past it.
  ImportLimits limits;
  limits.max_voxels = std::numeric_limits<double>::infinity();
  const double allowed = static_cast<double>(max_map_bytes) + OneCloudBlockBytes(config);
  limits.max_bytes = allowed >= 1.8e19 ? ~size_t{0} : static_cast<size_t>(allowed);
  if (!ImportOctree(snapshot.octree(), &map, error, limits)) {
    *error = "its map: " + *error;
    return nullptr;
  }
  if (!layer.ParseFromString(snapshot.semantic_layer()) || !RestoreSemanticLayer(layer, &map, error)) {
    *error = "its semantic layer: " + (error->empty() ? std::string("does not parse") : *error);
    return nullptr;
  }
  for (const auto& bump : snapshot.bumps()) {
    map.RestoreBump(static_cast<uint16_t>(bump.kx()), static_cast<uint16_t>(bump.ky()));
  }
  const store::v1::Counters& c = snapshot.counters();
  SessionCounters& counters = session->counters_for_restore();
  counters.scans_integrated = c.scans_integrated();
  counters.points_integrated = c.points_integrated();
  counters.points_skipped = c.points_skipped();
  counters.views_reached = c.views_reached();
  counters.views_failed = c.views_failed();
  counters.decisions = c.decisions();
  counters.path_length_m = c.path_length_m();
  counters.last_sim_time_s = c.last_sim_time_s();
  session->exploration_for_restore() = FromRecord(snapshot.exploration());
  RetryMemory& retries = session->retries_for_restore();
  for (const auto& scan : snapshot.scans()) {
    IntegrationResult r;
    r.points_integrated = scan.points_integrated();
    r.points_skipped = scan.points_skipped();
    r.voxels_changed = scan.voxels_changed();
    r.new_objects.assign(scan.new_object_ids().begin(), scan.new_object_ids().end());
    retries.scans.emplace_back(scan.scan_id(), r);
  }
  for (const auto& a : snapshot.answers()) retries.answers.push_back({a.request_id(), a.request_hash(), a.answer()});
  for (const auto& r : snapshot.reported()) retries.reported.emplace_back(r.decision_id(), KindOf(r.kind()));
  session->RestoreDone();
  return session;
}

bool Replay(const store::v1::Record& record, Session* session, size_t max_map_bytes, std::string* error) {
  switch (record.change_case()) {
    case store::v1::Record::kScan: {
      const Session::ScanAnswer answer =
          session->IntegrateScan(CloudOf(record.scan()), record.scan().scan_id(), max_map_bytes);
      const bool applied = answer.status == Session::ScanAnswer::Status::kIntegrated ||
                           answer.status == Session::ScanAnswer::Status::kAlreadyApplied;
      if (!applied) *error = "a scan does not apply: " + answer.error;
      return applied;
    }
    case store::v1::Record::kDecision:
      return session->CommitDecision(CommitOf(record.decision()), error);
    case store::v1::Record::kOutcome: {
      const Session::OutcomeStatus status = session->ReportOutcome(ReportOf(record.outcome()), error);
      if (status != Session::OutcomeStatus::kRecorded) *error = "an outcome does not apply to an open decision";
      return status == Session::OutcomeStatus::kRecorded;
    }
    case store::v1::Record::CHANGE_NOT_SET: break;
  }
  *error = "a record of no known kind";
  return false;
}

}  // namespace save::planner
