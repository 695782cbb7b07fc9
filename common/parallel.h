// ParallelFor: runs fn(i) for i in [0, n) on up to `threads` threads (the calling one
// included), handing out indices one at a time so that uneven items (a candidate whose
// rays all cross unknown space next to one that looks at a wall) balance themselves.
// fn must be safe to call concurrently for different i.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace save {

namespace internal {
inline std::atomic<unsigned>& ComputeThreadsSetting() {
  static std::atomic<unsigned> threads{0};
  return threads;
}
}  // namespace internal

/* The threads one request may compute on (a capture's render, a cloud's rays, the gains of
   a decision): the servers' `compute_threads` setting, or when it is 0 the machine's
   cores, at most 2. Episodes run side by side (save benchmark --jobs 2) are faster with 1
   each: their processes then do not take turns on the same cores. */
inline unsigned ComputeThreads() {
  const unsigned set = internal::ComputeThreadsSetting().load(std::memory_order_relaxed);
  return set > 0 ? set : std::min(2u, std::max(1u, std::thread::hardware_concurrency()));
}
/* Sets it for the process (0 = the default); call before serving. */
inline void SetComputeThreads(unsigned threads) { internal::ComputeThreadsSetting().store(threads); }

template <typename Fn>
void ParallelFor(size_t n, Fn&& fn, unsigned threads = ComputeThreads()) {
  std::atomic<size_t> next{0};
  // What fn throws on a helper is thrown here once every thread is done (a thread that
  // ends by an exception would end the process); the others take no further items.
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&] {
    try {
      for (size_t i = next++; i < n; i = next++) fn(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> helpers;
  helpers.reserve(std::min<size_t>(threads, n));
  for (unsigned t = 1; t < std::min<size_t>(threads, n); ++t) {
    try {
      helpers.emplace_back(work);
    } catch (...) {
      break;   // no thread to be had: the ones there are take the items
    }
  }
  work();
  for (auto& h : helpers) h.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace save
