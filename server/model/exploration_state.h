// The bookkeeping of an exploration episode in a session: which objects are processed
// and why, and the decisions whose outcome has not been reported yet.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/pose2d.h"

namespace save::planner {

// Frontier centroids closer than this are the same frontier, for the records that
// blacklist a frontier after failed or repeated goals.
constexpr double kSameFrontierM = 0.5;

/* Per-object progress of an episode. */
struct ObjectProgress {
  bool processed = false;
  std::string reason;
  uint32_t views_reached = 0;
  uint32_t views_failed = 0;
  std::vector<Pose2D> failed_goals;
};

/* What ReportOutcome needs of a decision. */
struct DecisionRecord {
  uint32_t target_id = 0;          // 0 for a frontier goal
  Pose2D goal;
  int views_per_object = 1;
  bool frontier = false;
  double frontier_x = 0.0, frontier_y = 0.0;   // the chosen cluster's centroid
};

/* What became of the goals sent to one frontier (matched by its centroid). */
struct FrontierRecord {
  double x = 0.0, y = 0.0;   // centroid
  int failures = 0;          // goals reported FAILED
  int reached = 0;           // goals reached while the frontier stayed
};

struct ExplorationState {
  std::vector<FrontierRecord> frontiers;
  std::map<uint32_t, ObjectProgress> objects;
  std::map<uint64_t, DecisionRecord> decisions;   // open ones: not reported yet
  uint64_t next_decision_id = 1;

  // A client that never reports would grow `decisions` without bound: beyond this many
  // open decisions the oldest is forgotten (ReportOutcome on it answers NOT_FOUND).
  static constexpr size_t kMaxOpenDecisions = 1024;

  /* Files a new decision under the next id and returns the id. */
  uint64_t AddDecision(const DecisionRecord& record) {
    const uint64_t id = next_decision_id++;
    decisions[id] = record;
    while (decisions.size() > kMaxOpenDecisions) decisions.erase(decisions.begin());
    return id;
  }
};

/* ReportOutcome's bookkeeping: the open decision is closed, its object (or frontier)
   counts the view reached or the goal failed; an object reached views_per_object times
   is processed. false when the decision is not open. */
bool RecordOutcome(ExplorationState* state, uint64_t decision_id, bool reached);

}  // namespace save::planner
