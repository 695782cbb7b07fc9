#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "server/reach/reachability.h"

namespace save::planner {
namespace {

// A cell's 8 neighbours, in rows from below: the steps along x and y.
constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

}  // namespace

GridReach::GridReach(const SemanticMap& map, const Pose2D& start, bool unknown_is_obstacle, double margin_m)
    : map_(map), unknown_is_obstacle_(unknown_is_obstacle), start_(start) {
  const KeyMath& keys = map.keys();
  const NavGrid& grid = map.nav_grid();
  free_radius_m_ = grid.config().inflation_radius_m;
  uint16_t xmin, ymin, xmax, ymax;
  grid.Extent(&xmin, &ymin, &xmax, &ymax);
  keys.ToKey(start.x, &start_x_);
  keys.ToKey(start.y, &start_y_);
  const int margin = static_cast<int>(std::ceil(margin_m / map.resolution()));
  int lo_x = start_x_ - margin, hi_x = start_x_ + margin, lo_y = start_y_ - margin, hi_y = start_y_ + margin;
  if (xmin <= xmax) {
    lo_x = std::min(lo_x, xmin - margin);
    hi_x = std::max(hi_x, xmax + margin);
    lo_y = std::min(lo_y, ymin - margin);
    hi_y = std::max(hi_y, ymax + margin);
  }
  // At most 2000 x 2000 cells (100 m at 5 cm) around the robot: a robot far from what it
  // mapped searches its own surroundings, not the whole gap.
  constexpr int kMaxHalfSpan = 1000;
  lo_x = std::max(lo_x, start_x_ - kMaxHalfSpan);
  hi_x = std::min(hi_x, start_x_ + kMaxHalfSpan);
  lo_y = std::max(lo_y, start_y_ - kMaxHalfSpan);
  hi_y = std::min(hi_y, start_y_ + kMaxHalfSpan);
  x0_ = std::max(0, lo_x);
  y0_ = std::max(0, lo_y);
  width_ = std::min(65535, hi_x) - x0_ + 1;
  height_ = std::min(65535, hi_y) - y0_ + 1;
  // The grid's answer for every cell of the window in one pass; the search then costs a
  // byte per neighbour (Traversable's own rule for the cells around the start aside).
  map.nav_grid().Passable(static_cast<uint16_t>(x0_), static_cast<uint16_t>(y0_), width_, height_,
                          unknown_is_obstacle_, &passable_);
  // Traversable's rule for the robot's own surroundings: the cells within the radius of
  // its position may be entered whatever the grid says.
  std::vector<uint8_t> open = passable_;
  const int near = static_cast<int>(std::ceil(free_radius_m_ / map.resolution())) + 1;
  for (int y = std::max<int>(y0_, start_y_ - near); y <= std::min<int>(y0_ + height_ - 1, start_y_ + near); ++y) {
    for (int x = std::max<int>(x0_, start_x_ - near); x <= std::min<int>(x0_ + width_ - 1, start_x_ + near); ++x) {
      if (std::hypot(keys.ToCoord(uint16_t(x)) - start_.x, keys.ToCoord(uint16_t(y)) - start_.y) <= free_radius_m_) {
        open[static_cast<size_t>(y - y0_) * width_ + (x - x0_)] = 1;
      }
    }
  }
  parent_.assign(passable_.size(), kUnreached);
  // Breadth first, in the order the cells were reached (a vector read from the front), the
  // 8 neighbours in rows from below; a reached cell is closed in `open`.
  const int32_t w = width_;
  const int32_t offsets[8] = {-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
  std::vector<int32_t> queue;
  queue.reserve(std::min<size_t>(passable_.size(), 1 << 20));
  const int32_t first = (start_y_ - y0_) * w + (start_x_ - x0_);
  parent_[static_cast<size_t>(first)] = -1;
  open[static_cast<size_t>(first)] = 0;
  queue.push_back(first);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int32_t at = queue[head];
    const int x = at % w, y = at / w;
    const bool inside = x > 0 && y > 0 && x < w - 1 && y < height_ - 1;   // all 8 neighbours in the window
    for (int n = 0; n < 8; ++n) {
      if (!inside && (x + kDx[n] < 0 || y + kDy[n] < 0 || x + kDx[n] >= w || y + kDy[n] >= height_)) continue;
      const int32_t index = at + offsets[n];
      if (!open[static_cast<size_t>(index)]) continue;
      open[static_cast<size_t>(index)] = 0;
      parent_[static_cast<size_t>(index)] = at;
      queue.push_back(index);
    }
  }
}

int GridReach::Index(double x, double y) const {
  uint16_t kx, ky;
  if (!map_.keys().ToKey(x, &kx) || !map_.keys().ToKey(y, &ky)) return -1;
  if (kx < x0_ || ky < y0_ || kx >= x0_ + width_ || ky >= y0_ + height_) return -1;
  return (ky - y0_) * width_ + (kx - x0_);
}

bool GridReach::Reachable(double x, double y) const {
  const int i = Index(x, y);
  return i >= 0 && parent_[static_cast<size_t>(i)] != kUnreached;
}

bool GridReach::Traversable(double x, double y) const {
  // Where the robot stands now is free whatever the map says: it is there.
  if (std::hypot(x - start_.x, y - start_.y) <= free_radius_m_) return true;
  uint16_t kx, ky;
  if (!map_.keys().ToKey(x, &kx) || !map_.keys().ToKey(y, &ky)) return false;
  if (kx >= x0_ && ky >= y0_ && kx < x0_ + width_ && ky < y0_ + height_) {
    return passable_[static_cast<size_t>(ky - y0_) * width_ + (kx - x0_)] != 0;
  }
  const NavGrid& grid = map_.nav_grid();
  if (grid.Blocked(kx, ky)) return false;
  return !(unknown_is_obstacle_ && grid.State(kx, ky) == CellState::kUnknown);
}

bool GridReach::SegmentTraversable(double x0, double y0, double x1, double y1) const {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * map_.resolution()))));
  for (int i = 0; i <= steps; ++i) {
    const double t = double(i) / steps;
    if (!Traversable(x0 + t * (x1 - x0), y0 + t * (y1 - y0))) return false;
  }
  return true;
}

