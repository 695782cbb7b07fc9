#include "server/session/session.h"

#include <algorithm>

namespace save::planner {

Session::Session(std::string id, std::string owner, SessionConfig config)
    : id_(std::move(id)),
      owner_(std::move(owner)),
      config_(std::move(config)),
      map_(config_.resolution_m, config_.sensor_model, NavGridFor(config_.robot, config_.resolution_m)) {
  memory_bytes_ = map_.memory_bytes();
}

Session::DecideAnswer Session::Decide(const NbvRequest& request, const Ontology& ontology) const {
  DecideAnswer answer;
  uint16_t key;
  if (!map_.keys().ToKey(request.robot.x, &key) || !map_.keys().ToKey(request.robot.y, &key)) {
    answer.status = DecideAnswer::Status::kPoseOutsideMap;
    answer.error = "lies outside the map's key range";
    return answer;
  }
  if (request.target_id != 0 && map_.objects().count(request.target_id) == 0) {
    answer.status = DecideAnswer::Status::kUnknownTarget;
    answer.error = "the session knows no object " + std::to_string(request.target_id);
    return answer;
  }
  answer.exploration = exploration_;
  answer.decision = DecideNextBestView(map_, config_, counters_, ontology, &answer.exploration, request);
  return answer;
}

Session::ScanAnswer Session::IntegrateScan(const LabelledCloud& cloud, const std::string& scan_id,
                                           size_t memory_limit_bytes) {
  ScanAnswer answer;
  if (!scan_id.empty()) {
    for (const auto& [id, result] : retries_.scans) {
      if (id == scan_id) {
        answer.status = ScanAnswer::Status::kAlreadyApplied;
        answer.result = result;
        return answer;
      }
    }
  }
  if (map_.memory_bytes() >= memory_limit_bytes) {
    answer.status = ScanAnswer::Status::kOverBudget;
    answer.error = "the map holds " + std::to_string(map_.memory_bytes() >> 20) + " MiB, its limit is " +
                   std::to_string(memory_limit_bytes >> 20) + " MiB";
    return answer;
  }
  PreparedCloud prepared;
  if (!map_.Prepare(cloud, &prepared, &answer.error, &answer.bad_point)) {
    answer.status = ScanAnswer::Status::kBadPoint;
    return answer;
  }
  if (log_ != nullptr && !log_->LogScan(scan_id, cloud, &answer.error)) {
    answer.status = ScanAnswer::Status::kNotDurable;
    return answer;
  }
  map_.Apply(cloud, &prepared, &answer.result);
  answer.status = ScanAnswer::Status::kIntegrated;
  ++counters_.scans_integrated;
  counters_.points_integrated += answer.result.points_integrated;
  counters_.points_skipped += answer.result.points_skipped;
  counters_.last_sim_time_s = std::max(counters_.last_sim_time_s, cloud.sim_time_s);
  if (!scan_id.empty()) {
    retries_.scans.emplace_back(scan_id, answer.result);
    if (retries_.scans.size() > RetryMemory::kScans) retries_.scans.pop_front();
  }
  memory_bytes_ = map_.memory_bytes();
  if (log_ != nullptr) log_->Applied(*this);
  return answer;
}

const std::string* Session::AnswerFor(const std::string& request_id, uint64_t request_hash, bool* conflict) const {
  *conflict = false;
  if (request_id.empty()) return nullptr;
  for (const RetryMemory::Answer& a : retries_.answers) {
    if (a.request_id != request_id) continue;
    if (a.request_hash != request_hash) {
      *conflict = true;
      return nullptr;
    }
    return &a.answer;
  }
  return nullptr;
}

bool Session::CommitDecision(DecisionCommit commit, std::string* error) {
  if (log_ != nullptr && !log_->LogDecision(commit, error)) return false;
  exploration_ = std::move(commit.exploration);
  ++counters_.decisions;
  if (!commit.request_id.empty()) {
    retries_.answers.push_back({std::move(commit.request_id), commit.request_hash, std::move(commit.answer)});
    if (retries_.answers.size() > RetryMemory::kAnswers) retries_.answers.pop_front();
  }
  if (log_ != nullptr) log_->Applied(*this);
  return true;
}

Session::OutcomeStatus Session::ReportOutcome(const OutcomeReport& report, std::string* error) {
  if (exploration_.decisions.count(report.decision_id) == 0) {
    for (const auto& [id, kind] : retries_.reported) {
      if (id == report.decision_id) return kind == report.kind ? OutcomeStatus::kRepeated : OutcomeStatus::kConflict;
    }
    return OutcomeStatus::kUnknownDecision;
  }
  if (log_ != nullptr && !log_->LogOutcome(report, error)) return OutcomeStatus::kNotDurable;
  const bool reached = report.kind == OutcomeReport::Kind::kReached;
  RecordOutcome(&exploration_, report.decision_id, reached);
  if (report.kind == OutcomeReport::Kind::kCollision) {
    map_.MarkBump(report.final_pose.x, report.final_pose.y, report.final_pose.yaw);
  }
  if (reached) ++counters_.views_reached;
  else ++counters_.views_failed;
  counters_.path_length_m += report.travelled_m;
  counters_.last_sim_time_s = std::max(counters_.last_sim_time_s, report.sim_time_s);
  retries_.reported.emplace_back(report.decision_id, report.kind);
  if (retries_.reported.size() > RetryMemory::kReported) retries_.reported.pop_front();
  if (log_ != nullptr) log_->Applied(*this);
  return OutcomeStatus::kRecorded;
}

}  // namespace save::planner
