// ORI and ONI on hand-built voxel sets.
#include "client/metrics.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace save::client {
namespace {

TEST(MetricsTest, KeysUnpackAsLittleEndianTriples) {
  const std::string packed("\x00\x80\x01\x80\x02\x80" "\xff\xff\x00\x00\x34\x12", 12);
  std::vector<VoxelKey> keys;
  std::string error;
  ASSERT_TRUE(UnpackKeys(packed, &keys, &error)) << error;
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0], (VoxelKey{32768, 32769, 32770}));
  EXPECT_EQ(keys[1], (VoxelKey{65535, 0, 0x1234}));
  EXPECT_FALSE(UnpackKeys(packed.substr(0, 11), &keys, &error));
  EXPECT_NE(error.find("11 bytes"), std::string::npos) << error;
}

TEST(MetricsTest, AnObjectsReconstructionIsItsPerceivedShareOfTruthVoxels) {
  // The surface of the cube [0, 0.1]^3 at 5 cm is the 3 x 3 x 3 block of keys without its
  // centre: 26 voxels. With its bottom layer (9) perceived, 9 / 26; against an oracle that
  // sees 20 of them, 9 of which perceived, 9 / 20.
  const ObjectScore score{1, 26, 9, true, 20, 9};
  EXPECT_DOUBLE_EQ(score.Reconstruction(), 9.0 / 26.0);
  EXPECT_DOUBLE_EQ(score.AchievableReconstruction(), 9.0 / 20.0);
  EXPECT_DOUBLE_EQ((ObjectScore{2, 0, 0, false}).Reconstruction(), 0.0);   // no truth voxels
}

TEST(MetricsTest, OriIsTheMeanOfPerObjectFractionsAndOniTheDetectedShare) {
  // Half of one object, all of a second, nothing of a third (never detected):
  // ORI = (0.5 + 1 + 0) / 3 = 0.5, ONI = 2 / 3.
  const std::vector<ObjectScore> objects = {{1, 26, 13, true}, {2, 10, 10, true}, {3, 4, 0, false}};
  EXPECT_DOUBLE_EQ(Ori(objects), 0.5);
  EXPECT_DOUBLE_EQ(Oni(objects), 2.0 / 3.0);
  // Each object weighs the same whatever its size: a large object half seen and a
  // small one fully seen give 0.75, not the voxel share 510 / 1010.
  EXPECT_DOUBLE_EQ(Ori({{1, 1000, 500, true}, {2, 10, 10, true}}), 0.75);
  // An object without truth voxels counts 0; no objects at all give 0.
  EXPECT_DOUBLE_EQ(Ori({{1, 0, 0, true}, {2, 4, 4, true}}), 0.5);
  EXPECT_DOUBLE_EQ(Ori({}), 0.0);
  EXPECT_DOUBLE_EQ(Oni({}), 0.0);
}

TEST(MetricsTest, OriAchievableDividesByTheVisibleVoxelsAndSkipsUnseeableObjects) {
  // Object 1: 20 truth voxels, 10 of them visible from some pose, 6 perceived of which 5
  // are visible ones: 5 / 10 = 0.5 (ORI 6 / 20 = 0.3). Object 2: 8 truth, 4 visible, all 4
  // perceived: 1.0. Object 3 sits where no camera sees it (0 visible): left out.
  // ORI achievable = (0.5 + 1.0) / 2 = 0.75; ORI = (0.3 + 0.5 + 0) / 3 = 0.2667.
  std::vector<ObjectScore> objects = {{1, 20, 6, true}, {2, 8, 4, true}, {3, 12, 0, false}};
  objects[0].visible_voxels = 10, objects[0].perceived_visible = 5;
  objects[1].visible_voxels = 4, objects[1].perceived_visible = 4;
  EXPECT_DOUBLE_EQ(objects[0].AchievableReconstruction(), 0.5);
  EXPECT_DOUBLE_EQ(objects[2].AchievableReconstruction(), 0.0);
  EXPECT_DOUBLE_EQ(OriAchievable(objects), 0.75);
  EXPECT_DOUBLE_EQ(Ori(objects), (0.3 + 0.5 + 0.0) / 3.0);
  // Without any visible voxels (no oracle) the index is 0, not a division by zero.
  EXPECT_DOUBLE_EQ(OriAchievable({{1, 5, 5, true}}), 0.0);
  // The bound: a map holding every visible voxel, 10 / 20, 4 / 8 and 0 / 12 over all three.
  EXPECT_DOUBLE_EQ(OriBound(objects), (0.5 + 0.5 + 0.0) / 3.0);
  EXPECT_DOUBLE_EQ(OriBound({}), 0.0);
}

TEST(MetricsTest, DilationGrowsEveryKeyToItsThreeByThreeByThreeBlock) {
  const std::vector<VoxelKey> one = DilateOneVoxel({{10, 10, 10}});
  EXPECT_EQ(one.size(), 27u);
  EXPECT_TRUE(std::binary_search(one.begin(), one.end(), VoxelKey{9, 9, 9}));
  EXPECT_TRUE(std::binary_search(one.begin(), one.end(), VoxelKey{11, 11, 11}));
  EXPECT_FALSE(std::binary_search(one.begin(), one.end(), VoxelKey{12, 10, 10}));
  // Two keys two apart along x: two blocks sharing their middle plane, 27 + 27 - 9.
  EXPECT_EQ(DilateOneVoxel({{10, 10, 10}, {12, 10, 10}}).size(), 45u);
  // A duplicate changes nothing; the key range's corner has 2 x 2 x 2.
  EXPECT_EQ(DilateOneVoxel({{10, 10, 10}, {10, 10, 10}}).size(), 27u);
  EXPECT_EQ(DilateOneVoxel({{0, 0, 0}}).size(), 8u);
  EXPECT_EQ(DilateOneVoxel({{65535, 65535, 65535}}).size(), 8u);
}

TEST(MetricsTest, PrecisionIsTheShareOfOccupiedVoxelsNearASurface) {
  EXPECT_DOUBLE_EQ(MapPrecision(99, 100), 0.99);
  EXPECT_DOUBLE_EQ(MapPrecision(100, 100), 1.0);
  EXPECT_DOUBLE_EQ(MapPrecision(0, 0), 1.0);   // an empty map claims nothing false
}

}  // namespace
}  // namespace save::client
