// nbv.info_gain_8x320x240: the unobserved-voxel gains of the 8 S-AvE candidates of the
// nearest object, 320 x 240 rays each, on a prof_office map built from five captures (the
// spawn and a turn on the spot): ours (ComputeGain: rays that cannot reach the target's
// box skipped, the start of the stretch before it skipped as far as the occlusion grid
// shows it clear, each walk stopped where it leaves the box, flat voxel lookups) against
// what an OctoMap user writes for the same gains on the same map as an octomap::OcTree:
// each ray culled by a slab test against the box, computeRayKeys from the camera to just
// past the box (or to the range), search() per key, fed to the same scorer. Both on one
// thread; ours on the servers' threads beside, as the planner runs the candidates.
//
// They agree when every gain is within one ray's worth (1 + 1e-4 of it) of the baseline's:
// a ray cut short past the box has a float direction a rounding away from the full ray's,
// so where two axes' boundaries nearly tie its walk may step in the other order. That ours
// equals the walk of every ray to the range bit for bit is the unit tests' to check
// (GainReferenceTest); the detail says how far apart the two are here.
//
// nbv.visible_surface_8x160x120: the same eight views scored by visible-surface at
// s-ave-plus's 160 x 120 rays (the gain of its candidates, most of its episodes' time),
// against the same OctoMap walk with that metric's scorer; the same agreement.
//
// nbv.next_best_view_s_ave: a whole S-AvE NextBestView decision on that map (target,
// candidates, gains, reachability, path); ours only, on one thread and on the servers'.
// It agrees when the decision matches one worked out beside it with the OctoMap walk's
// gains (CheckDecision says how). Which candidates are reachable is the planner's own
// verdict there: the reachability checks have unit tests against references of their own
// (tests/unit/reach_test.cc).
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "bench/bench_registry.h"
#include "common/parallel.h"
#include "server/session/session_store.h"
#include "server/map/octree_io.h"
#include "server/map/ray_keys.h"
#include "server/nbv/gains/unobserved_voxel.h"
#include "server/nbv/gains/visible_surface.h"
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

/* The objects the map holds voxels of, nearest first (box centre to the camera at the
   spawn; ties by instance id, the map's order). */
