#include "server/map/semantic_map.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "server/map/key_set.h"
#include "server/map/octree_io.h"
#include "server/api/map_messages.h"
#include "sim/simulator.h"
#include "tests/support/sim_capture.h"
#include "sim/world/world_loader.h"

namespace save::planner {
namespace {

constexpr uint16_t k0 = 32768;   // the key of [0, 0.05) at 5 cm

LabelledCloud Cloud(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& points,
                    const std::vector<uint32_t>& ids, double sim_time = 0.0) {
  LabelledCloud c;
  c.p_WS = origin;
  c.sim_time_s = sim_time;
  for (size_t i = 0; i < points.size(); ++i) {
    c.xyz_W.insert(c.xyz_W.end(), {points[i].x(), points[i].y(), points[i].z()});
    c.instance_ids.push_back(ids[i]);
    if (ids[i] != 0) c.classes[ids[i]] = "class" + std::to_string(ids[i]);   // every id needs a class
  }
  return c;
}

void Integrate(SemanticMap& map, const LabelledCloud& cloud, IntegrationResult* result = nullptr) {
  IntegrationResult r;
  std::string error;
  size_t bad = 0;
  ASSERT_TRUE(map.Integrate(cloud, &r, &error, &bad)) << error;
  if (result) *result = r;
}

TEST(SemanticMapTest, OneRayFreesTheVoxelsBeforeItsEndAndOccupiesTheEnd) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  // From the centre of voxel (k0, k0, k0) to the centre of the voxel 10 steps along +x.
  IntegrationResult r;
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{0.525f, 0.025f, 0.025f}}, {3}), &r);
  EXPECT_EQ(r.points_integrated, 1u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(map.State({uint16_t(k0 + i), k0, k0}), VoxelState::kFree) << i;
    // One miss: log(0.4 / 0.6) = -0.405465.
    EXPECT_NEAR(map.LogOdds({uint16_t(k0 + i), k0, k0}), -0.405465, 1e-5);
  }
  EXPECT_EQ(map.State({uint16_t(k0 + 10), k0, k0}), VoxelState::kOccupied);
  EXPECT_NEAR(map.LogOdds({uint16_t(k0 + 10), k0, k0}), 0.847298, 1e-5);   // log(0.7 / 0.3)
  EXPECT_EQ(map.State({uint16_t(k0 + 11), k0, k0}), VoxelState::kUnknown);
  EXPECT_EQ(map.State({k0, uint16_t(k0 + 1), k0}), VoxelState::kUnknown);
  EXPECT_EQ(r.voxels_changed, 11u);
  uint64_t occupied, free;
  map.CountStates(&occupied, &free);
  EXPECT_EQ(occupied, 1u);
  EXPECT_EQ(free, 10u);
  EXPECT_EQ(map.Label({uint16_t(k0 + 10), k0, k0}), 3u);
}

TEST(SemanticMapTest, RaysBeyondMaxRangeClearUpToItAndMarkNoEndpoint) {
  SensorModel sensor;
  sensor.max_range_m = 1.0;
  SemanticMap map(0.05, sensor, NavGridConfig{});
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{3.025f, 0.025f, 0.025f}}, {3}));
  uint64_t occupied, free;
  map.CountStates(&occupied, &free);
  EXPECT_EQ(occupied, 0u);
  // The ray ends at 1.025 m, inside voxel k0 + 20: the 20 voxels before it are free.
  EXPECT_EQ(free, 20u);
  EXPECT_EQ(map.State({uint16_t(k0 + 19), k0, k0}), VoxelState::kFree);
  EXPECT_EQ(map.State({uint16_t(k0 + 20), k0, k0}), VoxelState::kUnknown);
  EXPECT_TRUE(map.objects().empty());   // no endpoint, no label
}

TEST(SemanticMapTest, RepeatedHitsClampAndOccupiedWinsWithinOneCloud) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  // Two rays: one ends in voxel k0 + 5, the other passes through it to k0 + 10.
  const auto cloud = Cloud({0.025, 0.025, 0.025}, {{0.275f, 0.025f, 0.025f}, {0.525f, 0.025f, 0.025f}}, {1, 2});
  Integrate(map, cloud);
  EXPECT_EQ(map.State({uint16_t(k0 + 5), k0, k0}), VoxelState::kOccupied);
  for (int i = 0; i < 10; ++i) Integrate(map, cloud);
  // Clamped at log(0.97 / 0.03) = 3.476099.
  EXPECT_NEAR(map.LogOdds({uint16_t(k0 + 10), k0, k0}), 3.476099, 1e-5);
  // The origin's voxel, missed 11 times: clamped at log(0.12 / 0.88) = -1.992430.
  EXPECT_NEAR(map.LogOdds({k0, k0, k0}), -1.992430, 1e-5);
}

