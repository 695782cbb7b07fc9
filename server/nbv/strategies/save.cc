// "s-ave": the paper's semantic strategy. The circle's centre and radius come from the
// object's typical size in the ontology (view_geometry.h: SaveCircle); a class the
// ontology does not know falls back to AVE's circle.
#include "server/nbv/strategy.h"

namespace save::planner {
namespace {

class Save final : public Strategy {
 public:
  ViewCircle ViewsOf(const ObservedObject& object, const StrategyContext& c) const override {
    return SaveCircle(object, c.ontology->Find(object.class_name), c.camera, c.camera_xy, c.ave, c.dmax_m);
  }
};

}  // namespace

StrategyInfo SaveStrategy() {
  return {"s-ave", "S-AvE",
          "views of the nearest unprocessed object on a circle sized by its class's typical size (the paper's)",
          Concat({"parameters.offset_m", "parameters.clearance_m", "parameters.dmax_m"}, ObjectLoopParameters()),
          [] { return std::make_unique<Save>(); }};
}

}  // namespace save::planner
