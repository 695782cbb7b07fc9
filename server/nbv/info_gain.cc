#include "server/nbv/info_gain.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <mutex>

#include "server/nbv/gain_walk.h"

namespace save::planner {

bool NextToOccupied(const SemanticMap& map, const VoxelKey& k) {
  const VoxelKey n[6] = {{uint16_t(k.x + 1), k.y, k.z}, {uint16_t(k.x - 1), k.y, k.z}, {k.x, uint16_t(k.y + 1), k.z},
                         {k.x, uint16_t(k.y - 1), k.z}, {k.x, k.y, uint16_t(k.z + 1)}, {k.x, k.y, uint16_t(k.z - 1)}};
  for (const VoxelKey& v : n) {
    if (map.State(v) == VoxelState::kOccupied) return true;
  }
  return false;
}

bool PassesBesideHits(const SemanticMap& map, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      const VoxelKey& key) {
  const auto it = map.labels().find(key.Pack());
  if (it == map.labels().end() || it->second.hits.empty()) return false;
  const LabelVotes& v = it->second;
  const double half = 0.5 * map.resolution();
  const double centre[3] = {map.keys().ToCoord(key.x), map.keys().ToCoord(key.y), map.keys().ToCoord(key.z)};
  // The ray's stretch [t0, t1] inside the voxel and [u0, u1] inside the hit box (grown, and
  // cut to the voxel): it meets the hits where the two overlap.
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  double u0 = t0, u1 = t1;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::max(centre[a] - half, double(v.hits.lo[a]) - kHitBoxMarginM);
    const double hi = std::min(centre[a] + half, double(v.hits.hi[a]) + kHitBoxMarginM);
    if (std::abs(direction[a]) < 1e-12) {
      // Parallel to this axis' faces: beside the hits when outside their slab.
      if (origin[a] < lo || origin[a] > hi) return true;
      continue;
    }
    double ta = (centre[a] - half - origin[a]) / direction[a], tb = (centre[a] + half - origin[a]) / direction[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    double ua = (lo - origin[a]) / direction[a], ub = (hi - origin[a]) / direction[a];
    if (ua > ub) std::swap(ua, ub);
    u0 = std::max(u0, ua);
    u1 = std::min(u1, ub);
  }
  // The walk visited the voxel, so the ray crosses it; a stretch that rounding made empty
  // (a ray through an edge) counts as meeting the hits.
  if (!(t0 <= t1)) return false;
  return std::max(t0, u0) > std::min(t1, u1);
}

double AreaFactor(double x, double alpha) {
  if (x <= alpha) return -2.0 / (alpha * alpha * alpha) * x * x * x + 3.0 / (alpha * alpha) * x * x;
  const double a1 = alpha - 1.0;
  return (-2.0 * x * x * x + 3.0 * (alpha + 1.0) * x * x - 6.0 * alpha * x + (3.0 * alpha - 1.0)) / (a1 * a1 * a1);
}

GainRays::GainRays(const SemanticMap& map, const GainQuery& q) : origin(q.X_WC.translation()), range(q.camera.range_max_m) {
  const KeyMath& keys = map.keys();
  keys.ToKey(float(q.box_min.x()), float(q.box_min.y()), float(q.box_min.z()), &box_lo);
  keys.ToKey(float(q.box_max.x()), float(q.box_max.y()), float(q.box_max.z()), &box_hi);
  const double res = map.resolution();
  box_min_W = {keys.ToCoord(box_lo.x) - 0.5 * res, keys.ToCoord(box_lo.y) - 0.5 * res, keys.ToCoord(box_lo.z) - 0.5 * res};
  box_max_W = {keys.ToCoord(box_hi.x) + 0.5 * res, keys.ToCoord(box_hi.y) + 0.5 * res, keys.ToCoord(box_hi.z) + 0.5 * res};
  const Eigen::Matrix3d R = q.X_WC.linear();
  const std::shared_ptr<const std::vector<Eigen::Vector3d>> in_C = CameraRays(q.rays_h, q.rays_v, q.camera.fov_h_rad);
  directions.reserve(in_C->size());
  for (const Eigen::Vector3d& d_C : *in_C) directions.push_back(R * d_C);
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> CameraRays(int rays_h, int rays_v, double fov_h_rad) {
  // The last few ray sets asked for, kept: a decision scores every candidate with the
  // same camera, and normalising 76,800 rays cost more than turning them.
  struct Entry {
    int h, v;
    uint64_t fov_bits;   // the field of view's bits: a NaN is a key like any other
    std::shared_ptr<const std::vector<Eigen::Vector3d>> rays;
  };
  // Never destroyed: a gain still running on a server's thread at exit may ask for them.
  static auto* const mutex = new std::mutex;
  static auto* const kept = new std::vector<Entry>;
  uint64_t fov_bits;
  std::memcpy(&fov_bits, &fov_h_rad, sizeof fov_bits);
  const auto find = [&]() -> std::shared_ptr<const std::vector<Eigen::Vector3d>> {
    for (const Entry& e : *kept) {
      if (e.h == rays_h && e.v == rays_v && e.fov_bits == fov_bits) return e.rays;
    }
    return nullptr;
  };
  {
    std::lock_guard<std::mutex> lock(*mutex);
    if (auto rays = find()) return rays;
  }
  // The rays of a rays_h-wide pinhole image with the camera's horizontal field of view.
  auto rays = std::make_shared<std::vector<Eigen::Vector3d>>();
  const double f = 0.5 * rays_h / std::tan(0.5 * fov_h_rad);
  const double cx = 0.5 * rays_h, cy = 0.5 * rays_v;
  rays->reserve(static_cast<size_t>(std::max(0, rays_h)) * static_cast<size_t>(std::max(0, rays_v)));
  for (int v = 0; v < rays_v; ++v) {
    for (int u = 0; u < rays_h; ++u) rays->push_back(Eigen::Vector3d(f, cx - u - 0.5, cy - v - 0.5).normalized());
  }
  std::lock_guard<std::mutex> lock(*mutex);
  if (auto first = find()) return first;   // another thread made the same set meanwhile
  constexpr size_t kKept = 4;
  if (kept->size() == kKept) kept->erase(kept->begin());
  kept->push_back({rays_h, rays_v, fov_bits, rays});
  return rays;
}

void RegisterBuiltinGainMetrics(NamedRegistry<GainMetricInfo>* registry);   // gains/builtin.cc

namespace {

NamedRegistry<GainMetricInfo>& Registry() {
  // Never destroyed, so no static destructor at exit has to come after its last use.
  static auto* const registry = [] {
    auto* r = new NamedRegistry<GainMetricInfo>("gain metric");
    RegisterBuiltinGainMetrics(r);
    return r;
  }();
  return *registry;
}

}  // namespace

const NamedRegistry<GainMetricInfo>& GainMetrics() { return Registry(); }

bool RegisterGainMetric(GainMetricInfo metric, std::string* error) { return AddGainMetric(&Registry(), std::move(metric), error); }

bool AddGainMetric(NamedRegistry<GainMetricInfo>* registry, GainMetricInfo metric, std::string* error) {
  if (metric.description.empty()) {   // the name: NamedRegistry::Add
    *error = "gain metric '" + metric.name + "' needs a description";
    return false;
  }
  if (metric.compute == nullptr || metric.make == nullptr) {
    *error = "gain metric '" + metric.name + "' needs both its compute and its make function (GainMetricOf makes them)";
    return false;
  }
  return registry->Add(std::move(metric), error);
}

const GainMetricInfo* FindGainMetric(const std::string& name) { return GainMetrics().Find(name); }

}  // namespace save::planner