TEST(SemanticMapTest, AVoxelHitByTwoObjectsTakesTheMajority) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const Eigen::Vector3f p(0.51f, 0.01f, 0.01f), q(0.52f, 0.02f, 0.03f);   // both in voxel (k0 + 10, k0, k0)
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {p, p, p, q, q}, {5, 5, 5, 7, 7}));
  EXPECT_EQ(map.Label({uint16_t(k0 + 10), k0, k0}), 5u);
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {q, q, q, q}, {7, 7, 7, 7}));
  EXPECT_EQ(map.Label({uint16_t(k0 + 10), k0, k0}), 7u);   // 6 votes against 3
  const auto& objects = map.objects();
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects.at(7).occupied_voxels, 1u);
  EXPECT_EQ(objects.at(5).occupied_voxels, 0u);   // seen, but it owns no voxel now
  EXPECT_EQ(objects.at(7).captures_seen, 2u);
  EXPECT_EQ(objects.at(5).captures_seen, 1u);
}

TEST(SemanticMapTest, AVoxelsHitBoxHoldsWhereItsPointsEndedAndResumesOrIsRefused) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const VoxelKey voxel{uint16_t(k0 + 10), k0, k0};   // x [0.50, 0.55), y and z [0, 0.05)
  const Eigen::Vector3f p(0.51f, 0.01f, 0.01f), q(0.52f, 0.02f, 0.03f);
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {p, q, q}, {5, 7, 7}));
  const LabelVotes& votes = map.labels().at(voxel.Pack());
  ASSERT_FALSE(votes.hits.empty());
  EXPECT_EQ(votes.hits.lo[0], 0.51f);
  EXPECT_EQ(votes.hits.lo[1], 0.01f);
  EXPECT_EQ(votes.hits.lo[2], 0.01f);
  EXPECT_EQ(votes.hits.hi[0], 0.52f);
  EXPECT_EQ(votes.hits.hi[1], 0.02f);
  EXPECT_EQ(votes.hits.hi[2], 0.03f);
  // A later cloud grows it: a point at (0.545, 0.045, 0.002).
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {Eigen::Vector3f(0.545f, 0.045f, 0.002f)}, {7}));
  EXPECT_EQ(map.labels().at(voxel.Pack()).hits.lo[2], 0.002f);
  EXPECT_EQ(map.labels().at(voxel.Pack()).hits.hi[0], 0.545f);
  EXPECT_EQ(map.labels().at(voxel.Pack()).hits.hi[1], 0.045f);
  EXPECT_EQ(map.labels().at(voxel.Pack()).hits.lo[0], 0.51f);

  // The semantic layer carries it; a box that is not 6 finite values inside the voxel is
  // refused, with the field named.
  const v1::SemanticLayer layer = ToSemanticLayer(map);
  ASSERT_EQ(layer.voxels_size(), 1);
  ASSERT_EQ(layer.voxels(0).hit_box_size(), 6);
  EXPECT_EQ(layer.voxels(0).hit_box(3), 0.545f);
  const auto restore = [](const v1::SemanticLayer& l, std::string* error) {
    SemanticMap resumed(0.05, SensorModel{}, NavGridConfig{});
    return RestoreSemanticLayer(l, &resumed, error);
  };
  std::string error;
  EXPECT_TRUE(restore(layer, &error)) << error;
  v1::SemanticLayer five = layer;
  five.mutable_voxels(0)->mutable_hit_box()->RemoveLast();
  v1::SemanticLayer outside = layer;
  outside.mutable_voxels(0)->set_hit_box(3, 0.56f);   // past the voxel's x = 0.55 face
  v1::SemanticLayer inverted = layer;
  inverted.mutable_voxels(0)->set_hit_box(0, 0.549f);   // min x above max x (0.545)
  v1::SemanticLayer nan = layer;
  nan.mutable_voxels(0)->set_hit_box(1, std::numeric_limits<float>::quiet_NaN());
  for (const v1::SemanticLayer* bad : {&five, &outside, &inverted, &nan}) {
    error.clear();
    EXPECT_FALSE(restore(*bad, &error));
    EXPECT_NE(error.find("hit_box"), std::string::npos) << error;
  }
  // A layer without boxes (an older export) resumes, the voxels without one.
  v1::SemanticLayer none = layer;
  none.mutable_voxels(0)->clear_hit_box();
  SemanticMap resumed(0.05, SensorModel{}, NavGridConfig{});
  ASSERT_TRUE(RestoreSemanticLayer(none, &resumed, &error)) << error;
  EXPECT_TRUE(resumed.labels().at(voxel.Pack()).hits.empty());
}

