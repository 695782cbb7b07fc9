// VoxelStore: the occupancy of the planner's map as log-odds per leaf voxel, in blocks of
// 16 x 16 x 16 voxels allocated where something was observed. A voxel never observed is
// unknown (NaN). This flat layout is what the hot paths (scan integration, information
// gain) read and write; an octomap::OcTree is built from it only to export the map.
//
// Writing is not thread-safe; the owning session serialises it. Reading (Get, Cursor) is
// const and may run on several threads at once while nothing writes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>

#include "common/voxel_key.h"

namespace save::planner {

class VoxelStore {
 public:
  static constexpr int kBlockBits = 4;
  static constexpr int kBlockSize = 1 << kBlockBits;           // voxels per block edge
  static constexpr int kBlockVoxels = kBlockSize * kBlockSize * kBlockSize;
  struct Block {
    float log_odds[kBlockVoxels];
  };

  /* The voxel's log-odds, NaN when unknown. */
  float Get(const VoxelKey& key) const {
    const auto it = blocks_.find(BlockId(key));
    return it == blocks_.end() ? std::numeric_limits<float>::quiet_NaN() : it->second->log_odds[Offset(key)];
  }

  /* A reader that remembers the block of its last lookup: walks along a ray mostly stay
     in one block. One per thread. */
  class Cursor {
   public:
    explicit Cursor(const VoxelStore& store) : store_(store) {}
    float Get(const VoxelKey& key) {
      const uint64_t id = BlockId(key);
      if (id != id_) {
        id_ = id;
        const auto it = store_.blocks_.find(id);
        block_ = it == store_.blocks_.end() ? nullptr : it->second.get();
      }
      return block_ ? block_->log_odds[Offset(key)] : std::numeric_limits<float>::quiet_NaN();
    }

   private:
    const VoxelStore& store_;
    uint64_t id_ = ~uint64_t{0};
    const Block* block_ = nullptr;
  };
  /* The voxel's slot, creating its block (all unknown) if needed. */
  float& Slot(const VoxelKey& key) {
    const uint64_t id = BlockId(key);
    if (id != last_id_ || last_block_ == nullptr) {
      auto& block = blocks_[id];
      if (!block) {
        block = std::make_unique<Block>();
        std::fill(std::begin(block->log_odds), std::end(block->log_odds), std::numeric_limits<float>::quiet_NaN());
      }
      last_id_ = id;
      last_block_ = block.get();
    }
    return last_block_->log_odds[Offset(key)];
  }
  /* Calls f(key, log_odds) for every known voxel, block by block. */
  template <typename F>
  void ForEachKnown(F&& f) const {
    for (const auto& [id, block] : blocks_) {
      const VoxelKey base = BlockBase(id);
      for (int i = 0; i < kBlockVoxels; ++i) {
        const float v = block->log_odds[i];
        if (std::isnan(v)) continue;
        f(KeyAt(base, i), v);
      }
    }
  }
  /* Calls f(key, log_odds) for every voxel at or above `threshold` (so never an unknown
     one), block by block: the occupied voxels, found sixteen at a time. */
  template <typename F>
  void ForEachAtLeast(float threshold, F&& f) const {
    for (const auto& [id, block] : blocks_) {
      const VoxelKey base = BlockBase(id);
      for (int first = 0; first < kBlockVoxels; first += 16) {
        bool any = false;
        for (int i = first; i < first + 16; ++i) any |= block->log_odds[i] >= threshold;
        if (!any) continue;
        for (int i = first; i < first + 16; ++i) {
          const float v = block->log_odds[i];
          if (!(v >= threshold)) continue;
          f(KeyAt(base, i), v);
        }
      }
    }
  }
  size_t num_blocks() const { return blocks_.size(); }
  static constexpr size_t kBytesPerBlock = sizeof(Block) + 32;   // with the table's entry
  size_t memory_bytes() const { return blocks_.size() * kBytesPerBlock; }
  void Clear() {
    blocks_.clear();
    last_block_ = nullptr;
  }

 private:
  static uint64_t BlockId(const VoxelKey& k) {
    return (static_cast<uint64_t>(k.x >> kBlockBits) << 32) | (static_cast<uint64_t>(k.y >> kBlockBits) << 16) |
           static_cast<uint64_t>(k.z >> kBlockBits);
  }
  static VoxelKey BlockBase(uint64_t id) {
    return {static_cast<uint16_t>((id >> 32) << kBlockBits), static_cast<uint16_t>(((id >> 16) & 0xFFFF) << kBlockBits),
            static_cast<uint16_t>((id & 0xFFFF) << kBlockBits)};
  }
  static int Offset(const VoxelKey& k) {
    constexpr int m = kBlockSize - 1;
    return (k.x & m) | ((k.y & m) << kBlockBits) | ((k.z & m) << (2 * kBlockBits));
  }
  /* The key of voxel `offset` of the block at `base`: Offset's inverse. */
  static VoxelKey KeyAt(const VoxelKey& base, int offset) {
    constexpr int m = kBlockSize - 1;
    return {static_cast<uint16_t>(base.x + (offset & m)), static_cast<uint16_t>(base.y + ((offset >> kBlockBits) & m)),
            static_cast<uint16_t>(base.z + (offset >> (2 * kBlockBits)))};
  }

  struct IdHash {
    size_t operator()(uint64_t id) const { return static_cast<size_t>((id * 0x9E3779B97F4A7C15ull) >> 17); }
  };
  std::unordered_map<uint64_t, std::unique_ptr<Block>, IdHash> blocks_;
  // The block of the latest write: rays visit neighbouring voxels in turn.
  uint64_t last_id_ = ~uint64_t{0};
  Block* last_block_ = nullptr;
};

}  // namespace save::planner
