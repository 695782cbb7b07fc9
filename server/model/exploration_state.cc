#include "server/model/exploration_state.h"

#include <cmath>

namespace save::planner {

bool RecordOutcome(ExplorationState* state, uint64_t decision_id, bool reached) {
  const auto it = state->decisions.find(decision_id);
  if (it == state->decisions.end()) return false;
  const DecisionRecord& d = it->second;
  if (d.frontier) {
    FrontierRecord* record = nullptr;
    for (FrontierRecord& f : state->frontiers) {
      if (std::hypot(f.x - d.frontier_x, f.y - d.frontier_y) < kSameFrontierM) record = &f;
    }
    if (record == nullptr) {
      state->frontiers.push_back({d.frontier_x, d.frontier_y, 0, 0});
      record = &state->frontiers.back();
    }
    if (reached) ++record->reached;
    else ++record->failures;
    state->decisions.erase(it);
    return true;
  }
  ObjectProgress& progress = state->objects[d.target_id];
  if (reached) {
    ++progress.views_reached;
    if (!progress.processed && static_cast<int>(progress.views_reached) >= d.views_per_object) {
      progress.processed = true;
      progress.reason = "visited: " + std::to_string(progress.views_reached) + " view(s) reached";
    }
  } else {
    ++progress.views_failed;
    progress.failed_goals.push_back(d.goal);
  }
  state->decisions.erase(it);
  return true;
}

}  // namespace save::planner
