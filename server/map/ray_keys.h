// The voxels a ray passes through from its origin to its end, excluding the end's voxel:
// a 3-D DDA (Amanatides & Woo) with exactly the arithmetic of OctoMap 1.9's
// computeRayKeys (float direction and length, double step bookkeeping), so the free space
// the planner carves is the free space OctoMap would carve.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "common/voxel_key.h"

namespace save::planner {

/* Calls visit(key) for every voxel strictly before the end voxel; a visit that returns
   false (when it returns bool) ends the walk. Returns false (and visits nothing) when
   origin or end lies outside the key range.

   skip_until (> 0) leaves out the voxels the ray enters before that distance along it:
   the walk's state is advanced to there exactly as the full walk would reach it (each
   axis' boundary distances are the same repeated sums, and the full walk takes every
   crossing before skip_until before any after it), so the voxels visited from there on are
   the full walk's. */
template <typename Visit>
bool ForEachRayKey(const KeyMath& math, float ox, float oy, float oz, float ex, float ey, float ez, Visit&& visit,
                   double skip_until = 0.0) {
  VoxelKey key_origin, key_end;
  if (!math.ToKey(ox, oy, oz, &key_origin) || !math.ToKey(ex, ey, ez, &key_end)) return false;
  if (key_origin == key_end) return true;
  const auto go_on = [&](const VoxelKey& k) {
    if constexpr (std::is_same_v<decltype(visit(k)), bool>) {
      return visit(k);
    } else {
      visit(k);
      return true;
    }
  };
  float dir[3] = {ex - ox, ey - oy, ez - oz};
  // As octomath's Vector3::norm(): the squares summed in float, the root taken in double.
  const float length = static_cast<float>(std::sqrt(static_cast<double>(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])));
  // The end voxel is entered within a voxel diagonal of the end: never skip that far.
  if (skip_until >= length - 1.7321 * math.resolution()) skip_until = 0.0;
  if (skip_until <= 0.0 && !go_on(key_origin)) return true;
  for (float& d : dir) d /= length;
  const float origin[3] = {ox, oy, oz};
  int current[3] = {key_origin.x, key_origin.y, key_origin.z};
  const int end[3] = {key_end.x, key_end.y, key_end.z};
  int step[3];
  double t_max[3], t_delta[3];
  const double resolution = math.resolution();
  for (int i = 0; i < 3; ++i) {
    step[i] = dir[i] > 0.0f ? 1 : dir[i] < 0.0f ? -1 : 0;
    if (step[i] != 0) {
      double border = math.ToCoord(static_cast<uint16_t>(current[i]));
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin[i]) / dir[i];
      t_delta[i] = resolution / std::fabs(dir[i]);
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  if (skip_until > 0.0) {
    for (int i = 0; i < 3; ++i) {
      if (step[i] == 0) continue;
      while (t_max[i] < skip_until) {
        current[i] += step[i];
        t_max[i] += t_delta[i];
      }
    }
  }
  // The same loop with the three axes unrolled, so the bookkeeping stays in registers.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  int cx = current[0], cy = current[1], cz = current[2];
  while (true) {
    if (tx < ty) {
      if (tx < tz) {
        cx += step[0];
        tx += t_delta[0];
      } else {
        cz += step[2];
        tz += t_delta[2];
      }
    } else if (ty < tz) {
      cy += step[1];
      ty += t_delta[1];
    } else {
      cz += step[2];
      tz += t_delta[2];
    }
    if (cx == end[0] && cy == end[1] && cz == end[2]) break;
    // Past the ray's length without meeting the end voxel (rounding): stop as OctoMap does.
    if (std::min(std::min(tx, ty), tz) > length) break;
    if (!go_on(VoxelKey{static_cast<uint16_t>(cx), static_cast<uint16_t>(cy), static_cast<uint16_t>(cz)})) break;
  }
  return true;
}

}  // namespace save::planner
