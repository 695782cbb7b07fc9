// Strategies: how the planner chooses what to look at next, registered by name.
//
// A strategy is a class whose members each decide one step (all have defaults, the
// paper's AVE):
//   - ViewsObjects(): whether it plans views of the objects on the map at all; a strategy
//     that does not (the frontier baseline) only ever answers frontier goals;
//   - ViewsOf() / CirclesOf(): the circle(s) of candidate views around the target object,
//     and ViewsBeside(): views off the circles; the decision loop (next_best_view.h)
//     generates the candidates on them, checks their reachability, scores them by
//     information gain and answers with the best-ranked one it can reach;
//   - TargetsWeighed(): how many of the nearest unprocessed objects one decision scores
//     (default 1, the paper's nearest object);
//   - Utility(): what candidates are ranked by, across those objects (default: the gain);
//   - Saturated(): whether the best gain leaves the object processed (default: below the
//     absolute parameters.gain_threshold);
//   - SetDefaults(), DefaultMetric(), FrontierStyle(), EndReason(): its defaults for the
//     request's tunables and gain metric, how it looks at frontiers, and the DONE reason
//     when nothing is left.
// The registry holds, per strategy, its name (what NextBestView's `strategy` field and
// `save explore --strategy` take), the label the benchmark's tables and figures show,
// a one-line description and the request fields it reads (server/nbv/nbv_parameters.h
// has their ranges). The service's validation, `save-planner --list-strategies`, the
// ListStrategies RPC and with it the CLI's checks and the benchmark's labels all read it.
//
// Adding a strategy (docs/architecture.md has a worked example): one file in
// server/nbv/strategies/ with a function returning its StrategyInfo, declared and listed
// in strategies/builtin.cc. A planner built outside the tree registers its own before it
// serves: StrategyRegistry::Global().Register(MyStrategy(), &error).
//
// Thread-safety: Register and the lookups may be called concurrently; a registered
// strategy is never removed, so the pointers Find returns stay valid (NamedRegistry).
// Strategies are stateless: one instance serves every session at once.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/named_registry.h"
#include "common/planner_listing.h"
#include "common/pose2d.h"
#include "common/robot_models.h"
#include "server/nbv/nbv_parameters.h"
#include "server/nbv/view_geometry.h"
#include "server/ontology/ontology.h"