std::vector<const ObjectRecord*> ByDistance(const Scene& scene) {
  const Eigen::Vector3d camera_W(0, 0, scene.config.camera.height_m);
  std::vector<std::pair<double, const ObjectRecord*>> objects;
  for (const auto& [id, o] : scene.session->map().objects()) {
    if (o.occupied_voxels > 0) objects.emplace_back((0.5 * (o.box_min + o.box_max) - camera_W).norm(), &o);
  }
  std::stable_sort(objects.begin(), objects.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const ObjectRecord*> sorted;
  for (const auto& [distance, o] : objects) sorted.push_back(o);
  return sorted;
}

StrategyContext Context(const Scene& scene) {
  StrategyContext context;
  context.ontology = &scene.ontology;
  context.camera = scene.config.camera;
  context.robot_model = scene.config.robot;
  context.resolution_m = scene.config.resolution_m;
  return context;
}

/* An object's S-AvE circle with its 8 candidates, as the planner makes them. */
struct Views {
  ViewCircle circle;
  std::vector<CandidateView> candidates;
};

Views ViewsOfObject(const Scene& scene, const ObjectRecord& o) {
  const CameraModel& camera = scene.config.camera;
  const ViewCircle circle = FindStrategy("s-ave")->ViewsOf({o.box_min, o.box_max, o.Centroid(), o.class_name}, Context(scene));
  return {circle, CandidatesOnCircle(circle, 8, camera, {camera.pitch_rad})};
}

/* The gain query of one view of the circle's box, with the default parameters. */
GainQuery QueryOf(const Scene& scene, const ViewCircle& circle, const CandidateView& view) {
  const NbvParameters p;
  GainQuery q;
  q.X_WC = view.X_WC;
  q.rays_h = p.gain_rays_h;
  q.rays_v = p.gain_rays_v;
  q.camera = scene.config.camera;
  q.box_min = circle.box_min - Eigen::Vector3d::Constant(p.box_inflation_m);
  q.box_max = circle.box_max + Eigen::Vector3d::Constant(p.box_inflation_m);
  return q;
}

/* The S-AvE candidates of the nearest object. */
std::vector<GainQuery> Queries(const Scene& scene) {
  const Views views = ViewsOfObject(scene, *ByDistance(scene).front());
  std::vector<GainQuery> queries;
  for (const CandidateView& v : views.candidates) queries.push_back(QueryOf(scene, views.circle, v));
  return queries;
}

/* Whether two gains of one query agree: within one ray's worth (see the file's comment). */
bool GainsAgree(double ours, double theirs) { return std::abs(ours - theirs) <= 1.0 + 1e-4 * std::abs(theirs); }

/* The baseline's gain of one query: OctoMap's ray keys and search() per key. */
template <class Metric = UnobservedVoxel>
double OctoMapGain(const SemanticMap& map, const octomap::OcTree& tree, const GainQuery& query) {
  MetricScorer<Metric> scorer(map, query);   // the metric's own scorer, as ComputeGain calls it
  const GainRays& rays = scorer.rays();
  const Eigen::Vector3d& o = rays.origin;
  const octomap::point3d origin(float(o.x()), float(o.y()), float(o.z()));
  const double res = map.resolution();
  octomap::KeyRay ray;
  for (const Eigen::Vector3d& d : rays.directions) {
    // Slab test against the box grown by a voxel: a ray that never enters it within range
    // scores nothing, and none of its voxels past the box can score.
    double t0 = 0.0, t1 = rays.range;
    for (int k = 0; k < 3 && t0 <= t1; ++k) {
      const double lo = rays.box_min_W[k] - res, hi = rays.box_max_W[k] + res;
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < lo || o[k] > hi) t0 = t1 + 1.0;
        continue;
      }
      double a = (lo - o[k]) / d[k], b = (hi - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 <= t1) {
      const Eigen::Vector3f end = t1 + 2.0 * res < rays.range ? (o + (t1 + 2.0 * res) * d).cast<float>() : rays.RayEnd(d);
      tree.computeRayKeys(origin, octomap::point3d(end.x(), end.y(), end.z()), ray);
      for (const octomap::OcTreeKey& k : ray) {
        const octomap::OcTreeNode* node = tree.search(k);
        float log_odds = node ? node->getLogOdds() : std::numeric_limits<float>::quiet_NaN();
        // The metric's rule for an occupied voxel the ray passes beside its hits (their box
        // is the planner map's: an OctoMap tree has no such record).
        if (MetricScorer<Metric>::kPassesBesideHits) log_odds = LogOddsBesideHits(map, o, d, {k[0], k[1], k[2]}, log_odds);
        if (!scorer.Visit({k[0], k[1], k[2]}, log_odds)) break;
      }
    }
    scorer.EndRay();
  }
  return scorer.Result();
}

/* The gains of the queries by `name` (Metric, its scorer), ours against the baseline. */
template <class Metric>
BenchResult RunGains(const BenchOptions& options, const char* name, const std::vector<GainQuery>& queries) {
  const Scene& scene = BenchScene();
  const SemanticMap& map = scene.session->map();
  std::vector<double> ours(queries.size()), theirs(queries.size());
  const GainMetricInfo& metric = *FindGainMetric(name);
  BenchResult result;
  bench::TimeOurs(options, [&] {
    // As the planner: one occlusion grid per decision, then the candidates on the threads.
    const OcclusionGrid occluders(map);
    ParallelFor(queries.size(), [&](size_t i) {
      GainQuery q = queries[i];
      q.occluders = &occluders;
      ours[i] = ComputeGain(map, q, metric);
    });
  }, &result);
  const std::unique_ptr<octomap::OcTree> tree = BuildOcTree(map);
  result.baseline_ms = bench::MedianMs(options, [&] {
    for (size_t i = 0; i < queries.size(); ++i) theirs[i] = OctoMapGain<Metric>(map, *tree, queries[i]);
  }, 3);
  double largest = 0.0;
  result.agree = true;
  for (size_t i = 0; i < ours.size(); ++i) {
    result.agree = result.agree && GainsAgree(ours[i], theirs[i]);
    largest = std::max(largest, std::abs(ours[i] - theirs[i]));
  }
  std::ostringstream detail;
  detail.precision(1);
  detail << std::fixed << "gains";
  for (const double g : ours) detail << " " << g;
  detail << "; largest difference from the baseline's " << largest;
  result.detail = detail.str();
  return result;
}

