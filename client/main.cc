// save: the S-AvE command-line client.
#include <cstring>
#include <iostream>
#include <string>

#include "common/memory.h"
#include "client/commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, const char* const*);
};

constexpr Command kCommands[] = {
    {"health", "ask the planner and the simulator whether they are alive and ready", save::client::RunHealth},
    {"explore", "run one exploration episode and write its timeline, summary and map", save::client::RunExplore},
    {"benchmark", "run worlds x strategies x repeats in parallel; results.csv, summary.md, figures", save::client::RunBenchmark},
    {"teleop", "drive the robot from the keyboard (the Human baseline), ORI live, same files", save::client::RunTeleop},
    {"nbv", "ask the planner for one NextBestView decision and print it", save::client::RunNbv},
    {"oracle", "compute (and cache) which truth voxels a reachable camera pose can see", save::client::RunOracle},
    {"strategies", "the strategies, gain metrics and tunables a planner knows", save::client::RunStrategies},
    {"load", "put a planner under a fleet's load: errors, latency percentiles, memory", save::client::RunLoad},
    {"world", "read a world file (YAML or Gazebo SDF): show it, or convert it to YAML", save::client::RunWorld},
};

void PrintUsage(std::ostream& out) {
  out << "usage: save COMMAND [flags]\n\n"
         "The S-AvE client: talks to save-planner (default 127.0.0.1:50051) and save-sim\n"
         "(default 127.0.0.1:50052).\n\ncommands:\n";
  for (const Command& c : kCommands) out << "  " << c.name << std::string(12 - std::strlen(c.name), ' ') << c.summary << "\n";
  out << "\n'save COMMAND --help' shows the flags of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  save::ReuseLargeAllocations();
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (name == c.name) return c.run(argc, argv);
  }
  std::cerr << "save: unknown command '" << name << "'\n\n";
  PrintUsage(std::cerr);
  return 2;
}
