// GridReach and FootprintChecker against references written from their definitions, on
// rooms of random obstacles: the searches must reach the same cells by the same parents
// (so the same paths), and the footprint check must call every pose as the geometry does.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "server/reach/reachability.h"

namespace save::planner {
namespace {

constexpr uint16_t k0 = 32768;
constexpr double kRes = 0.05;

/* A 4 x 3 m room of seen floor, its corner beyond (3.0, 2.0) unseen, with an obstacle
   voxel at 0.25-0.30 m over about 0.5 % of the cells. */
std::vector<VoxelKey> RandomRoom(SemanticMap* map, std::mt19937* random) {
  std::uniform_int_distribution<int> permille(0, 999);
  std::vector<VoxelKey> obstacles;
  for (int x = 0; x < 80; ++x) {
    for (int y = 0; y < 60; ++y) {
      if (x >= 60 && y >= 40) continue;
      map->RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);   // the floor, seen
      if (permille(*random) < 5) {
        obstacles.push_back({uint16_t(k0 + x), uint16_t(k0 + y), uint16_t(k0 + 5)});
        map->RestoreVoxel(obstacles.back(), 2.0f);
      }
    }
  }
  map->FinishRestore(0);
  return obstacles;
}

/* GridReach's definition, looked up cell by cell: breadth first from the robot's cell over
   the known extent plus 1.5 m, 8 neighbours in rows from below, through cells the robot's
   centre may stand in (within the inflation radius of where it stands, or not blocked and,
   when unknown is an obstacle, not unknown). */
struct ReferenceSearch {
  int x0, y0, w, h;
  std::vector<int> parent;   // -2 unreached, -1 the start

  ReferenceSearch(const SemanticMap& map, const Pose2D& start, bool unknown_is_obstacle) {
    const KeyMath& keys = map.keys();
    const NavGrid& grid = map.nav_grid();
    uint16_t xmin = 0, ymin = 0, xmax = 0, ymax = 0, sx = 0, sy = 0;
    grid.Extent(&xmin, &ymin, &xmax, &ymax);
    keys.ToKey(start.x, &sx);
    keys.ToKey(start.y, &sy);
    const int margin = 30;
    x0 = std::min<int>(xmin, sx) - margin;
    y0 = std::min<int>(ymin, sy) - margin;
    w = std::max<int>(xmax, sx) + margin - x0 + 1;
    h = std::max<int>(ymax, sy) + margin - y0 + 1;
    const double radius = grid.config().inflation_radius_m;
    const auto open = [&](int x, int y) {
      if (std::hypot(keys.ToCoord(uint16_t(x)) - start.x, keys.ToCoord(uint16_t(y)) - start.y) <= radius) return true;
      if (grid.Blocked(uint16_t(x), uint16_t(y))) return false;
      return !(unknown_is_obstacle && grid.State(uint16_t(x), uint16_t(y)) == CellState::kUnknown);
    };
    parent.assign(size_t(w) * h, -2);
    std::vector<int> queue = {(sy - y0) * w + (sx - x0)};
    parent[size_t(queue[0])] = -1;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int at = queue[head], x = x0 + at % w, y = y0 + at / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < x0 || ny < y0 || nx >= x0 + w || ny >= y0 + h) continue;
          const int i = (ny - y0) * w + (nx - x0);
          if (parent[size_t(i)] != -2 || !open(nx, ny)) continue;
          parent[size_t(i)] = at;
          queue.push_back(i);
        }
      }
    }
  }
  /* The length of the shortest 8-connected path from the start to cell i over the reached
     cells, a voxel a straight step and sqrt(2) a diagonal one: Bellman-Ford, relaxing every
     cell until nothing changes. */
  double Shortest(int i) const {
    if (lengths.empty()) {
      lengths.assign(parent.size(), 1e18);
      for (size_t c = 0; c < parent.size(); ++c) {
        if (parent[c] == -1) lengths[c] = 0.0;
      }
      for (bool changed = true; changed;) {
        changed = false;
        for (int c = 0; c < w * h; ++c) {
          if (parent[size_t(c)] == -2) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = c % w + dx, ny = c / w + dy;
              if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h || parent[size_t(ny * w + nx)] == -2) continue;
              const double through = lengths[size_t(ny * w + nx)] + (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * kRes;
              if (through < lengths[size_t(c)] - 1e-12) {
                lengths[size_t(c)] = through;
                changed = true;
              }
            }
          }
        }
      }
    }
    return lengths[size_t(i)];
  }
  mutable std::vector<double> lengths;

  /* The cells from the start to cell i. */
  std::vector<int> Cells(int i) const {
    std::vector<int> cells;
    for (; i >= 0; i = parent[size_t(i)]) cells.insert(cells.begin(), i);
    return cells;
  }
};