TEST(SemanticMapTest, RegistryBoxesCentroidsAndTimes) {
  SemanticMap map(0.1, SensorModel{}, NavGridConfig{});
  // Object 4: points in voxels x 1.0-1.1 and 1.2-1.3 (at 10 cm), y and z in [0, 0.1).
  LabelledCloud first = Cloud({0.05, 0.05, 0.05}, {{1.05f, 0.05f, 0.05f}, {1.25f, 0.05f, 0.05f}}, {4, 4}, 2.0);
  first.classes[4] = "chair";
  IntegrationResult r;
  Integrate(map, first, &r);
  ASSERT_EQ(r.new_objects, std::vector<uint32_t>{4});
  LabelledCloud second = Cloud({0.05, 0.05, 0.05}, {{1.05f, 0.05f, 0.05f}}, {4}, 5.0);
  second.classes[4] = "chair";
  Integrate(map, second);
  const ObjectRecord& o = map.objects().at(4);
  EXPECT_EQ(o.class_name, "chair");
  EXPECT_EQ(o.occupied_voxels, 2u);
  EXPECT_NEAR(o.box_min.x(), 1.0, 1e-9);
  EXPECT_NEAR(o.box_max.x(), 1.3, 1e-9);
  EXPECT_NEAR(o.box_min.y(), 0.0, 1e-9);
  EXPECT_NEAR(o.box_max.z(), 0.1, 1e-9);
  EXPECT_NEAR(o.Centroid().x(), (1.05 + 1.25 + 1.05) / 3, 1e-6);
  EXPECT_EQ(o.point_count, 3u);
  EXPECT_EQ(o.captures_seen, 2u);
  EXPECT_EQ(o.first_seen_s, 2.0);
  EXPECT_EQ(o.last_seen_s, 5.0);
  const auto voxels = map.ObjectVoxels(4);
  ASSERT_EQ(voxels.size(), 2u);
  EXPECT_EQ(voxels[0].x, 32768 + 10);
}

TEST(SemanticMapTest, NanPointsAreSkippedAndOffMapPointsRejectTheCloudUnchanged) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  IntegrationResult r;
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{0.525f, 0.025f, 0.025f}, {nan, 0.0f, 0.0f}}, {1, 1}), &r);
  EXPECT_EQ(r.points_skipped, 1u);
  EXPECT_EQ(r.points_integrated, 1u);
  const uint64_t before = map.Checksum();
  // 3 m from a sensor placed near the key range's edge (1638.4 m at 5 cm): off the map.
  SensorModel sensor;
  std::string error;
  size_t bad = 0;
  LabelledCloud off = Cloud({1637.0, 0.0, 0.0}, {{1.0f, 0.0f, 0.0f}, {1640.0f, 0.0f, 0.0f}}, {0, 0});
  EXPECT_FALSE(map.Integrate(off, &r, &error, &bad));
  EXPECT_EQ(bad, 1u);
  EXPECT_NE(error.find("point 1"), std::string::npos);
  EXPECT_EQ(map.Checksum(), before);
  EXPECT_EQ(map.scans_integrated(), 1u);
}

/* A capture of unit_room from the simulator library. */
LabelledCloud SimCapture(const std::string& world, const Pose2D& pose) {
  return testing::CaptureInWorld(std::string(SAVE_WORLDS_DIR) + "/" + world + ".yaml", pose);
}

/* Inserts `cloud` into an OcTree the way SemanticMap integrates (discretized, the same
   clamping) and compares every voxel's log-odds with `ours`. */
void ExpectSameAsOctomap(const SemanticMap& ours, const LabelledCloud& cloud, double resolution, double max_range,
                         size_t min_voxels) {
  octomap::OcTree tree(resolution);
  tree.setClampingThresMin(0.12);
  tree.setClampingThresMax(0.97);
  octomap::Pointcloud points;
  for (size_t i = 0; i < cloud.size(); ++i) points.push_back(cloud.xyz_W[3 * i], cloud.xyz_W[3 * i + 1], cloud.xyz_W[3 * i + 2]);
  tree.insertPointCloud(points, octomap::point3d(float(cloud.p_WS.x()), float(cloud.p_WS.y()), float(cloud.p_WS.z())),
                        max_range, false, true);
  size_t theirs = 0, mismatches = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey base = it.getIndexKey();
    const int span = 1 << (16 - it.getDepth());
    for (int dz = 0; dz < span; ++dz)
      for (int dy = 0; dy < span; ++dy)
        for (int dx = 0; dx < span; ++dx) {
          ++theirs;
          const float v = ours.LogOdds({uint16_t(base[0] + dx), uint16_t(base[1] + dy), uint16_t(base[2] + dz)});
          if (std::isnan(v) || std::abs(v - it->getLogOdds()) > 1e-6f) ++mismatches;
        }
  }
  uint64_t occupied, free;
  ours.CountStates(&occupied, &free);
  EXPECT_GT(theirs, min_voxels);
  EXPECT_EQ(occupied + free, theirs);   // the same voxels are known...
  EXPECT_EQ(mismatches, 0u);            // ...with the same log-odds
}

