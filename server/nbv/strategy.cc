#include "server/nbv/strategy.h"

#include "server/nbv/info_gain.h"
#include "server/nbv/nbv_parameters.h"

namespace save::planner {

ViewCircle Strategy::ViewsOf(const ObservedObject& object, const StrategyContext& context) const {
  return AveCircle(object, context.ave);
}

double Strategy::Utility(double gain, const Pose2D&, const ViewCircle&, const StrategyContext&) const { return gain; }

bool Strategy::Saturated(double best_gain, uint32_t, const ViewCircle&, const NbvParameters& p, const StrategyContext&,
                         std::string* why) const {
  if (best_gain >= p.gain_threshold) return false;
  *why = "reconstructed: best reachable gain " + ShortNumberText(best_gain) + " below the threshold " +
         ShortNumberText(p.gain_threshold);
  return true;
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Functions, not globals: a registration during static initialisation (a lab's planner
// registering at namespace scope) must find them built.
const std::vector<std::string>& BudgetParameters() {
  static const std::vector<std::string> fields = {"budget.max_sim_time_s", "budget.max_views",
                                                  "budget.max_path_length_m"};
  return fields;
}

const std::vector<std::string>& FrontierParameters() {
  static const std::vector<std::string> fields = {
      "frontier.min_cluster_cells", "frontier.min_distance_m",  "frontier.weight_distance",
      "frontier.weight_heading",    "frontier.weight_clearance", "frontier.look_around_turns",
      "frontier.look_around_turn_rad", "frontier.max_reached"};
  return fields;
}

const std::vector<std::string>& ObjectLoopParameters() {
  // With no object left the loop explores frontiers, so it reads their fields too.
  static const std::vector<std::string> fields =
      Concat(Concat({"parameters.num_candidates", "parameters.sphere_rings", "parameters.sphere_max_pitch_rad",
                     "parameters.gain_rays_h", "parameters.gain_rays_v", "parameters.gain_threshold",
                     "parameters.views_per_object", "parameters.box_inflation_m"},
                    FrontierParameters()),
             BudgetParameters());
  return fields;
}

StrategyRegistry& StrategyRegistry::Global() {
  static StrategyRegistry* const registry = [] {
    auto* r = new StrategyRegistry;   // never destroyed, so no static destructor at exit has to come after its last use
    RegisterBuiltinStrategies(r);
    return r;
  }();
  return *registry;
}

bool StrategyRegistry::Register(StrategyInfo info, std::string* error) {
  const std::string name = info.name;   // NamedRegistry::Add checks it
  if (info.label.empty() || info.description.empty()) {
    *error = "strategy '" + name + "' needs a label and a description";
    return false;
  }
  if (!info.make) {
    *error = "strategy '" + name + "' has no factory";
    return false;
  }
  for (const std::string& field : info.parameters) {
    if (FindParameter(field) == nullptr) {
      *error = "strategy '" + name + "' reads '" + field + "', which no decision parameter is called";
      return false;
    }
  }
  std::shared_ptr<const Strategy> strategy = info.make();
  if (strategy == nullptr) {
    *error = "strategy '" + name + "': its factory made nothing";
    return false;
  }
  return entries_.Add({name, std::move(info), std::move(strategy)}, error);
}

const Strategy* FindStrategy(const std::string& name) {
  const StrategyEntry* entry = StrategyRegistry::Global().Find(name);
  return entry == nullptr ? nullptr : entry->strategy.get();
}

PlannerListing ListPlanner() {
  PlannerListing listing;
  for (const StrategyEntry* e : StrategyRegistry::Global().All()) {
    listing.strategies.push_back({e->info.name, e->info.label, e->info.description, e->info.parameters});
  }
  for (const GainMetricInfo* g : GainMetrics().All()) listing.gain_metrics.push_back({g->name, g->description});
  listing.tunables = DecisionParameters();
  return listing;
}

}  // namespace save::planner
