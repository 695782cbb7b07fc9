// Helpers of the libFuzzer targets: splitting one input into several messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace save::fuzz {

/* The input as pieces: each a 2-byte little-endian length and that many bytes (the last
   piece takes what is left), at most `max_pieces`. libFuzzer mutates lengths and bodies
   alike, so sequences of messages are explored, not just single ones. */
inline std::vector<std::string_view> Pieces(const uint8_t* data, size_t size, size_t max_pieces) {
  std::vector<std::string_view> pieces;
  size_t at = 0;
  while (at < size && pieces.size() < max_pieces) {
    if (size - at < 2) break;
    const size_t length = data[at] | (size_t{data[at + 1]} << 8);
    at += 2;
    const size_t take = length < size - at ? length : size - at;
    pieces.emplace_back(reinterpret_cast<const char*>(data + at), take);
    at += take;
  }
  return pieces;
}

}  // namespace save::fuzz
