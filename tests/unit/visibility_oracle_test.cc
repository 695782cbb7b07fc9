// The visibility oracle behind ori_achievable: which truth voxels a reachable camera
// pose sees, checked on a room whose answer is worked out by hand.
#include "sim/truth/visibility_oracle.h"

#include <gtest/gtest.h>

#include "sim/world/world_loader.h"
#include "sim_test_world.h"

namespace save::sim {
namespace {

/* A crate 1.00 x 1.00 x 0.99 m in a 6 x 4 m room, its faces off the voxel boundaries:
   x [2.02, 3.02], y [-0.48, 0.52], z [0, 0.99]. */
WorldSpec CrateRoom(const testing::TempWorldDir& dir) {
  dir.Write("models/crate.yaml",
            "model: crate\nclass: crate\nbox: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 0.99]}\n"
            "parts:\n  - {box: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 0.99]}}\n");
  return LoadWorldFile(dir.Write("crate_room.yaml",
                                 std::string("name: crate_room\n"
                                             "description: a crate in a room\n") +
                                     testing::SixByFourRoomWalls() + "objects:\n"
                                 "  - {id: 3, name: the_crate, model: crate, pose: [2.52, 0.02, 0.0, 0.0]}\n"));
}

TEST(VisibilityOracleTest, ACameraBelowTheTopSeesEverySideVoxelAndNoTopOrBottomInterior) {
  const testing::TempWorldDir dir("oracle_crate");
  const WorldSpec world = CrateRoom(dir);
  const VisibilityResult r = ComputeVisibility(world, 0.05, {});
  ASSERT_EQ(r.objects.size(), 1u);
  const ObjectVisibility& crate = r.objects[0];
  EXPECT_EQ(crate.instance_id, 3u);
  // Key columns: x floor(2.02 / 0.05) = 40 .. floor(3.02 / 0.05) = 60, 21 of them; y -10 ..
  // 10, 21; z layers 0 .. floor(0.99 / 0.05) = 19, 20. The surface: the 80 perimeter
  // columns in all 20 layers (1600) plus the 19 x 19 = 361 interior voxels of the top
  // layer and 361 of the bottom layer: 2322.
  EXPECT_EQ(crate.truth_voxels, 2322u);
  // The camera is 0.6 m high: the top face is never seen from above, the bottom lies on
  // the floor; the robot (radius 0.25 m) drives all around the crate (0.98 m behind it),
  // so every side voxel is seen: exactly the 1600 perimeter voxels.
  EXPECT_EQ(crate.visible.size(), 1600u);
  for (const VoxelKey& k : crate.visible) {
    const int x = k.x - 32768, y = k.y - 32768, z = k.z - 32768;
    ASSERT_TRUE(z >= 0 && z <= 19) << z;
    ASSERT_TRUE(x == 40 || x == 60 || y == -10 || y == 10) << x << " " << y << " " << z;   // a perimeter column
  }
  // Reachable floor: the room's 6 x 4 m minus the 0.25 m footprint margin along the walls
  // (5.5 x 3.5 = 19.25 m^2) minus the crate grown by 0.25 m (1 + 4 * 0.25 + pi * 0.25^2 =
  // 2.196 m^2): 17.05 m^2, 6822 cells of 5 cm; the cell grid rounds the edges.
  EXPECT_NEAR(static_cast<double>(r.reachable_cells), 6822.0, 0.03 * 6822.0);
  // Positions every 4th cell in x and y (one per 0.04 m^2, plus a row and a column at the
  // edges: 28 x 18 minus about 56 around the crate = 448), 12 yaws each.
  EXPECT_EQ(r.poses % 12, 0u);
  EXPECT_NEAR(static_cast<double>(r.poses / 12), 448.0, 0.05 * 448.0);
}

TEST(VisibilityOracleTest, WhatTheRobotCannotReachItDoesNotSee) {
  // The same crate, but the robot is walled into the west half: a wall at x = 0.5 from
  // wall to wall. The crate's west face (x = 2.02) is 1.5 m away across the wall: the camera
  // never sees it, nor anything else of the crate.
  const testing::TempWorldDir dir("oracle_walled");
  WorldSpec world = CrateRoom(dir);
  StaticBox wall;
  wall.centre_W = {0.5, 0.0, 1.25};
  wall.half_extents = {0.075, 2.1, 1.25};
  world.walls.push_back(wall);
  VisibilityOptions coarse;   // nothing to see: a coarse sampling tells as much
  coarse.pose_step_m = 0.4;
  coarse.image_width_px = 80;
  const VisibilityResult r = ComputeVisibility(world, 0.05, coarse);
  EXPECT_EQ(r.objects[0].truth_voxels, 2322u);
  EXPECT_EQ(r.objects[0].visible.size(), 0u);
  // West of the wall: x in [-1.75, 0.175], y in [-1.75, 1.75]: 1.925 * 3.5 = 6.74 m^2.
  EXPECT_NEAR(static_cast<double>(r.reachable_cells), 6.7375 / 0.0025, 0.03 * 6.7375 / 0.0025);
}

TEST(VisibilityOracleTest, TheCacheFileRoundTripsAndRejectsAnotherFingerprintOrDamage) {
  VisibilityResult r;
  r.world = "w";
  r.resolution_m = 0.05;
  r.reachable_cells = 12;
  r.poses = 36;
  r.objects = {{1, 10, {{32768, 32769, 32770}, {1, 2, 3}}}, {4, 5, {}}};
  const std::string text = SerializeVisibility(r, 0xabcdef0123456789ull);
  VisibilityResult back;
  std::string error;
  ASSERT_TRUE(ParseVisibility(text, 0xabcdef0123456789ull, &back, &error)) << error;
  EXPECT_EQ(back.world, "w");
  EXPECT_DOUBLE_EQ(back.resolution_m, 0.05);
  EXPECT_EQ(back.poses, 36u);
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[0].truth_voxels, 10u);
  EXPECT_EQ(back.objects[0].visible, r.objects[0].visible);
  EXPECT_TRUE(back.objects[1].visible.empty());
  EXPECT_FALSE(ParseVisibility(text, 0x1ull, &back, &error));
  EXPECT_NE(error.find("fingerprint"), std::string::npos) << error;
  EXPECT_FALSE(ParseVisibility(text.substr(0, text.size() - 8), 0xabcdef0123456789ull, &back, &error));
  EXPECT_FALSE(ParseVisibility("hello", 0xabcdef0123456789ull, &back, &error));
  // A count the file cannot hold is refused before anything is allocated for it.
  std::string huge = text.substr(0, text.find("objects "));
  huge += "objects 1\n1 67000000 60000000 1 2 3\n";
  EXPECT_FALSE(ParseVisibility(huge, 0xabcdef0123456789ull, &back, &error));
  EXPECT_NE(error.find("more keys than the file holds"), std::string::npos) << error;
}

TEST(VisibilityOracleTest, TheFingerprintFollowsTheGeometryAndTheOptions) {
  const testing::TempWorldDir dir("oracle_fingerprint");
  WorldSpec world = CrateRoom(dir);
  const uint64_t base = VisibilityFingerprint(world, 0.05, {});
  EXPECT_EQ(VisibilityFingerprint(world, 0.05, {}), base);
  EXPECT_NE(VisibilityFingerprint(world, 0.1, {}), base);
  VisibilityOptions options;
  options.yaw_steps = 8;
  EXPECT_NE(VisibilityFingerprint(world, 0.05, options), base);
  world.camera.height_m = 0.7;
  EXPECT_NE(VisibilityFingerprint(world, 0.05, {}), base);
  world = CrateRoom(dir);
  world.walls.pop_back();
  EXPECT_NE(VisibilityFingerprint(world, 0.05, {}), base);
}

TEST(VisibilityOracleTest, BadArgumentsThrow) {
  const testing::TempWorldDir dir("oracle_bad");
  const WorldSpec world = CrateRoom(dir);
  EXPECT_THROW(ComputeVisibility(world, 0.0, {}), std::invalid_argument);
  VisibilityOptions options;
  options.yaw_steps = 0;
  EXPECT_THROW(ComputeVisibility(world, 0.05, options), std::invalid_argument);
  options = {};
  options.image_width_px = 4;
  EXPECT_THROW(ComputeVisibility(world, 0.05, options), std::invalid_argument);
}

}  // namespace
}  // namespace save::sim
