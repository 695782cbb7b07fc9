#include <algorithm>

#include "server/reach/reachability.h"

namespace save::planner {

GoalReacher::GoalReacher(const SemanticMap& map, const RobotModel& robot, const Pose2D& start, bool unknown_is_obstacle)
    : map_(map), footprint_(robot), start_(start), unknown_is_obstacle_(unknown_is_obstacle) {}

const GridReach& GoalReacher::known_grid() {
  if (!known_grid_) {
    known_grid_ = std::make_unique<GridReach>(map_, start_, /*unknown_is_obstacle=*/true);
    if (!unknown_is_obstacle_) grid_ = std::make_unique<GridReach>(map_, start_, false);
  }
  return *known_grid_;
}

Reach GoalReacher::Check(const Pose2D& goal, const std::vector<Pose2D>& failed_goals, std::string* detail) {
  uint16_t kx, ky;
  if (!map_.keys().ToKey(goal.x, &kx) || !map_.keys().ToKey(goal.y, &ky)) {
    *detail = "outside the map's key range";
    return Reach::kOutsideMap;
  }
  for (const Pose2D& f : failed_goals) {
    if (Distance(f, goal) < 0.1) {
      *detail = "the robot failed to reach it before";
      return Reach::kNoPath;
    }
  }
  std::string what;
  if (footprint_.Collides(map_, goal, unknown_is_obstacle_, &what)) {
    *detail = "the footprint at the goal touches " + what;
    return what.find("unknown") != std::string::npos ? Reach::kGoalInUnknown : Reach::kGoalInCollision;
  }
  // Goals must stand where the robot has seen free floor: paths may cross unknown space
  // (optimistically, unless unknown_is_obstacle), but a goal beyond an unseen wall costs a
  // whole drive to find out.
  if (map_.nav_grid().State(kx, ky) != CellState::kFree) {
    *detail = "the goal's cell has not been seen free";
    return Reach::kGoalInUnknown;
  }
  const GridReach& known = known_grid();
  if (!known.Traversable(goal.x, goal.y)) {
    *detail = "too close to an obstacle on the navigation grid";
    return Reach::kGoalInCollision;
  }
  // Paths through seen free space first; through unknown space only when there is no other
  // way (and unknown_is_obstacle allows it).
  if (!known.Reachable(goal.x, goal.y) && (grid_ == nullptr || !grid_->Reachable(goal.x, goal.y))) {
    *detail = "not connected to the robot on the navigation grid";
    return Reach::kNoPath;
  }
  return Reach::kUnchecked;
}

const GridReach* GoalReacher::RouteTo(const Pose2D& goal) {
  const GridReach& known = known_grid();
  return known.Reachable(goal.x, goal.y) ? &known : grid_.get();
}

double GoalReacher::GridPathLengthM(const Pose2D& goal) {
  const GridReach* route = RouteTo(goal);
  return route != nullptr ? route->PathLengthM(goal.x, goal.y) : -1.0;
}

PlannedPath GoalReacher::Plan(const Pose2D& goal, std::chrono::steady_clock::time_point deadline,
                              const std::function<bool()>& cancelled) {
  const GridReach* route = RouteTo(goal);
  if (route == nullptr) return {false, {}, "not connected to the robot on the navigation grid"};
  // OMPL plans the path; the grid search already proved one exists, so when RRT-Connect
  // does not find it within its iterations, the grid's own path is used.
  PlannedPath path = PlanPath(*route, map_, start_, goal, deadline, cancelled);
  if (!path.found) {
    path.waypoints = route->GridPath(goal);
    path.found = !path.waypoints.empty();
    path.detail = "grid path (" + path.detail + ")";
  }
  return path;
}

}  // namespace save::planner
