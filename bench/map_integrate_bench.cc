// map.integrate_640x480: one 640x480 labelled capture of prof_office (taken with the
// simulator library from the spawn pose) integrated at 5 cm into an empty map: ours
// (SemanticMap::Integrate, labels and registry included) against what an OctoMap user
// writes for one scan: octomap::OcTree::insertPointCloud(cloud, origin, 5 m,
// lazy_eval=true, discretize=true) and then updateInnerOccupancy() (the same leaves as
// lazy_eval=false, without updating the inner nodes on every voxel), on the same points,
// in the same process. Both on one thread (OctoMap has none); ours on the servers'
// threads beside. They agree when the occupied and free voxel sets match on >= 99.9 % of
// the voxels either map knows.
#include <octomap/OcTree.h>

#include <sstream>
#include <unordered_map>

#include "bench/bench_registry.h"
#include "server/map/semantic_map.h"
#include "sim/simulator.h"
#include "tests/support/sim_capture.h"
#include "sim/world/world_loader.h"

namespace save::planner {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

BenchResult Run(const BenchOptions& options) {
  sim::Simulator simulator;
  std::string error;
  simulator.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml"), &error);
  const sim::CaptureData& capture = simulator.Capture(false);
  const LabelledCloud cloud = testing::CloudOfCapture(simulator, capture);
  const SensorModel sensor;   // the defaults: hit 0.7, miss 0.4, clamping 0.12-0.97, 5 m

  std::unique_ptr<SemanticMap> ours;
  BenchResult result;
  bench::TimeOurs(options, [&] {
    ours = std::make_unique<SemanticMap>(0.05, sensor, NavGridConfig{});
    IntegrationResult r;
    size_t bad = 0;
    ours->Integrate(cloud, &r, &error, &bad);
  }, &result);

  octomap::Pointcloud points;
  for (size_t i = 0; i < cloud.size(); ++i) points.push_back(cloud.xyz_W[3 * i], cloud.xyz_W[3 * i + 1], cloud.xyz_W[3 * i + 2]);
  const octomap::point3d origin(float(cloud.p_WS.x()), float(cloud.p_WS.y()), float(cloud.p_WS.z()));
  std::unique_ptr<octomap::OcTree> tree;
  result.baseline_ms = bench::MedianMs(options, [&] {
    tree = std::make_unique<octomap::OcTree>(0.05);
    tree->setProbHit(sensor.prob_hit);
    tree->setProbMiss(sensor.prob_miss);
    tree->setClampingThresMin(sensor.clamp_min);
    tree->setClampingThresMax(sensor.clamp_max);
    tree->insertPointCloud(points, origin, sensor.max_range_m, true, true);
    tree->updateInnerOccupancy();
  });

  // Compare voxel by voxel at leaf resolution (pruned octree leaves expanded).
  std::unordered_map<uint64_t, bool> theirs;   // key -> occupied
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey base = it.getIndexKey();
    const int span = 1 << (tree->getTreeDepth() - it.getDepth());
    const bool occupied = tree->isNodeOccupied(*it);
    for (int dz = 0; dz < span; ++dz)
      for (int dy = 0; dy < span; ++dy)
        for (int dx = 0; dx < span; ++dx)
          theirs[VoxelKey{uint16_t(base[0] + dx), uint16_t(base[1] + dy), uint16_t(base[2] + dz)}.Pack()] = occupied;
  }
  size_t same = 0, only_ours = 0, total_ours = 0;
  ours->store().ForEachKnown([&](const VoxelKey& k, float) {
    ++total_ours;
    const auto it = theirs.find(k.Pack());
    if (it == theirs.end()) {
      ++only_ours;
      return;
    }
    if (it->second == (ours->State(k) == VoxelState::kOccupied)) ++same;
  });
  const size_t union_size = theirs.size() + only_ours;
  const double agreement = union_size ? double(same) / double(union_size) : 1.0;
  result.agree = agreement >= 0.999;
  uint64_t occupied = 0, free = 0;
  ours->CountStates(&occupied, &free);
  std::ostringstream detail;
  detail.precision(4);
  detail << std::fixed << 100.0 * agreement << " % of " << union_size << " voxels agree (" << occupied << " occupied, "
         << free << " free); " << cloud.size() << " points; " << ours->objects().size() << " objects labelled";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("map.integrate_640x480", "one prof_office capture into an empty 5 cm map: ours vs OcTree::insertPointCloud(lazy_eval, discretize)", Run);

}  // namespace save::planner