TEST(SemanticMapTest, MatchesOctomapsDiscretizedInsertionVoxelForVoxel) {
  const LabelledCloud cloud = SimCapture("unit_room", {0.3, -0.2, 0.4});
  SemanticMap ours(0.05, SensorModel{}, NavGridConfig{});
  Integrate(ours, cloud);
  ExpectSameAsOctomap(ours, cloud, 0.05, 5.0, 10000);
}

TEST(SemanticMapTest, ExportsOctomapFilesThatOctomapAndItsToolsRead) {
  const LabelledCloud cloud = SimCapture("unit_room", {});
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  Integrate(map, cloud);
  const std::string ot = ExportOctree(map, OctreeFormat::kFull);
  std::istringstream in(ot);
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  ASSERT_NE(tree, nullptr);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.05);
  size_t checked = 0;
  map.store().ForEachKnown([&](const VoxelKey& k, float v) {
    const octomap::OcTreeNode* node = tree->search(octomap::OcTreeKey(k.x, k.y, k.z));
    ASSERT_NE(node, nullptr);
    EXPECT_FLOAT_EQ(node->getLogOdds(), v);
    ++checked;
  });
  EXPECT_GT(checked, 1000u);

  const std::string bt = ExportOctree(map, OctreeFormat::kBinary);
  octomap::OcTree binary(0.05);
  std::istringstream bt_in(bt);
  ASSERT_TRUE(binary.readBinary(bt_in));
  uint64_t occupied, free;
  map.CountStates(&occupied, &free);
  size_t occupied_leaves = 0;
  for (auto it = binary.begin_leafs(), end = binary.end_leafs(); it != end; ++it) {
    if (binary.isNodeOccupied(*it)) occupied_leaves += size_t{1} << (3 * (16 - it.getDepth()));
  }
  EXPECT_EQ(occupied_leaves, occupied);

  // Debian's octomap-tools read them too: convert_octree turns the .bt into a .ot.
  const std::string base = ::testing::TempDir() + "/export_test_" + std::to_string(::getpid());   // concurrent runs
  std::ofstream(base + ".bt", std::ios::binary) << bt;
  const std::string command = "convert_octree " + base + ".bt " + base + "_converted.ot > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
  std::ifstream converted(base + "_converted.ot", std::ios::binary);
  std::unique_ptr<octomap::AbstractOcTree> again(octomap::AbstractOcTree::read(converted));
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->getTreeType(), "OcTree");
}

TEST(SemanticMapTest, ExportThenImportGivesAnIdenticalMapAndRegistry) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  Integrate(map, SimCapture("prof_office", {}));
  Integrate(map, SimCapture("prof_office", {0.5, -0.6, -0.8}));
  ASSERT_GT(map.objects().size(), 2u);
  const std::string ot = ExportOctree(map, OctreeFormat::kFull);
  const std::string layer = ToSemanticLayer(map).SerializeAsString();

  SemanticMap resumed(0.05, SensorModel{}, NavGridConfig{});
  std::string error;
  ASSERT_TRUE(ImportOctree(ot, &resumed, &error)) << error;
  v1::SemanticLayer parsed;
  ASSERT_TRUE(parsed.ParseFromString(layer));
  ASSERT_TRUE(RestoreSemanticLayer(parsed, &resumed, &error)) << error;
  EXPECT_EQ(resumed.Checksum(), map.Checksum());
  ASSERT_EQ(resumed.objects().size(), map.objects().size());
  for (const auto& [id, o] : map.objects()) {
    const ObjectRecord& r = resumed.objects().at(id);
    EXPECT_EQ(r.class_name, o.class_name);
    EXPECT_EQ(r.occupied_voxels, o.occupied_voxels);
    EXPECT_EQ(r.box_min, o.box_min);
    EXPECT_EQ(r.box_max, o.box_max);
    EXPECT_EQ(r.Centroid(), o.Centroid());
  }
  // A map of another resolution does not take it.
  SemanticMap coarse(0.1, SensorModel{}, NavGridConfig{});
  EXPECT_FALSE(ImportOctree(ot, &coarse, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos);
  EXPECT_FALSE(ImportOctree("not a map", &coarse, &error));
}

/* Exports a map (.ot and semantic layer), resumes them into a map of the same settings
   and exports that: every export must resume, and give the same bytes again. */
