// Watchdog: runs a callback when a deadline passes unless it was disarmed first. The
// servers arm one for every stream read or write they start, so a client that stops
// sending chunks, or stops reading what it asked for, is ended after the idle limit
// instead of keeping its call open for good.
//
// One thread serves every deadline, in time order; callbacks run on it, one at a time, and
// must be short (they finish a call). Disarm() returns only once the callback can no
// longer run: when it is running on another thread, Disarm waits for it to return, so
// the object the callback points to may be destroyed right after. Never call Disarm while
// holding a lock the callback takes.
//
//   Watchdog dog;
//   const Watchdog::Id id = dog.Arm(steady_clock::now() + 10s, [this] { Expire(); });
//   ...
//   dog.Disarm(id);
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

namespace save::rpc {

class Watchdog {
 public:
  using Id = uint64_t;
  using Clock = std::chrono::steady_clock;

  Watchdog();
  /* Disarms everything and joins the thread. */
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  /* Calls `on_expiry` at `when` unless disarmed before. Never returns 0. */
  Id Arm(Clock::time_point when, std::function<void()> on_expiry);
  /* true when the callback had not started (it never will); false when it has run, or
     Id is 0 or unknown. Waits for a callback running on another thread. */
  bool Disarm(Id id);

 private:
  void Loop();

  std::mutex mutex_;   // guards everything below
  std::condition_variable changed_;
  std::multimap<Clock::time_point, Id> order_;
  std::map<Id, std::pair<Clock::time_point, std::function<void()>>> armed_;
  Id next_id_ = 1;
  Id running_ = 0;     // the callback being run, 0 when none
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace save::rpc
