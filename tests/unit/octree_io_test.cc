#include "server/map/octree_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include "tests/support/sim_capture.h"

namespace save::planner {
namespace {

/* A .ot header counting `size` nodes. */
std::string OtHeader(int size) {
  return "# Octomap OcTree file\n# (feel free to add / change comments, but leave the first line as it is!)\n"
         "id OcTree\nsize " + std::to_string(size) + "\nres 0.05\ndata\n";
}
const std::string kOtHeader = OtHeader(1);
const std::string kBtHeader = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.05\ndata\n";

std::string Float(float v) {
  std::string s(4, '\0');
  std::memcpy(s.data(), &v, 4);
  return s;
}

/* .ot nodes from the root down to one leaf at `depth` with log-odds `value`, each inner
   node with child 0 only: depth + 1 nodes. */
std::string Chain(int depth, float value) {
  std::string nodes;
  for (int d = 0; d < depth; ++d) nodes += Float(0.5f) + '\x01';
  return nodes + Float(value) + '\x00';
}

/* Every voxel a parsed file expands to, with its log-odds. */
std::map<uint64_t, float> Expand(const ParsedOctree& parsed) {
  std::map<uint64_t, float> voxels;
  for (const OctreeLeaf& leaf : parsed.leaves) {
    const int span = 1 << (16 - leaf.depth);
    for (int dz = 0; dz < span; ++dz)
      for (int dy = 0; dy < span; ++dy)
        for (int dx = 0; dx < span; ++dx)
          voxels[VoxelKey{uint16_t(leaf.key.x + dx), uint16_t(leaf.key.y + dy), uint16_t(leaf.key.z + dz)}.Pack()] =
              leaf.log_odds;
  }
  return voxels;
}

/* The same, from OctoMap's own reader. */
std::map<uint64_t, float> Expand(const octomap::OcTree& tree) {
  std::map<uint64_t, float> voxels;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey base = it.getIndexKey();
    const int span = 1 << (16 - it.getDepth());
    for (int dz = 0; dz < span; ++dz)
      for (int dy = 0; dy < span; ++dy)
        for (int dx = 0; dx < span; ++dx)
          voxels[VoxelKey{uint16_t(base[0] + dx), uint16_t(base[1] + dy), uint16_t(base[2] + dz)}.Pack()] =
              it->getLogOdds();
  }
  return voxels;
}

SemanticMap OfficeMap() {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  for (const Pose2D& pose : {Pose2D{}, Pose2D{0.5, -0.6, -0.8}}) {
    const LabelledCloud cloud = testing::CaptureInWorld(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml", pose);
    IntegrationResult result;
    std::string error;
    size_t bad = 0;
    EXPECT_TRUE(map.Integrate(cloud, &result, &error, &bad)) << error;
  }
  return map;
}

TEST(OctreeIoTest, ReadsWhatOctomapReadsVoxelForVoxelInBothFormats) {
  const SemanticMap map = OfficeMap();
  for (const OctreeFormat format : {OctreeFormat::kFull, OctreeFormat::kBinary}) {
    const std::string bytes = ExportOctree(map, format);
    ParsedOctree ours;
    std::string error;
    ASSERT_TRUE(ParseOctree(bytes, kMaxImportVoxels, &ours, &error)) << error;
    EXPECT_DOUBLE_EQ(ours.resolution_m, 0.05);

    std::istringstream in(bytes);
    std::unique_ptr<octomap::OcTree> theirs;
    if (format == OctreeFormat::kFull) {
      theirs.reset(dynamic_cast<octomap::OcTree*>(octomap::AbstractOcTree::read(in)));
    } else {
      theirs = std::make_unique<octomap::OcTree>(0.05);
      ASSERT_TRUE(theirs->readBinary(in));
    }
    ASSERT_NE(theirs, nullptr);
    const auto expected = Expand(*theirs);
    EXPECT_GT(expected.size(), 10000u);
    EXPECT_EQ(Expand(ours), expected) << (format == OctreeFormat::kFull ? ".ot" : ".bt");
    EXPECT_EQ(ours.voxels, static_cast<double>(expected.size()));
  }
  // The .bt leaves carry OctoMap's default clamping, as its reader gives them.
  const octomap::OcTree defaults(0.05);
  ParsedOctree bt;
  std::string error;
  ASSERT_TRUE(ParseOctree(ExportOctree(map, OctreeFormat::kBinary), kMaxImportVoxels, &bt, &error));
  for (const OctreeLeaf& leaf : bt.leaves) {
    ASSERT_TRUE(leaf.log_odds == defaults.getClampingThresMinLog() || leaf.log_odds == defaults.getClampingThresMaxLog());
  }
}

TEST(OctreeIoTest, AnEmptyMapRoundTrips) {
  const SemanticMap empty(0.05, SensorModel{}, NavGridConfig{});
  for (const OctreeFormat format : {OctreeFormat::kFull, OctreeFormat::kBinary}) {
    ParsedOctree parsed;
    std::string error;
    ASSERT_TRUE(ParseOctree(ExportOctree(empty, format), kMaxImportVoxels, &parsed, &error)) << error;
    EXPECT_TRUE(parsed.leaves.empty());
  }
}

// The resume payload that hung a planner thread in OctoMap's recursive reader, its memory
// growing until the kernel killed the process: an .ot header and 4 KiB of 0xFF.
TEST(OctreeIoTest, TheHostileResumePayloadIsRefusedAtItsFirstNode) {
  const std::string payload = kOtHeader + std::string(4096, '\xFF');
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  std::string error;
  EXPECT_FALSE(ImportOctree(payload, &map, &error));
  EXPECT_NE(error.find("node 1 has a log-odds that is not finite"), std::string::npos) << error;
  EXPECT_EQ(map.store().num_blocks(), 0u);
}

TEST(OctreeIoTest, NodesThatClaimChildrenForeverEndAtTheTreeDepthOrTheInputsEnd) {
  // Finite values, every node claiming eight children: refused at the 17th level.
  std::string nodes;
  while (nodes.size() < 4096) nodes += Float(1.0f) + '\xFF';
  ParsedOctree parsed;
  std::string error;
  EXPECT_FALSE(ParseOctree(kOtHeader + nodes, kMaxImportVoxels, &parsed, &error));
  EXPECT_NE(error.find("node 17 has children below the tree's 16 levels"), std::string::npos) << error;
  // .bt: every child an inner node, 4 MiB of it.
  EXPECT_FALSE(ParseOctree(kBtHeader + std::string(4 << 20, '\xFF'), kMaxImportVoxels, &parsed, &error));
  EXPECT_NE(error.find("node 17 has children below the tree's 16 levels"), std::string::npos) << error;
  // A tree cut short: 8 whole nodes of 5 bytes, then 2 bytes of the ninth.
  EXPECT_FALSE(ParseOctree(OtHeader(17) + Chain(16, 0.5f).substr(0, 42), kMaxImportVoxels, &parsed, &error));
  EXPECT_NE(error.find("the data ends inside node 9 at byte"), std::string::npos) << error;
}

TEST(OctreeIoTest, AChainDeeperThanSixteenLevelsIsRefused) {
  ParsedOctree parsed;
  std::string error;
  EXPECT_FALSE(ParseOctree(OtHeader(18) + Chain(17, 0.5f), kMaxImportVoxels, &parsed, &error));
  EXPECT_NE(error.find("below the tree's 16 levels"), std::string::npos) << error;

  // 16 levels: the leaf is one voxel, the one at key (0, 0, 0) (child 0 is the low corner).
  ASSERT_TRUE(ParseOctree(OtHeader(17) + Chain(16, 0.25f), kMaxImportVoxels, &parsed, &error)) << error;
  ASSERT_EQ(parsed.leaves.size(), 1u);
  EXPECT_EQ(parsed.leaves[0].depth, 16);
  EXPECT_EQ(parsed.leaves[0].key, (VoxelKey{0, 0, 0}));
  EXPECT_EQ(parsed.leaves[0].log_odds, 0.25f);
  EXPECT_EQ(parsed.voxels, 1.0);
}

TEST(OctreeIoTest, BadHeadersAndTailsAreNamed) {
  const std::string tree = Chain(16, 0.5f);   // 17 nodes
  const auto refused = [](const std::string& bytes, const std::string& expected) {
    ParsedOctree parsed;
    std::string error;
    EXPECT_FALSE(ParseOctree(bytes, kMaxImportVoxels, &parsed, &error)) << expected;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  };
  refused("not a map", "no OctoMap header");
  refused("# Octomap OcTree filex\nid OcTree\n", "no OctoMap header");
  refused("# Octomap OcTree file\nid OcTree\nsize 17\nres 0.05\n", "no 'data' line");
  refused("# Octomap OcTree file\nid OcTree\nsize 17\ndata\n" + tree, "no 'res' line");
  refused("# Octomap OcTree file\nid OcTree\nres 0.05\ndata\n" + tree, "no 'size' line");
  refused("# Octomap OcTree file\nid OcTree\nsize 17\nres -1\ndata\n" + tree, "'res' is not a positive number");
  refused("# Octomap OcTree file\nid OcTree\nsize x\nres 0.05\ndata\n" + tree, "'size' is not a node count");
  refused("# Octomap OcTree file\nid ColorOcTree\nsize 17\nres 0.05\ndata\n" + tree, "holds a 'ColorOcTree'");
  refused("# Octomap OcTree file\n" + std::string(5000, '#') + "\n", "within its first 4096 bytes");
  refused(OtHeader(17) + tree + "junk", "4 bytes follow the tree's last node");
  refused(OtHeader(18) + tree, "'size' says 18 nodes, the data holds 17");
  refused(OtHeader(17) + Chain(16, std::numeric_limits<float>::infinity()), "node 17 has a log-odds that is not finite");

  // A resolution other than the session's is refused before anything is built.
  SemanticMap coarse(0.1, SensorModel{}, NavGridConfig{});
  std::string error;
  EXPECT_FALSE(ImportOctree(OtHeader(17) + tree, &coarse, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;
  EXPECT_EQ(coarse.store().num_blocks(), 0u);
}

TEST(OctreeIoTest, ALeafThatStandsForTooManyVoxelsIsRefusedBeforeAnyIsBuilt) {
  // A .ot root with one child leaf at depth 1: 32768^3 voxels.
  ParsedOctree parsed;
  std::string error;
  EXPECT_FALSE(ParseOctree(OtHeader(2) + Chain(1, 0.5f), kMaxImportVoxels, &parsed, &error));
  EXPECT_NE(error.find("expands to more than 50000000 voxels"), std::string::npos) << error;
  // A depth-15 leaf is 2 x 2 x 2 voxels: within a limit of 8, not of 7.
  ASSERT_TRUE(ParseOctree(OtHeader(16) + Chain(15, -1.0f), 8, &parsed, &error)) << error;
  EXPECT_EQ(parsed.voxels, 8.0);
  EXPECT_FALSE(ParseOctree(OtHeader(16) + Chain(15, -1.0f), 7, &parsed, &error));
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  ASSERT_TRUE(ImportOctree(OtHeader(16) + Chain(15, -1.0f), &map, &error)) << error;
  EXPECT_EQ(map.LogOdds({1, 1, 1}), -1.0f);
  EXPECT_TRUE(std::isnan(map.LogOdds({2, 0, 0})));
}

// Found in review: a few bytes per voxel can name voxels in blocks of 16 KiB each, so a
// small file asked for gigabytes; the import now counts the blocks first.
TEST(OctreeIoTest, AnImportIsRefusedWhenItsVoxelBlocksExceedTheMemoryAllowed) {
  SemanticMap sparse(0.05, SensorModel{}, NavGridConfig{});
  for (uint16_t i = 0; i < 100; ++i) sparse.RestoreVoxel({uint16_t(32768 + 16 * i), 32768, 32768}, 1.0f);   // a block each
  ASSERT_EQ(sparse.store().num_blocks(), 100u);
  const std::string bt = ExportOctree(sparse, OctreeFormat::kBinary);
  EXPECT_LT(bt.size(), 1300u);   // about 12 bytes for each block of 16 KiB
  ImportLimits limits;
  limits.max_bytes = 99 * VoxelStore::kBytesPerBlock;
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  std::string error;
  EXPECT_FALSE(ImportOctree(bt, &map, &error, limits));
  EXPECT_NE(error.find("MiB of voxel blocks"), std::string::npos) << error;
  EXPECT_EQ(map.store().num_blocks(), 0u);
  limits.max_bytes = 100 * VoxelStore::kBytesPerBlock;   // exactly enough
  ASSERT_TRUE(ImportOctree(bt, &map, &error, limits)) << error;
  EXPECT_EQ(map.store().num_blocks(), 100u);
  EXPECT_EQ(map.memory_bytes() >= 100 * VoxelStore::kBytesPerBlock, true);
}

}  // namespace
}  // namespace save::planner