void ExpectExportResumesByteForByte(const SemanticMap& map, double resolution, const SensorModel& sensor,
                                    const std::string& what) {
  const std::string ot = ExportOctree(map, OctreeFormat::kFull);
  const std::string bt = ExportOctree(map, OctreeFormat::kBinary);
  const std::string layer = ToSemanticLayer(map).SerializeAsString();
  SemanticMap resumed(resolution, sensor, NavGridConfig{});
  std::string error;
  ASSERT_TRUE(ImportOctree(ot, &resumed, &error)) << what << ": " << error;
  v1::SemanticLayer parsed;
  ASSERT_TRUE(parsed.ParseFromString(layer)) << what;
  ASSERT_TRUE(RestoreSemanticLayer(parsed, &resumed, &error)) << what << ": " << error;
  EXPECT_EQ(resumed.Checksum(), map.Checksum()) << what;
  EXPECT_TRUE(ExportOctree(resumed, OctreeFormat::kFull) == ot) << what;
  EXPECT_TRUE(ExportOctree(resumed, OctreeFormat::kBinary) == bt) << what;
  EXPECT_TRUE(ToSemanticLayer(resumed).SerializeAsString() == layer) << what;
}

TEST(SemanticMapTest, EveryExportResumesAndExportsAgainByteForByte) {
  // Varied sessions: real captures of two worlds from several poses, thinned at random and
  // relabelled with many ids (more than a voxel's four vote slots), NaN points, rays beyond
  // range, other sensor models and resolutions, and an empty map.
  const std::vector<std::pair<std::string, Pose2D>> views = {
      {"prof_office", {}}, {"prof_office", {0.5, -0.6, -0.8}}, {"apartment_4", {}}, {"apartment_4", {0.4, 0.3, 2.0}}};
  std::vector<LabelledCloud> clouds;
  for (const auto& [world, pose] : views) clouds.push_back(SimCapture(world, pose));
  std::mt19937 rng(7);
  for (int variant = 0; variant < 8; ++variant) {
    const double resolution = variant % 3 == 2 ? 0.1 : 0.05;
    SensorModel sensor;
    if (variant % 2 == 1) {
      sensor.prob_hit = 0.65 + 0.01 * variant;
      sensor.prob_miss = 0.45;
      sensor.free_threshold = 0.4;
    }
    SemanticMap map(resolution, sensor, NavGridConfig{});
    const int scans = variant == 0 ? 0 : 1 + variant % 4;
    for (int k = 0; k < scans; ++k) {
      LabelledCloud cloud = clouds[(variant + k) % clouds.size()];
      std::uniform_real_distribution<double> u(0.0, 1.0);
      LabelledCloud thinned = cloud;
      thinned.xyz_W.clear();
      thinned.instance_ids.clear();
      for (size_t i = 0; i < cloud.size(); ++i) {
        if (u(rng) < 0.3) continue;
        float x = cloud.xyz_W[3 * i], y = cloud.xyz_W[3 * i + 1], z = cloud.xyz_W[3 * i + 2];
        if (u(rng) < 0.01) x = std::numeric_limits<float>::quiet_NaN();
        thinned.xyz_W.insert(thinned.xyz_W.end(), {x, y, z});
        uint32_t id = cloud.instance_ids[i];
        if (variant >= 4 && u(rng) < 0.2) id = 1 + static_cast<uint32_t>(u(rng) * 40);   // many ids per voxel
        thinned.instance_ids.push_back(id);
        if (id != 0 && !thinned.classes.count(id)) thinned.classes[id] = "class-" + std::to_string(id % 7);
      }
      thinned.sim_time_s = 1.5 * k;
      Integrate(map, thinned);
    }
    ExpectExportResumesByteForByte(map, resolution, sensor, "variant " + std::to_string(variant));
  }
}

TEST(KeySetTest, GrowsPastItsSizeKeepingNumbersAndEmptiesOnReset) {
  KeySet fresh;   // no Reset yet: the first insertion sizes it, and it grows from there
  EXPECT_FALSE(fresh.Contains(42));
  for (uint64_t k = 0; k < 5000; ++k) EXPECT_EQ(fresh.Insert(k * 31, static_cast<uint32_t>(k)), k);
  for (uint64_t k = 0; k < 5000; ++k) ASSERT_TRUE(fresh.Contains(k * 31)) << k;
  KeySet set;
  set.Reset(100000);   // a large table first: later small resets must not probe all of it
  for (uint64_t k = 0; k < 1000; ++k) EXPECT_EQ(set.Insert(k * 7919, static_cast<uint32_t>(k)), k);
  set.Reset(10);       // 1024 slots probed: 50,000 keys make it double seven times, to 131,072
  EXPECT_FALSE(set.Contains(7919));
  for (uint64_t k = 0; k < 50000; ++k) EXPECT_EQ(set.Insert(k * 7919, static_cast<uint32_t>(k)), k);
  for (uint64_t k = 0; k < 50000; ++k) {
    ASSERT_TRUE(set.Contains(k * 7919)) << k;
    ASSERT_EQ(set.Insert(k * 7919, 123456u), k) << k;   // already there: its first number
  }
  EXPECT_FALSE(set.Contains(50000 * 7919));
  set.Reset(1);
  for (uint64_t k = 0; k < 50000; k += 997) EXPECT_FALSE(set.Contains(k * 7919)) << k;
}

