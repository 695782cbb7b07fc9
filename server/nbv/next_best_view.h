// The NextBestView decision of the object-centric strategies (S-AvE, AVE, s-ave-plus),
// and the bookkeeping of an episode that ReportOutcome feeds.
//
// A decision: pick the nearest not-yet-processed objects (camera to the centre of their
// boxes; the strategy's TargetsWeighed, 1 for the paper's); ask the strategy for each
// one's circles of views and views beside it; generate the candidates; put each
// through the cheap reachability checks (goal on the map, not failed before, footprint
// free by FCL, goal cell seen free, connected to the robot on the navigation grid); score
// those that pass by information gain into the target's box (an unreachable view reveals
// nothing); rank them by the strategy's utility (the gain by default). Only the nearest
// object is judged: if the strategy finds its best gain saturated (by default: below the
// gain threshold) it is processed ("reconstructed", "saturated"), and so is it when none
// of its candidates passes or has a path ("unreachable"). The open objects' candidates
// are then planned (OMPL, or the grid's path when RRT-Connect runs out of iterations) in
// one ranking, best utility first, and the first with a path is the answer; without one
// the next objects are tried. One that had views_per_object reached views is processed
// ("visited"). When no object is left a frontier is explored; when none is left either,
// the episode is done (the strategy's EndReason, or EXPLORED when the frontiers left are
// unreachable by construction).
//
// Strategies plug in through the registry (strategy.h), by name; the decision's tunables
// and their rules are in nbv_parameters.h.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/pose2d.h"
#include "server/explore/frontier_goals.h"
#include "server/map/semantic_map.h"
#include "server/model/exploration_state.h"
#include "server/model/session_config.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/nbv_parameters.h"
#include "server/nbv/strategy.h"
#include "server/nbv/view_geometry.h"
#include "server/ontology/ontology.h"
#include "server/reach/reachability.h"

namespace save::planner {

struct ScoredCandidate {
  CandidateView view;
  double gain = 0.0;
  double utility = 0.0;   // what it was ranked by (Strategy::Utility; the gain by default)
  Reach reach = Reach::kUnchecked;
  std::string detail;
};

struct NbvDecision {
  bool timed_out = false;   // the time limit or the caller's deadline ran out first
  bool frontier_goal = false;   // the goal explores a frontier (target_id 0)
  bool done = false;
  DoneReason done_reason = DoneReason::kNone;
  std::string done_detail;
  uint64_t decision_id = 0;
  CandidateView goal;
  std::vector<Pose2D> path;
  uint32_t target_id = 0;
  std::string target_class;
  std::vector<ScoredCandidate> candidates;   // of the target answered with, ranked
  std::vector<FrontierLeft> frontiers_left;  // done: the frontier clusters no goal went to, and why
  ViewCircle circle;
  double candidates_ms = 0.0, gain_ms = 0.0, reachability_ms = 0.0, total_ms = 0.0;
};

struct NbvRequest {
  Pose2D robot;
  const Strategy* strategy = nullptr;   // from StrategyRegistry; required
  std::string strategy_name;            // its registered name, for the answer
  const GainMetricInfo* metric = FindGainMetric("");   // required; the default unobserved-voxel
  NbvParameters parameters;
  Budget budget;
  uint32_t target_id = 0;   // 0 = the nearest unprocessed object
  FrontierParams frontier;
  std::chrono::steady_clock::time_point deadline;
  std::function<bool()> cancelled;

  /* A strategy and a gain metric given, every tunable in its range (nbv_parameters.h), and no target
     object for a strategy that plans no views of objects. */
  bool IsValid(FieldError* error) const;
};

/* Decides; updates `state` (processed objects, the new decision). */
NbvDecision DecideNextBestView(const SemanticMap& map, const SessionConfig& config, const SessionCounters& counters,
                               const Ontology& ontology, ExplorationState* state, const NbvRequest& request);

}  // namespace save::planner
