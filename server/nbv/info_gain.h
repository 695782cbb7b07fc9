// Volumetric information gain of a candidate view of one target object.
//
// Rays: gain_rays_h x gain_rays_v over the camera's real field of view (pinhole pixel
// centres of a gain_rays_h-wide image with the same focal geometry), from the candidate's
// camera pose, up to the camera's range. Voxels are visited in OctoMap's order
// (ray_keys.h). Every metric is object-centric: only the voxels inside the target's box
// score, but any occupied voxel on the way (another object, a wall) ends the ray.
// p is a voxel's occupancy probability (0.5 when never observed); the visibility of an
// in-box voxel is P_v = prod over the in-box voxels before it on the ray of (1 - p) —
// outside the box only occupied voxels occlude, since the unknown space between a
// candidate and the object is mostly free and would otherwise make every gain vanish
// (0.5^50 through 2.5 m of unknown voxels); H(p) is the entropy in nats. A ray ends where
// its visibility drops below 1e-6 (20 unknown voxels): what it could add beyond is below
// 2e-6. "Unknown" is the map's unknown state (never observed, or between the
// free and occupied thresholds).
//
// Metrics (names as NextBestViewRequest.gain_metric takes them):
//   unobserved-voxel   sum of P_v over unknown voxels in the box (the paper's; with p = 0.5
//                      a ray adds 0.5 + 0.25 + ... like the original's 0.5^k)
//   occlusion-aware    sum of P_v H(p) over all voxels in the box
//   average-entropy    over rays that end on an occupied voxel in the box: the mean H(p)
//                      of their in-box voxels
//   rear-side-voxel    number of rays ending on an occupied in-box voxel right after an
//                      unknown one
//   rear-side-entropy  per such ray, sum of P_v H(p) over the run of unknown voxels before
//                      the occupied one, plus its own P_v H(p)
//   proximity-count    unknown in-box voxels next to (6-neighbour) an occupied voxel,
//                      weighted by P_v: unknown space just behind seen surfaces
//   area-factor        Vasquez-Gomez: rays hitting the box are classed occupied (first
//                      known in-box voxel occupied) / occlusion-plane (first in-box voxel
//                      unknown next to an occupied one) / other; gain f_0.2(x_o) + f_0.8(x_p)
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/robot_models.h"
#include "server/map/semantic_map.h"

namespace save::planner {

enum class GainMetric {
  kUnobservedVoxel,
  kOcclusionAware,
  kAverageEntropy,
  kRearSideVoxel,
  kRearSideEntropy,
  kProximityCount,
  kAreaFactor
};

/* Empty = unobserved-voxel. false for an unknown name. */
bool ParseGainMetric(const std::string& name, GainMetric* metric);

struct GainQuery {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  // the candidate camera, C: x forward, y left, z up
  int rays_h = 320;
  int rays_v = 240;
  CameraModel camera;           // field of view and range
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();   // the target's box, already inflated
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  // Asked every 4096 rays; true abandons the gain (its value is then meaningless).
  std::function<bool()> stop;
  // Optional: where occupied voxels may be. With it, a ray's stretch before the box that
  // can pass no occupied voxel is skipped instead of walked; the scores stay the same.
  const class OcclusionGrid* occluders = nullptr;
};

/* The gain, skipping rays that cannot reach the box and stopping each ray past it. */
double ComputeGain(const SemanticMap& map, const GainQuery& query, GainMetric metric);

/* Scores the voxels of a query's rays, whatever walks them: ComputeGain, or a reference
   that walks every ray to the camera's range (tests, and the benchmark's OctoMap
   baseline). Feed each ray's voxels in order with Visit() until it returns false, then
   EndRay(); Result() after the last ray. */
class GainScorer {
 public:
  GainScorer(const SemanticMap& map, const GainQuery& query, GainMetric metric);
  /* The query's ray directions in W, row by row (unit vectors). */
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
  /* Where each ray's walk ends: the camera's range along it. */
  Eigen::Vector3f RayEnd(const Eigen::Vector3d& direction) const;
  const Eigen::Vector3d& origin() const { return origin_; }
  /* The box as voxel keys (inclusive) and in W (the union of those voxels). */
  VoxelKey box_lo() const { return lo_; }
  VoxelKey box_hi() const { return hi_; }
  const Eigen::Vector3d& box_min_W() const { return box_min_; }
  const Eigen::Vector3d& box_max_W() const { return box_max_; }

  /* One voxel of the current ray with its log-odds (NaN = unknown); false = the ray
     ends here (an occupied voxel). */
  bool Visit(const VoxelKey& key, float log_odds) {
    const bool in_box = key.x >= lo_.x && key.x <= hi_.x && key.y >= lo_.y && key.y <= hi_.y && key.z >= lo_.z &&
                        key.z <= hi_.z;
    // Outside the target's box only an occupied voxel hides it (NaN, unknown, compares false).
    if (!in_box) return !(log_odds >= occupied_log_odds_);
    return VisitInBox(key, log_odds);
  }
  void EndRay();
  double Result() const;

 private:
  bool VisitInBox(const VoxelKey& key, float log_odds);
  /* p and H(p) of a log-odds, remembered for the last known value met: a map's known
     voxels take few distinct values (sums of the hit and miss steps, clamped), so runs of
     them cost no exp() or log(). */
  void Known(float log_odds, double* p, double* h);

  const SemanticMap& map_;
  GainMetric metric_;
  bool needs_entropy_;
  float memo_log_odds_ = std::numeric_limits<float>::quiet_NaN();
  double memo_p_ = 0.5, memo_h_ = 0.0;
  float occupied_log_odds_;
  std::vector<Eigen::Vector3d> directions_;
  Eigen::Vector3d origin_;
  double range_;
  VoxelKey lo_, hi_;
  Eigen::Vector3d box_min_, box_max_;
  // The current ray.
  double visibility_ = 1.0, run_ = 0.0, ray_score_ = 0.0, ray_entropy_ = 0.0;
  int ray_entropy_count_ = 0, area_class_ = 0;
  bool previous_unknown_ = false, first_in_box_ = true, seen_known_in_box_ = false, hit_box_ = false,
       ended_occupied_ = false;
  // All rays.
  double total_ = 0.0, entropy_sum_ = 0.0;
  int entropy_count_ = 0, rays_in_box_ = 0, occupied_rays_ = 0, plane_rays_ = 0;
};

/* Vasquez-Gomez's area factor f_alpha(x). */
double AreaFactor(double x, double alpha);

}  // namespace save::planner
