#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <mutex>

#include <cmath>

#include "server/reach/reachability.h"

namespace save::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

PlannedPath PlanPath(const GridReach& grid, const SemanticMap& map, const Pose2D& start, const Pose2D& goal,
                     std::chrono::steady_clock::time_point deadline, const std::function<bool()>& cancelled) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);   // a server logs its own way
  // OMPL seeds its generators from the clock unless told otherwise: with a fixed seed the
  // same requests in the same order give the same paths, so an episode can be repeated.
  static std::once_flag seeded;
  std::call_once(seeded, [] { ompl::RNG::setSeed(1); });
  PlannedPath result;
  auto space = std::make_shared<ob::SE2StateSpace>();
  // Bounds: the box around start and goal grown by 3 m, which holds any sensible detour.
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::min(start.x, goal.x) - 3.0);
  bounds.setHigh(0, std::max(start.x, goal.x) + 3.0);
  bounds.setLow(1, std::min(start.y, goal.y) - 3.0);
  bounds.setHigh(1, std::max(start.y, goal.y) + 3.0);
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&grid](const ob::State* state) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return grid.Traversable(s->getX(), s->getY());
  });
  // OMPL's resolution is a fraction of the space's extent: one voxel, so a motion cannot
  // step over a wall one voxel thick.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(map.resolution() / space->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> from(space), to(space);
  from->setXY(start.x, start.y);
  from->setYaw(start.yaw);
  to->setXY(goal.x, goal.y);
  to->setYaw(goal.yaw);
  // OMPL's yaw lies in [-pi, pi); a robot's yaw adds up its turns (15.7 rad after a few
  // decisions) and a view straight along -x faces exactly pi. Out of bounds, OMPL took the
  // start for invalid and every path fell back to the grid search's.
  space->enforceBounds(from.get());
  space->enforceBounds(to.get());
  setup.setStartAndGoalStates(from, to);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerTerminationCondition stop(
      [&] { return std::chrono::steady_clock::now() >= deadline || (cancelled && cancelled()); });
  const ob::PlannerStatus status = setup.solve(stop);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.detail = status == ob::PlannerStatus::TIMEOUT ? "no path found within the time limit"
                                                         : "no path (" + status.asString() + ")";
    return result;
  }
  setup.simplifySolution(ob::timedPlannerTerminationCondition(0.02));
  const og::PathGeometric& path = setup.getSolutionPath();
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* s = path.getState(i)->as<ob::SE2StateSpace::StateType>();
    result.waypoints.push_back({s->getX(), s->getY(), s->getYaw()});
  }
  // The robot turns towards each waypoint and only the last yaw matters: keep the goal's.
  if (!result.waypoints.empty()) result.waypoints.back() = goal;
  if (!result.waypoints.empty()) result.waypoints.front() = start;
  result.found = true;
  return result;
}

}  // namespace save::planner
