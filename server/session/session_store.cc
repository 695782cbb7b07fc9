#include "server/session/session_store.h"

#include <random>

namespace save::planner {

SessionStore::AddError SessionStore::Add(std::shared_ptr<Session> session) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.count(session->id()) > 0) return AddError::kAlreadyExists;
  if (static_cast<int>(sessions_.size()) >= max_sessions_) return AddError::kFull;
  const std::string id = session->id();
  sessions_.emplace(id, std::move(session));
  return AddError::kNone;
}

std::shared_ptr<Session> SessionStore::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

std::shared_ptr<Session> SessionStore::Erase(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return nullptr;
  std::shared_ptr<Session> session = std::move(it->second);
  sessions_.erase(it);
  return session;
}

size_t SessionStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.size();
}

size_t SessionStore::memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t sum = 0;
  for (const auto& [id, session] : sessions_) sum += session->memory_bytes();
  return sum;
}

std::string SessionStore::RandomId() {
  // std::random_device reads the kernel's random source (getrandom) on Linux.
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (int word = 0; word < 4; ++word) {
    uint32_t bits = device();
    for (int i = 0; i < 8; ++i, bits >>= 4) id += kHex[bits & 15];
  }
  return id;
}

}  // namespace save::planner
