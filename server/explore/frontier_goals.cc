#include "server/explore/frontier_goals.h"

#include <algorithm>
#include <cmath>

namespace save::planner {
namespace {

double Clearance(const NavGrid& grid, const KeyMath& keys, double x, double y) {
  uint16_t kx = 0, ky = 0;
  if (!keys.ToKey(x, &kx) || !keys.ToKey(y, &ky)) return 0.0;
  const int r = static_cast<int>(std::ceil(1.0 / keys.resolution()));
  double best = 1.0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (grid.Blocked(static_cast<uint16_t>(kx + dx), static_cast<uint16_t>(ky + dy))) {
        best = std::min(best, std::hypot(dx, dy) * keys.resolution());
      }
    }
  }
  return std::max(best, keys.resolution());
}

}  // namespace

bool FrontierBlacklisted(const ExplorationState& state, double x, double y, const FrontierParams& params) {
  for (const FrontierRecord& f : state.frontiers) {
    if (std::hypot(f.x - x, f.y - y) < kSameFrontierM && (f.failures > 0 || f.reached >= params.max_reached)) return true;
  }
  return false;
}

FrontierChoice ChooseFrontierGoal(const SemanticMap& map, GoalReacher* reacher, const Pose2D& robot,
                                  const ExplorationState& state, const FrontierParams& params,
                                  std::chrono::steady_clock::time_point deadline, const std::function<bool()>& cancelled) {
  return ChooseFrontierGoal(map, ClusterFrontiers(map.frontiers().cells(), map.keys(), params.min_cluster_cells), reacher,
                            robot, state, params, deadline, cancelled);
}

FrontierChoice ChooseFrontierGoal(const SemanticMap& map, const std::vector<FrontierCluster>& clusters,
                                  GoalReacher* reacher, const Pose2D& robot, const ExplorationState& state,
                                  const FrontierParams& params, std::chrono::steady_clock::time_point deadline,
                                  const std::function<bool()>& cancelled) {
  FrontierChoice best;
  const KeyMath& keys = map.keys();
  best.clusters = clusters.size();
  double best_score = -1.0;
  size_t unreachable = 0;
  for (const FrontierCluster& cluster : clusters) {
    if (FrontierBlacklisted(state, cluster.centroid.x(), cluster.centroid.y(), params)) {
      ++best.blacklisted;
      continue;
    }
    // The cells nearest the centroid, in turn, until one passes the checks.
    std::vector<std::pair<double, Eigen::Vector2d>> cells;
    for (const uint32_t c : cluster.cells) {
      const Eigen::Vector2d p(keys.ToCoord(static_cast<uint16_t>(c >> 16)), keys.ToCoord(static_cast<uint16_t>(c & 0xFFFF)));
      cells.emplace_back((p - cluster.centroid).norm(), p);
    }
    std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    bool found = false;
    for (size_t i = 0; i < std::min<size_t>(10, cells.size()) && !found; ++i) {
      const Eigen::Vector2d& p = cells[i].second;
      const double d = std::hypot(p.x() - robot.x, p.y() - robot.y);
      if (d < params.min_distance_m) continue;
      const double heading = std::atan2(p.y() - robot.y, p.x() - robot.x);
      const Pose2D goal{p.x(), p.y(), heading};
      std::string detail;
      if (reacher->Check(goal, {}, &detail) != Reach::kUnchecked) continue;
      found = true;
      const double h = std::abs(WrapAngle(heading - robot.yaw));
      const double score = std::pow(d, params.weight_distance) *
                           std::pow(1.0 / std::max(std::cos(h), 0.1), params.weight_heading) *
                           std::pow(Clearance(map.nav_grid(), keys, p.x(), p.y()), params.weight_clearance);
      if (score > best_score) {
        best_score = score;
        best.goal = goal;
        best.centroid = cluster.centroid;
        best.cluster_cells = cluster.size();
        best.found = true;
      }
    }
    if (!found) ++unreachable;
  }
  if (!best.found) {
    best.detail = std::to_string(clusters.size()) + " frontier cluster(s): " + std::to_string(best.blacklisted) +
                  " blacklisted, " + std::to_string(unreachable) + " without a reachable viewpoint";
    return best;
  }
  const PlannedPath path = reacher->Plan(best.goal, deadline, cancelled);
  if (!path.found) {
    best.found = false;
    best.detail = "no path to the best frontier viewpoint: " + path.detail;
    return best;
  }
  best.path = path.waypoints;
  for (int t = 1; t <= params.look_around_turns; ++t) {
    best.path.push_back({best.goal.x, best.goal.y, best.goal.yaw + t * params.look_around_turn_rad});
  }
  return best;
}

}  // namespace save::planner