BenchResult RunInfoGain(const BenchOptions& options) {
  return RunGains<UnobservedVoxel>(options, "unobserved-voxel", Queries(BenchScene()));
}

/* The same eight views scored as s-ave-plus scores its candidates: visible-surface at its
   160 x 120 rays. */
BenchResult RunVisibleSurface(const BenchOptions& options) {
  std::vector<GainQuery> queries = Queries(BenchScene());
  for (GainQuery& q : queries) {
    q.rays_h = 160;
    q.rays_v = 120;
  }
  return RunGains<VisibleSurface>(options, "visible-surface", queries);
}

/* Whether `decision`, from the spawn with the default parameters, is the one worked out
   beside it: the objects nearer than its target each have no candidate that passes the
   cheap reachability checks with an OctoMap-walk gain at the threshold (S-AvE processes
   them as reconstructed or unreachable); every candidate of the target that got a gain has
   the OctoMap walk's (GainsAgree); and the goal has the highest gain among the candidates
   no path search ruled out, with a path. */
bool CheckDecision(const Scene& scene, const NbvRequest& request, const NbvDecision& decision) {
  const SemanticMap& map = scene.session->map();
  if (decision.done || decision.path.empty() || decision.candidates.empty()) return false;
  const std::unique_ptr<octomap::OcTree> tree = BuildOcTree(map);
  const NbvParameters p;
  for (const ObjectRecord* o : ByDistance(scene)) {
    if (o->instance_id == decision.target_id) break;
    const Views views = ViewsOfObject(scene, *o);
    GoalReacher reacher(map, scene.config.robot, request.robot, p.unknown_is_obstacle);
    for (const CandidateView& v : views.candidates) {
      std::string why;
      if (reacher.Check({v.x, v.y, v.yaw}, {}, &why) != Reach::kUnchecked) continue;
      if (OctoMapGain(map, *tree, QueryOf(scene, views.circle, v)) >= p.gain_threshold + 1.0) return false;
    }
  }
  double best = -1.0;
  const ScoredCandidate* goal = nullptr;
  for (const ScoredCandidate& c : decision.candidates) {
    const bool scored = c.reach == Reach::kUnchecked || c.reach == Reach::kReachable || c.reach == Reach::kNoPath;
    if (!scored) continue;
    if (!GainsAgree(c.gain, OctoMapGain(map, *tree, QueryOf(scene, decision.circle, c.view)))) return false;
    if (c.reach == Reach::kReachable) goal = &c;
    if (c.reach != Reach::kNoPath) best = std::max(best, c.gain);
  }
  return goal != nullptr && goal->gain == best && goal->gain >= p.gain_threshold && goal->view.x == decision.goal.x &&
         goal->view.y == decision.goal.y && goal->view.yaw == decision.goal.yaw;
}

BenchResult RunNextBestView(const BenchOptions& options) {
  const Scene& scene = BenchScene();
  NbvRequest request;
  request.robot = {0, 0, 0};
  request.strategy = FindStrategy("s-ave");
  NbvDecision decision;
  BenchResult result;
  bench::TimeOurs(options, [&] {
    ExplorationState state;
    request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    decision = DecideNextBestView(scene.session->map(), scene.config, scene.session->counters(), scene.ontology, &state, request);
  }, &result);
  result.agree = CheckDecision(scene, request, decision);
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
SAVE_BENCHMARK("nbv.visible_surface_8x160x120",
               "the same 8 views' visible-surface gains at s-ave-plus's 160x120 rays: ours vs computeRayKeys + search",
               RunVisibleSurface);
SAVE_BENCHMARK("nbv.next_best_view_s_ave", "a whole S-AvE NextBestView on a prof_office map (ours only)", RunNextBestView);

}  // namespace save::planner
