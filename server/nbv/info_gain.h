// Volumetric information gain of a candidate view of one target object.
//
// Rays: gain_rays_h x gain_rays_v over the camera's real field of view (pinhole pixel
// centres of a gain_rays_h-wide image with the same focal geometry), from the candidate's
// camera pose, up to the camera's range. Voxels are visited in OctoMap's order
// (ray_keys.h). Every metric is object-centric: only the voxels inside the target's box
// score, but any occupied voxel on the way (another object, a wall) ends the ray — in a
// metric that passes beside hits (visible-surface), unless the ray crosses it beside the
// box of the points that hit it (PassesBesideHits).
// p is a voxel's occupancy probability (0.5 when never observed); the visibility of an
// in-box voxel is P_v = prod over the in-box voxels before it on the ray of (1 - p) —
// outside the box only occupied voxels occlude, since the unknown space between a
// candidate and the object is mostly free and would otherwise make every gain vanish
// (0.5^50 through 2.5 m of unknown voxels); H(p) is the entropy in nats. A ray ends where
// its visibility drops below 1e-6 (20 unknown voxels): what it could add beyond is below
// 2e-6. "Unknown" is the map's unknown state (never observed, or between the
// free and occupied thresholds).
//
// Metrics (names as NextBestViewRequest.gain_metric takes them; each is a scorer in its
// own file in server/nbv/gains/, see gain_walk.h):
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
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/named_registry.h"
#include "common/robot_models.h"
#include "server/map/semantic_map.h"

namespace save::planner {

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
  // Threads the walk of the rays may use; the voxels are scored in ray order whatever
  // the number, so the gain is the same on any.
  unsigned threads = 1;
};

/* A query's rays and target box, what every walk needs. */
struct GainRays {
  GainRays(const SemanticMap& map, const GainQuery& query);
  std::vector<Eigen::Vector3d> directions;   // in W, row by row (unit vectors)
  Eigen::Vector3d origin;
  double range;
  VoxelKey box_lo, box_hi;                   // the box as voxel keys (inclusive)
  Eigen::Vector3d box_min_W, box_max_W;      // and in W (the union of those voxels)
  /* Where a ray's walk ends: the camera's range along it. */
  Eigen::Vector3f RayEnd(const Eigen::Vector3d& direction) const { return (origin + range * direction).cast<float>(); }
};

/* The unit rays of a rays_h x rays_v pinhole image with that horizontal field of view, in
   the camera frame (x forward, y left, z up), row by row; the same set is shared by every
   query that asks for it. */
std::shared_ptr<const std::vector<Eigen::Vector3d>> CameraRays(int rays_h, int rays_v, double fov_h_rad);

/* One in-box voxel of a ray, as a metric scores it. */
struct InBoxVoxel {
  VoxelKey key;
  VoxelState state;
  double visibility;        // P_v: the product of (1 - p) over the in-box voxels before it
  double p, h;              // its occupancy probability and entropy (h only if the metric needs it)
  bool first_in_box;        // the ray's first voxel in the box
  bool previous_unknown;    // the in-box voxel before it was unknown
  bool seen_known_in_box;   // a known voxel came before it in the box
};

/* How a ray ended, for EndRay. */
struct RayOutcome {
  bool hit_box = false;          // it met a voxel of the box
  bool ended_occupied = false;   // on an occupied in-box voxel
};

/* Scores the voxels of a query's rays, whatever walks them: ComputeGain, a reference
   that walks every ray to the camera's range (tests), or the benchmark's OctoMap
   baseline. Feed each ray's voxels in order with Visit() until it returns false, then
   EndRay(); Result() after the last ray. Made by a metric's GainMetricInfo::make. */
class RayScorer {
 public:
  virtual ~RayScorer() = default;
  /* One voxel of the current ray with its log-odds (NaN = unknown); false = the ray ends
     here (an occupied voxel, or nothing further can score). */
  virtual bool Visit(const VoxelKey& key, float log_odds) = 0;
  virtual void EndRay() = 0;
  virtual double Result() const = 0;
  const GainRays& rays() const { return *rays_; }

 protected:
  explicit RayScorer(const GainRays* rays) : rays_(rays) {}

 private:
  const GainRays* rays_;
};

