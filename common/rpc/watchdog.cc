#include "common/rpc/watchdog.h"

namespace save::rpc {

Watchdog::Watchdog() : thread_([this] { Loop(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    armed_.clear();
    order_.clear();
  }
  changed_.notify_all();
  thread_.join();
}

Watchdog::Id Watchdog::Arm(Clock::time_point when, std::function<void()> on_expiry) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Id id = next_id_++;
  armed_.emplace(id, std::make_pair(when, std::move(on_expiry)));
  order_.emplace(when, id);
  changed_.notify_all();
  return id;
}

bool Watchdog::Disarm(Id id) {
  if (id == 0) return false;
  std::unique_lock<std::mutex> lock(mutex_);
  const auto it = armed_.find(id);
  if (it != armed_.end()) {
    const auto range = order_.equal_range(it->second.first);
    for (auto o = range.first; o != range.second; ++o) {
      if (o->second == id) {
        order_.erase(o);
        break;
      }
    }
    armed_.erase(it);
    return true;
  }
  // Running now: wait for it, unless this is the callback itself (or what it called
  // inline) disarming on the watchdog's own thread.
  if (std::this_thread::get_id() != thread_.get_id()) changed_.wait(lock, [&] { return running_ != id; });
  return false;
}

void Watchdog::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (order_.empty()) {
      changed_.wait(lock);
      continue;
    }
    const auto first = order_.begin();
    // A copy: wait_until reads its deadline again after waking, and a Disarm while it
    // waits may have erased the entry the reference pointed into.
    const Clock::time_point due = first->first;
    if (due > Clock::now()) {
      changed_.wait_until(lock, due);
      continue;
    }
    const Id id = first->second;
    order_.erase(first);
    auto entry = armed_.find(id);
    std::function<void()> callback = std::move(entry->second.second);
    armed_.erase(entry);
    running_ = id;
    lock.unlock();
    callback();
    callback = nullptr;
    lock.lock();
    running_ = 0;
    changed_.notify_all();
  }
}

}  // namespace save::rpc