/* The navigation tests' scans: floor points every centimetre along x from x0 to x1 at
   y (label 0), then `extra` points with label `id`, seen from (0.025, 0.025, 0.6). */
void IntegrateFloorAnd(SemanticMap& map, float x0, float x1, float y, const std::vector<Eigen::Vector3f>& extra,
                       uint32_t id) {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint32_t> ids;
  for (float x = x0; x < x1; x += 0.01f) {
    points.emplace_back(x, y, 0.0f);
    ids.push_back(0);
  }
  points.insert(points.end(), extra.begin(), extra.end());
  ids.insert(ids.end(), extra.size(), id);
  Integrate(map, Cloud({0.025, 0.025, 0.6}, points, ids));
}

TEST(NavGridTest, FloorSeenIsFreeObstaclesBlockWithinTheRadius) {
  NavGridConfig nav;
  nav.band_max_m = 0.7;
  nav.inflation_radius_m = 0.2;
  SemanticMap map(0.05, SensorModel{}, nav);
  // From 0.6 m up: floor points at z = 0 along x (1.0 - 2.0 m) and one obstacle point
  // at (1.5, 0.5, 0.3).
  IntegrateFloorAnd(map, 1.0f, 2.0f, 0.01f, {{1.525f, 0.525f, 0.325f}}, 9);
  const NavGrid& grid = map.nav_grid();
  const uint16_t y0 = 32768;
  EXPECT_EQ(grid.State(32768 + 30, y0), CellState::kFree);          // x 1.50-1.55: floor seen
  EXPECT_EQ(grid.State(32768 + 30, y0 + 10), CellState::kOccupied);  // the obstacle's column
  EXPECT_TRUE(grid.Blocked(32768 + 30, y0 + 10));
  EXPECT_TRUE(grid.Blocked(32768 + 30, y0 + 6));    // 4 cells = 0.20 m from it: within the radius
  EXPECT_FALSE(grid.Blocked(32768 + 30, y0 + 5));   // 5 cells = 0.25 m: outside
  EXPECT_EQ(grid.State(32768 - 40, y0), CellState::kUnknown);
}

TEST(NavGridTest, PassableMarksAWindowAsStateAndBlockedAnswerCellByCell) {
  NavGridConfig nav;
  nav.inflation_radius_m = 0.2;
  SemanticMap map(0.05, SensorModel{}, nav);
  // The same floor and obstacle as above: floor along x 1.0-2.0 m (keys +20..+39) at
  // y key +0, the obstacle at (+30, +10) blocking 4 cells around it.
  IntegrateFloorAnd(map, 1.0f, 2.0f, 0.01f, {{1.525f, 0.525f, 0.325f}}, 9);
  const NavGrid& grid = map.nav_grid();
  // A window across tile edges (tiles are 64 cells: key 32768 starts one) and past what is known.
  const uint16_t x0 = 32768 - 5, y0 = 32768 - 3;
  const int width = 80, height = 20;
  for (const bool unknown_is_obstacle : {false, true}) {
    std::vector<uint8_t> marks;
    grid.Passable(x0, y0, width, height, unknown_is_obstacle, &marks);
    ASSERT_EQ(marks.size(), size_t(width * height));
    int passable = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const uint16_t kx = uint16_t(x0 + x), ky = uint16_t(y0 + y);
        const bool expected =
            !grid.Blocked(kx, ky) && !(unknown_is_obstacle && grid.State(kx, ky) == CellState::kUnknown);
        ASSERT_EQ(marks[size_t(y * width + x)], expected ? 1 : 0) << kx << ", " << ky << " " << unknown_is_obstacle;
        passable += expected;
      }
    }
    if (!unknown_is_obstacle) {
      // All but the obstacle's disk of radius 4 cells: the 49 cells within 0.2 m of it.
      EXPECT_EQ(passable, width * height - 49);
    } else {
      // Only cells seen free: the floor's 20 (none within 0.2 m of the obstacle 10 cells
      // away) and the few just before it whose floor voxels the rays crossed.
      for (int x = 20; x < 40; ++x) EXPECT_EQ(marks[size_t(3 * width + 5 + x)], 1) << x;
      EXPECT_GE(passable, 20);
      EXPECT_LE(passable, 25);
    }
  }
}

