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
};

struct BenchResult {
  double ours_ms = 0.0;                  // median wall time of our implementation
  std::optional<double> baseline_ms;     // median of the library baseline, if there is one
  bool agree = false;                    // ours and the baseline gave the same answer
  std::string detail;                    // what was compared, sizes, spread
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

/* Runs `fn` `repeats` times and returns the median wall time in milliseconds. */
double MedianMs(int repeats, const std::function<void()>& fn);

}  // namespace save::bench

#define SAVE_BENCH_CONCAT_(a, b) a##b
#define SAVE_BENCH_CONCAT(a, b) SAVE_BENCH_CONCAT_(a, b)
#define SAVE_BENCHMARK(name, description, fn) \
  static ::save::bench::Registrar SAVE_BENCH_CONCAT(save_bench_registrar_, __LINE__)(name, description, fn)
