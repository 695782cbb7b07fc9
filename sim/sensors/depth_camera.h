// DepthCamera renders what the robot's RGB-D camera sees: per pixel a depth and the
// instance id of the surface hit (the paper's ideal detector), and the labelled point
// cloud the planner integrates.
//
// Geometry: the camera frame C has x along the optical axis, y left, z up; pixel (u, v)
// (u right, v down, centres at +0.5) looks along (f, cx - u - 0.5, cy - v - 0.5) in C with
// f = FocalPx(), cx = width / 2, cy = height / 2. C sits height_m above the base centre,
// pitched by pitch_rad (positive down) and turned by the base's yaw.
//
// Depth is the distance along the optical axis (a depth image's z), valid in
// [range_min_m, range_max_m]. The cloud holds one point per valid pixel (its hit point
// in W and instance id; with optional Gaussian depth noise along the ray) and, for each
// pixel whose ray meets nothing within range_max_m, a no-return point at twice
// range_max_m along the ray with id 0. Pixels closer than range_min_m give no point.
//
// Rows are rendered by up to `threads` threads when the caster allows it
// (RayCaster::thread_safe); the result does not depend on the split: each row draws its
// noise from its own generator, seeded from one draw of the caller's.
//
// Thread-safety: one Render() at a time per camera (it keeps a scratch buffer).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose2d.h"
#include "common/robot_models.h"
#include "sim/world/ray_caster.h"

namespace save::sim {

struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;          // row-major; NaN where invalid (too near, no return)
  std::vector<uint32_t> instance_ids;  // row-major; 0 where invalid or wall/floor
  std::vector<float> xyz_W;            // the cloud: 3 floats per point
  std::vector<uint32_t> point_ids;     // one per point
  std::vector<uint8_t> point_hit;      // one per point: 1 a surface hit, 0 a no-return ray
  size_t no_return = 0;                // points that are no-return rays
  size_t too_near = 0;                 // pixels dropped for range_min_m
};

class DepthCamera {
 public:
  /* @param threads bands of rows are split between this many threads; 0 = ComputeThreads()
     (common/parallel.h). */
  explicit DepthCamera(const CameraModel& model, int threads = 0);
  const CameraModel& model() const { return model_; }
  int threads() const { return threads_; }

  /* X_WC: the camera's pose in W for the base at `base`. */
  Eigen::Isometry3d CameraPose(const Pose2D& base) const;
  /* Renders through `caster`. `rng` draws the depth noise; it may be null when the model
     has none. */
  DepthImage Render(const RayCaster& caster, const Pose2D& base, std::mt19937_64* rng) const;
  /* The same into `image`, reusing its buffers: repeated renders then allocate nothing. */
  void Render(const RayCaster& caster, const Pose2D& base, std::mt19937_64* rng, DepthImage* image) const;

 private:
  // Against a Scene the image is cast in tiles of this many pixels a side, each against
  // the part of the scene inside the tile's own pyramid: smaller tiles for a scene of
  // primitives, whose tiles are built anew, larger ones for a scene of meshes, whose tiles
  // are pruned from its hierarchy (Scene::PrunesInVisible). Each was the fastest of 24,
  // 32, 48 and 64 px on the worlds of their kind on the portable lanes; on AVX2 lanes the
  // mesh worlds take the same from 48 to 128 px, within 3 %, and from 32 to 64 px once the
  // tiles linked the small subtrees across their faces.
  static constexpr int kTilePx = 32;
  static constexpr int kPrunedTilePx = 48;
  CameraModel model_;
  int threads_ = 1;
  std::vector<Eigen::Vector3f> directions_C_;   // unit pixel rays in C, row-major
  std::vector<float> t_max_C_;                  // per pixel: how far along its ray the range reaches
  mutable std::vector<uint8_t> pixel_kind_scratch_;   // per pixel: 0 no point, 1 hit, 2 no return
};

}  // namespace save::sim
