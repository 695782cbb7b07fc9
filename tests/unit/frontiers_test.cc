#include "server/map/frontiers.h"

#include <gtest/gtest.h>

#include "server/map/semantic_map.h"
#include "sim/simulator.h"
#include "sim/world/world_loader.h"
#include "tests/support/sim_capture.h"

namespace save::planner {
namespace {

constexpr uint16_t k0 = 32768;

/* Marks the floor voxel of each cell in [x0, x1) x [y0, y1) occupied: floor seen, free cells. */
void SeeFloor(SemanticMap* map, int x0, int x1, int y0, int y1) {
  for (int x = x0; x < x1; ++x) {
    for (int y = y0; y < y1; ++y) map->RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);
  }
}

TEST(FrontiersTest, TheBorderOfASeenFloorIsOneFrontierClusterAndSmallPatchesAreDropped) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  SeeFloor(&map, 0, 20, 0, 10);    // a 20 x 10 patch: its border of 2 * 20 + 2 * 8 = 56 cells
  SeeFloor(&map, 40, 43, 0, 3);    // a 3 x 3 patch far away: 8 border cells, below 10
  map.FinishRestore(0);
  const NavGrid& grid = map.nav_grid();
  EXPECT_EQ(grid.State(k0 + 5, k0 + 5), CellState::kFree);
  EXPECT_TRUE(IsFrontier(grid, k0, k0 + 5));        // on the border
  EXPECT_FALSE(IsFrontier(grid, k0 + 5, k0 + 5));   // inside: every neighbour is known
  const auto cells = FindFrontiers(grid);
  EXPECT_EQ(cells.size(), 56u + 8u);
  const auto clusters = ClusterFrontiers(cells, map.keys(), 10);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].size(), 56u);
  // The centroid of a rectangle's border is its centre: cells 0..19 x 0..9 at 5 cm.
  EXPECT_NEAR(clusters[0].centroid.x(), (0.025 + 19 * 0.05 + 0.025) / 2, 1e-9);
  EXPECT_NEAR(clusters[0].centroid.y(), (0.025 + 9 * 0.05 + 0.025) / 2, 1e-9);
  // The restore went through the tracker: the same set, kept incrementally.
  EXPECT_EQ(map.frontiers().cells(), cells);
}

TEST(FrontiersTest, AnObstacleSplitsAClusterAndAWallCellIsNoFrontier) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  SeeFloor(&map, 0, 30, 0, 1);     // a 30 x 1 strip: every cell borders unknown space
  for (uint16_t z = k0 + 2; z < k0 + 6; ++z) map.RestoreVoxel({k0 + 15, k0, z}, 2.0f);   // an obstacle on cell 15
  map.FinishRestore(0);
  EXPECT_EQ(map.nav_grid().State(k0 + 15, k0), CellState::kOccupied);
  const auto clusters = ClusterFrontiers(FindFrontiers(map.nav_grid()), map.keys(), 10);
  ASSERT_EQ(clusters.size(), 2u);   // cells 0..14 and 16..29
  EXPECT_EQ(clusters[0].size(), 15u);
  EXPECT_EQ(clusters[1].size(), 14u);
}

TEST(FrontiersTest, TheIncrementalSetEqualsARecomputationAfterRealScans) {
  sim::Simulator simulator;
  std::string error;
  ASSERT_TRUE(simulator.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/unit_room.yaml"), &error));
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const auto integrate = [&](const sim::CaptureData& capture) {
    const LabelledCloud cloud = testing::CloudOfCapture(simulator, capture);
    IntegrationResult r;
    size_t bad = 0;
    ASSERT_TRUE(map.Integrate(cloud, &r, &error, &bad));
    EXPECT_EQ(map.frontiers().cells(), FindFrontiers(map.nav_grid()));
  };
  integrate(simulator.Capture(false));
  sim::PathOptions options;
  options.pose_rate_hz = 0;
  simulator.ExecutePath({{0, 0, 1.6}, {0, 0, 3.1}, {-1.0, -1.0, -1.5}}, options, [&](const sim::MotionEvent& e) {
    if (e.kind == sim::MotionEvent::Kind::kCapture) integrate(*e.capture);
    return true;
  });
  EXPECT_GT(map.frontiers().cells().size(), 50u);
}

}  // namespace
}  // namespace save::planner
