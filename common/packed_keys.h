// OctoMap keys on the wire (ObjectTruth.keys, QueryVoxelsRequest.keys): little-endian
// uint16 triples, 6 bytes per key. The one place that packs and unpacks them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace save {

using PackedKey = std::array<uint16_t, 3>;

/* Appends (k0, k1, k2) to `packed`. */
inline void AppendPackedKey(uint16_t k0, uint16_t k1, uint16_t k2, std::string* packed) {
  const char b[6] = {static_cast<char>(k0 & 0xff), static_cast<char>(k0 >> 8), static_cast<char>(k1 & 0xff),
                     static_cast<char>(k1 >> 8),   static_cast<char>(k2 & 0xff), static_cast<char>(k2 >> 8)};
  packed->append(b, 6);
}

/* Key i of `packed`; requires 6 * (i + 1) <= packed.size(). */
inline PackedKey PackedKeyAt(const std::string& packed, size_t i) {
  const auto* b = reinterpret_cast<const unsigned char*>(packed.data()) + 6 * i;
  return {static_cast<uint16_t>(b[0] | b[1] << 8), static_cast<uint16_t>(b[2] | b[3] << 8),
          static_cast<uint16_t>(b[4] | b[5] << 8)};
}

}  // namespace save
