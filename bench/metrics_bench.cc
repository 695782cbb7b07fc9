// metrics.score_map: what one timeline row of `save explore` costs on the planner's side.
// A 5 cm map of apartment_4 from 40 captures (8 yaws at the spawn and 1 m from it); every object's
// ground-truth keys are scored against it. Ours: the map's own state of each key (what
// QueryVoxels answers). Baseline: the same map as an octomap::OcTree, loaded once before
// the timing (exported as .bt and read back, as a client holding the map file has it),
// searched key by key with search() and isNodeOccupied(). Both on one thread. They agree
// when every object's count of occupied truth voxels is the same.
#include <octomap/OcTree.h>

#include <sstream>

#include "bench/bench_registry.h"
#include "server/map/octree_io.h"
#include "server/map/semantic_map.h"
#include "sim/sensors/depth_camera.h"
#include "sim/truth/ground_truth.h"
#include "sim/world/ray_caster.h"
#include "sim/world/world_loader.h"
#include "tests/support/sim_capture.h"

namespace save::planner {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

BenchResult Run(const BenchOptions& options) {
  const sim::WorldSpec world = sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/apartment_4.yaml");
  const sim::Scene scene(world);
  const sim::DepthCamera camera(world.camera);
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  std::string error;
  const double offsets[5][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int i = 0; i < 40; ++i) {
    Pose2D pose = world.spawn;
    pose.x += offsets[i / 8][0];
    pose.y += offsets[i / 8][1];
    pose.yaw += (i % 8) * kPi / 4;
    sim::DepthImage image;
    camera.Render(scene, pose, nullptr, &image);
    const LabelledCloud cloud = testing::CloudOfImage(camera, world, pose, image);
    IntegrationResult r;
    size_t bad = 0;
    map.Integrate(cloud, &r, &error, &bad);
  }
  const std::vector<sim::ObjectSurface> truth = sim::SurfaceVoxels(world, 0.05, {});
  size_t truth_keys = 0;
  for (const auto& o : truth) truth_keys += o.keys.size();

  std::vector<size_t> ours(truth.size()), theirs(truth.size());
  BenchResult result;
  result.ours_ms = bench::MedianMs(options, [&] {
    for (size_t i = 0; i < truth.size(); ++i) {
      ours[i] = 0;
      for (const VoxelKey& k : truth[i].keys) ours[i] += map.State(k) == VoxelState::kOccupied;
    }
  });
  const std::string bt = ExportOctree(map, OctreeFormat::kBinary);
  std::istringstream in(bt);
  octomap::OcTree tree(0.05);
  std::string line;
  while (std::getline(in, line) && line != "data") {}   // the header
  tree.readBinaryData(in);   // it prints " done." on stderr
  result.baseline_ms = bench::MedianMs(options, [&] {
    for (size_t i = 0; i < truth.size(); ++i) {
      theirs[i] = 0;
      for (const VoxelKey& k : truth[i].keys) {
        const octomap::OcTreeNode* n = tree.search(octomap::OcTreeKey(k.x, k.y, k.z));
        theirs[i] += n != nullptr && tree.isNodeOccupied(n);
      }
    }
  });
  result.agree = ours == theirs;
  size_t perceived = 0;
  for (const size_t n : ours) perceived += n;
  uint64_t occupied = 0, free = 0;
  map.CountStates(&occupied, &free);
  std::ostringstream detail;
  detail << truth.size() << " objects, " << truth_keys << " truth voxels, " << perceived << " of them occupied; map "
         << occupied << " occupied + " << free << " free voxels, .bt " << bt.size() / 1024 << " KiB";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("metrics.score_map", "score apartment_4's truth voxels against a 40-capture map: state lookups vs search() on the map loaded as an OcTree",
               Run);

}  // namespace save::planner
