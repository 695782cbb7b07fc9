// ParallelFor: runs fn(i) for i in [0, n) on up to `threads` threads (the calling one
// included), handing out indices one at a time so that uneven items (a candidate whose
// rays all cross unknown space next to one that looks at a wall) balance themselves.
// fn must be safe to call concurrently for different i.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace save {

template <typename Fn>
void ParallelFor(size_t n, Fn&& fn, unsigned threads = std::min(2u, std::max(1u, std::thread::hardware_concurrency()))) {
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < n; i = next++) fn(i);
  };
  std::vector<std::thread> helpers;
  for (unsigned t = 1; t < std::min<size_t>(threads, n); ++t) helpers.emplace_back(work);
  work();
  for (auto& h : helpers) h.join();
}

}  // namespace save
