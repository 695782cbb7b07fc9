// The watchdog that ends idle streams: timers fire once, in deadline order, and a timer
// disarmed while the watchdog's thread waits for it is gone without a trace (the thread
// once kept a reference to the disarmed deadline; AddressSanitizer caught it reading it).
#include "common/rpc/watchdog.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace save::rpc {
namespace {

using std::chrono::milliseconds;

TEST(WatchdogTest, ADisarmedTimerNeverFiresAndTheNextOneStillDoes) {
  Watchdog watchdog;
  std::atomic<int> far{0}, near{0};
  // The thread now waits until this deadline, an hour away.
  const Watchdog::Id id = watchdog.Arm(Watchdog::Clock::now() + std::chrono::hours(1), [&] { ++far; });
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_TRUE(watchdog.Disarm(id));
  EXPECT_FALSE(watchdog.Disarm(id));   // once only
  // A new timer wakes the thread, which must not look at the erased deadline.
  watchdog.Arm(Watchdog::Clock::now() + milliseconds(20), [&] { ++near; });
  for (int i = 0; i < 500 && near.load() == 0; ++i) std::this_thread::sleep_for(milliseconds(10));
  EXPECT_EQ(near.load(), 1);
  EXPECT_EQ(far.load(), 0);
}

TEST(WatchdogTest, TimersFireOnceInDeadlineOrder) {
  Watchdog watchdog;
  std::atomic<int> order{0}, first{-1}, second{-1};
  const auto now = Watchdog::Clock::now();
  watchdog.Arm(now + milliseconds(60), [&] { second = order++; });
  watchdog.Arm(now + milliseconds(20), [&] { first = order++; });
  for (int i = 0; i < 500 && order.load() < 2; ++i) std::this_thread::sleep_for(milliseconds(10));
  EXPECT_EQ(first.load(), 0);
  EXPECT_EQ(second.load(), 1);
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(order.load(), 2);
}

}  // namespace
}  // namespace save::rpc
