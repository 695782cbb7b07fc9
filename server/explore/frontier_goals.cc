#include "server/explore/frontier_goals.h"

#include <algorithm>
#include <cmath>

namespace save::planner {
namespace {

// Set-back viewpoints per cluster: every 30 degrees, so that one of them lies within 15
// degrees of any free direction the cluster is seen from.
constexpr int kSetBackViews = 12;

/* Distance to the nearest blocked cell, searched within 1 m and at most 20 cells, floored
   at one cell. Keys beyond the key range count as free. */
double Clearance(const NavGrid& grid, const KeyMath& keys, double x, double y) {
  uint16_t kx = 0, ky = 0;
  if (!keys.ToKey(x, &kx) || !keys.ToKey(y, &ky)) return 0.0;
  const int r = std::min(20, static_cast<int>(std::ceil(1.0 / keys.resolution())));
  double best = r * keys.resolution();
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int cx = kx + dx, cy = ky + dy;
      if (cx < 0 || cy < 0 || cx > 0xFFFF || cy > 0xFFFF) continue;
      if (grid.Blocked(static_cast<uint16_t>(cx), static_cast<uint16_t>(cy))) {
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
  FrontierChoice out;
  const KeyMath& keys = map.keys();
  out.clusters = clusters.size();
  const auto out_of_time = [&] {
    out.timed_out = std::chrono::steady_clock::now() >= deadline || (cancelled && cancelled());
    return out.timed_out;
  };
  struct Viewpoint {
    double score;
    Pose2D goal;
    const FrontierCluster* cluster;
  };
  std::vector<Viewpoint> viewpoints;
  size_t unreachable = 0;
  for (const FrontierCluster& cluster : clusters) {
    if (out_of_time()) return out;
    if (FrontierBlacklisted(state, cluster.centroid.x(), cluster.centroid.y(), params)) {
      ++out.blacklisted;
      out.left.push_back({cluster.centroid, cluster.size(), FrontierLeft::Why::kBlacklisted});
      continue;
    }
    // Set-back viewpoints facing the centroid (when asked for), then the cells nearest
    // the centroid, in turn, until one passes the checks.
    std::vector<std::pair<double, Eigen::Vector2d>> cells;
    for (const uint32_t c : cluster.cells) {
      const Eigen::Vector2d p(keys.ToCoord(static_cast<uint16_t>(c >> 16)), keys.ToCoord(static_cast<uint16_t>(c & 0xFFFF)));
      cells.emplace_back((p - cluster.centroid).norm(), p);
    }
    const size_t tries = std::min<size_t>(10, cells.size());
    std::partial_sort(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(tries), cells.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Pose2D> goals;
    if (params.view_distance_m > 0) {
      for (int k = 0; k < kSetBackViews; ++k) {
        const double a = 2 * M_PI * k / kSetBackViews;
        const Eigen::Vector2d p = cluster.centroid + params.view_distance_m * Eigen::Vector2d(std::cos(a), std::sin(a));
        goals.push_back({p.x(), p.y(), std::atan2(cluster.centroid.y() - p.y(), cluster.centroid.x() - p.x())});
      }
    }
    const size_t set_back = goals.size();
    for (size_t i = 0; i < tries; ++i) {
      const Eigen::Vector2d& p = cells[i].second;
      goals.push_back({p.x(), p.y(), std::atan2(p.y() - robot.y, p.x() - robot.x)});
    }
    bool found = false, by_construction = true;
    for (size_t i = 0; i < goals.size() && !found; ++i) {
      const Pose2D& goal = goals[i];
      const double d = std::hypot(goal.x - robot.x, goal.y - robot.y);
      if (d < params.min_distance_m) {
        by_construction = by_construction && i < set_back;
        continue;
      }
      std::string detail;
      const Reach reach = reacher->Check(goal, {}, &detail);
      if (reach != Reach::kUnchecked) {
        // A set-back viewpoint may fail anywhere; the verdict is the cells' own.
        by_construction = by_construction && (i < set_back || reach == Reach::kGoalInCollision || reach == Reach::kNoPath);
        continue;
      }
      found = true;
      double score;
      if (params.cost_aware) {
        score = double(cluster.size()) / (d + 1.0);
      } else {
        const double h = std::abs(WrapAngle(goal.yaw - robot.yaw));
        score = std::pow(d, params.weight_distance) * std::pow(1.0 / std::max(std::cos(h), 0.1), params.weight_heading) *
                std::pow(Clearance(map.nav_grid(), keys, goal.x, goal.y), params.weight_clearance);
      }
      viewpoints.push_back({score, goal, &cluster});
    }
    if (!found) {
      ++unreachable;
      const bool no_robot_fits = by_construction && tries > 0;
      if (no_robot_fits) ++out.unreachable_by_construction;
      out.left.push_back({cluster.centroid, cluster.size(),
                          no_robot_fits ? FrontierLeft::Why::kNoRobotFits : FrontierLeft::Why::kNoViewpoint});
    }
  }
  // Highest score first; the first one with a path wins.
  std::stable_sort(viewpoints.begin(), viewpoints.end(), [](const Viewpoint& a, const Viewpoint& b) { return a.score > b.score; });
  size_t no_path = 0;
  for (const Viewpoint& v : viewpoints) {
    if (out_of_time()) return out;
    const PlannedPath path = reacher->Plan(v.goal, deadline, cancelled);
    if (!path.found) {
      ++no_path;
      out.left.push_back({v.cluster->centroid, v.cluster->size(), FrontierLeft::Why::kNoPath});   // its one viewpoint
      continue;
    }
    out.found = true;
    out.left.clear();
    out.goal = v.goal;
    out.centroid = v.cluster->centroid;
    out.cluster_cells = v.cluster->size();
    out.path = path.waypoints;
    for (int t = 1; t <= params.look_around_turns; ++t) {
      out.path.push_back({v.goal.x, v.goal.y, v.goal.yaw + t * params.look_around_turn_rad});
    }
    return out;
  }
  out.detail = std::to_string(clusters.size()) + " frontier cluster(s): " + std::to_string(out.blacklisted) +
               " blacklisted, " + std::to_string(unreachable) + " without a reachable viewpoint (" +
               std::to_string(out.unreachable_by_construction) + " of them where no robot fits), " +
               std::to_string(no_path) + " without a path";
  return out;
}

}  // namespace save::planner
