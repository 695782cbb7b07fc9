// Whether the robot can reach a candidate view, and how: the checks NextBestView walks the
// ranked candidates through until one passes.
//
//  1. FootprintChecker (FCL): the robot's body — a cylinder, or a box for a rectangular
//     footprint, over its height band — against the map's occupied voxels in that band
//     around the goal (and its unknown ones when unknown space counts as an obstacle).
//  2. GridReach: one breadth-first search over the navigation grid from the robot's cell
//     through cells that are not blocked (nor unknown, when unknown is an obstacle),
//     answering for every candidate at once; cells the robot stands on count as free.
//  3. PathPlanner (OMPL): RRT-Connect in SE(2) from the robot's pose to the goal over the
//     same cells, motions checked every voxel, within a time limit; the simplified path is
//     the answer's path.
//
// FCL's and OMPL's headers stay in their .cc files.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/pose2d.h"
#include "common/robot_models.h"
#include "server/map/semantic_map.h"

namespace save::planner {

class FootprintChecker {
 public:
  explicit FootprintChecker(const RobotModel& robot);
  ~FootprintChecker();
  /* true when the robot at `pose` would touch an occupied voxel (or an unknown one when
     `unknown_is_obstacle`); `what` then says which. */
  bool Collides(const SemanticMap& map, const Pose2D& pose, bool unknown_is_obstacle, std::string* what) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/* Cells reachable from the robot over the navigation grid. It copies the grid's answers
   for its window when built: valid while the map does not change (one decision). */
class GridReach {
 public:
  /* Searches from `start` over the known grid plus `margin_m` around it. */
  GridReach(const SemanticMap& map, const Pose2D& start, bool unknown_is_obstacle, double margin_m = 1.5);
  bool Reachable(double x, double y) const;
  /* Whether the robot's centre may stand at (x, y) by the grid. */
  bool Traversable(double x, double y) const;
  /* Whether the straight segment between two points stays on traversable cells (checked
     every half voxel). */
  bool SegmentTraversable(double x0, double y0, double x1, double y1) const;
  /* The breadth-first path of cell centres from the robot to (x, y), shortened by
     skipping waypoints wherever the straight segment stays traversable; empty when
     unreachable. The first point is the robot's position, the last (x, y). */
  std::vector<Pose2D> GridPath(const Pose2D& goal) const;
  /* The length of the shortest 8-connected path over the reached cells to (x, y)'s cell,
     cell centre to cell centre (a voxel a straight step, sqrt(2) voxels a diagonal one);
     -1 when unreached. What a drive round a row of desks costs, which the straight line
     does not see. The first call computes every cell's (a Dijkstra over the search's
     window); not thread-safe. */
  double PathLengthM(double x, double y) const;

 private:
  int Index(double x, double y) const;
  const SemanticMap& map_;
  bool unknown_is_obstacle_;
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  static constexpr int32_t kUnreached = -2;
  std::vector<uint8_t> passable_;  // per cell of the window: NavGrid::Passable
  std::vector<int32_t> parent_;    // per cell: the cell it was reached from (-1 = the start; kUnreached)
  void ShortestLengths() const;
  mutable std::vector<float> length_;   // per reached cell: its shortest path's length (on first use)
  uint16_t start_x_ = 0, start_y_ = 0;
  double free_radius_m_ = 0.0;
  Pose2D start_;
};

/* The outcome of a candidate's reachability checks. */
enum class Reach { kUnchecked, kReachable, kGoalInCollision, kGoalInUnknown, kNoPath, kOutsideMap };

struct PlannedPath {
  bool found = false;
  std::vector<Pose2D> waypoints;   // from the start to the goal
  std::string detail;
};

/* RRT-Connect's iterations per path. A plan that needs more gives up, and the caller takes
   the grid search's path. */
inline constexpr uint64_t kPathPlannerIterations = 20000;

/* OMPL RRT-Connect over the cells GridReach calls traversable, seeded from the query, so
   the same query on the same map gives the same path. Gives up after
   kPathPlannerIterations, at `deadline` or when `cancelled` returns true. */
PlannedPath PlanPath(const GridReach& grid, const SemanticMap& map, const Pose2D& start, const Pose2D& goal,
                     std::chrono::steady_clock::time_point deadline, const std::function<bool()>& cancelled);

/* The checks and the path planning for goals from one robot pose on one map state, in the
   order NextBestView and the frontier goals use them (docs/algorithms.md). The grids are
   built on the first goal that needs them. */
class GoalReacher {
 public:
  GoalReacher(const SemanticMap& map, const RobotModel& robot, const Pose2D& start, bool unknown_is_obstacle);
  /* The cheap checks: on the map, not failed before (within 0.1 m of `failed_goals`),
     footprint free (FCL), the goal's cell seen free, not blocked, connected to the robot on
     the grid. kUnchecked when it passes them all; otherwise why not, with `detail`. */
  Reach Check(const Pose2D& goal, const std::vector<Pose2D>& failed_goals, std::string* detail);
  /* A path to a goal that passed Check: OMPL within kPathPlannerIterations (and
     `deadline`), else the grid's own. */
  PlannedPath Plan(const Pose2D& goal, std::chrono::steady_clock::time_point deadline,
                   const std::function<bool()>& cancelled);
  /* The length of the grid path to a goal that passed Check (GridReach::PathLengthM, over
     seen-free cells when they connect it, else over unknown ones too); -1 when none. */
  double GridPathLengthM(const Pose2D& goal);
  /* The grid over seen-free cells (built on first use). */
  const GridReach& known_grid();

 private:
  const SemanticMap& map_;
  FootprintChecker footprint_;
  Pose2D start_;
  bool unknown_is_obstacle_;
  /* The grid a goal's path goes over: seen-free cells when they connect it, else unknown
     ones too (null when unknown_is_obstacle). */
  const GridReach* RouteTo(const Pose2D& goal);
  std::unique_ptr<GridReach> known_grid_, grid_;   // seen-free cells only; unknown ones too
};

}  // namespace save::planner
