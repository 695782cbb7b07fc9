// Voxel keys: the one key type of the planner's map, the simulator's ground truth, the
// metrics and the wire, and the one range-checked coordinate-to-key function.
//
// A key is numerically identical to octomap::OcTreeKey at the tree's leaf depth (16):
// k = floor(c * (1 / resolution)) + 32768 per axis, so a key here, in the simulator's
// ground truth and in an octomap::OcTree of the same resolution name the same voxel, and
// ORI can compare keys across processes. A coordinate outside the key range (|c| at or
// beyond 32768 voxels) has no key: ToKey says so instead of wrapping around.
//
// On the wire (ObjectTruth.keys, QueryVoxelsRequest.keys) a key is three little-endian
// uint16, 6 bytes: AppendPackedKey and PackedKeyAt are the one place that packs them.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace save {

struct VoxelKey {
  uint16_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const VoxelKey& o) const { return !(*this == o); }
  /* x, then y, then z. */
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

  /* false when the coordinate lies outside the key range (or is NaN). */
  bool ToKey(double c, uint16_t* key) const {
    // floor(s) is in [-kTreeMax, kTreeMax) exactly when s is (the bounds are integers, and
    // NaN is in neither): range-checked before the cast, so a huge coordinate cannot
    // overflow the int. Then floor by hand, as truncation moved down for a negative
    // fraction: the same value as std::floor, without its call into libm on a target
    // without SSE4.1 (three per point of every scan).
    const double s = inverse_ * c;
    if (!(s >= -kTreeMax && s < kTreeMax)) return false;
    int v = static_cast<int>(s);
    v -= s < static_cast<double>(v);
    *key = static_cast<uint16_t>(v + kTreeMax);
    return true;
  }
  /* The planner's points are floats, as OctoMap's point3d. */
  bool ToKey(float x, float y, float z, VoxelKey* key) const {
    return ToKey(double(x), &key->x) && ToKey(double(y), &key->y) && ToKey(double(z), &key->z);
  }
  /* The simulator's surface samples are doubles. */
  bool ToKey(double x, double y, double z, VoxelKey* key) const {
    return ToKey(x, &key->x) && ToKey(y, &key->y) && ToKey(z, &key->z);
  }
  /* The centre of the voxel with key k on one axis. */
  double ToCoord(uint16_t k) const { return (double(int(k) - kTreeMax) + 0.5) * resolution_; }

 private:
  double resolution_;
  double inverse_;
};

/* Appends `k` to `packed`. */
inline void AppendPackedKey(const VoxelKey& k, std::string* packed) {
  const char b[6] = {static_cast<char>(k.x & 0xff), static_cast<char>(k.x >> 8), static_cast<char>(k.y & 0xff),
                     static_cast<char>(k.y >> 8),   static_cast<char>(k.z & 0xff), static_cast<char>(k.z >> 8)};
  packed->append(b, 6);
}

/* Key i of `packed`; requires 6 * (i + 1) <= packed.size(). */
inline VoxelKey PackedKeyAt(const std::string& packed, size_t i) {
  const auto* b = reinterpret_cast<const unsigned char*>(packed.data()) + 6 * i;
  return {static_cast<uint16_t>(b[0] | b[1] << 8), static_cast<uint16_t>(b[2] | b[3] << 8),
          static_cast<uint16_t>(b[4] | b[5] << 8)};
}

}  // namespace save
