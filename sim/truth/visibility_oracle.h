// The achievable bound of the reconstruction metric (docs/metrics.md, "ORI achievable"):
// which ground-truth voxels of each object the robot's camera can see at all, from some
// pose the robot can reach.
//
// Reachable floor: the world's bounds are covered by a grid of `connect_step_m` cells; a
// cell is free when the robot's footprint centred on it touches nothing (BulletWorld, the
// simulator's own collision test; for a rectangular footprint at every sampled yaw, so
// that the robot can turn there). The reachable floor is the 4-connected set of free
// cells around the spawn.
// Camera poses: every reachable cell on a `pose_step_m` lattice, at `yaw_steps` yaws
// evenly spaced over the full turn. Each pose renders the world's camera model noise-free
// at `image_width_px` (the field of view unchanged, so each pixel covers more angle); a
// ground-truth voxel is visible when some pixel's hit point falls in it, whatever the
// surface hit — exactly how a point marks a voxel occupied in the planner's map.
//
//   const VisibilityResult v = ComputeVisibility(world, 0.05, {});
//   for (const ObjectSurface& o : v.visible) ...   // o.keys: a subset of the object's truth
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/truth/ground_truth.h"
#include "sim/world/world_spec.h"

namespace save::sim {

struct VisibilityOptions {
  double connect_step_m = 0.05;   // cell of the reachability flood fill
  double pose_step_m = 0.2;       // spacing of the sampled camera positions
  int yaw_steps = 12;             // yaws per position, 360 / yaw_steps degrees apart
  int image_width_px = 320;       // render width; the height follows the camera's aspect
  // Hit points count up to this distance from the camera (the planner integrates a ray's
  // endpoint up to its sensor max_range, 5 m by default); 0 = the camera's range_max_m.
  double max_range_m = 0.0;
  int threads = 0;                // 0 = ComputeThreads() (common/parallel.h)
};

struct ObjectVisibility {
  uint32_t instance_id = 0;
  uint64_t truth_voxels = 0;        // its ground-truth surface voxels at the resolution
  std::vector<VoxelKey> visible;    // the visible ones, sorted
};

struct VisibilityResult {
  std::string world;
  double resolution_m = 0.0;
  uint64_t reachable_cells = 0;     // footprint-free cells connected to the spawn
  uint64_t poses = 0;               // camera poses rendered
  std::vector<ObjectVisibility> objects;   // every object, by ascending id
};

/* Runs the sampling. `progress` (may be null) is called with (poses done, poses total)
   now and then. Throws std::invalid_argument for a resolution <= 0, steps <= 0, fewer
   than one yaw or an image narrower than 8 pixels; std::runtime_error when the spawn is
   in collision. */
VisibilityResult ComputeVisibility(const WorldSpec& world, double resolution_m, const VisibilityOptions& options,
                                   const std::function<void(uint64_t, uint64_t)>& progress = nullptr);

/* A 64-bit digest of everything the result depends on: the objects' truth voxels at the
   resolution, walls, floor, spawn, camera, robot and the options. Caches key on it. */
uint64_t VisibilityFingerprint(const WorldSpec& world, double resolution_m, const VisibilityOptions& options);

/* The result as a small text file (header, then one line per object: id, truth count,
   visible count, the visible keys) and back. Read returns false with `error` on anything
   malformed. */
std::string SerializeVisibility(const VisibilityResult& result, uint64_t fingerprint);
bool ParseVisibility(const std::string& text, uint64_t expected_fingerprint, VisibilityResult* result,
                     std::string* error);

}  // namespace save::sim
