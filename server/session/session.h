// Session: one robot's map and episode on the planner, and every rule of how it changes.
//
// A session holds the semantic map, the counters GetSessionStats reports, the exploration
// state of its episode (processed objects, open decisions), and what lets a client retry
// a change safely: the results of recent scans by scan id, recent answers by request id
// and the decisions already reported. Every change goes through one of three methods —
// IntegrateScan, CommitDecision, ReportOutcome — which check it, hand it to the session's
// log (the planner's data dir; none for a session kept in memory only), and only then
// apply it. A change the log cannot make durable is not applied, and one that fails its
// checks is not logged, so a failed call changes nothing and a restart that replays the
// log rebuilds exactly the acknowledged state (the changes are deterministic).
//
// States: created (empty, or resumed from an export) -> changed by scans, decisions and
// outcomes -> dropped by the store. Its id, owner and config never change.
//
// Thread-safety: none inside; hold mutex() for the whole of a read or a change. The store
// hands out shared pointers, so a call that found the session finishes on it even if it
// is deleted meanwhile.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <utility>

#include "common/pose2d.h"
#include "common/robot_models.h"
#include "server/model/exploration_state.h"
#include "server/model/labelled_cloud.h"
#include "server/model/sensor_model.h"
#include "server/model/session_config.h"
#include "server/map/semantic_map.h"
#include "server/nbv/next_best_view.h"

namespace save::planner {

/* What became of a decision's goal (ReportOutcome). */
struct OutcomeReport {
  enum class Kind { kReached, kFailed, kCollision };
  uint64_t decision_id = 0;
  Kind kind = Kind::kReached;
  Pose2D final_pose;          // where the robot ended; what a collision blocks ahead of
  double travelled_m = 0.0;
  double sim_time_s = 0.0;
};

/* A decision to keep: the exploration state after it and, for a retry of the same
   request, the answer as it was sent. */
struct DecisionCommit {
  std::string request_id;     // the client's; empty when it gave none
  uint64_t request_hash = 0;  // of the request, so a reused id with another request is told apart
  ExplorationState exploration;
  std::string answer;         // the serialized response
};

/* What lets a client retry a change whose acknowledgement it did not get. Bounded: the
   oldest entries are forgotten first. */
struct RetryMemory {
  static constexpr size_t kScans = 256, kAnswers = 16, kReported = 1024;
  struct Answer {
    std::string request_id;
    uint64_t request_hash = 0;
    std::string answer;
  };
  std::deque<std::pair<std::string, IntegrationResult>> scans;   // scan id -> its result
  std::deque<Answer> answers;
  std::deque<std::pair<uint64_t, OutcomeReport::Kind>> reported;  // decision id -> outcome
};

class Session;

/* Where a session's changes go before they are applied. Each Log* returns false with
   `error` when the change could not be made durable; the session then leaves it. */
class SessionLog {
 public:
  virtual ~SessionLog() = default;
  virtual bool LogScan(const std::string& scan_id, const LabelledCloud& cloud, std::string* error) = 0;
  virtual bool LogDecision(const DecisionCommit& commit, std::string* error) = 0;
  virtual bool LogOutcome(const OutcomeReport& report, std::string* error) = 0;
  /* After a logged change was applied (the mutex still held): a point to write a
     snapshot that bounds the replay. */
  virtual void Applied(const Session& session) = 0;
};

class Session {
 public:
  Session(std::string id, std::string owner, SessionConfig config);
  const std::string& id() const { return id_; }
  /* The principal that created it ("" when the server requires no tokens). */
  const std::string& owner() const { return owner_; }
  const SessionConfig& config() const { return config_; }

  /* Guards everything below; hold it for the whole of a read or a change. */
  std::mutex& mutex() { return mutex_; }
  const SessionCounters& counters() const { return counters_; }
  const SemanticMap& map() const { return map_; }
  const ExplorationState& exploration() const { return exploration_; }
  const RetryMemory& retries() const { return retries_; }
  /* The map's memory_bytes() as of the latest change; readable without the mutex (the
     store sums it for the server's budget). */
  size_t memory_bytes() const { return memory_bytes_.load(std::memory_order_relaxed); }

  /* --- changes ----------------------------------------------------------------------- */

  struct ScanAnswer {
    enum class Status { kIntegrated, kAlreadyApplied, kBadPoint, kOverBudget, kNotDurable } status;
    IntegrationResult result;   // kIntegrated, and kAlreadyApplied (the first time's)
    std::string error;          // the others
    size_t bad_point = 0;       // kBadPoint: the point's index, or -1 for the sensor origin
  };
  /* Integrates one cloud unless `scan_id` (may be empty) was applied already. A session
     holding `memory_limit_bytes` or more refuses it (kOverBudget): one cloud can overshoot
     the limit by at most what it adds. */
  ScanAnswer IntegrateScan(const LabelledCloud& cloud, const std::string& scan_id, size_t memory_limit_bytes);

  /* The answer kept for `request_id`, or null. `conflict` is set when the id was given
     with another request. */
  const std::string* AnswerFor(const std::string& request_id, uint64_t request_hash, bool* conflict) const;
  struct DecideAnswer {
    enum class Status { kDecided, kPoseOutsideMap, kUnknownTarget } status = Status::kDecided;
    NbvDecision decision;
    ExplorationState exploration;   // the episode's state after the decision
    std::string error;              // the other statuses
  };
  /* A NextBestView decision for this session's map and episode: the robot inside the
     map's key range, a requested target the session knows, then DecideNextBestView on a
     copy of the exploration state. Changes nothing; CommitDecision keeps the result. */
  DecideAnswer Decide(const NbvRequest& request, const Ontology& ontology) const;
  /* Keeps a decision: the new exploration state, one more decision counted. false (and
     nothing kept) when the log failed. */
  bool CommitDecision(DecisionCommit commit, std::string* error);

  enum class OutcomeStatus { kRecorded, kRepeated, kUnknownDecision, kConflict, kNotDurable };
  /* kRepeated: the same outcome was recorded for the decision already (a retry; nothing
     changes). kConflict: another outcome was. */
  OutcomeStatus ReportOutcome(const OutcomeReport& report, std::string* error);

  /* --- restoring (the data dir, a resumed export) ------------------------------------ */

  /* Logs every later change to `log` (not owned; null = none). */
  void set_log(SessionLog* log) { log_ = log; }
  SessionLog* log() const { return log_; }
  SemanticMap& map_for_restore() { return map_; }
  SessionCounters& counters_for_restore() { return counters_; }
  ExplorationState& exploration_for_restore() { return exploration_; }
  RetryMemory& retries_for_restore() { return retries_; }
  /* Refreshes memory_bytes() after a restore. */
  void RestoreDone() { memory_bytes_ = map_.memory_bytes(); }

 private:
  const std::string id_;
  const std::string owner_;
  const SessionConfig config_;
  std::mutex mutex_;
  SessionCounters counters_;
  SemanticMap map_;
  ExplorationState exploration_;
  RetryMemory retries_;
  SessionLog* log_ = nullptr;
  std::atomic<size_t> memory_bytes_{0};
};

}  // namespace save::planner