/* How far the box of a voxel's hits is grown when PassesBesideHits tests a ray against
   it. The box of the points stops short of a surface that goes on past the voxel's faces
   by up to the points' spacing (a 640-pixel row over 60 degrees puts them 1.6 mrad
   apart: 2 mm at 1.25 m, 4 mm at Dmax's 2.5 m, more at grazing angles), and a ray through
   that sliver would pass a wall. Measured with s-ave-plus on the five worlds
   (docs/algorithms.md): without the margin the episodes ran 1.2-1.6 times longer, with
   views into gaps that are not there; 5 mm saw less under the desks of phd_office. A
   voxel hit by a few points has a small box, so rays pass it more often than its surface
   would let them: an optimistic gain, which the view's capture then corrects (using the
   box only from 4 hits on measured no better: phd_office 0.887 by 900 s). */
inline constexpr double kHitBoxMarginM = 0.002;

/* Whether the ray from `origin` along unit `direction` crosses the occupied voxel `key`
   without meeting the box of the points that hit it (LabelVotes, grown by
   kHitBoxMarginM): the voxel's surface lies beside the ray, as a desk top's underside lies
   above a ray that passes under it in the same voxel. False for a voxel without a
   recorded box, and when the ray's stretch in the voxel cannot be computed. */
bool PassesBesideHits(const SemanticMap& map, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      const VoxelKey& key);

/* What a walk hands a metric that passes beside hits (GainMetricInfo::passes_beside_hits)
   for an occupied voxel the ray crosses beside its hits: empty space, log-odds -infinity
   (probability 0, free, visibility unchanged). */
inline constexpr float kBesideHitsLogOdds = -std::numeric_limits<float>::infinity();

/* What such a walk hands the metric for voxel `key` of the ray (origin, direction), whose
   log-odds is `log_odds`: kBesideHitsLogOdds when the voxel is occupied and the ray passes
   beside its hits, else the log-odds itself. */
inline float LogOddsBesideHits(const SemanticMap& map, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               const VoxelKey& key, float log_odds) {
  return log_odds >= map.occupied_log_odds() && PassesBesideHits(map, origin, direction, key) ? kBesideHitsLogOdds
                                                                                              : log_odds;
}

/* A gain metric: a small scorer in its own file (server/nbv/gains/), registered by name. */
struct GainMetricInfo {
  std::string name;          // as NextBestViewRequest.gain_metric takes it
  std::string description;   // one line

  /* The gain of a query: the fast walk (skipping rays that cannot reach the box and
     stopping each ray where it leaves it) with this metric's scorer chosen once, not per
     voxel. */
  double (*compute)(const SemanticMap& map, const GainQuery& query) = nullptr;
  /* The metric's scorer, for walks made elsewhere. */
  std::unique_ptr<RayScorer> (*make)(const SemanticMap& map, const GainQuery& query) = nullptr;
  // Its walks hand it an occupied voxel the ray crosses beside the voxel's hits as empty
  // space (PassesBesideHits, kBesideHitsLogOdds); a walk made elsewhere (make) must do
  // the same. Set from the metric's kPassesBesideHits by GainMetricOf.
  bool passes_beside_hits = false;
};

/* The planner's gain metrics (gains/builtin.cc adds the built-in ones; the first,
   unobserved-voxel, is the default), for lookups. */
const NamedRegistry<GainMetricInfo>& GainMetrics();
/* Adds a metric to GainMetrics(); false with `error` for a bad or taken name, no
   description, or a missing compute or make function. Register before serving. */
bool RegisterGainMetric(GainMetricInfo metric, std::string* error);
/* The same checks, adding to `registry` (the built-ins' registration). */
bool AddGainMetric(NamedRegistry<GainMetricInfo>* registry, GainMetricInfo metric, std::string* error);
/* The metric of that name ("" = the default), or null. */
const GainMetricInfo* FindGainMetric(const std::string& name);

/* metric.compute(map, query). */
inline double ComputeGain(const SemanticMap& map, const GainQuery& query, const GainMetricInfo& metric) {
  return metric.compute(map, query);
}

/* Vasquez-Gomez's area factor f_alpha(x). */
double AreaFactor(double x, double alpha);

}  // namespace save::planner