TEST(GridReachTest, ReachesTheCellsOfABreadthFirstSearchByTheSameParents) {
  std::mt19937 random(5);
  for (int room = 0; room < 6; ++room) {
    SemanticMap map(kRes, SensorModel{}, NavGridConfig{});
    RandomRoom(&map, &random);
    const bool unknown_is_obstacle = room % 2 == 1;
    std::uniform_real_distribution<double> x(0.3, 3.7), y(0.3, 2.7);
    const Pose2D start{x(random), y(random), 0.0};
    const GridReach reach(map, start, unknown_is_obstacle);
    const ReferenceSearch reference(map, start, unknown_is_obstacle);
    const KeyMath& keys = map.keys();
    size_t reached = 0;
    for (int i = 0; i < reference.w * reference.h; ++i) {
      const double cx = keys.ToCoord(uint16_t(reference.x0 + i % reference.w));
      const double cy = keys.ToCoord(uint16_t(reference.y0 + i / reference.w));
      const bool expected = reference.parent[size_t(i)] != -2;
      ASSERT_EQ(reach.Reachable(cx, cy), expected) << room << ": " << cx << ", " << cy;
      reached += expected;
      if (!expected || i % 37 != 0) continue;
      // The grid path visits the reference's cells in order (it only leaves some out where
      // a straight segment stays traversable): same parents, same path.
      const std::vector<Pose2D> path = reach.GridPath({cx, cy, 0.0});
      const std::vector<int> cells = reference.Cells(i);
      ASSERT_FALSE(path.empty());
      // The path length is the reference's shortest one over the same cells.
      ASSERT_NEAR(reach.PathLengthM(cx, cy), reference.Shortest(i), 1e-4) << room << ": " << cx << ", " << cy;
      size_t at = 0;
      for (size_t p = 1; p + 1 < path.size(); ++p) {
        uint16_t kx = 0, ky = 0;
        keys.ToKey(path[p].x, &kx);
        keys.ToKey(path[p].y, &ky);
        const int cell = (ky - reference.y0) * reference.w + (kx - reference.x0);
        while (at < cells.size() && cells[at] != cell) ++at;
        ASSERT_LT(at, cells.size()) << "waypoint " << p << " is not on the reference's path";
      }
    }
    // The room is open enough that most of it is reached.
    EXPECT_GT(reached, unknown_is_obstacle ? 2000u : 4000u) << room;
  }
}

TEST(GridReachTest, ThePathLengthCountsAVoxelAStepAndTheDetourRoundAWall) {
  // A 4 x 3 m room of seen floor with a wall across x = 2.0-2.05 m from y = 0 to 2.5 m.
  SemanticMap map(kRes, SensorModel{}, NavGridConfig{});
  for (int x = 0; x < 80; ++x) {
    for (int y = 0; y < 60; ++y) {
      map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);
      if (x == 40 && y < 50) map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), uint16_t(k0 + 5)}, 2.0f);
    }
  }
  map.FinishRestore(0);
  const GridReach reach(map, {0.525, 0.525, 0.0}, true);
  EXPECT_NEAR(reach.PathLengthM(0.525, 0.525), 0.0, 1e-6);
  // Ten cells east: ten straight steps, 0.5 m; ten east and ten north: ten diagonal ones.
  EXPECT_NEAR(reach.PathLengthM(1.025, 0.525), 0.5, 1e-5);
  EXPECT_NEAR(reach.PathLengthM(1.025, 1.025), 10 * std::sqrt(2.0) * kRes, 1e-5);
  // Beyond the wall, 2.0 m east: round its end cell (2.025, 2.475), whose neighbours within
  // the robot's 0.25 m are blocked, so the path passes a cell centre at y >= 2.775. The
  // octile length by (2.025, 2.775), 30 diagonal steps and 15 straight up to it, 10 and 35
  // down, is 5.328 m, and the blocked cells beside the wall make it a little longer. Not
  // the 2 m across.
  const double beyond = reach.PathLengthM(2.525, 0.525);
  EXPECT_GT(beyond, (40 * std::sqrt(2.0) + 50) * kRes - 1e-5);
  EXPECT_LT(beyond, 5.6);
  // A cell inside the wall is not reached.
  EXPECT_EQ(reach.PathLengthM(2.025, 0.525), -1.0);
}

TEST(FootprintCheckerTest, TouchesWhereTheGeometrySaysTheBodyMeetsAnOccupiedVoxel) {
  std::mt19937 random(9);
  SemanticMap map(kRes, SensorModel{}, NavGridConfig{});
  const std::vector<VoxelKey> obstacles = RandomRoom(&map, &random);
  const RobotModel robot;   // a cylinder of 0.25 m over the band 0.05-0.7 m
  const FootprintChecker checker(robot);
  std::uniform_real_distribution<double> x(0.4, 2.6), y(0.4, 1.6), yaw(-M_PI, M_PI);
  int touching = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2D pose{x(random), y(random), yaw(random)};
    // The disc meets a voxel's square when the square's nearest point lies within it.
    bool expected = false;
    for (const VoxelKey& k : obstacles) {
      const double cx = map.keys().ToCoord(k.x), cy = map.keys().ToCoord(k.y);
      const double dx = std::max(std::abs(pose.x - cx) - 0.5 * kRes, 0.0);
      const double dy = std::max(std::abs(pose.y - cy) - 0.5 * kRes, 0.0);
      expected = expected || std::hypot(dx, dy) < robot.footprint.radius_m;
    }
    std::string what;
    ASSERT_EQ(checker.Collides(map, pose, false, &what), expected) << pose.x << ", " << pose.y << " " << what;
    touching += expected;
  }
  // Both verdicts occur often enough to mean something.
  EXPECT_GT(touching, 300);
  EXPECT_LT(touching, 2700);
}

}  // namespace
}  // namespace save::planner
