#include "server/map/nav_grid.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace save::planner {

NavGrid::NavGrid(const KeyMath& math, const NavGridConfig& config) : math_(math), config_(config) {
  math_.ToKey(0.0, &floor_key_);   // the voxel [0, res): where floor points land
  math_.ToKey(std::max(config.band_min_m, math.resolution()), &band_lo_);
  // The top voxel is the highest whose bottom lies below the band's top, as
  // FootprintChecker's: a voxel whose bottom is at the robot's height (a desk top at
  // 0.727 m over a 0.7 m robot, in the voxel [0.70, 0.75)) does not stop the robot from
  // standing under it, while one the robot reaches into by any part does.
  math_.ToKey(std::max(config.band_max_m - kBandTopEpsilonM, 0.0), &band_hi_);
  band_lo_ = std::max<uint16_t>(band_lo_, floor_key_ + 1);
  band_hi_ = std::max(band_hi_, band_lo_);
  const int r = static_cast<int>(std::ceil(config.inflation_radius_m / math.resolution()));
  for (int dx = -r; dx <= r; ++dx) {
    for (int dy = -r; dy <= r; ++dy) {
      if (std::hypot(dx, dy) * math.resolution() <= config.inflation_radius_m + 1e-9) disk_.emplace_back(dx, dy);
    }
  }
}

NavGrid::Cell* NavGrid::At(uint16_t kx, uint16_t ky) {
  const uint32_t id = TileId(kx, ky);
  if (id != last_tile_id_ || last_tile_ == nullptr) {
    auto& tile = tiles_[id];
    if (!tile) tile = std::make_unique<Tile>();
    last_tile_id_ = id;
    last_tile_ = tile.get();
  }
  return &last_tile_->cells[TileOffset(kx, ky)];
}

const NavGrid::Cell* NavGrid::Find(uint16_t kx, uint16_t ky) const {
  const auto it = tiles_.find(TileId(kx, ky));
  return it == tiles_.end() ? nullptr : &it->second->cells[TileOffset(kx, ky)];
}

void NavGrid::MarkDirty(uint16_t kx, uint16_t ky) {
  Cell* cell = At(kx, ky);
  if (cell->dirty) return;
  cell->dirty = true;
  dirty_.push_back(PackCell(kx, ky));
}

template <typename Changed>
void NavGrid::Inflate(uint16_t kx, uint16_t ky, int delta, Changed&& changed) {
  for (const auto& [dx, dy] : disk_) {
    const uint16_t nx = static_cast<uint16_t>(kx + dx), ny = static_cast<uint16_t>(ky + dy);
    Cell* n = At(nx, ny);
    const bool was_blocked = n->inflation > 0;
    n->inflation = static_cast<uint16_t>(n->inflation + delta);
    if (was_blocked != (n->inflation > 0)) changed(PackCell(nx, ny));
  }
}

std::vector<uint32_t> NavGrid::Refresh(const StateFn& state) {
  std::unordered_set<uint32_t> changed;
  for (const uint32_t packed : dirty_) {
    const uint16_t kx = static_cast<uint16_t>(packed >> 16), ky = static_cast<uint16_t>(packed & 0xFFFF);
    bool any_occupied = false;
    for (int kz = band_lo_; kz <= band_hi_ && !any_occupied; ++kz) any_occupied = state({kx, ky, uint16_t(kz)}) == 2;
    CellState next = CellState::kUnknown;
    if (any_occupied) {
      next = CellState::kOccupied;
    } else if (state({kx, ky, floor_key_}) == 2 || state({kx, ky, static_cast<uint16_t>(floor_key_ - 1)}) == 2 ||
               state({kx, ky, band_lo_}) == 1) {
      // Floor points at z = 0 land in the voxel above or, by a float's rounding, below 0.
      next = CellState::kFree;
    }
    Cell* cell = At(kx, ky);
    cell->dirty = false;
    const CellState before = cell->state;
    if (before == next) continue;
    if (before == CellState::kUnknown) ++known_;
    if (next == CellState::kUnknown) --known_;
    if (next != CellState::kUnknown) {
      known_x_min_ = std::min(known_x_min_, kx);
      known_x_max_ = std::max(known_x_max_, kx);
      known_y_min_ = std::min(known_y_min_, ky);
      known_y_max_ = std::max(known_y_max_, ky);
    }
    cell->state = next;
    changed.insert(packed);
    if ((before == CellState::kOccupied) != (next == CellState::kOccupied)) {
      Inflate(kx, ky, next == CellState::kOccupied ? 1 : -1, [&](uint32_t c) { changed.insert(c); });
    }
  }
  dirty_.clear();
  return {changed.begin(), changed.end()};
}

