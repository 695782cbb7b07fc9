// Choosing where to explore next: a reachable viewpoint on a frontier cluster, scored as the
// original FE baseline did (original-system.md section 1.8), then a look around on arrival.
//
// For each cluster of at least min_cluster_cells frontier cells, the viewpoint is its cell
// nearest the centroid that passes the reachability checks (trying the 10 nearest). Score,
// highest first, the original's product with configurable exponents:
//   score = d^w_d * (1 / max(cos h, 0.1))^w_h * c^w_c
// with d the distance from the robot, h the heading change to face it, c the clearance of
// the viewpoint from the nearest blocked cell (up to 1 m). Viewpoints nearer than
// min_distance_m are skipped. A frontier is blacklisted (explore_lite's lesson) once a goal
// to it failed, or after max_reached goals to it were reached without it going away.
// A strategy may also try viewpoints set back from the cluster, facing it
// (FrontierParams::view_distance_m), and rank by cells per distance (cost_aware).
// The path ends with look_around_turns in-place turns of look_around_turn_rad (the
// original spun four times 0.8 rad/s for 1.8 s = 1.44 rad).
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "server/model/exploration_state.h"
#include "server/map/frontiers.h"
#include "server/map/semantic_map.h"
#include "server/reach/reachability.h"

namespace save::planner {

struct FrontierParams {
  size_t min_cluster_cells = 10;
  double min_distance_m = 0.5;
  double weight_distance = 1.0;
  double weight_heading = 1.0;
  double weight_clearance = 1.0;
  int look_around_turns = 4;
  double look_around_turn_rad = 1.44;
  int max_reached = 2;
  // Set by a strategy, not by the request (s-ave-plus, strategies/save_plus.cc):
  // view_distance_m > 0 also tries viewpoints that stand back from the frontier and face
  // it, on a ring of that radius around the cluster's centroid, before its cells; and
  // cost_aware ranks by cluster cells / (distance + 1 m) instead of the FE score, so a
  // near frontier of the same size wins.
  double view_distance_m = 0.0;
  bool cost_aware = false;
};

/* A cluster no goal was chosen at, and why: what a DONE answer leaves. */
struct FrontierLeft {
  enum class Why { kBlacklisted, kNoViewpoint, kNoRobotFits, kNoPath };
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  size_t cells = 0;
  Why why = Why::kNoViewpoint;
};

struct FrontierChoice {
  bool found = false;
  Pose2D goal;
  std::vector<Pose2D> path;        // to the goal, then the look-around turns
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  size_t cluster_cells = 0;
  size_t clusters = 0;             // clusters considered
  size_t blacklisted = 0;
  // Clusters no robot can reach by construction: every viewpoint tried on its cells failed
  // because the footprint does not fit there (a sliver inside the inflation band, a
  // furniture interior) or the cell is cut off from the robot even through unknown space.
  size_t unreachable_by_construction = 0;
  bool timed_out = false;          // the deadline or the caller's cancellation came first
  std::string detail;              // why none was found
  std::vector<FrontierLeft> left;  // when none was found: every cluster, and why
};

/* Whether `state` has written off the frontier at (x, y). */
bool FrontierBlacklisted(const ExplorationState& state, double x, double y, const FrontierParams& params);

/* The best frontier goal among `clusters` (of at least params.min_cluster_cells, from
   ClusterFrontiers), with a path to it and the look-around turns. */
FrontierChoice ChooseFrontierGoal(const SemanticMap& map, const std::vector<FrontierCluster>& clusters,
                                  GoalReacher* reacher, const Pose2D& robot, const ExplorationState& state,
                                  const FrontierParams& params, std::chrono::steady_clock::time_point deadline,
                                  const std::function<bool()>& cancelled);
/* The same on the map's own frontier set. */
FrontierChoice ChooseFrontierGoal(const SemanticMap& map, GoalReacher* reacher, const Pose2D& robot,
                                  const ExplorationState& state, const FrontierParams& params,
                                  std::chrono::steady_clock::time_point deadline, const std::function<bool()>& cancelled);

}  // namespace save::planner
