#include "server/nbv/info_gain.h"

#include <cmath>
#include <cstdlib>
#include <iostream>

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
  // The rays of a rays_h-wide pinhole image with the camera's horizontal field of view.
  const double f = 0.5 * q.rays_h / std::tan(0.5 * q.camera.fov_h_rad);
  const double cx = 0.5 * q.rays_h, cy = 0.5 * q.rays_v;
  const Eigen::Matrix3d R = q.X_WC.linear();
  directions.reserve(static_cast<size_t>(q.rays_h) * q.rays_v);
  for (int v = 0; v < q.rays_v; ++v) {
    for (int u = 0; u < q.rays_h; ++u) directions.push_back(R * Eigen::Vector3d(f, cx - u - 0.5, cy - v - 0.5).normalized());
  }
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
