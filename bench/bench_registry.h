// The registry of save-bench: each benchmark times the project's implementation and the
// library baseline on the same input in the same process, checks that their answers
// agree, and reports medians.
//
// A benchmark registers itself from its own .cc file:
//   SAVE_BENCHMARK("map.integrate_640x480", "one capture into the map", RunIntegrate);
// where RunIntegrate(const BenchOptions&) returns a BenchResult.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace save::bench {

struct BenchOptions {
  int repeats = 5;          // timed runs per side; the median is reported
  int warmup = 2;           // untimed runs before them: the first runs of a process pay for fresh pages
};

/* ours_ms and baseline_ms are both on one thread, so their ratio is per core; a case
   whose implementation can use more threads also reports ours_threaded_ms on
   `threads` threads (what the servers compute one call on, common/parallel.h). */
struct BenchResult {
  double ours_ms = 0.0;                  // median wall time of our implementation, one thread
  std::optional<double> ours_threaded_ms;   // median on `threads` threads, where ours can use them
  unsigned threads = 1;
  std::optional<double> baseline_ms;     // median of the library baseline, one thread, if there is one
  bool agree = false;                    // ours and the baseline gave the same answer
  std::string detail;                    // what was compared, sizes, spread
  std::string skipped;                   // non-empty: the case's input is not on this machine (why)
};

struct Benchmark {
  std::string name;
  std::string description;
  std::function<BenchResult(const BenchOptions&)> run;
};

std::vector<Benchmark>& Registry();

struct Registrar {
  Registrar(std::string name, std::string description, std::function<BenchResult(const BenchOptions&)> run) {
    Registry().push_back({std::move(name), std::move(description), std::move(run)});
  }
};

/* Runs `fn` options.warmup times untimed, then min(options.repeats, max_repeats) times,
   and returns the median wall time in milliseconds. */
double MedianMs(const BenchOptions& options, const std::function<void()>& fn, int max_repeats = 1000);

/* MedianMs with the process's compute threads (common/parallel.h) set to `threads` for
   the runs, restored after. */
double MedianMsOnThreads(unsigned threads, const BenchOptions& options, const std::function<void()>& fn);

/* Ours on one thread into result->ours_ms, and when the machine gives a call more than
   one, on that many into ours_threaded_ms. */
void TimeOurs(const BenchOptions& options, const std::function<void()>& fn, BenchResult* result);

}  // namespace save::bench

#define SAVE_BENCH_CONCAT_(a, b) a##b
#define SAVE_BENCH_CONCAT(a, b) SAVE_BENCH_CONCAT_(a, b)
#define SAVE_BENCHMARK(name, description, fn) \
  static ::save::bench::Registrar SAVE_BENCH_CONCAT(save_bench_registrar_, __LINE__)(name, description, fn)
