// SessionStore owns the planner's sessions: one per robot, each with its own map and
// bookkeeping (server/session/session.h), addressed by a session id.
//
// Thread-safety: every method may be called concurrently. The store's mutex guards only
// the id -> session table; a Session carries its own mutex for its contents, so calls on
// different sessions run in parallel and calls on one session are serialised.
//
//   SessionStore store(16);
//   store.Add(std::make_shared<Session>(SessionStore::RandomId(), principal, config));
//   std::shared_ptr<Session> s = store.Find(id);
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/session/session.h"

namespace save::planner {

class SessionStore {
 public:
  enum class AddError { kNone, kAlreadyExists, kFull };

  /* @param max_sessions how many sessions may exist at once (>= 1). */
  explicit SessionStore(int max_sessions) : max_sessions_(max_sessions) {}

  /* Adds a session built by the caller (empty, resumed or restored) under its id. */
  AddError Add(std::shared_ptr<Session> session);
  /* The session, or null when the id is unknown. */
  std::shared_ptr<Session> Find(const std::string& id) const;
  /* Removes the session and returns it; null when the id is unknown. In-flight calls
     holding it finish on it. */
  std::shared_ptr<Session> Erase(const std::string& id);
  size_t size() const;
  int max_sessions() const { return max_sessions_; }
  /* Sum of the sessions' map memory, for the server's budget. */
  size_t memory_bytes() const;

  /* An id for a session whose client chose none: 32 hex digits from the system's random
     source, so one client cannot guess another's. */
  static std::string RandomId();

 private:
  const int max_sessions_;
  mutable std::mutex mutex_;  // guards sessions_
  std::map<std::string, std::shared_ptr<Session>> sessions_;
};

}  // namespace save::planner
