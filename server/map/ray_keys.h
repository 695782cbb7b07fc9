// The voxels a ray passes through from its origin to its end, excluding the end's voxel:
// a 3-D DDA (Amanatides & Woo) with exactly the arithmetic of OctoMap 1.9's
// computeRayKeys (float direction and length, double step bookkeeping), so the free space
// the planner carves is the free space OctoMap would carve.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "common/voxel_key.h"

namespace save::planner {

/* One ray's DDA between its set-up and its walk (ForEachRayKey's state), so that the
   skipped start of several rays can be advanced at once (SkipRayStarts). */
struct RayDda {
  VoxelKey origin_key{};  // visited first when nothing is skipped
  int current[3] = {}, end[3] = {}, step[3] = {};
  double t_max[3] = {}, t_delta[3] = {};
  float length = 0.0f;
  double skip = 0.0;      // > 0: the voxels the ray enters before this distance are left out
  bool walks = false;     // false: nothing to visit (the origin's voxel is the end's)
};

/* ForEachRayKey's set-up: false (and nothing to walk) when origin or end lies outside the
   key range. With skip_until > 0 the state still has to be advanced there (SkipRayStart
   or SkipRayStarts) before it is walked. */
inline bool StartRayDda(const KeyMath& math, float ox, float oy, float oz, float ex, float ey, float ez,
                        double skip_until, RayDda* r) {
  VoxelKey key_end;
  r->walks = false;
  if (!math.ToKey(ox, oy, oz, &r->origin_key) || !math.ToKey(ex, ey, ez, &key_end)) return false;
  if (r->origin_key == key_end) return true;
  r->walks = true;
  float dir[3] = {ex - ox, ey - oy, ez - oz};
  // As octomath's Vector3::norm(): the squares summed in float, the root taken in double.
  r->length = static_cast<float>(std::sqrt(static_cast<double>(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])));
  // The end voxel is entered within a voxel diagonal of the end: never skip that far.
  r->skip = skip_until >= r->length - 1.7321 * math.resolution() ? 0.0 : skip_until;
  for (float& d : dir) d /= r->length;
  const float origin[3] = {ox, oy, oz};
  const uint16_t key[3] = {r->origin_key.x, r->origin_key.y, r->origin_key.z};
  const int end[3] = {key_end.x, key_end.y, key_end.z};
  const double resolution = math.resolution();
  for (int i = 0; i < 3; ++i) {
    r->current[i] = key[i];
    r->end[i] = end[i];
    r->step[i] = dir[i] > 0.0f ? 1 : dir[i] < 0.0f ? -1 : 0;
    if (r->step[i] != 0) {
      double border = math.ToCoord(key[i]);
      border += static_cast<float>(r->step[i] * resolution * 0.5);
      r->t_max[i] = (border - origin[i]) / dir[i];
      r->t_delta[i] = resolution / std::fabs(dir[i]);
    } else {
      r->t_max[i] = r->t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  return true;
}

/* Advances the state past the voxels entered before r->skip: each axis' boundary
   distances are the walk's own repeated sums, and the full walk takes every crossing
   before the skip before any after it. */
inline void SkipRayStart(RayDda* r) {
  if (!(r->skip > 0.0)) return;
  for (int i = 0; i < 3; ++i) {
    if (r->step[i] == 0) continue;
    while (r->t_max[i] < r->skip) {
      r->current[i] += r->step[i];
      r->t_max[i] += r->t_delta[i];
    }
  }
}

/* SkipRayStart for N rays at once (N even; a null entry, a ray that does not walk and one
   with nothing to skip are left as they are), to the same sums: one ray's crossings are a
   chain of dependent additions, and the 3 N chains of N rays run side by side in vector
   lanes. */
template <int N>
void SkipRayStarts(RayDda* const (&rays)[N]) {
  static_assert(N % 2 == 0, "rays go in pairs, one vector of two doubles per axis");
  using D2 = double __attribute__((vector_size(16)));
  using I2 = int64_t __attribute__((vector_size(16)));
  constexpr int kPairs = N / 2, kVectors = 3 * kPairs;
  constexpr double kNone = -std::numeric_limits<double>::infinity();   // no distance is below it
  D2 t[kVectors], delta[kVectors], skip[kVectors];
  I2 crossed[kVectors];
  const auto skip_of = [&](int r) {
    const RayDda* ray = rays[r];
    return ray != nullptr && ray->walks && ray->skip > 0.0 ? ray->skip : kNone;
  };
  for (int p = 0; p < kPairs; ++p) {
    const double s0 = skip_of(2 * p), s1 = skip_of(2 * p + 1);
    for (int i = 0; i < 3; ++i) {
      const int v = i * kPairs + p;
      const RayDda* a = s0 != kNone ? rays[2 * p] : nullptr;
      const RayDda* b = s1 != kNone ? rays[2 * p + 1] : nullptr;
      t[v] = D2{a ? a->t_max[i] : 0.0, b ? b->t_max[i] : 0.0};
      delta[v] = D2{a ? a->t_delta[i] : 0.0, b ? b->t_delta[i] : 0.0};
      skip[v] = D2{s0, s1};
      crossed[v] = I2{0, 0};
    }
  }
  // A lane adds its delta while its distance is below the skip (t + 0.0 is t itself), as
  // SkipRayStart's loop does; an axis with no step has t = delta = DBL_MAX, never below.
  while (true) {
    I2 any = I2{0, 0};
    for (int v = 0; v < kVectors; ++v) {
      const I2 below = t[v] < skip[v];
      t[v] += reinterpret_cast<D2>(reinterpret_cast<I2>(delta[v]) & below);
      crossed[v] -= below;   // a true lane is -1
      any |= below;
    }
#if defined(__SSE2__)
    if (__builtin_ia32_movmskpd(reinterpret_cast<D2>(any)) == 0) break;
#else
    if ((any[0] | any[1]) == 0) break;
#endif
  }
  for (int p = 0; p < kPairs; ++p) {
    for (int lane = 0; lane < 2; ++lane) {
      RayDda* ray = rays[2 * p + lane];
      if (skip_of(2 * p + lane) == kNone) continue;
      for (int i = 0; i < 3; ++i) {
        const int v = i * kPairs + p;
        ray->t_max[i] = t[v][lane];
        ray->current[i] += ray->step[i] * static_cast<int>(crossed[v][lane]);
      }
    }
  }
}

/* The walk of a set-up (and, where it skips, advanced) ray with a linear index kept along:
   visit(key, index) for every voxel from the skip on, strictly before the end voxel, until
   a visit returns false (when it returns bool). `index` is the caller's index of the voxel
   the walk starts in (r.current), `stride` what a step along each axis adds to it (a dense
   grid's 1, nx, nx * ny), so a grid cell costs an addition per step instead of its index
   computed per voxel. */
template <bool kIndexed = true, typename Visit>
void WalkRayDdaIndexed(const RayDda& r, const int64_t (&stride)[3], int64_t index, Visit&& visit) {
  if (!r.walks) return;
  const auto go_on = [&](const VoxelKey& k, int64_t i) {
    if constexpr (std::is_same_v<decltype(visit(k, i)), bool>) {
      return visit(k, i);
    } else {
      visit(k, i);
      return true;
    }
  };
  if (r.skip <= 0.0 && !go_on(r.origin_key, index)) return;
  // The loop with the three axes unrolled, and its constants copied out of the state (which
  // a visit's stores might alias), so the bookkeeping stays in registers.
  double tx = r.t_max[0], ty = r.t_max[1], tz = r.t_max[2];
  int cx = r.current[0], cy = r.current[1], cz = r.current[2];
  const int sx = r.step[0], sy = r.step[1], sz = r.step[2];
  const int ex = r.end[0], ey = r.end[1], ez = r.end[2];
  const double dx = r.t_delta[0], dy = r.t_delta[1], dz = r.t_delta[2];
  const int64_t ix = sx * stride[0], iy = sy * stride[1], iz = sz * stride[2];
  const double length = r.length;
  while (true) {
    if (tx < ty) {
      if (tx < tz) {
        cx += sx;
        tx += dx;
        if constexpr (kIndexed) index += ix;
      } else {
        cz += sz;
        tz += dz;
        if constexpr (kIndexed) index += iz;
      }
    } else if (ty < tz) {
      cy += sy;
      ty += dy;
      if constexpr (kIndexed) index += iy;
    } else {
      cz += sz;
      tz += dz;
      if constexpr (kIndexed) index += iz;
    }
    if (cx == ex && cy == ey && cz == ez) break;
    // Past the ray's length without meeting the end voxel (rounding): stop as OctoMap does.
    if (std::min(std::min(tx, ty), tz) > length) break;
    if (!go_on(VoxelKey{static_cast<uint16_t>(cx), static_cast<uint16_t>(cy), static_cast<uint16_t>(cz)}, index)) break;
  }
}

/* The walk without an index (none is kept): visit(key). */
template <typename Visit>
void WalkRayDda(const RayDda& r, Visit&& visit) {
  constexpr int64_t kNoStride[3] = {0, 0, 0};
  WalkRayDdaIndexed<false>(r, kNoStride, 0, [&](const VoxelKey& k, int64_t) { return visit(k); });
}

/* Calls visit(key) for every voxel strictly before the end voxel; a visit that returns
   false (when it returns bool) ends the walk. Returns false (and visits nothing) when
   origin or end lies outside the key range.

   skip_until (> 0) leaves out the voxels the ray enters before that distance along it:
   the walk's state is advanced to there exactly as the full walk would reach it
   (SkipRayStart), so the voxels visited from there on are the full walk's. */
template <typename Visit>
bool ForEachRayKey(const KeyMath& math, float ox, float oy, float oz, float ex, float ey, float ez, Visit&& visit,
                   double skip_until = 0.0) {
  RayDda r;
  if (!StartRayDda(math, ox, oy, oz, ex, ey, ez, skip_until, &r)) return false;
  SkipRayStart(&r);
  WalkRayDda(r, visit);
  return true;
}

}  // namespace save::planner
