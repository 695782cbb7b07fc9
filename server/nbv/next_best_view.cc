#include "server/nbv/next_best_view.h"

#include "common/camera_pose.h"
#include "common/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "server/nbv/occlusion_grid.h"
#include "server/reach/reachability.h"

namespace save::planner {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::string Format(double v) { return ShortNumberText(v); }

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

/* Whether `a` ranks before `b`: higher utility, then (for equal utilities, e.g. every view
   beyond a budget's reach) higher gain. */
bool Ranks(const ScoredCandidate& a, const ScoredCandidate& b) {
  if (a.utility != b.utility) return a.utility > b.utility;
  return a.gain > b.gain;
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

namespace {

/* "" when the budget leaves room for another decision, else why not. */
std::string BudgetSpent(const Budget& budget, const SessionCounters& counters) {
  if (budget.max_sim_time_s > 0 && counters.last_sim_time_s >= budget.max_sim_time_s) {
    return "sim time " + Format(counters.last_sim_time_s) + " s reached the budget of " + Format(budget.max_sim_time_s) +
           " s";
  }
  if (budget.max_views > 0 && counters.views_reached >= budget.max_views) {
    return std::to_string(counters.views_reached) + " views reached the budget";
  }
  if (budget.max_path_length_m > 0 && counters.path_length_m >= budget.max_path_length_m) {
    return "path length " + Format(counters.path_length_m) + " m reached the budget";
  }
  return "";
}

/* Sim time the budget leaves (infinity without one). */
double TimeLeft(const Budget& budget, const SessionCounters& counters) {
  if (budget.max_sim_time_s <= 0) return std::numeric_limits<double>::infinity();
  return std::max(budget.max_sim_time_s - counters.last_sim_time_s, 0.0);
}

/* The camera pitches candidates are generated at: the camera's own, or the sphere's rings. */
std::vector<double> CandidatePitches(const CameraModel& camera, const NbvParameters& p) {
  if (!p.sphere) return {camera.pitch_rad};
  std::vector<double> pitches;
  for (int r = 0; r < p.sphere_rings; ++r) {
    pitches.push_back(p.sphere_rings == 1 ? 0.0
                                          : -p.sphere_max_pitch_rad + 2 * p.sphere_max_pitch_rad * r / (p.sphere_rings - 1));
  }
  return pitches;
}

/* One decision, step by step: the budget, then object after object (target, candidates,
   cheap reachability, gains, judgement, paths) until one has a reachable view, and the
   frontier search when no object is left. */
class Decision {
 public:
  Decision(const SemanticMap& map, const SessionConfig& config, const SessionCounters& counters, const Ontology& ontology,
           ExplorationState* state, const NbvRequest& request)
      : map_(map),
        counters_(counters),
        state_(state),
        request_(request),
        p_(request.parameters),
        camera_(config.camera),
        camera_W_(request.robot.x, request.robot.y, config.camera.height_m),
        context_{&ontology,     config.camera, camera_W_.head<2>(), p_.ave, p_.dmax_m,
                 request.robot, config.robot,  config.resolution_m, TimeLeft(request.budget, counters),
                 [this](const Pose2D& goal) { return reacher_.GridPathLengthM(goal); }},
        pitches_(CandidatePitches(config.camera, p_)),
        reacher_(map, config.robot, request.robot, p_.unknown_is_obstacle) {}
  // context_ holds a function bound to this decision's reacher_: it never moves.
  Decision(const Decision&) = delete;
  Decision& operator=(const Decision&) = delete;

  NbvDecision Run() {
    if (const std::string spent = BudgetSpent(request_.budget, counters_); !spent.empty()) {
      return Finish(DoneReason::kBudgetExhausted, spent);
    }
    int objects_tried = 0;
    const size_t weighed = request_.target_id != 0 ? 1 : std::max(1, request_.strategy->TargetsWeighed());
    while (true) {
      if (OutOfTime()) return TimedOut("the planning time ran out after " + std::to_string(objects_tried) + " object(s)");
      const std::vector<const ObjectRecord*> targets = ChooseTargets(weighed);
      objects_tried += static_cast<int>(targets.size());
      if (request_.target_id != 0) {
        if (targets.empty()) {
          return Finish(DoneReason::kAllObjectsProcessed, "no view of object " + std::to_string(request_.target_id) +
                                                              " passed the gain and reachability checks");
        }
        tried_requested_ = true;
      }
      if (targets.empty()) return ExploreFrontier();   // no object to look at (or the FE baseline)
      // Each target's candidates, scored once per decision; the open ones' candidates
      // compete in one ranking. Only the nearest is judged (processed when saturated or
      // unreachable): the floor around the others may not be seen yet, so few of their
      // candidates pass today.
      std::vector<Evaluation*> open;
      bool choose_again = false;
      for (const ObjectRecord* target : targets) {
        Evaluation* e = Evaluated(*target);
        if (e == nullptr || OutOfTime()) break;   // some gains are missing: judge no object on them
        if (!e->verdict.empty()) {
          if (target == targets.front()) Process(*target, e->verdict);
          // The object without a view that was weighed besides the nearest has nothing to
          // offer: the next one without a view takes its place (ChooseTargets passes it over).
          choose_again = choose_again || (targets.size() > weighed && target == targets.back());
          continue;
        }
        open.push_back(e);
      }
      if (OutOfTime() || choose_again) continue;   // answered at the top of the loop, or chosen anew
      if (DefersToFrontiers(open)) {
        const FrontierChoice& f = ChooseFrontier();
        if (f.timed_out) return TimedOut("the planning time ran out while choosing a frontier goal");
        if (f.found && DriveS(f.path) <= 0.5 * context_.time_left_s) return AnswerFrontier(f);
      }
      if (Answer(open)) return Done();
      if (OutOfTime()) continue;   // a path search the deadline cut short proves nothing
      // Every candidate of the nearest failed its path search: it is unreachable.
      if (!open.empty() && open.front()->target == targets.front()) {
        Process(*targets.front(), UnreachableReason(open.front()->scored));
      }
    }
  }

 private:
  bool OutOfTime() const {
    return std::chrono::steady_clock::now() >= request_.deadline || (request_.cancelled && request_.cancelled());
  }
  NbvDecision Done() {
    decision_.total_ms = MsSince(start_);
    return decision_;
  }
  NbvDecision Finish(DoneReason reason, const std::string& detail) {
    decision_.done = true;
    decision_.done_reason = reason;
    decision_.done_detail = detail;
    return Done();
  }
  NbvDecision TimedOut(const std::string& detail) {
    decision_.timed_out = true;
    decision_.done_detail = detail;
    return Done();
  }

  /* The `n` nearest objects not processed yet (camera to the centre of its box), nearest
     first, and after them the nearest without a view of its own when none of them is
     without and the strategy asks for it (WeighsNearestUnviewed); or the requested one,
     once; empty when there is none. */
  std::vector<const ObjectRecord*> ChooseTargets(size_t n) {
    if (!request_.strategy->ViewsObjects()) return {};
    std::vector<std::pair<double, const ObjectRecord*>> open;
    for (const auto& [id, o] : map_.objects()) {
      if (request_.target_id != 0) {   // the caller chose: that object, processed or not, once
        if (id == request_.target_id && !tried_requested_) return {&o};
        continue;
      }
      if (o.occupied_voxels == 0 || state_->objects[id].processed) continue;
      open.emplace_back((0.5 * (o.box_min + o.box_max) - camera_W_).norm(), &o);
    }
    // Nearest first; ties keep the map's order (by instance id), as the single choice did.
    std::stable_sort(open.begin(), open.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<const ObjectRecord*> targets;
    bool unviewed = false;
    for (size_t i = 0; i < open.size() && i < n; ++i) {
      targets.push_back(open[i].second);
      unviewed = unviewed || state_->objects[open[i].second->instance_id].views_reached == 0;
    }
    if (!unviewed && request_.strategy->WeighsNearestUnviewed(context_)) {
      for (size_t i = n; i < open.size(); ++i) {
        const uint32_t id = open[i].second->instance_id;
        if (state_->objects[id].views_reached != 0 || NothingToTry(id)) continue;
        targets.push_back(open[i].second);
        break;
      }
    }
    return targets;
  }

  /* Whether this decision has evaluated the object and found nothing left to try in it: a
     verdict, or no candidate whose path is still to be planned. */
  bool NothingToTry(uint32_t instance_id) const {
    const auto found = evaluated_.find(instance_id);
    if (found == evaluated_.end()) return false;
    if (!found->second.verdict.empty()) return true;
    for (const ScoredCandidate& c : found->second.scored) {
      if (c.reach == Reach::kUnchecked) return false;
    }
    return true;
  }

  /* The frontier goal search, run once per decision (the map does not change during one):
     a deferred view's look and the frontier answer share it. */
  const FrontierChoice& ChooseFrontier() {
    if (!frontier_) {
      const auto t_frontier = std::chrono::steady_clock::now();
      FrontierParams params = request_.frontier;
      request_.strategy->FrontierStyle(context_, &params);
      frontier_ =
          ChooseFrontierGoal(map_, &reacher_, request_.robot, *state_, params, request_.deadline, request_.cancelled);
      decision_.reachability_ms += MsSince(t_frontier);
    }
    return *frontier_;
  }

  /* The best-scoring reachable frontier as the goal, or why there is none. */
  NbvDecision ExploreFrontier() {
    const FrontierChoice& f = ChooseFrontier();
    if (f.timed_out) return TimedOut("the planning time ran out while choosing a frontier goal");
    if (!f.found) {
      decision_.frontiers_left = f.left;
      const DoneReason end = request_.strategy->EndReason();
      const std::string objects = request_.strategy->ViewsObjects() ? "every known object is processed and " : "";
      if (f.clusters == 0) return Finish(end, objects + "no frontier is left");
      // What is left no robot can ever stand at: the space is explored.
      if (f.unreachable_by_construction == f.clusters) {
        return Finish(end == DoneReason::kAllObjectsProcessed ? DoneReason::kExplored : end,
                      objects + "the frontiers left are unreachable by construction: " + f.detail);
      }
      return Finish(DoneReason::kNoReachableFrontier, f.detail);
    }
    return AnswerFrontier(f);
  }

  /* A frontier goal that was found, as the answer. */
  NbvDecision AnswerFrontier(const FrontierChoice& f) {
    decision_.frontier_goal = true;
    decision_.goal.x = f.goal.x;
    decision_.goal.y = f.goal.y;
    decision_.goal.yaw = f.goal.yaw;
    decision_.goal.pitch_rad = camera_.pitch_rad;
    decision_.goal.X_WC = CameraPoseW(f.goal, camera_.height_m, camera_.pitch_rad);
    decision_.path = f.path;
    DecisionRecord record;
    record.goal = f.goal;
    record.frontier = true;
    record.frontier_x = f.centroid.x();
    record.frontier_y = f.centroid.y();
    decision_.decision_id = state_->AddDecision(record);
    return Done();
  }

  /* The target's candidates on its strategy's circles, each through the cheap
     reachability checks; returns the indices of those that pass. */
  std::vector<size_t> Candidates(const std::vector<ViewCircle>& circles, const std::vector<Pose2D>& beside,
                                 const ObjectProgress& progress, std::vector<ScoredCandidate>* scored) {
    const auto t_candidates = std::chrono::steady_clock::now();
    for (const ViewCircle& circle : circles) {
      for (const CandidateView& v : CandidatesOnCircle(circle, p_.num_candidates, camera_, pitches_)) {
        ScoredCandidate c;
        c.view = v;
        scored->push_back(c);
      }
    }
    for (const double pitch : pitches_) {
      for (const Pose2D& base : beside) {
        ScoredCandidate c;
        c.view = ViewFrom(base, camera_, pitch);
        scored->push_back(c);
      }
    }
    decision_.candidates_ms += MsSince(t_candidates);
    // Only the views that pass get a gain (an unreachable view reveals nothing); the path
    // is planned later, for the best of them only.
    const auto t_reach = std::chrono::steady_clock::now();
    std::vector<size_t> passing;
    for (size_t i = 0; i < scored->size(); ++i) {
      ScoredCandidate& c = (*scored)[i];
      c.reach = reacher_.Check({c.view.x, c.view.y, c.view.yaw}, progress.failed_goals, &c.detail);
      if (c.reach == Reach::kUnchecked) passing.push_back(i);
    }
    decision_.reachability_ms += MsSince(t_reach);
    return passing;
  }

  /* The information gain of the passing candidates, on ComputeThreads() threads, then
     the ranking: the scored candidates by the strategy's utility, the unreachable ones
     after them. */
  void ScoreAndRank(const ViewCircle& circle, const std::vector<size_t>& passing, std::vector<ScoredCandidate>* scored) {
    const auto t_gain = std::chrono::steady_clock::now();
    if (!occluders_ && !passing.empty()) occluders_ = std::make_unique<OcclusionGrid>(map_);
    const Eigen::Vector3d inflate = Eigen::Vector3d::Constant(p_.box_inflation_m);
    const auto out_of_time = [this] { return OutOfTime(); };
    ParallelFor(passing.size(), [&](size_t j) {
      if (OutOfTime()) return;   // the loop's next check answers DEADLINE_EXCEEDED
      ScoredCandidate& c = (*scored)[passing[j]];
      GainQuery q;
      q.X_WC = c.view.X_WC;
      q.rays_h = p_.gain_rays_h;
      q.rays_v = p_.gain_rays_v;
      q.camera = camera_;
      q.box_min = circle.box_min - inflate;
      q.box_max = circle.box_max + inflate;
      q.stop = out_of_time;
      q.occluders = occluders_.get();
      // One candidate alone gets the threads for its rays; several share them out.
      q.threads = passing.size() == 1 ? ComputeThreads() : 1;
      c.gain = ComputeGain(map_, q, *request_.metric);
    });
    for (const size_t i : passing) {
      ScoredCandidate& c = (*scored)[i];
      c.utility = request_.strategy->Utility(c.gain, {c.view.x, c.view.y, c.view.yaw}, circle, context_);
    }
    std::stable_sort(scored->begin(), scored->end(), [](const ScoredCandidate& a, const ScoredCandidate& b) {
      const bool a_open = a.reach == Reach::kUnchecked, b_open = b.reach == Reach::kUnchecked;
      if (a_open != b_open) return a_open;
      return Ranks(a, b);
    });
    decision_.gain_ms += MsSince(t_gain);
  }

  /* One target's candidates, scored and ranked (by the strategy's utility, then gain). */
  struct Evaluation {
    const ObjectRecord* target = nullptr;
    std::vector<ViewCircle> circles;
    std::vector<ScoredCandidate> scored;
    std::string verdict;   // why the object is processed when judged (saturated, unreachable); empty: open
  };

  /* The object's evaluation in this decision, computed on first use: the map does not
     change during a decision, and a candidate whose path failed stays failed. Null when
     the deadline cut its gains short (nothing is kept; the caller times out). */
  Evaluation* Evaluated(const ObjectRecord& target) {
    const auto found = evaluated_.find(target.instance_id);
    if (found != evaluated_.end()) return &found->second;
    Evaluation e;
    e.target = &target;
    const ObjectProgress& progress = state_->objects[target.instance_id];
    const ObservedObject observed{target.box_min, target.box_max, target.Centroid(), target.class_name};
    const auto t_circle = std::chrono::steady_clock::now();
    e.circles = request_.strategy->CirclesOf(observed, context_);
    const std::vector<Pose2D> beside = request_.strategy->ViewsBeside(observed, context_);
    decision_.candidates_ms += MsSince(t_circle);   // the candidates' stage: the circles, then the views on them
    const ViewCircle& circle = e.circles.front();
    const std::vector<size_t> passing = Candidates(e.circles, beside, progress, &e.scored);
    ScoreAndRank(circle, passing, &e.scored);
    if (OutOfTime()) return nullptr;   // some gains are missing
    if (passing.empty()) {
      e.verdict = UnreachableReason(e.scored);
    } else {
      double best_gain = 0.0;
      for (const ScoredCandidate& c : e.scored) {
        if (c.reach == Reach::kUnchecked) best_gain = std::max(best_gain, c.gain);
      }
      std::string why;
      if (request_.strategy->Saturated(best_gain, progress.views_reached, circle, p_, context_, &why)) e.verdict = why;
    }
    return &evaluated_.emplace(target.instance_id, std::move(e)).first->second;
  }

  void Process(const ObjectRecord& target, const std::string& reason) {
    ObjectProgress& progress = state_->objects[target.instance_id];
    progress.processed = true;
    progress.reason = reason;
  }

  /* The drive along a path's waypoints at the robot's top speed (the turns left out). */
  double DriveS(const std::vector<Pose2D>& path) const {
    double metres = 0.0;
    for (size_t i = 1; i < path.size(); ++i) metres += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    return metres / context_.robot_model.max_linear_speed_mps;
  }

  /* Whether the view the open objects' ranking puts first is one the strategy would
     rather explore before (Strategy::DefersToFrontiers). */
  bool DefersToFrontiers(const std::vector<Evaluation*>& open) {
    const Evaluation* best_e = nullptr;
    const ScoredCandidate* best = nullptr;
    for (const Evaluation* e : open) {
      for (const ScoredCandidate& c : e->scored) {
        if (c.reach != Reach::kUnchecked) continue;
        if (best == nullptr || Ranks(c, *best)) best = &c, best_e = e;
      }
    }
    if (best == nullptr) return false;
    const ObjectProgress& progress = state_->objects[best_e->target->instance_id];
    return request_.strategy->DefersToFrontiers(best->gain, progress.views_reached, best_e->circles.front(), context_);
  }

  /* Paths for the open objects' candidates that passed the cheap checks, best utility
     first whichever object they view (then best gain); the first with a path is the
     answer. False when none has one. */
  bool Answer(const std::vector<Evaluation*>& open) {
    struct Pick {
      Evaluation* e;
      ScoredCandidate* c;
    };
    std::vector<Pick> picks;
    for (Evaluation* e : open) {
      for (ScoredCandidate& c : e->scored) {
        if (c.reach == Reach::kUnchecked) picks.push_back({e, &c});
      }
    }
    // Each object's candidates are ranked already, so one object's order is kept.
    std::stable_sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) { return Ranks(*a.c, *b.c); });
    const auto t_path = std::chrono::steady_clock::now();
    for (const Pick& pick : picks) {
      ScoredCandidate& c = *pick.c;
      const PlannedPath path = reacher_.Plan({c.view.x, c.view.y, c.view.yaw}, request_.deadline, request_.cancelled);
      if (!path.found) {
        c.reach = Reach::kNoPath;
        c.detail = path.detail;
        if (OutOfTime()) break;
        continue;
      }
      if (!path.detail.empty()) c.detail = path.detail;
      c.reach = Reach::kReachable;
      decision_.reachability_ms += MsSince(t_path);
      const ObjectRecord& target = *pick.e->target;
      decision_.goal = c.view;
      decision_.path = path.waypoints;
      decision_.target_id = target.instance_id;
      decision_.target_class = target.class_name;
      decision_.circle = pick.e->circles.front();
      decision_.candidates = pick.e->scored;
      decision_.decision_id =
          state_->AddDecision({target.instance_id, {c.view.x, c.view.y, c.view.yaw}, p_.views_per_object});
      return true;
    }
    decision_.reachability_ms += MsSince(t_path);
    return false;
  }

  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  const SemanticMap& map_;
  const SessionCounters& counters_;
  ExplorationState* state_;
  const NbvRequest& request_;
  const NbvParameters& p_;
  const CameraModel& camera_;
  const Eigen::Vector3d camera_W_;
  const StrategyContext context_;
  std::optional<FrontierChoice> frontier_;   // ChooseFrontier's, once searched
  const std::vector<double> pitches_;
  GoalReacher reacher_;
  std::unique_ptr<OcclusionGrid> occluders_;   // built before the first gain
  bool tried_requested_ = false;
  std::map<uint32_t, Evaluation> evaluated_;   // this decision's, by instance id
  NbvDecision decision_;
};

}  // namespace

NbvDecision DecideNextBestView(const SemanticMap& map, const SessionConfig& config, const SessionCounters& counters,
                               const Ontology& ontology, ExplorationState* state, const NbvRequest& request) {
  return Decision(map, config, counters, ontology, state, request).Run();
}

}  // namespace save::planner
