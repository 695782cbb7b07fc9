// On an apartment_4 map built from a drive through all of its hall, kitchen and living
// room (captures at 1 Hz), one more capture is integrated. Both on one thread.
//
// explore.frontier_update: the frontier set brought up to date from the navigation cells
// that capture changed (FrontierTracker::Update), against a recomputation of every
// frontier cell from scratch (FindFrontiers). They agree when the sets are equal.
//
// explore.frontier_goal: the frontiers clustered and a goal chosen with its path
// (ClusterFrontiers + ChooseFrontierGoal), ours only. It agrees when the clusters equal
// those of the set recomputed from scratch and the goal, every pose of its path and the
// straight segments between them stay on traversable cells (of a grid built afresh).
#include <sstream>

#include "bench/bench_registry.h"
#include "server/explore/frontier_goals.h"
#include "server/map/frontiers.h"
#include "server/map/semantic_map.h"
#include "server/reach/reachability.h"
#include "sim/simulator.h"
#include "tests/support/sim_capture.h"
#include "sim/world/world_loader.h"

namespace save::planner {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

/* apartment_4 after the drive, and the capture whose update is timed. */
struct FrontierScene {
  SemanticMap map{0.05, SensorModel{}, NavGridConfig{}};
  sim::CaptureData last;
  std::vector<uint32_t> changed;   // the navigation cells the last capture changed
  FrontierTracker before;          // the frontier set before the last capture's update
};

const FrontierScene& Scene() {
  static FrontierScene* scene = [] {
    auto* s = new FrontierScene;
    sim::Simulator simulator;
    std::string error;
    simulator.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/apartment_4.yaml"), &error);
    const auto integrate = [&](const sim::CaptureData& capture) {
      const LabelledCloud cloud = testing::CloudOfCapture(simulator, capture);
      IntegrationResult r;
      size_t bad = 0;
      s->map.Integrate(cloud, &r, &error, &bad);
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
    s->last = simulator.Capture(false);
    integrate(s->last);
    s->before = s->map.frontiers();
    s->changed = s->map.last_changed_cells();
    return s;
  }();
  return *scene;
}

BenchResult RunFrontierUpdate(const BenchOptions& options) {
  const FrontierScene& scene = Scene();
  const SemanticMap& map = scene.map;
  FrontierTracker tracker = scene.before;
  std::unordered_set<uint32_t> from_scratch;
  BenchResult result;
  // Re-examining the same changed cells again costs what the first time did.
  result.ours_ms = bench::MedianMs(options, [&] { tracker.Update(map.nav_grid(), scene.changed); });
  result.baseline_ms = bench::MedianMs(options, [&] { from_scratch = FindFrontiers(map.nav_grid()); });
  result.agree = tracker.cells() == from_scratch;
  std::ostringstream detail;
  detail << map.nav_grid().num_known() << " known cells, " << scene.changed.size() << " changed by the capture, "
         << from_scratch.size() << " frontier cells";
  result.detail = detail.str();
  return result;
}

BenchResult RunFrontierGoal(const BenchOptions& options) {
  const FrontierScene& scene = Scene();
  const SemanticMap& map = scene.map;
  const FrontierParams params;
  const ExplorationState state;
  std::vector<FrontierCluster> clusters;
  FrontierChoice goal;
  BenchResult result;
  result.ours_ms = bench::MedianMs(options, [&] {
    clusters = ClusterFrontiers(map.frontiers().cells(), map.keys(), params.min_cluster_cells);
    GoalReacher reacher(map, RobotModel{}, scene.last.robot_pose, false);
    goal = ChooseFrontierGoal(map, clusters, &reacher, scene.last.robot_pose, state, params,
                              std::chrono::steady_clock::now() + std::chrono::seconds(5), [] { return false; });
  });
  // Independently of the choice: the goal, every pose of its path and the segments between
  // them stay on traversable cells of a grid built afresh, and the clusters are those of
  // the frontier set recomputed from scratch.
  const std::vector<FrontierCluster> expected =
      ClusterFrontiers(FindFrontiers(map.nav_grid()), map.keys(), params.min_cluster_cells);
  result.agree = goal.found && !goal.path.empty() && clusters.size() == expected.size();
  for (size_t i = 0; result.agree && i < clusters.size(); ++i) result.agree = clusters[i].cells == expected[i].cells;
  const GridReach grid(map, scene.last.robot_pose, false);
  for (size_t i = 0; i < goal.path.size(); ++i) {
    const Pose2D& p = goal.path[i];
    result.agree = result.agree && grid.Traversable(p.x, p.y);
    if (i > 0) result.agree = result.agree && grid.SegmentTraversable(goal.path[i - 1].x, goal.path[i - 1].y, p.x, p.y);
  }
  std::ostringstream detail;
  detail << clusters.size() << " clusters; goal ";
  if (goal.found) {
    detail << "(" << goal.goal.x << ", " << goal.goal.y << ") with a " << goal.path.size() << "-pose path";
  } else {
    detail << "none: " << goal.detail;
  }
  detail << "; ours only (no library chooses frontier goals)";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("explore.frontier_update", "frontier update after one capture on apartment_4: incremental vs from scratch",
               RunFrontierUpdate);
SAVE_BENCHMARK("explore.frontier_goal", "cluster the frontiers of apartment_4 and choose a goal with a path (ours only)",
               RunFrontierGoal);

}  // namespace save::planner
