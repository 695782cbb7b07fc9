#include "server/nbv/info_gain.h"

#include <cmath>

#include "server/map/ray_keys.h"
#include "server/nbv/occlusion_grid.h"

namespace save::planner {
namespace {

// A ray whose visibility fell below this ends: all it could add is below 2e-6 (a run of
// unknown voxels halves it each time), far under any gain threshold.
constexpr double kMinVisibility = 1e-6;

double Entropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

double Probability(float log_odds) { return std::isnan(log_odds) ? 0.5 : 1.0 - 1.0 / (1.0 + std::exp(double(log_odds))); }

bool NextToOccupied(const SemanticMap& map, const VoxelKey& k) {
  const VoxelKey n[6] = {{uint16_t(k.x + 1), k.y, k.z}, {uint16_t(k.x - 1), k.y, k.z}, {k.x, uint16_t(k.y + 1), k.z},
                         {k.x, uint16_t(k.y - 1), k.z}, {k.x, k.y, uint16_t(k.z + 1)}, {k.x, k.y, uint16_t(k.z - 1)}};
  for (const VoxelKey& v : n) {
    if (map.State(v) == VoxelState::kOccupied) return true;
  }
  return false;
}

}  // namespace

bool ParseGainMetric(const std::string& name, GainMetric* metric) {
  if (name.empty() || name == "unobserved-voxel") *metric = GainMetric::kUnobservedVoxel;
  else if (name == "occlusion-aware") *metric = GainMetric::kOcclusionAware;
  else if (name == "average-entropy") *metric = GainMetric::kAverageEntropy;
  else if (name == "rear-side-voxel") *metric = GainMetric::kRearSideVoxel;
  else if (name == "rear-side-entropy") *metric = GainMetric::kRearSideEntropy;
  else if (name == "proximity-count") *metric = GainMetric::kProximityCount;
  else if (name == "area-factor") *metric = GainMetric::kAreaFactor;
  else return false;
  return true;
}

double AreaFactor(double x, double alpha) {
  if (x <= alpha) return -2.0 / (alpha * alpha * alpha) * x * x * x + 3.0 / (alpha * alpha) * x * x;
  const double a1 = alpha - 1.0;
  return (-2.0 * x * x * x + 3.0 * (alpha + 1.0) * x * x - 6.0 * alpha * x + (3.0 * alpha - 1.0)) / (a1 * a1 * a1);
}

GainScorer::GainScorer(const SemanticMap& map, const GainQuery& q, GainMetric metric)
    : map_(map),
      metric_(metric),
      needs_entropy_(metric == GainMetric::kOcclusionAware || metric == GainMetric::kAverageEntropy ||
                     metric == GainMetric::kRearSideEntropy),
      occupied_log_odds_(map.occupied_log_odds()),
      origin_(q.X_WC.translation()),
      range_(q.camera.range_max_m) {
  const KeyMath& keys = map.keys();
  keys.ToKey(float(q.box_min.x()), float(q.box_min.y()), float(q.box_min.z()), &lo_);
  keys.ToKey(float(q.box_max.x()), float(q.box_max.y()), float(q.box_max.z()), &hi_);
  const double res = map.resolution();
  box_min_ = {keys.ToCoord(lo_.x) - 0.5 * res, keys.ToCoord(lo_.y) - 0.5 * res, keys.ToCoord(lo_.z) - 0.5 * res};
  box_max_ = {keys.ToCoord(hi_.x) + 0.5 * res, keys.ToCoord(hi_.y) + 0.5 * res, keys.ToCoord(hi_.z) + 0.5 * res};
  // The rays of a rays_h-wide pinhole image with the camera's horizontal field of view.
  const double f = 0.5 * q.rays_h / std::tan(0.5 * q.camera.fov_h_rad);
  const double cx = 0.5 * q.rays_h, cy = 0.5 * q.rays_v;
  const Eigen::Matrix3d R = q.X_WC.linear();
  directions_.reserve(static_cast<size_t>(q.rays_h) * q.rays_v);
  for (int v = 0; v < q.rays_v; ++v) {
    for (int u = 0; u < q.rays_h; ++u) directions_.push_back(R * Eigen::Vector3d(f, cx - u - 0.5, cy - v - 0.5).normalized());
  }
}

Eigen::Vector3f GainScorer::RayEnd(const Eigen::Vector3d& d) const { return (origin_ + range_ * d).cast<float>(); }

void GainScorer::Known(float log_odds, double* p, double* h) {
  if (log_odds != memo_log_odds_) {   // NaN (unknown) never equals: callers handle it
    memo_log_odds_ = log_odds;
    memo_p_ = Probability(log_odds);
    memo_h_ = needs_entropy_ ? Entropy(memo_p_) : 0.0;
  }
  *p = memo_p_;
  *h = memo_h_;
}

bool GainScorer::VisitInBox(const VoxelKey& k, float log_odds) {
  const VoxelState state = map_.StateOf(log_odds);
  static const double kUnknownEntropy = Entropy(0.5);
  double p = 0.5, h = needs_entropy_ ? kUnknownEntropy : 0.0;
  if (!std::isnan(log_odds)) Known(log_odds, &p, &h);
  hit_box_ = true;
  switch (metric_) {
    case GainMetric::kUnobservedVoxel:
      if (state == VoxelState::kUnknown) ray_score_ += visibility_;
      break;
    case GainMetric::kOcclusionAware: ray_score_ += visibility_ * h; break;
    case GainMetric::kAverageEntropy:
      ray_entropy_ += h;
      ++ray_entropy_count_;
      break;
    case GainMetric::kRearSideVoxel:
      if (state == VoxelState::kOccupied && previous_unknown_) ray_score_ += 1.0;
      break;
    case GainMetric::kRearSideEntropy:
      if (state == VoxelState::kUnknown) {
        run_ += visibility_ * h;
      } else if (state == VoxelState::kOccupied) {
        if (previous_unknown_) ray_score_ += run_ + visibility_ * h;
      } else {
        run_ = 0.0;
      }
      break;
    case GainMetric::kProximityCount:
      if (state == VoxelState::kUnknown && NextToOccupied(map_, k)) ray_score_ += visibility_;
      break;
    case GainMetric::kAreaFactor:
      if (first_in_box_ && state == VoxelState::kUnknown && NextToOccupied(map_, k)) area_class_ = 2;
      if (!seen_known_in_box_ && state == VoxelState::kOccupied && area_class_ == 0) area_class_ = 1;
      break;
  }
  first_in_box_ = false;
  if (state != VoxelState::kUnknown) seen_known_in_box_ = true;
  if (state == VoxelState::kOccupied) {
    ended_occupied_ = true;
    return false;   // the ray ends on the surface
  }
  previous_unknown_ = state == VoxelState::kUnknown;
  visibility_ *= 1.0 - p;
  // Below this the voxels further along cannot show in any score: the ray ends.
  return visibility_ >= kMinVisibility;
}

void GainScorer::EndRay() {
  total_ += ray_score_;
  if (hit_box_) ++rays_in_box_;
  if (area_class_ == 1) ++occupied_rays_;
  if (area_class_ == 2) ++plane_rays_;
  if (ended_occupied_) {
    entropy_sum_ += ray_entropy_;
    entropy_count_ += ray_entropy_count_;
  }
  visibility_ = 1.0;
  run_ = ray_score_ = ray_entropy_ = 0.0;
  ray_entropy_count_ = area_class_ = 0;
  previous_unknown_ = seen_known_in_box_ = hit_box_ = ended_occupied_ = false;
  first_in_box_ = true;
}

double GainScorer::Result() const {
  switch (metric_) {
    case GainMetric::kAverageEntropy: return entropy_count_ ? entropy_sum_ / entropy_count_ : 0.0;
    case GainMetric::kAreaFactor:
      if (rays_in_box_ == 0) return 0.0;
      return AreaFactor(double(occupied_rays_) / rays_in_box_, 0.2) + AreaFactor(double(plane_rays_) / rays_in_box_, 0.8);
    default: return total_;
  }
}

double ComputeGain(const SemanticMap& map, const GainQuery& query, GainMetric metric) {
  GainScorer scorer(map, query, metric);
  const Eigen::Vector3d& o = scorer.origin();
  const Eigen::Vector3f origin = o.cast<float>();
  const double res = map.resolution();
  const Eigen::Vector3d& lo = scorer.box_min_W();
  const Eigen::Vector3d& hi = scorer.box_max_W();
  const double range = query.camera.range_max_m;
  VoxelStore::Cursor cursor(map.store());
  size_t ray = 0;
  for (const Eigen::Vector3d& d : scorer.directions()) {
    if (query.stop && (++ray & 4095) == 0 && query.stop()) break;
    // Slab test: a ray that never enters the box (grown by a voxel, since the walked voxels
    // and not the exact ray decide) within range scores nothing.
    double t0 = 0.0, t1 = range;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < lo[k] - res || o[k] > hi[k] + res) t0 = range + 1.0;
        continue;
      }
      double a = (lo[k] - res - o[k]) / d[k], b = (hi[k] + res - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1) continue;
    // Voxels entered before the (grown) box less two voxels lie outside the box: when none
    // of them can be occupied either, the walk starts after them.
    double skip = 0.0;
    const double cut = t0 - 2.0 * res;
    if (query.occluders != nullptr && cut > 0.0 && query.occluders->SegmentClear(o, d, cut)) skip = cut;
    // Past the box nothing can score: a DDA step crosses one voxel boundary, so
    // sqrt(3) (t1 - skip) / res + 3 steps take the walk beyond it.
    const size_t max_steps = static_cast<size_t>((t1 - skip) / res * 1.7321) + 3;
    const Eigen::Vector3f end = scorer.RayEnd(d);
    size_t steps = 0;
    ForEachRayKey(
        map.keys(), origin.x(), origin.y(), origin.z(), end.x(), end.y(), end.z(),
        [&](const VoxelKey& k) {
          if (++steps > max_steps) return false;
          return scorer.Visit(k, cursor.Get(k));
        },
        skip);
    scorer.EndRay();
  }
  return scorer.Result();
}

}  // namespace save::planner
