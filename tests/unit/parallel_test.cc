// ParallelFor: every item once, on any number of threads; what an item throws reaches the
// caller once every thread is done, instead of ending the process.
#include "common/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace save {
namespace {

TEST(ParallelForTest, EveryItemRunsOnceOnAnyNumberOfThreads) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    std::vector<std::atomic<int>> runs(1000);
    ParallelFor(runs.size(), [&](size_t i) { ++runs[i]; }, threads);
    for (size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << i << " on " << threads;
  }
}

TEST(ParallelForTest, WhatAnItemThrowsReachesTheCallerAndStopsTheRest) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(ParallelFor(
                     100000,
                     [&](size_t i) {
                       ++ran;
                       if (i == 10) throw std::runtime_error("item 10");
                     },
                     threads),
                 std::runtime_error);
    // Once item 10 threw, the threads take no further items: far fewer than all ran.
    EXPECT_LT(ran.load(), 100000) << threads;
  }
}

}  // namespace
}  // namespace save
