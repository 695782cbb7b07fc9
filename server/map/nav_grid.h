// NavGrid: the 2-D navigation grid a diff-drive base plans on, projected from the 3-D
// map. Its cells are the map's voxel columns (same x/y keys and resolution).
//
// A column's state, over the robot's height band (band_min_m to band_max_m above the
// floor): occupied when any voxel of the band is occupied; free when none is and the
// floor under it was seen (the floor voxel is occupied) or the band's lowest voxel is
// free; unknown otherwise. A cell is blocked when an occupied cell lies within the
// inflation radius of its centre (the robot's circumscribed radius): the robot's centre
// may stand only on cells that are not blocked. Obstacles the robot found by touch
// (AddBump) block their surroundings the same way, whatever the voxels say.
//
// Updates are incremental: the map marks the columns whose voxels changed state and
// Refresh() recomputes only those, adjusting the inflation counts around each cell whose
// occupancy flipped.
//
// Not thread-safe; owned by a SemanticMap.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "common/robot_models.h"
#include "common/voxel_key.h"

namespace save::planner {

/* Below a band's top by this, a point is in the voxel under it when the top lies on a voxel
   boundary (NavGrid and FootprintChecker). */
constexpr double kBandTopEpsilonM = 1e-6;

struct NavGridConfig {
  double band_min_m = 0.05;          // lowest height that can block the robot
  double band_max_m = 0.7;           // the robot's height
  double inflation_radius_m = 0.25;  // the robot's circumscribed radius
};

enum class CellState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

class NavGrid {
 public:
  /* Voxel state lookups the grid needs: 0 unknown, 1 free, 2 occupied. */
  using StateFn = std::function<uint8_t(const VoxelKey&)>;

  NavGrid(const KeyMath& math, const NavGridConfig& config);

  /* A voxel in column (kx, ky) changed state. */
  void MarkDirty(uint16_t kx, uint16_t ky);
  /* Recomputes the dirty columns. Returns the cells whose state or blocked flag changed. */
  std::vector<uint32_t> Refresh(const StateFn& state);

  CellState State(uint16_t kx, uint16_t ky) const;
  /* Within the inflation radius of an occupied or bumped cell (or one itself). */
  bool Blocked(uint16_t kx, uint16_t ky) const;
  /* An obstacle found by touch in cell (kx, ky), which the map's voxels may not show: the
     cells around it are blocked as around an occupied cell, for good (Refresh leaves it).
     Returns the cells whose blocked flag changed; none when it was bumped already. */
  std::vector<uint32_t> AddBump(uint16_t kx, uint16_t ky);
  bool Bumped(uint16_t kx, uint16_t ky) const;
  /* Marks of the cells the robot's centre may stand in by the grid, for the window of
     `width` x `height` cells from (x0, y0): out[(y - y0) * width + (x - x0)] is 1 when the
     cell is not blocked, and not unknown when `unknown_is_obstacle`, else 0. One pass over
     the tiles, for searches that would otherwise look each neighbour up in the tile map. */
  void Passable(uint16_t x0, uint16_t y0, int width, int height, bool unknown_is_obstacle,
                std::vector<uint8_t>* out) const;
  /* Every bumped cell (PackCell), ascending. */
  std::vector<uint32_t> BumpedCells() const;
  /* The key range that holds every known cell: [x_min, x_max] x [y_min, y_max]; empty
     (x_min > x_max) before anything was seen. */
  void Extent(uint16_t* x_min, uint16_t* y_min, uint16_t* x_max, uint16_t* y_max) const;
  size_t num_known() const { return known_; }
  /* Calls f(kx, ky, state) for every cell that is not unknown. */
  template <typename F>
  void ForEachKnown(F&& f) const {
    for (const auto& [id, tile] : tiles_) {
      const uint16_t x0 = static_cast<uint16_t>((id >> 16) << kTileBits), y0 = static_cast<uint16_t>((id & 0xFFFF) << kTileBits);
      for (int i = 0; i < (1 << (2 * kTileBits)); ++i) {
        const Cell& c = tile->cells[i];
        if (c.state != CellState::kUnknown) {
          f(static_cast<uint16_t>(x0 + (i & ((1 << kTileBits) - 1))), static_cast<uint16_t>(y0 + (i >> kTileBits)), c.state);
        }
      }
    }
  }
  size_t memory_bytes() const { return tiles_.size() * (sizeof(Tile) + 32); }
  const NavGridConfig& config() const { return config_; }
  uint16_t floor_key() const { return floor_key_; }
  static uint32_t PackCell(uint16_t kx, uint16_t ky) { return (uint32_t{kx} << 16) | ky; }

 private:
  struct Cell {
    CellState state = CellState::kUnknown;
    bool dirty = false;       // queued for the next Refresh
    bool bumped = false;      // AddBump: an obstacle found by touch
    uint16_t inflation = 0;   // occupied and bumped cells within the radius, itself included
  };
  Cell* At(uint16_t kx, uint16_t ky);
  /* Adds delta to the inflation count of every cell within the radius of (kx, ky); calls
     changed(packed cell) for each whose blocked flag flipped. */
  template <typename Changed>
  void Inflate(uint16_t kx, uint16_t ky, int delta, Changed&& changed);
  const Cell* Find(uint16_t kx, uint16_t ky) const;

  // Cells live in tiles of 64 x 64 allocated where something is known, so clouds far apart
  // cost two tiles, not the area between them.
  static constexpr int kTileBits = 6;
  struct Tile {
    Cell cells[1 << (2 * kTileBits)];
  };
  static uint32_t TileId(uint16_t kx, uint16_t ky) { return (uint32_t{kx} >> kTileBits << 16) | (ky >> kTileBits); }
  static int TileOffset(uint16_t kx, uint16_t ky) {
    constexpr int m = (1 << kTileBits) - 1;
    return ((ky & m) << kTileBits) | (kx & m);
  }

  KeyMath math_;
  NavGridConfig config_;
  uint16_t floor_key_, band_lo_, band_hi_;   // z keys: the floor voxel and the band
  std::vector<std::pair<int, int>> disk_;    // cell offsets within the inflation radius
  std::unordered_map<uint32_t, std::unique_ptr<Tile>> tiles_;
  uint16_t known_x_min_ = 65535, known_y_min_ = 65535, known_x_max_ = 0, known_y_max_ = 0;   // cells ever known
  std::vector<uint32_t> dirty_;      // cells queued for Refresh, each once (Cell::dirty)
  uint32_t last_tile_id_ = ~uint32_t{0};   // the tile of the latest At(): neighbours share it
  Tile* last_tile_ = nullptr;
  size_t known_ = 0;
};

/* The navigation grid's band and inflation for a robot: its height, and its
   circumscribed radius plus one voxel. */
NavGridConfig NavGridFor(const RobotModel& robot, double resolution_m);

}  // namespace save::planner
