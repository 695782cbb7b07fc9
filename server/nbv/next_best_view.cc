#include "server/nbv/next_best_view.h"

#include "common/camera_pose.h"
#include "common/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "server/nbv/occlusion_grid.h"
#include "server/reach/reachability.h"

namespace save::planner {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::string Format(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

/* Why an object has no reachable view, counted by how its candidates failed, e.g.
   "unreachable: none of its 8 candidates can be reached (3 in collision, 5 on unseen floor)". */
std::string UnreachableReason(const std::vector<ScoredCandidate>& scored) {
  int collision = 0, unknown = 0, no_path = 0, outside = 0;
  for (const ScoredCandidate& c : scored) {
    collision += c.reach == Reach::kGoalInCollision;
    unknown += c.reach == Reach::kGoalInUnknown;
    no_path += c.reach == Reach::kNoPath;
    outside += c.reach == Reach::kOutsideMap;
  }
  std::string parts;
  for (const auto& [n, what] : {std::pair{collision, "in collision"}, std::pair{unknown, "on unseen floor"},
                                std::pair{no_path, "without a path"}, std::pair{outside, "outside the map"}}) {
    if (n == 0) continue;
    parts += (parts.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  }
  return "unreachable: none of its " + std::to_string(scored.size()) + " candidates can be reached" +
         (parts.empty() ? "" : " (" + parts + ")");
}

}  // namespace

bool NbvRequest::IsValid(FieldError* error) const {
  if (strategy == nullptr) {
    *error = {"strategy", "is required"};
    return false;
  }
  if (metric == nullptr) {
    *error = {"gain_metric", "is required"};
    return false;
  }
  if (!strategy->ViewsObjects() && target_id != 0) {
    *error = {"target_instance_id", "this strategy plans no views of objects; leave it 0"};
    return false;
  }
  return parameters.IsValid(error) && IsValidFrontier(frontier, error) && budget.IsValid(error);
}

NbvDecision DecideNextBestView(const SemanticMap& map, const SessionConfig& config, const SessionCounters& counters,
                               const Ontology& ontology, ExplorationState* state, const NbvRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  const NbvParameters& p = request.parameters;
  NbvDecision decision;
  const auto finish = [&](DoneReason reason, const std::string& detail) {
    decision.done = true;
    decision.done_reason = reason;
    decision.done_detail = detail;
    decision.total_ms = MsSince(start);
    return decision;
  };
  const Budget& budget = request.budget;
  if (budget.max_sim_time_s > 0 && counters.last_sim_time_s >= budget.max_sim_time_s) {
    return finish(DoneReason::kBudgetExhausted, "sim time " + Format(counters.last_sim_time_s) + " s reached the budget of " +
                                                    Format(budget.max_sim_time_s) + " s");
  }
  if (budget.max_views > 0 && counters.views_reached >= budget.max_views) {
    return finish(DoneReason::kBudgetExhausted, std::to_string(counters.views_reached) + " views reached the budget");
  }
  if (budget.max_path_length_m > 0 && counters.path_length_m >= budget.max_path_length_m) {
    return finish(DoneReason::kBudgetExhausted, "path length " + Format(counters.path_length_m) + " m reached the budget");
  }

  const CameraModel& camera = config.camera;
  const Eigen::Vector3d camera_W(request.robot.x, request.robot.y, camera.height_m);
  StrategyContext context{&ontology, camera, camera_W.head<2>(), p.ave, p.dmax_m};
  std::vector<double> pitches = {camera.pitch_rad};
  if (p.sphere) {
    pitches.clear();
    for (int r = 0; r < p.sphere_rings; ++r) {
      pitches.push_back(p.sphere_rings == 1 ? 0.0 : -p.sphere_max_pitch_rad + 2 * p.sphere_max_pitch_rad * r / (p.sphere_rings - 1));
    }
  }
  GoalReacher reacher(map, config.robot, request.robot, request.parameters.unknown_is_obstacle);
  std::unique_ptr<OcclusionGrid> occluders;   // built before the first gain
  bool tried_requested = false;

  const auto out_of_time = [&] {
    return std::chrono::steady_clock::now() >= request.deadline || (request.cancelled && request.cancelled());
  };
  int objects_tried = 0;
  while (true) {
    if (out_of_time()) {
      decision.timed_out = true;
      decision.done_detail = "the planning time ran out after " + std::to_string(objects_tried) + " object(s)";
      decision.total_ms = MsSince(start);
      return decision;
    }
    ++objects_tried;
    // 1. The target: the nearest object not processed yet.
    const ObjectRecord* target = nullptr;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const auto& [id, o] : map.objects()) {
      if (!request.strategy->ViewsObjects()) break;
      if (request.target_id != 0) {   // the caller chose: that object, processed or not, once
        if (id == request.target_id && decision.candidates.empty() && !tried_requested) target = &o;
        continue;
      }
      if (o.occupied_voxels == 0 || state->objects[id].processed) continue;
      const double d = (0.5 * (o.box_min + o.box_max) - camera_W).norm();
      if (d < best_distance) {
        best_distance = d;
        target = &o;
      }
    }
    if (request.target_id != 0) {
      if (target == nullptr) {
        return finish(DoneReason::kAllObjectsProcessed, "no view of object " + std::to_string(request.target_id) +
                                                            " passed the gain and reachability checks");
      }
      tried_requested = true;
    }
    if (target == nullptr) {
      // No object to look at (or the FE baseline): explore the best-scoring reachable frontier.
      const auto t_frontier = std::chrono::steady_clock::now();
      const FrontierChoice f = ChooseFrontierGoal(map, &reacher, request.robot, *state, request.frontier, request.deadline,
                                                  request.cancelled);
      decision.reachability_ms += MsSince(t_frontier);
      if (f.timed_out) {
        decision.timed_out = true;
        decision.done_detail = "the planning time ran out while choosing a frontier goal";
        decision.total_ms = MsSince(start);
        return decision;
      }
      if (!f.found) {
        if (f.clusters == 0) {
          return finish(DoneReason::kAllObjectsProcessed,
                        request.strategy->ViewsObjects() ? "every known object is processed and no frontier is left"
                                                          : "no frontier is left");
        }
        return finish(DoneReason::kNoReachableFrontier, f.detail);
      }
      decision.frontier_goal = true;
      decision.goal.x = f.goal.x;
      decision.goal.y = f.goal.y;
      decision.goal.yaw = f.goal.yaw;
      decision.goal.pitch_rad = camera.pitch_rad;
      decision.goal.X_WC = CameraPoseW(f.goal, camera.height_m, camera.pitch_rad);
      decision.path = f.path;
      DecisionRecord record;
      record.goal = f.goal;
      record.frontier = true;
      record.frontier_x = f.centroid.x();
      record.frontier_y = f.centroid.y();
      decision.decision_id = state->AddDecision(record);
      decision.total_ms = MsSince(start);
      return decision;
    }
    ObjectProgress& progress = state->objects[target->instance_id];
    const auto t_candidates = std::chrono::steady_clock::now();
    ObservedObject observed{target->box_min, target->box_max, target->Centroid(), target->class_name};
    const ViewCircle circle = request.strategy->ViewsOf(observed, context);
    std::vector<ScoredCandidate> scored;
    for (const CandidateView& v : CandidatesOnCircle(circle, p.num_candidates, camera, pitches)) {
      ScoredCandidate c;
      c.view = v;
      scored.push_back(c);
    }
    decision.candidates_ms += MsSince(t_candidates);

    // 2. The cheap reachability checks of every candidate. Only the views that pass them
    //    get a gain (an unreachable view reveals nothing); the path is planned later, for
    //    the best of them only.
    const auto t_reach = std::chrono::steady_clock::now();
    std::vector<size_t> passing;
    for (size_t i = 0; i < scored.size(); ++i) {
      ScoredCandidate& c = scored[i];
      c.reach = reacher.Check({c.view.x, c.view.y, c.view.yaw}, progress.failed_goals, &c.detail);
      if (c.reach == Reach::kUnchecked) passing.push_back(i);
    }
    decision.reachability_ms += MsSince(t_reach);

    // 3. Information gain of the passing candidates, on ComputeThreads() threads.
    const auto t_gain = std::chrono::steady_clock::now();
    if (!occluders && !passing.empty()) occluders = std::make_unique<OcclusionGrid>(map);
    const Eigen::Vector3d inflate = Eigen::Vector3d::Constant(p.box_inflation_m);
    ParallelFor(passing.size(), [&](size_t j) {
      {
        if (out_of_time()) return;   // the loop's next check answers DEADLINE_EXCEEDED
        ScoredCandidate& c = scored[passing[j]];
        GainQuery q;
        q.X_WC = c.view.X_WC;
        q.rays_h = p.gain_rays_h;
        q.rays_v = p.gain_rays_v;
        q.camera = camera;
        q.box_min = circle.box_min - inflate;
        q.box_max = circle.box_max + inflate;
        q.stop = out_of_time;
        q.occluders = occluders.get();
        c.gain = ComputeGain(map, q, *request.metric);
      }
    });
    // Ranked: the scored candidates by gain, then the unreachable ones.
    std::stable_sort(scored.begin(), scored.end(), [](const ScoredCandidate& a, const ScoredCandidate& b) {
      const bool a_open = a.reach == Reach::kUnchecked, b_open = b.reach == Reach::kUnchecked;
      if (a_open != b_open) return a_open;
      return a.gain > b.gain;
    });
    decision.gain_ms += MsSince(t_gain);
    if (out_of_time()) continue;   // some gains are missing: do not judge the object on them
    if (passing.empty()) {
      progress.processed = true;
      progress.reason = UnreachableReason(scored);
      continue;
    }
    if (scored.front().gain < p.gain_threshold) {
      progress.processed = true;
      progress.reason = "reconstructed: best reachable gain " + Format(scored.front().gain) + " below the threshold " +
                        Format(p.gain_threshold);
      continue;
    }

    // 4. Paths, in ranked order; the first candidate with one is the answer.
    const auto t_path = std::chrono::steady_clock::now();
    const ScoredCandidate* answer = nullptr;
    PlannedPath path;
    for (ScoredCandidate& c : scored) {
      if (c.reach != Reach::kUnchecked) break;   // the rest failed a cheap check
      path = reacher.Plan({c.view.x, c.view.y, c.view.yaw}, request.deadline, request.cancelled);
      if (path.found && !path.detail.empty()) c.detail = path.detail;
      if (!path.found) {
        c.reach = Reach::kNoPath;
        c.detail = path.detail;
        continue;
      }
      c.reach = Reach::kReachable;
      answer = &c;
      break;
    }
    decision.reachability_ms += MsSince(t_path);
    if (answer == nullptr) {
      progress.processed = true;
      progress.reason = UnreachableReason(scored);
      continue;
    }
    decision.goal = answer->view;
    decision.path = path.waypoints;
    decision.target_id = target->instance_id;
    decision.target_class = target->class_name;
    decision.circle = circle;
    decision.candidates = scored;
    decision.decision_id =
        state->AddDecision({target->instance_id, {answer->view.x, answer->view.y, answer->view.yaw}, p.views_per_object});
    decision.total_ms = MsSince(start);
    return decision;
  }
}

}  // namespace save::planner
