// "ave": the baseline without semantics. The circle is centred on the observed box and
// sized by what was seen of it (view_geometry.h: AveCircle), which is Strategy's default.
#include "server/nbv/strategy.h"

namespace save::planner {

StrategyInfo AveStrategy() {
  return {"ave", "AVE", "views of the nearest unprocessed object on a circle around its observed box (no semantics)",
          Concat({"parameters.offset_m", "parameters.clearance_m"}, ObjectLoopParameters()),
          [] { return std::make_unique<Strategy>(); }};
}

}  // namespace save::planner
