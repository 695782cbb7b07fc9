// KeySet: a set of packed voxel keys for per-cloud bookkeeping, numbering each distinct
// key in the order it was first inserted — open addressing with linear probing in a flat
// array that is cleared in O(1) by bumping a generation, so a cloud of 300,000 points
// deduplicates without an allocation once the table has grown to the clouds it sees.
#pragma once

#include <cstdint>
#include <algorithm>
#include <vector>

namespace save::planner {

class KeySet {
 public:
  /* Empties the set, sizing it for about `expected` keys (it grows past them). Only the
     first slots the size needs are probed, however large the array once grew: a small
     cloud after a large one stays in the cache. */
  void Reset(size_t expected) {
    size_t capacity = 1024;
    while (capacity < 2 * expected) capacity *= 2;
    if (capacity > slots_.size()) {
      slots_.assign(capacity, Slot{});
      generation_ = 0;
    }
    mask_ = capacity - 1;
    count_ = 0;
    if (++generation_ == 0) {   // wrapped: clear for real
      slots_.assign(slots_.size(), Slot{});
      generation_ = 1;
    }
  }
  /* The key's number: `next` (and the key is added) when it was not in the set yet. */
  uint32_t Insert(uint64_t key, uint32_t next) {
    if (slots_.empty() || 2 * (count_ + 1) > mask_ + 1) Grow();
    size_t i = Hash(key) & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.generation != generation_) {
        s.generation = generation_;
        s.key = key;
        s.index = next;
        ++count_;
        return next;
      }
      if (s.key == key) return s.index;
      i = (i + 1) & mask_;
    }
  }
  bool Contains(uint64_t key) const {
    if (slots_.empty()) return false;
    size_t i = Hash(key) & mask_;
    while (true) {
      const Slot& s = slots_[i];
      if (s.generation != generation_) return false;
      if (s.key == key) return true;
      i = (i + 1) & mask_;
    }
  }

 private:
  struct Slot {
    uint64_t key = 0;
    uint32_t generation = 0;
    uint32_t index = 0;
  };
  static size_t Hash(uint64_t k) {
    k *= 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(k ^ (k >> 32));
  }
  /* Doubles the probed table, keeping the keys of this generation with their numbers. */
  [[gnu::noinline]] void Grow() {
    const size_t probed = slots_.empty() ? 0 : mask_ + 1;   // none before the first Reset
    const size_t capacity = std::max<size_t>(1024, 2 * probed);
    std::vector<Slot>& live = grow_scratch_;
    live.clear();
    for (size_t i = 0; i < probed; ++i) {
      if (slots_[i].generation == generation_) live.push_back(slots_[i]);
    }
    if (capacity > slots_.size()) slots_.resize(capacity);
    mask_ = capacity - 1;
    if (++generation_ == 0) {
      slots_.assign(slots_.size(), Slot{});
      generation_ = 1;
    }
    count_ = 0;
    for (const Slot& s : live) {
      size_t i = Hash(s.key) & mask_;
      while (slots_[i].generation == generation_) i = (i + 1) & mask_;
      slots_[i] = {s.key, generation_, s.index};
      ++count_;
    }
  }

  std::vector<Slot> slots_;
  std::vector<Slot> grow_scratch_;   // Grow's copy of the live keys, kept for the next growth
  size_t mask_ = 0;
  uint32_t generation_ = 0;
  size_t count_ = 0;
};

}  // namespace save::planner
