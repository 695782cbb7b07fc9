#include "tests/plugins/example_plugins.h"

#include "server/nbv/gain_walk.h"

namespace save::testing {
namespace {

class WideAve final : public planner::Strategy {
 public:
  planner::ViewCircle ViewsOf(const planner::ObservedObject& object,
                              const planner::StrategyContext& context) const override {
    planner::ViewCircle circle = planner::AveCircle(object, context.ave);
    circle.radius_m += 0.5;
    circle.note = "AVE's circle, 0.5 m wider";
    return circle;
  }
};

struct RaysInBox {
  static constexpr bool kNeedsEntropy = false;
  double rays = 0.0;
  void InBox(const planner::InBoxVoxel&, const planner::SemanticMap&) {}
  void EndRay(const planner::RayOutcome& ray) { rays += ray.hit_box ? 1.0 : 0.0; }
  double Result() const { return rays; }
};

}  // namespace

planner::StrategyInfo WideAveStrategy() {
  return {"wide-ave", "Wide AVE", "AVE's circle, half a metre wider (the architecture docs' example)",
          planner::Concat({"parameters.offset_m", "parameters.clearance_m"}, planner::ObjectLoopParameters()),
          [] { return std::make_unique<WideAve>(); }};
}

planner::GainMetricInfo RaysInBoxGain() {
  return planner::GainMetricOf<RaysInBox>("rays-in-box", "rays that meet the target's box (the docs' example)");
}

bool RegisterExamplePlugins(std::string* error) {
  return planner::StrategyRegistry::Global().Register(WideAveStrategy(), error) &&
         planner::RegisterGainMetric(RaysInBoxGain(), error);
}

}  // namespace save::testing
