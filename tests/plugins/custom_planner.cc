// save-planner-example: the planner with the example strategy and gain metric
// registered, as a lab would build its own (docs/architecture.md).
#include <iostream>

#include "server/service/planner_main.h"
#include "tests/plugins/example_plugins.h"

int main(int argc, char** argv) {
  std::string error;
  if (!save::testing::RegisterExamplePlugins(&error)) {
    std::cerr << "save-planner-example: " << error << "\n";
    return 1;
  }
  return save::planner::RunPlanner(argc, argv);
}