TEST(NavGridTest, AVoxelWhoseBottomIsAtTheRobotsTopDoesNotBlock) {
  NavGridConfig nav;
  nav.band_max_m = 0.7;   // the robot's height, on a voxel boundary at 5 cm
  SemanticMap map(0.05, SensorModel{}, nav);
  // Floor seen along x 1.0-2.0 m; a desk top's underside at 0.727 m over x 1.5-1.55 m (the
  // voxel [0.70, 0.75)) and an apron at 0.69 m over x 1.8-1.85 m (the voxel [0.65, 0.70)).
  IntegrateFloorAnd(map, 1.0f, 2.0f, 0.01f, {{1.525f, 0.025f, 0.727f}, {1.825f, 0.025f, 0.69f}}, 7);
  const NavGrid& grid = map.nav_grid();
  const uint16_t y0 = 32768;
  EXPECT_EQ(grid.State(32768 + 30, y0), CellState::kFree);       // under the top: the robot fits
  EXPECT_EQ(grid.State(32768 + 36, y0), CellState::kOccupied);   // the apron reaches into the band
  // At 3 cm the 0.7 m top falls inside the voxel [0.69, 0.72): a point at 0.71 m in it
  // blocks, one at 0.725 m in [0.72, 0.75) does not.
  SemanticMap fine(0.03, SensorModel{}, nav);
  // x keys 50 and 60.
  IntegrateFloorAnd(fine, 0.9f, 2.0f, 0.015f, {{1.515f, 0.015f, 0.71f}, {1.815f, 0.015f, 0.725f}}, 7);
  EXPECT_EQ(fine.nav_grid().State(32768 + 50, y0), CellState::kOccupied);
  EXPECT_EQ(fine.nav_grid().State(32768 + 60, y0), CellState::kFree);
}

TEST(NavGridTest, ABumpBlocksAroundTheCellAheadForGoodAndLeavesTheVoxelsAlone) {
  NavGridConfig nav;
  nav.inflation_radius_m = 0.2;
  SemanticMap map(0.05, SensorModel{}, nav);
  const NavGrid& grid = map.nav_grid();
  // The robot at (1.0, 0.0) facing +y: the cell 0.2 + 0.05 m ahead holds y = 0.25, key
  // 32768 + 5; x = 1.0 is key 32768 + 20.
  const uint16_t kx = 32768 + 20, ky = 32768 + 5;
  EXPECT_FALSE(grid.Blocked(kx, ky));
  ASSERT_TRUE(map.MarkBump(1.0, 0.0, M_PI / 2));
  EXPECT_TRUE(grid.Bumped(kx, ky));
  EXPECT_FALSE(map.MarkBump(1.0, 0.0, M_PI / 2));   // bumped already
  EXPECT_TRUE(grid.Blocked(kx, ky));
  EXPECT_TRUE(grid.Blocked(kx, ky + 4));    // 0.20 m beyond it: within the radius
  EXPECT_FALSE(grid.Blocked(kx, ky + 5));   // 0.25 m: outside
  EXPECT_TRUE(grid.Blocked(kx, ky - 4));    // 0.20 m back towards the robot, at y = 0.05
  EXPECT_FALSE(grid.Blocked(kx, ky - 5));   // the robot's own cell stays open
  EXPECT_EQ(grid.State(kx, ky), CellState::kUnknown);   // the map's view of the cell is unchanged
  uint64_t occupied = 0, free = 0;
  map.CountStates(&occupied, &free);
  EXPECT_EQ(occupied + free, 0u);
  // The cell turning occupied and free again leaves the bump's block in place.
  std::vector<Eigen::Vector3f> points = {{1.025f, 0.275f, 0.3f}};
  Integrate(map, Cloud({1.025, -0.475, 0.3}, points, {0}));
  EXPECT_EQ(grid.State(kx, ky), CellState::kOccupied);
  for (int i = 0; i < 10; ++i) Integrate(map, Cloud({1.025, -0.475, 0.3}, {{1.025f, 1.275f, 0.3f}}, {0}));
  EXPECT_NE(grid.State(kx, ky), CellState::kOccupied);
  EXPECT_TRUE(grid.Blocked(kx, ky + 4));
}

}  // namespace
}  // namespace save::planner

