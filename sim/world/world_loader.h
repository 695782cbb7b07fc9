// Reading world and model files (docs/worlds.md). Every error throws save::YamlError with
// the file, line and key, so a malformed world never half-loads.
#pragma once

#include <string>
#include <vector>

#include "common/yaml_file.h"
#include "sim/world/world_spec.h"

namespace save::sim {

/* Reads a world file and the model files it uses. */
WorldSpec LoadWorldFile(const std::string& path);
/* The same from a parsed file: its path names the world (the file name's stem) and the
   directory its models are found in. */
WorldSpec LoadWorld(const YamlFile& file);

/* Reads an OBJ file's vertices and faces (polygons are fanned into triangles). */
TriangleMesh LoadObjFile(const std::string& path);

struct WorldEntry {
  std::string name;
  std::string description;
  uint32_t num_objects = 0;
  std::string path;
};

/* The worlds of a directory: every *.yaml directly in it, read only as far as the name,
   description and object count, sorted by name. Files that cannot be read are skipped
   and described in `errors`. */
std::vector<WorldEntry> ScanWorlds(const std::string& dir, std::vector<std::string>* errors);

}  // namespace save::sim
