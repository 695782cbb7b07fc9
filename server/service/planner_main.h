// RunPlanner: save-planner's main(). A planner built outside the tree with strategies or
// gain metrics of its own registers them, then calls it:
//
//   int main(int argc, char** argv) {
//     std::string error;
//     if (!save::planner::StrategyRegistry::Global().Register(MyStrategy(), &error)) { ... }
//     return save::planner::RunPlanner(argc, argv);
//   }
#pragma once

namespace save::planner {

int RunPlanner(int argc, char** argv);

}  // namespace save::planner
