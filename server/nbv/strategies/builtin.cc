// The strategies that ship with the planner, in the order `--list-strategies` shows
// them; the first is the default. Adding one: its file in this folder, its declaration
// below and its name in the list.
#include <iostream>
#include <cstdlib>

#include "server/nbv/strategy.h"

namespace save::planner {

StrategyInfo SaveStrategy();       // save.cc
StrategyInfo AveStrategy();        // ave.cc
StrategyInfo FrontierStrategy();   // frontier.cc
StrategyInfo SavePlusStrategy();   // save_plus.cc

void RegisterBuiltinStrategies(StrategyRegistry* registry) {
  for (StrategyInfo (*make)() : {SaveStrategy, AveStrategy, FrontierStrategy, SavePlusStrategy}) {
    std::string error;
    if (!registry->Register(make(), &error)) {
      std::cerr << "built-in strategy refused: " << error << "\n";   // a programming error
      std::abort();
    }
  }
}

}  // namespace save::planner
