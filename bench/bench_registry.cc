#include "bench/bench_registry.h"

#include <algorithm>

#include "common/parallel.h"

namespace save::bench {

std::vector<Benchmark>& Registry() {
  static std::vector<Benchmark> registry;
  return registry;
}

double MedianMs(const BenchOptions& options, const std::function<void()>& fn, int max_repeats) {
  for (int i = 0; i < options.warmup; ++i) fn();
  std::vector<double> times;
  for (int i = 0; i < std::max(1, std::min(options.repeats, max_repeats)); ++i) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  const size_t n = times.size();
  return n % 2 == 1 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
}

double MedianMsOnThreads(unsigned threads, const BenchOptions& options, const std::function<void()>& fn) {
  const unsigned before = internal::ComputeThreadsSetting().load();   // 0 stays "the default"
  SetComputeThreads(threads);
  const double ms = MedianMs(options, fn);
  SetComputeThreads(before);
  return ms;
}

void TimeOurs(const BenchOptions& options, const std::function<void()>& fn, BenchResult* result) {
  const unsigned threads = ComputeThreads();
  result->ours_ms = MedianMsOnThreads(1, options, fn);
  result->threads = threads;
  if (threads > 1) result->ours_threaded_ms = MedianMsOnThreads(threads, options, fn);
}

}  // namespace save::bench
