// SessionStore owns the planner's sessions: one per robot, each with its own map and
// bookkeeping, addressed by a session id.
//
// Thread-safety: every method may be called concurrently. The store's mutex guards only
// the id -> session table; a Session carries its own mutex for its contents, so calls on
// different sessions run in parallel and calls on one session are serialised.
//
//   SessionStore store(16);
//   auto created = store.Create("", config);       // server-chosen id
//   std::shared_ptr<Session> s = store.Find(created.session->id());
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "common/robot_models.h"
#include "server/core/exploration_state.h"
#include "server/core/sensor_model.h"
#include "server/map/semantic_map.h"

namespace save::planner {

/* What a session is created with; fixed for its lifetime. */
struct SessionConfig {
  double resolution_m = 0.05;
  SensorModel sensor_model;
  RobotModel robot;
  CameraModel camera;
};

/* Counters reported by GetSessionStats. */
struct SessionCounters {
  uint64_t scans_integrated = 0;
  uint64_t points_integrated = 0;
  uint64_t points_skipped = 0;
  uint32_t views_reached = 0;
  uint32_t views_failed = 0;
  uint32_t decisions = 0;
  double path_length_m = 0.0;
  double last_sim_time_s = 0.0;
};

/* The navigation grid's band and inflation for a robot: its height, and its
   circumscribed radius plus one voxel. */
NavGridConfig NavGridFor(const RobotModel& robot, double resolution_m);

class Session {
 public:
  explicit Session(SessionConfig config);
  const std::string& id() const { return id_; }
  const SessionConfig& config() const { return config_; }

  /* Guards everything below; hold it for the whole of a read or an update. */
  std::mutex& mutex() { return mutex_; }
  SessionCounters& counters() { return counters_; }
  SemanticMap& map() { return map_; }
  ExplorationState& exploration() { return exploration_; }

 private:
  friend class SessionStore;   // sets the id when the session is added
  std::string id_;
  const SessionConfig config_;
  std::mutex mutex_;
  SessionCounters counters_;
  SemanticMap map_;
  ExplorationState exploration_;
};

class SessionStore {
 public:
  enum class CreateError { kNone, kAlreadyExists, kFull };
  struct CreateResult {
    std::shared_ptr<Session> session;  // null on error
    CreateError error = CreateError::kNone;
  };

  /* @param max_sessions how many sessions may exist at once (>= 1). */
  explicit SessionStore(int max_sessions) : max_sessions_(max_sessions) {}

  /* Creates a session; an empty id makes the store choose "s1", "s2", ... */
  CreateResult Create(const std::string& id, SessionConfig config);
  /* Adds a session built by the caller (e.g. resumed from a saved map) under `id`. */
  CreateResult Add(const std::string& id, std::shared_ptr<Session> session);
  /* The session, or null when the id is unknown. */
  std::shared_ptr<Session> Find(const std::string& id) const;
  /* false when the id is unknown. In-flight calls holding the session finish on it. */
  bool Erase(const std::string& id);
  size_t size() const;
  int max_sessions() const { return max_sessions_; }

 private:
  const int max_sessions_;
  mutable std::mutex mutex_;  // guards sessions_ and next_number_
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  uint64_t next_number_ = 1;
};

}  // namespace save::planner
