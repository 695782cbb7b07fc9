#include "server/core/session_store.h"

namespace save::planner {

NavGridConfig NavGridFor(const RobotModel& robot, double resolution_m) {
  NavGridConfig nav;
  nav.band_max_m = robot.height_m;
  // A voxel's extent of margin: obstacles are known as voxels, and the cell test measures
  // to their centres, so the true surface can be up to half a voxel diagonal nearer.
  nav.inflation_radius_m = robot.footprint.CircumscribedRadiusM() + resolution_m;
  return nav;
}

Session::Session(SessionConfig config)
    : config_(std::move(config)), map_(config_.resolution_m, config_.sensor_model, NavGridFor(config_.robot, config_.resolution_m)) {}

SessionStore::CreateResult SessionStore::Create(const std::string& id, SessionConfig config) {
  return Add(id, std::make_shared<Session>(std::move(config)));
}

SessionStore::CreateResult SessionStore::Add(const std::string& id, std::shared_ptr<Session> session) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<int>(sessions_.size()) >= max_sessions_) return {nullptr, CreateError::kFull};
  std::string chosen = id;
  if (chosen.empty()) {
    do {
      chosen = "s" + std::to_string(next_number_++);
    } while (sessions_.count(chosen) > 0);
  } else if (sessions_.count(chosen) > 0) {
    return {nullptr, CreateError::kAlreadyExists};
  }
  session->id_ = chosen;
  sessions_.emplace(chosen, session);
  return {session, CreateError::kNone};
}

std::shared_ptr<Session> SessionStore::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

bool SessionStore::Erase(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.erase(id) > 0;
}

size_t SessionStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.size();
}

}  // namespace save::planner
