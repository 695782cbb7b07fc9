// The NextBestView decision of the object-centric strategies (S-AvE, AVE), and the
// bookkeeping of an episode that ReportOutcome feeds.
//
// A decision: pick the nearest not-yet-processed object (camera to the centre of its
// box); ask the strategy for its circle of views; generate the candidates; put each
// through the cheap reachability checks (goal on the map, not failed before, footprint
// free by FCL, goal cell seen free, connected to the robot on the navigation grid); score
// those that pass by information gain into the target's box (an unreachable view reveals
// nothing); rank them; if even the best scores below the gain threshold the object is
// processed ("reconstructed") and the next one is tried; otherwise plan paths (OMPL, or
// the grid's path when RRT-Connect runs out of time) in ranked order and answer with the
// first candidate that has one. An object none of whose candidates passes is processed
// ("unreachable"); one that had views_per_object reached views is processed ("visited").
// When no object is left, the episode is done.
//
// Strategies plug in through ViewStrategy, by name.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/pose2d.h"
#include "server/core/session.h"
#include "server/explore/frontier_goals.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/view_geometry.h"
#include "server/reach/reachability.h"

namespace save::planner {

/* The inputs a strategy may use to place its views. */
struct StrategyContext {
  const Ontology* ontology = nullptr;
  CameraModel camera;
  Eigen::Vector2d camera_xy = Eigen::Vector2d::Zero();
  AveParams ave;
  double dmax_m = 2.5;
};

class ViewStrategy {
 public:
  virtual ~ViewStrategy() = default;
  virtual const char* name() const = 0;
  /* The circle of candidate views around `object`. */
  virtual ViewCircle ViewsOf(const ObservedObject& object, const StrategyContext& context) const = 0;
};

/* "s-ave" or "ave"; null for other names. */
const ViewStrategy* FindViewStrategy(const std::string& name);

/* Tuning of one decision, defaults filled in. */
struct NbvParameters {
  int num_candidates = 8;
  bool sphere = false;
  int sphere_rings = 3;
  double sphere_max_pitch_rad = 0.5;
  AveParams ave;
  double dmax_m = 2.5;
  int gain_rays_h = 320;
  int gain_rays_v = 240;
  double gain_threshold = 1000.0;
  int views_per_object = 1;
  bool unknown_is_obstacle = false;
  double box_inflation_m = 0.1;
};

struct Budget {
  double max_sim_time_s = 0.0;   // 0 = none
  uint32_t max_views = 0;
  double max_path_length_m = 0.0;
};

enum class DoneReason { kNone, kAllObjectsProcessed, kNoReachableFrontier, kBudgetExhausted };

struct ScoredCandidate {
  CandidateView view;
  double gain = 0.0;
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
  ViewCircle circle;
  double candidates_ms = 0.0, gain_ms = 0.0, reachability_ms = 0.0, total_ms = 0.0;
};

struct NbvRequest {
  Pose2D robot;
  const ViewStrategy* strategy = nullptr;
  GainMetric metric = GainMetric::kUnobservedVoxel;
  NbvParameters parameters;
  Budget budget;
  uint32_t target_id = 0;   // 0 = the nearest unprocessed object
  bool frontier_only = false;   // the FE baseline: frontier goals only
  FrontierParams frontier;
  std::chrono::steady_clock::time_point deadline;
  std::function<bool()> cancelled;
};

/* Decides; updates `state` (processed objects, the new decision). */
NbvDecision DecideNextBestView(const SemanticMap& map, const SessionConfig& config, const SessionCounters& counters,
                               const Ontology& ontology, ExplorationState* state, const NbvRequest& request);

}  // namespace save::planner