double GridReach::PathLengthM(double x, double y) const {
  const int end = Index(x, y);
  if (end < 0 || parent_[static_cast<size_t>(end)] == kUnreached) return -1.0;
  if (length_.empty()) ShortestLengths();
  return length_[static_cast<size_t>(end)];
}

void GridReach::ShortestLengths() const {
  // Dijkstra from the start over the cells the search reached (the connected ones), a
  // voxel a straight step and sqrt(2) voxels a diagonal one; ties in the heap broken by
  // the cell's index, so the order, and each float sum, is the same on every run.
  const int32_t w = width_;
  const int32_t offsets[8] = {-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
  const float res = static_cast<float>(map_.resolution());
  const float diagonal = static_cast<float>(std::sqrt(2.0) * map_.resolution());
  length_.assign(parent_.size(), std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  const int32_t first = (start_y_ - y0_) * w + (start_x_ - x0_);   // the search's start, parent -1
  length_[static_cast<size_t>(first)] = 0.0f;
  heap.push({0.0f, first});
  while (!heap.empty()) {
    const auto [d, at] = heap.top();
    heap.pop();
    if (d > length_[static_cast<size_t>(at)]) continue;   // reached shorter since
    const int x = at % w, y = at / w;
    for (int n = 0; n < 8; ++n) {
      if (x + kDx[n] < 0 || y + kDy[n] < 0 || x + kDx[n] >= w || y + kDy[n] >= height_) continue;
      const int32_t next = at + offsets[n];
      if (parent_[static_cast<size_t>(next)] == kUnreached) continue;
      const float through = d + (kDx[n] != 0 && kDy[n] != 0 ? diagonal : res);
      if (through < length_[static_cast<size_t>(next)]) {
        length_[static_cast<size_t>(next)] = through;
        heap.push({through, next});
      }
    }
  }
}

std::vector<Pose2D> GridReach::GridPath(const Pose2D& goal) const {
  const int end = Index(goal.x, goal.y);
  if (end < 0 || parent_[static_cast<size_t>(end)] == kUnreached) return {};
  std::vector<Pose2D> cells;
  for (int i = end; i >= 0; i = parent_[static_cast<size_t>(i)]) {
    const uint16_t kx = static_cast<uint16_t>(x0_ + i % width_), ky = static_cast<uint16_t>(y0_ + i / width_);
    cells.push_back({map_.keys().ToCoord(kx), map_.keys().ToCoord(ky), 0.0});
  }
  std::reverse(cells.begin(), cells.end());
  cells.front() = {start_.x, start_.y, start_.yaw};
  cells.back() = goal;
  // Shortcut: from each kept point, jump to the farthest point still in straight sight.
  std::vector<Pose2D> path = {cells.front()};
  size_t at = 0;
  while (at + 1 < cells.size()) {
    size_t next = at + 1;
    for (size_t j = cells.size() - 1; j > at + 1; --j) {
      if (SegmentTraversable(cells[at].x, cells[at].y, cells[j].x, cells[j].y)) {
        next = j;
        break;
      }
    }
    path.push_back(cells[next]);
    at = next;
  }
  path.back() = goal;
  return path;
}

}  // namespace save::planner
