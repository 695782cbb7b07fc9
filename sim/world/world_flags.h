// The flags that say how a Gazebo world's references are found and its objects classed
// (--model-path, --stand-in-boxes, --class-map), shared by the commands that read worlds
// (save world, explore, teleop, oracle, benchmark) and save-sim.
#pragma once

#include <string>
#include <vector>

#include "common/flags.h"
#include "sim/world/world_loader.h"

namespace save::sim {

/* The class map the binaries read by default (the installed ontology/model_classes.yaml). */
extern const char* const kDefaultClassMap;

/* Adds --model-path, --stand-in-boxes and --class-map; Parse fills `options` from them. */
struct WorldOptionFlags {
  std::string model_path;       // DIR[:DIR...]
  std::string stand_in_boxes;   // FILE
  std::string class_map = kDefaultClassMap;   // FILE; "none" (or "") for none
  void Add(FlagParser* flags);
  /* False with `error` when a directory or the file does not exist. */
  bool Parse(WorldLoadOptions* options, std::string* error) const;
  /* The flags again, for a child process (empty when none were given). */
  std::vector<std::string> Args() const;
};

/* `--world` given as a path to a world file (it has a '/' or ends in .yaml, .world or
   .sdf): splits it into the directory and the world's name. False when it is a name. */
bool SplitWorldPath(const std::string& world, std::string* dir, std::string* name);

}  // namespace save::sim
