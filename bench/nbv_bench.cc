// nbv.info_gain_8x320x240: the unobserved-voxel gains of the 8 S-AvE candidates of the
// nearest object, 320 x 240 rays each, on a prof_office map built from five captures (the
// spawn and a turn on the spot): ours (ComputeGain: rays that cannot reach the target's
// box skipped, each walk stopped past it, flat voxel lookups, the candidates on two threads
// as the planner runs them) against the original's and rpg's method on the same map as an
// octomap::OcTree — computeRayKeys to the camera's range and search() per key — fed to the
// same scorer. They agree when every score is equal.
//
// nbv.next_best_view_s_ave: a whole S-AvE NextBestView decision on that map (target,
// candidates, gains, reachability, path); ours only. It agrees when it answers with a
// reachable goal.
#include <octomap/OcTree.h>

#include <sstream>
#include <thread>

#include "bench/bench_registry.h"
#include "common/parallel.h"
#include "server/session/session_store.h"
#include "server/map/octree_io.h"
#include "server/map/ray_keys.h"
#include "server/nbv/gains/unobserved_voxel.h"
#include "server/nbv/next_best_view.h"
#include "server/nbv/occlusion_grid.h"
#include "sim/simulator.h"
#include "tests/support/sim_capture.h"
#include "sim/world/world_loader.h"

namespace save::planner {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

struct Scene {
  SessionConfig config;
  std::unique_ptr<Session> session;
  Ontology ontology;
};

/* prof_office after a capture at the spawn and four during a turn on the spot. */
const Scene& BenchScene() {
  static Scene* scene = [] {
    auto* s = new Scene;
    s->session = std::make_unique<Session>("bench", "", s->config);
    s->ontology = Ontology::Load(SAVE_ONTOLOGY_FILE);
    sim::Simulator simulator;
    std::string error;
    simulator.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml"), &error);
    const auto integrate = [&](const sim::CaptureData& capture) {
      const LabelledCloud cloud = testing::CloudOfCapture(simulator, capture);
      s->session->IntegrateScan(cloud, "", ~size_t{0});
    };
    integrate(simulator.Capture(false));
    sim::PathOptions options;
    options.pose_rate_hz = 0;
    simulator.ExecutePath({{0, 0, 1.57}, {0, 0, 3.14}, {0, 0, -1.57}, {0, 0, 0}}, options, [&](const sim::MotionEvent& e) {
      if (e.kind == sim::MotionEvent::Kind::kCapture) integrate(*e.capture);
      return true;
    });
    return s;
  }();
  return *scene;
}

/* The S-AvE candidates of the nearest object, as the planner makes them. */
std::vector<GainQuery> Queries(const Scene& scene) {
  const SemanticMap& map = scene.session->map();
  const CameraModel& camera = scene.config.camera;
  const Eigen::Vector3d camera_W(0, 0, camera.height_m);
  const ObjectRecord* target = nullptr;
  for (const auto& [id, o] : map.objects()) {
    if (o.occupied_voxels == 0) continue;
    if (!target || (0.5 * (o.box_min + o.box_max) - camera_W).norm() < (0.5 * (target->box_min + target->box_max) - camera_W).norm()) {
      target = &o;
    }
  }
  const StrategyContext context{&scene.ontology, camera, {0.0, 0.0}, AveParams{}, 2.5};
  const ViewCircle circle = FindStrategy("s-ave")->ViewsOf({target->box_min, target->box_max, target->Centroid(), target->class_name}, context);
  std::vector<GainQuery> queries;
  for (const CandidateView& v : CandidatesOnCircle(circle, 8, camera, {camera.pitch_rad})) {
    GainQuery q;
    q.X_WC = v.X_WC;
    q.camera = camera;
    q.box_min = circle.box_min - Eigen::Vector3d::Constant(0.1);
    q.box_max = circle.box_max + Eigen::Vector3d::Constant(0.1);
    queries.push_back(q);
  }
  return queries;
}

BenchResult RunInfoGain(const BenchOptions& options) {
  const Scene& scene = BenchScene();
  const SemanticMap& map = scene.session->map();
  const std::vector<GainQuery> queries = Queries(scene);
  std::vector<double> ours(queries.size()), theirs(queries.size());
  const GainMetricInfo& metric = *FindGainMetric("unobserved-voxel");
  BenchResult result;
  result.ours_ms = bench::MedianMs(options.repeats, [&] {
    // As the planner: one occlusion grid per decision, then the candidates on two threads.
    const OcclusionGrid occluders(map);
    ParallelFor(queries.size(), [&](size_t i) {
      GainQuery q = queries[i];
      q.occluders = &occluders;
      ours[i] = ComputeGain(map, q, metric);
    });
  });
  const std::unique_ptr<octomap::OcTree> tree = BuildOcTree(map);
  octomap::KeyRay ray;
  result.baseline_ms = bench::MedianMs(std::min(options.repeats, 3), [&] {
    for (size_t i = 0; i < queries.size(); ++i) {
      // The metric's own scorer, called directly as ComputeGain calls it.
      MetricScorer<UnobservedVoxel> scorer(map, queries[i]);
      const GainRays& rays = scorer.rays();
      const octomap::point3d origin(float(rays.origin.x()), float(rays.origin.y()), float(rays.origin.z()));
      for (const Eigen::Vector3d& d : rays.directions) {
        const Eigen::Vector3f end = rays.RayEnd(d);
        tree->computeRayKeys(origin, octomap::point3d(end.x(), end.y(), end.z()), ray);
        for (const octomap::OcTreeKey& k : ray) {
          const octomap::OcTreeNode* node = tree->search(k);
          if (!scorer.Visit({k[0], k[1], k[2]}, node ? node->getLogOdds() : std::numeric_limits<float>::quiet_NaN())) break;
        }
        scorer.EndRay();
      }
      theirs[i] = scorer.Result();
    }
  });
  result.agree = ours == theirs;
  std::ostringstream detail;
  detail.precision(1);
  detail << std::fixed << "gains";
  for (const double g : ours) detail << " " << g;
  detail << "; ours on 2 threads, the baseline on 1";
  result.detail = detail.str();
  return result;
}

BenchResult RunNextBestView(const BenchOptions& options) {
  const Scene& scene = BenchScene();
  NbvRequest request;
  request.robot = {0, 0, 0};
  request.strategy = FindStrategy("s-ave");
  NbvDecision decision;
  BenchResult result;
  result.ours_ms = bench::MedianMs(options.repeats, [&] {
    ExplorationState state;
    request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    decision = DecideNextBestView(scene.session->map(), scene.config, scene.session->counters(), scene.ontology, &state, request);
  });
  result.agree = !decision.done && !decision.path.empty();
  std::ostringstream detail;
  detail.precision(1);
  detail << std::fixed << "target " << decision.target_id << " (" << decision.target_class << "), stages: candidates "
         << decision.candidates_ms << " ms, gain " << decision.gain_ms << " ms, reachability " << decision.reachability_ms
         << " ms; path of " << decision.path.size() << " waypoints";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("nbv.info_gain_8x320x240", "8 candidates' unobserved-voxel gains at 320x240 rays: ours vs computeRayKeys + search", RunInfoGain);
SAVE_BENCHMARK("nbv.next_best_view_s_ave", "a whole S-AvE NextBestView on a prof_office map (ours only)", RunNextBestView);

}  // namespace save::planner