namespace save::planner {
namespace {

TEST(SemanticMapLimitsTest, ACraftedTinyOctreeThatExpandsToTrillionsIsRefused) {
  // A .bt root with eight free leaves at depth 1: each stands for 32768^3 voxels.
  const std::string bt = std::string("# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.05\ndata\n") + "\x55\x55";
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  std::string error;
  EXPECT_FALSE(ImportOctree(bt, &map, &error));
  EXPECT_NE(error.find("expands to more than"), std::string::npos) << error;
  EXPECT_EQ(map.store().num_blocks(), 0u);
}

TEST(SemanticMapLimitsTest, CloudsTooWideForTheByteGridMarkInHashSetsWithTheSameResult) {
  // At 1 cm a 10 m range spans 2000^3 voxels, far beyond the 16 MB byte grid.
  SensorModel sensor;
  sensor.max_range_m = 10.0;
  SemanticMap ours(0.01, sensor, NavGridConfig{});
  LabelledCloud cloud;
  cloud.p_WS = {0.005, 0.005, 0.6};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-6.0f, 6.0f);
  for (int i = 0; i < 300; ++i) {
    cloud.xyz_W.insert(cloud.xyz_W.end(), {u(rng), u(rng), std::abs(u(rng)) / 3});
    cloud.instance_ids.push_back(1 + i % 3);
  }
  cloud.classes = {{1, "a"}, {2, "b"}, {3, "c"}};
  IntegrationResult r;
  std::string error;
  size_t bad = 0;
  ASSERT_TRUE(ours.Integrate(cloud, &r, &error, &bad)) << error;
  ExpectSameAsOctomap(ours, cloud, 0.01, 10.0, 50000);
}

TEST(SemanticMapLimitsTest, CloudsFarApartCostTilesNotTheAreaBetween) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  for (const double x : {-400.0, 400.0}) {
    LabelledCloud cloud;
    cloud.p_WS = {x, x, 0.6};
    cloud.xyz_W = {float(x + 1.0), float(x), 0.0f, float(x + 1.0), float(x + 0.3), 0.3f};
    cloud.instance_ids = {0, 5};
    cloud.classes[5] = "chair";
    IntegrationResult r;
    std::string error;
    size_t bad = 0;
    ASSERT_TRUE(map.Integrate(cloud, &r, &error, &bad)) << error;
  }
  EXPECT_LT(map.memory_bytes(), size_t{4} << 20);   // a dense grid over the 800 m gap would be 256 M cells
}

TEST(SemanticMapTest, TheEndpointGuardSparesTheVoxelsNextToARaysEnd) {
  SensorModel guarded;
  guarded.endpoint_guard_voxels = 1;
  SemanticMap map(0.05, guarded, NavGridConfig{});
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{0.525f, 0.025f, 0.025f}}, {3}));
  for (int i = 0; i < 9; ++i) EXPECT_EQ(map.State({uint16_t(k0 + i), k0, k0}), VoxelState::kFree) << i;
  EXPECT_EQ(map.State({uint16_t(k0 + 9), k0, k0}), VoxelState::kUnknown);   // next to the end: spared
  EXPECT_EQ(map.State({uint16_t(k0 + 10), k0, k0}), VoxelState::kOccupied);
  // A ray past it that ends farther on clears it: the guard is each ray's own.
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{1.025f, 0.025f, 0.025f}}, {0}));
  EXPECT_EQ(map.State({uint16_t(k0 + 9), k0, k0}), VoxelState::kFree);
}

TEST(SemanticMapTest, AnObjectsOccupiedVoxelTakesTheLabelledMiss) {
  SensorModel sticky;
  sticky.labelled_prob_miss = 0.49;
  ASSERT_TRUE([&] { FieldError e; return sticky.IsValid(&e); }());
  SemanticMap map(0.05, sticky, NavGridConfig{});
  // Voxel k0 + 10 hit by object 3, voxel k0 + 10 one row over (y + 1) hit by the background.
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{0.525f, 0.025f, 0.025f}}, {3}));
  Integrate(map, Cloud({0.025, 0.075, 0.025}, {{0.525f, 0.075f, 0.025f}}, {0}));
  // Rays through both, ending two voxels farther.
  Integrate(map, Cloud({0.025, 0.025, 0.025}, {{0.625f, 0.025f, 0.025f}}, {0}));
  Integrate(map, Cloud({0.025, 0.075, 0.025}, {{0.625f, 0.075f, 0.025f}}, {0}));
  // log(0.7/0.3) + log(0.49/0.51) = 0.847298 - 0.040005; the background's takes 0.4's -0.405465.
  EXPECT_NEAR(map.LogOdds({uint16_t(k0 + 10), k0, k0}), 0.807293, 1e-5);
  EXPECT_NEAR(map.LogOdds({uint16_t(k0 + 10), uint16_t(k0 + 1), k0}), 0.441833, 1e-5);
  // Free voxels take the ordinary miss: two of them.
  EXPECT_NEAR(map.LogOdds({uint16_t(k0 + 5), k0, k0}), -0.810930, 1e-5);
  SensorModel bad = sticky;
  bad.labelled_prob_miss = 0.1;   // under clamp_min 0.12
  FieldError e;
  EXPECT_FALSE(bad.IsValid(&e));
  EXPECT_EQ(e.field, "sensor_model.labelled_prob_miss");
  bad = sticky;
  bad.endpoint_guard_voxels = 4;
  EXPECT_FALSE(bad.IsValid(&e));
  EXPECT_EQ(e.field, "sensor_model.endpoint_guard_voxels");
}

}  // namespace
}  // namespace save::planner
