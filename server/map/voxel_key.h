// Voxel keys of the planner's map, numerically identical to octomap::OcTreeKey at the
// tree's leaf depth (16): k = floor(c * (1 / resolution)) + 32768 per axis, so a key here
// and in an octomap::OcTree of the same resolution name the same voxel.
#pragma once

#include <cmath>
#include <cstdint>

namespace save::planner {

struct VoxelKey {
  uint16_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const VoxelKey& o) const { return !(*this == o); }
  bool operator<(const VoxelKey& o) const { return Pack() < o.Pack(); }
  uint64_t Pack() const { return (uint64_t{x} << 32) | (uint64_t{y} << 16) | z; }
  static VoxelKey Unpack(uint64_t p) {
    return {static_cast<uint16_t>(p >> 32), static_cast<uint16_t>(p >> 16), static_cast<uint16_t>(p)};
  }
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const {
    // A strong 64-bit mix (OctoMap's linear KeyHash collides badly on large maps).
    uint64_t h = k.Pack() * 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

/* The coordinate <-> key arithmetic of one resolution, done exactly as OctoMap does it. */
class KeyMath {
 public:
  static constexpr int kTreeMax = 32768;

  explicit KeyMath(double resolution) : resolution_(resolution), inverse_(1.0 / resolution) {}
  double resolution() const { return resolution_; }

  /* false when the coordinate lies outside the key range. */
  bool ToKey(double c, uint16_t* key) const {
    // Range-checked before the cast: a huge coordinate must not overflow the int (NaN fails).
    const double v = std::floor(inverse_ * c);
    if (!(v >= -kTreeMax && v < kTreeMax)) return false;
    const int k = static_cast<int>(v);
    *key = static_cast<uint16_t>(k + kTreeMax);
    return true;
  }
  bool ToKey(float x, float y, float z, VoxelKey* key) const {
    return ToKey(x, &key->x) && ToKey(y, &key->y) && ToKey(z, &key->z);
  }
  /* The centre of the voxel with key k on one axis. */
  double ToCoord(uint16_t k) const { return (double(int(k) - kTreeMax) + 0.5) * resolution_; }

 private:
  double resolution_;
  double inverse_;
};

}  // namespace save::planner
