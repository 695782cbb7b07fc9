// explore.frontier_update: on an apartment_4 map built from a drive through all of its
// hall, kitchen and living room (captures at 1 Hz), one more capture is integrated; then
// the frontier set is brought up to date from the navigation cells that capture changed,
// clustered and a frontier goal chosen (ours: FrontierTracker::Update + ClusterFrontiers +
// ChooseFrontierGoal), against a recomputation of every frontier cell from scratch and the
// same clustering and goal choice (baseline). They agree when the frontier sets, the
// clusters and the chosen goals are equal.
#include <sstream>

#include "bench/bench_registry.h"
#include "server/explore/frontier_goals.h"
#include "server/map/frontiers.h"
#include "server/map/semantic_map.h"
#include "sim/simulator.h"
#include "tests/support/sim_capture.h"
#include "sim/world/world_loader.h"

namespace save::planner {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

BenchResult RunFrontierUpdate(const BenchOptions& options) {
  sim::Simulator simulator;
  std::string error;
  simulator.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/apartment_4.yaml"), &error);
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const auto integrate = [&](const sim::CaptureData& capture) {
    const LabelledCloud cloud = testing::CloudOfCapture(simulator, capture);
    IntegrationResult r;
    size_t bad = 0;
    map.Integrate(cloud, &r, &error, &bad);
  };
  sim::PathOptions options_path;
  options_path.pose_rate_hz = 0;
  const auto on_event = [&](const sim::MotionEvent& e) {
    if (e.kind == sim::MotionEvent::Kind::kCapture) integrate(*e.capture);
    return true;
  };
  // Hall, kitchen (through the door at x 0.66-1.66), back, living room (door y -0.95-1.05).
  for (const Pose2D& goal : std::vector<Pose2D>{{0, 0, 3.1}, {1.2, 0.0, 1.57}, {1.2, 4.5, 0.0}, {1.2, 4.5, 3.1},
                                                {1.2, 0.0, 0.0}, {4.4, 0.0, 1.57}, {4.4, 2.3, 0.0}, {4.4, 2.3, -1.6}}) {
    simulator.ExecutePath({goal}, options_path, on_event);
  }
  const sim::CaptureData last = simulator.Capture(false);   // the capture whose update is timed
  integrate(last);
  FrontierTracker tracker = map.frontiers();
  const std::vector<uint32_t> changed = map.last_changed_cells();
  std::vector<FrontierCluster> ours, theirs;
  std::unordered_set<uint32_t> from_scratch;
  FrontierChoice our_goal, their_goal;
  const FrontierParams params;
  const ExplorationState state;
  const auto choose = [&](const std::vector<FrontierCluster>& clusters) {
    GoalReacher reacher(map, RobotModel{}, last.robot_pose, false);
    return ChooseFrontierGoal(map, clusters, &reacher, last.robot_pose, state, params,
                              std::chrono::steady_clock::now() + std::chrono::seconds(5), [] { return false; });
  };
  BenchResult result;
  // Re-examining the same changed cells again costs what the first time did.
  result.ours_ms = bench::MedianMs(options.repeats, [&] {
    tracker.Update(map.nav_grid(), changed);
    ours = ClusterFrontiers(tracker.cells(), map.keys(), params.min_cluster_cells);
    our_goal = choose(ours);
  });
  result.baseline_ms = bench::MedianMs(options.repeats, [&] {
    from_scratch = FindFrontiers(map.nav_grid());
    theirs = ClusterFrontiers(from_scratch, map.keys(), params.min_cluster_cells);
    their_goal = choose(theirs);
  });
  // The frontier update alone, where the incremental tracker's gain shows.
  const double update_ms = bench::MedianMs(options.repeats, [&] { tracker.Update(map.nav_grid(), changed); });
  const double scratch_ms = bench::MedianMs(options.repeats, [&] { from_scratch = FindFrontiers(map.nav_grid()); });
  result.agree = tracker.cells() == from_scratch && ours.size() == theirs.size() && our_goal.found &&
                 their_goal.found && our_goal.goal.x == their_goal.goal.x && our_goal.goal.y == their_goal.goal.y &&
                 our_goal.goal.yaw == their_goal.goal.yaw;
  for (size_t i = 0; result.agree && i < ours.size(); ++i) result.agree = ours[i].cells == theirs[i].cells;
  std::ostringstream detail;
  detail << map.nav_grid().num_known() << " known cells, " << changed.size() << " changed by the capture, "
         << from_scratch.size() << " frontier cells in " << theirs.size() << " clusters; goal ";
  if (our_goal.found) {
    detail << "(" << our_goal.goal.x << ", " << our_goal.goal.y << ") with a " << our_goal.path.size() << "-pose path";
  } else {
    detail << "none: " << our_goal.detail;
  }
  detail << "; the update alone " << update_ms << " vs " << scratch_ms << " ms";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("explore.frontier_update", "frontier update after one capture on apartment_4: incremental vs from scratch",
               RunFrontierUpdate);

}  // namespace save::planner