namespace save::planner {

/* Why a decision ended the episode (NbvDecision::done_reason). */
enum class DoneReason {
  kNone,
  kAllObjectsProcessed,
  kNoReachableFrontier,
  kBudgetExhausted,
  kExplored,            // every object processed; the frontiers left are unreachable by construction
  kCoverageSaturated,   // a saturating strategy's end (Strategy::EndReason)
};

/* The inputs a strategy may use to place and rank its views. */
struct StrategyContext {
  const Ontology* ontology = nullptr;
  CameraModel camera;
  Eigen::Vector2d camera_xy = Eigen::Vector2d::Zero();   // where the robot's camera is now
  AveParams ave;
  double dmax_m = 2.5;
  Pose2D robot;                 // the robot's base pose now
  RobotModel robot_model;       // its footprint and speed limits
  double resolution_m = 0.05;   // the map's voxel edge
  double time_left_s = std::numeric_limits<double>::infinity();   // sim time the request's budget leaves
  // The length of the robot's path to a base pose over the navigation grid, by the search
  // behind the reachability checks (GoalReacher::GridPathLengthM); negative when the grid
  // does not connect it. Empty when the caller has no grid (the straight line is then
  // all there is).
  std::function<double(const Pose2D&)> grid_path_m;
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  /* false: no views of objects, only frontier goals. */
  virtual bool ViewsObjects() const { return true; }
  /* The circle of candidate views around `object`. Default: AVE's circle around the
     observed box. */
  virtual ViewCircle ViewsOf(const ObservedObject& object, const StrategyContext& context) const;
  /* Every circle candidates are generated on; the first one's box is the gain's target and
     its geometry is what the answer reports. Default: ViewsOf's. */
  virtual std::vector<ViewCircle> CirclesOf(const ObservedObject& object, const StrategyContext& context) const {
    return {ViewsOf(object, context)};
  }
  /* Base poses scored beside the circles' candidates (each at every candidate pitch),
     e.g. views close to the object's sides that no circle passes. Default: none. */
  virtual std::vector<Pose2D> ViewsBeside(const ObservedObject&, const StrategyContext&) const { return {}; }
  /* How many of the nearest unprocessed objects one decision scores: the answer is the
     reachable view of best utility among them. Default 1: the nearest object alone. */
  virtual int TargetsWeighed() const { return 1; }
  /* Whether a decision whose TargetsWeighed() nearest objects have all had views of their
     own also weighs the nearest object that has had none (it is then one of the decision's
     targets, though never the one judged). Default: never. */
  virtual bool WeighsNearestUnviewed(const StrategyContext& /*context*/) const { return false; }
  /* The ranking score of a candidate that passed the cheap checks, from its gain, its base
     pose and the target's circle (whose box the gain looked into); candidates of the
     objects a decision weighs compete on it. Default: the gain itself. */
  virtual double Utility(double gain, const Pose2D& view, const ViewCircle& target, const StrategyContext& context) const;
  /* Whether the best gain of the object's reachable candidates leaves nothing worth a view
     (the object is processed, `why` says why); views_reached: the views reached so far
     with the object as the decision's target. Default: below parameters.gain_threshold. */
  virtual bool Saturated(double best_gain, uint32_t views_reached, const ViewCircle& circle, const NbvParameters& p,
                         const StrategyContext& context, std::string* why) const;
  /* Whether the decision should look for a frontier goal before answering this view (the
     best the ranking found), which adds `gain` to an object that has had views_reached
     views: a small refinement can wait while there are objects left to find. The view is
     answered when no frontier goal is found, or when the drive to it (its path at the top
     speed) would take more than half the budget's time left: what a frontier finds needs
     time to be viewed. Default: never. */
  virtual bool DefersToFrontiers(double /*gain*/, uint32_t /*views_reached*/, const ViewCircle& /*circle*/,
                                 const StrategyContext& /*context*/) const {
    return false;
  }
  /* Its defaults for the request's tunables, applied before the request's own values. */
  virtual void SetDefaults(NbvParameters*) const {}
  /* The gain metric when the request names none ("" = the registry's first). */
  virtual std::string DefaultMetric() const { return ""; }
  /* How it looks at frontiers: the fields FrontierParams keeps for strategies. */
  virtual void FrontierStyle(const StrategyContext&, FrontierParams*) const {}
  /* The DONE reason when every object is processed and no frontier is left. */
  virtual DoneReason EndReason() const { return DoneReason::kAllObjectsProcessed; }
};

struct StrategyInfo {
  std::string name;          // lower case, digits and '-', e.g. "s-ave"
  std::string label;         // the benchmark's series label, e.g. "S-AvE"
  std::string description;   // one line
  // The request fields it reads, as nbv_parameters.h names them ("parameters.dmax_m",
  // "frontier.max_reached"); an object strategy lists the decision loop's too
  // (ObjectLoopParameters()).
  std::vector<std::string> parameters;
  std::function<std::unique_ptr<Strategy>()> make;
};

/* `a` followed by `b`. */
std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b);

/* The fields every decision reads (the budget), the frontier search's, and those the
   object decision loop reads whatever the strategy (its own, the frontier search's for
   when no object is left, and the budget). */
const std::vector<std::string>& BudgetParameters();
const std::vector<std::string>& FrontierParameters();
const std::vector<std::string>& ObjectLoopParameters();

/* A registered strategy: its description and its one instance. */
struct StrategyEntry {
  std::string name;   // info.name
  StrategyInfo info;
  std::shared_ptr<const Strategy> strategy;
};

class StrategyRegistry {
 public:
  /* The planner's registry, with the built-in strategies (strategies/builtin.cc). */
  static StrategyRegistry& Global();

  /* false with `error` for a bad or taken name, an empty label or description, no
     factory, or a parameter nbv_parameters.h does not know. */
  bool Register(StrategyInfo info, std::string* error);
  /* The strategy of that name; the empty name is the first registered (the default).
     Null when unknown. */
  const StrategyEntry* Find(const std::string& name) const { return entries_.Find(name); }
  /* In registration order. */
  std::vector<const StrategyEntry*> All() const { return entries_.All(); }
  /* "s-ave, ave, frontier". */
  std::string Names() const { return entries_.Names(); }

 private:
  NamedRegistry<StrategyEntry> entries_{"strategy"};
};

/* The global registry's strategy of that name ("" = the default), or null. */
const Strategy* FindStrategy(const std::string& name);

/* The global registries and the decision's table, for --list-strategies and the
   ListStrategies RPC. */
PlannerListing ListPlanner();

/* Registers the strategies that ship with the planner (strategies/builtin.cc). */
void RegisterBuiltinStrategies(StrategyRegistry* registry);

}  // namespace save::planner
