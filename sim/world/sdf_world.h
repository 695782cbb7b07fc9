// Gazebo SDF worlds (docs/worlds.md), read with Debian's sdformat (its headers stay in
// sdf_world.cc) and their meshes with assimp (mesh_file.h).
//
// A world's top-level models become, in this order of rules:
//   - the floor: a model whose geometry is all planes (Gazebo's ground_plane);
//   - left out, with a note: a model without any collision (a decal the robot drives
//     through), or one the class list marks `ignore`;
//   - objects: with a class list, the models it names; without one, every other model but
//     the building (the model named after the world file or its <world name>);
//   - the building (WorldSpec::structure, instance 0): the rest, as triangles in W.
// The <state> block of a saved world gives the models' and links' poses. Every error
// throws YamlError naming the file, the line and the model, link and visual.
#pragma once

#include <string>

#include "sim/world/world_loader.h"
#include "sim/world/world_spec.h"

namespace save::sim {

/* Reads the world and the meshes it uses. The robot starts at the origin, facing +x, as
   Gazebo spawns a robot without a pose. */
WorldSpec LoadSdfWorld(const std::string& path, const WorldLoadOptions& options);

/* The name, description and object count, by the same rules, without reading a mesh. */
WorldEntry ScanSdfWorld(const std::string& path, const WorldLoadOptions& options);

/* The class list used for a world file: DIR/STEM.classes.yaml, else the original S-AvE's
   DIR/STEM_object_locations.yaml, else none (""). */
std::string ClassListPath(const std::string& world_path);

}  // namespace save::sim
