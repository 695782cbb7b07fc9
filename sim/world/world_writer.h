// Writing a world in the plain YAML format (docs/worlds.md), so that a Gazebo world can be
// inspected and edited: `save world convert IN.world OUT.yaml`.
#pragma once

#include <string>

#include "sim/world/world_spec.h"

namespace save::sim {

/* Writes `world` as the YAML world `out_path` (its name becomes the file's stem) with its
   models and meshes in the directory STEM_models/ beside it: a model file per distinct
   model, OBJ files for meshes, the building's triangles as `walls.meshes`. Numbers are
   written to 17 digits, so reading the result gives the same geometry. Throws YamlError
   with the reason when the world cannot be written as YAML (a floor not at z = 0, a file
   that cannot be written) or when `out_path` or the models directory exists and
   `overwrite` is false. */
void WriteYamlWorld(const WorldSpec& world, const std::string& out_path, bool overwrite = false);

}  // namespace save::sim
