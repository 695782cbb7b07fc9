// "frontier": the frontier-exploration baseline (FE). It plans no views of objects; every
// goal is the best-scoring reachable frontier (explore/frontier_goals.h).
#include "server/nbv/strategy.h"

namespace save::planner {
namespace {

class Frontier final : public Strategy {
 public:
  bool ViewsObjects() const override { return false; }
};

}  // namespace

StrategyInfo FrontierStrategy() {
  return {"frontier", "FE", "frontier goals only, the best-scoring reachable one each time (no views of objects)",
          Concat(FrontierParameters(), BudgetParameters()),
          [] { return std::make_unique<Frontier>(); }};
}

}  // namespace save::planner