CellState NavGrid::State(uint16_t kx, uint16_t ky) const {
  const Cell* c = Find(kx, ky);
  return c ? c->state : CellState::kUnknown;
}

std::vector<uint32_t> NavGrid::AddBump(uint16_t kx, uint16_t ky) {
  std::vector<uint32_t> changed;
  Cell* cell = At(kx, ky);
  if (cell->bumped) return changed;
  cell->bumped = true;
  Inflate(kx, ky, 1, [&](uint32_t c) { changed.push_back(c); });
  return changed;
}

std::vector<uint32_t> NavGrid::BumpedCells() const {
  std::vector<uint32_t> cells;
  for (const auto& [id, tile] : tiles_) {
    const uint16_t x0 = static_cast<uint16_t>((id >> 16) << kTileBits), y0 = static_cast<uint16_t>((id & 0xFFFF) << kTileBits);
    for (int i = 0; i < (1 << (2 * kTileBits)); ++i) {
      if (tile->cells[i].bumped) {
        cells.push_back(PackCell(static_cast<uint16_t>(x0 + (i & ((1 << kTileBits) - 1))),
                                 static_cast<uint16_t>(y0 + (i >> kTileBits))));
      }
    }
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

void NavGrid::Passable(uint16_t x0, uint16_t y0, int width, int height, bool unknown_is_obstacle,
                       std::vector<uint8_t>* out) const {
  // A cell no tile holds is unknown and not blocked, as State and Blocked answer.
  out->assign(static_cast<size_t>(width) * height, unknown_is_obstacle ? 0 : 1);
  const int x_end = x0 + width, y_end = y0 + height;
  constexpr int kSide = 1 << kTileBits;
  for (const auto& [id, tile] : tiles_) {
    const int tx = static_cast<int>((id >> 16) << kTileBits), ty = static_cast<int>((id & 0xFFFF) << kTileBits);
    const int xa = std::max<int>(tx, x0), xb = std::min(tx + kSide, x_end);
    const int ya = std::max<int>(ty, y0), yb = std::min(ty + kSide, y_end);
    for (int y = ya; y < yb; ++y) {
      const Cell* row = &tile->cells[(y - ty) << kTileBits];
      uint8_t* marks = out->data() + static_cast<size_t>(y - y0) * width;
      for (int x = xa; x < xb; ++x) {
        const Cell& c = row[x - tx];
        marks[x - x0] = c.inflation == 0 && !(unknown_is_obstacle && c.state == CellState::kUnknown);
      }
    }
  }
}

bool NavGrid::Bumped(uint16_t kx, uint16_t ky) const {
  const Cell* c = Find(kx, ky);
  return c != nullptr && c->bumped;
}

bool NavGrid::Blocked(uint16_t kx, uint16_t ky) const {
  const Cell* c = Find(kx, ky);
  return c != nullptr && c->inflation > 0;
}

void NavGrid::Extent(uint16_t* x_min, uint16_t* y_min, uint16_t* x_max, uint16_t* y_max) const {
  *x_min = known_x_min_;
  *y_min = known_y_min_;
  *x_max = known_x_max_;
  *y_max = known_y_max_;
}

NavGridConfig NavGridFor(const RobotModel& robot, double resolution_m) {
  NavGridConfig nav;
  nav.band_max_m = robot.height_m;
  // A voxel's extent of margin: obstacles are known as voxels, and the cell test measures
  // to their centres, so the true surface can be up to half a voxel diagonal nearer.
  nav.inflation_radius_m = robot.footprint.CircumscribedRadiusM() + resolution_m;
  return nav;
}

}  // namespace save::planner
