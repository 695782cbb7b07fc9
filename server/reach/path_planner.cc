#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <cstring>
#include <random>

#include "server/reach/reachability.h"

namespace save::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/* Uniform samples of SE(2) within the space's bounds from a generator of its own. OMPL's
   samplers take their seeds from one process-wide sequence, so a path depended on how
   many plans the process had made before (another session's, or none after a restart);
   seeded from the query itself, the same query on the same map gets the same path. */
class SeededSe2Sampler final : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, uint64_t seed) : ob::StateSampler(space), rng_(seed) {}
  void sampleUniform(ob::State* state) override {
    const auto& bounds = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(Uniform(bounds.low[0], bounds.high[0]), Uniform(bounds.low[1], bounds.high[1]));
    s->setYaw(Uniform(-M_PI, M_PI));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(n->getX() + Uniform(-distance, distance), n->getY() + Uniform(-distance, distance));
    s->setYaw(n->getYaw() + Uniform(-distance, distance));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    std::normal_distribution<double> noise(0.0, stddev);
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(m->getX() + noise(rng_), m->getY() + noise(rng_));
    s->setYaw(m->getYaw() + noise(rng_));
    space_->enforceBounds(state);
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  std::mt19937_64 rng_;
};

uint64_t SeedOf(const Pose2D& start, const Pose2D& goal) {
  uint64_t h = 1469598103934665603ull;
  for (const double v : {start.x, start.y, start.yaw, goal.x, goal.y, goal.yaw}) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

/* Shortcuts a path without randomness: from each kept state, straight on to the farthest
   later state the motion to which is valid. (OMPL's simplifier shortcuts at random and
   for as long as a timer allows, which made the path depend on the machine's load.) */
void Shortcut(const ob::SpaceInformationPtr& si, og::PathGeometric* path) {
  std::vector<ob::State*>& states = path->getStates();
  if (states.size() < 3) return;
  std::vector<bool> keep(states.size(), false);
  keep.front() = keep.back() = true;
  for (size_t i = 0; i + 1 < states.size();) {
    size_t j = states.size() - 1;
    while (j > i + 1 && !si->checkMotion(states[i], states[j])) --j;
    keep[j] = true;
    i = j;
  }
  std::vector<ob::State*> result;
  for (size_t i = 0; i < states.size(); ++i) {
    if (keep[i]) {
      result.push_back(states[i]);
    } else {
      si->freeState(states[i]);
    }
  }
  states = std::move(result);
}

}  // namespace

PlannedPath PlanPath(const GridReach& grid, const SemanticMap& map, const Pose2D& start, const Pose2D& goal,
                     std::chrono::steady_clock::time_point deadline, const std::function<bool()>& cancelled) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);   // a server logs its own way
  PlannedPath result;
  auto space = std::make_shared<ob::SE2StateSpace>();
  // Bounds: the box around start and goal grown by 3 m, which holds any sensible detour.
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::min(start.x, goal.x) - 3.0);
  bounds.setHigh(0, std::max(start.x, goal.x) + 3.0);
  bounds.setLow(1, std::min(start.y, goal.y) - 3.0);
  bounds.setHigh(1, std::max(start.y, goal.y) + 3.0);
  space->setBounds(bounds);
  const uint64_t seed = SeedOf(start, goal);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSe2Sampler>(s, seed); });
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
  // A budget of iterations, not of time, so the answer does not depend on how busy the
  // machine is; the deadline and the cancellation only end a call that must fail anyway.
  uint64_t iterations = 0;
  const ob::PlannerTerminationCondition stop([&] {
    return ++iterations > kPathPlannerIterations || std::chrono::steady_clock::now() >= deadline ||
           (cancelled && cancelled());
  });
  const ob::PlannerStatus status = setup.solve(stop);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.detail = status == ob::PlannerStatus::TIMEOUT
                        ? "no path found in " + std::to_string(kPathPlannerIterations) + " iterations"
                        : "no path (" + status.asString() + ")";
    return result;
  }
  og::PathGeometric& path = setup.getSolutionPath();
  Shortcut(setup.getSpaceInformation(), &path);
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
