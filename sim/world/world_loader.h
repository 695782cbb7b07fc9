// Reading world and model files (docs/worlds.md). Every error throws save::YamlError with
// the file, line and key, so a malformed world never half-loads.
#pragma once

#include <string>
#include <vector>

#include "common/yaml_file.h"
#include "sim/world/world_spec.h"

namespace save::sim {

/* How a Gazebo world's references are found (docs/worlds.md); YAML worlds ignore it. */
struct WorldLoadOptions {
  // Directories searched for model://NAME/..., before those of $GAZEBO_MODEL_PATH and
  // then the world file's own models/ and ../models/.
  std::vector<std::string> model_path;
  // A CSV of model boxes, `model,min_x,min_y,min_z,max_x,max_y,max_z[,note]` in the model
  // frame: a mesh of model://MODEL/ that is missing is replaced by MODEL's box, and the
  // world's notes say so. Empty: a missing mesh is an error.
  std::string stand_in_boxes;
  // A YAML file `models: {MODEL: CLASS, ...}`: the class of an object whose class comes
  // from its model's name (ontology/model_classes.yaml). Empty: the model's name.
  std::string class_map;
};

/* A Gazebo world: a file ending in .world or .sdf. */
bool IsSdfWorldFile(const std::string& path);

/* Reads a world file and the files it uses: YAML (a world and its models) or, by its
   extension, a Gazebo SDF world and its meshes (sim/world/sdf_world.h). */
WorldSpec LoadWorldFile(const std::string& path, const WorldLoadOptions& options = {});
/* The same from a parsed file: its path names the world (the file name's stem) and the
   directory its models are found in. */
WorldSpec LoadWorld(const YamlFile& file);

/* A world reaches at most this far from the origin on any axis: well inside the voxel
   keys' range (1,638 m at 5 cm), which the map, the truth and the oracle rely on. */
inline constexpr double kMaxWorldExtentM = 1000.0;
/* Throws YamlError naming the world's file unless everything in it is finite and within
   kMaxWorldExtentM. Both readers call it. */
void CheckWorldExtent(const WorldSpec& world);

/* Reads an OBJ file's vertices and faces (polygons are fanned into triangles). */
TriangleMesh LoadObjFile(const std::string& path);

struct WorldEntry {
  std::string name;
  std::string description;
  uint32_t num_objects = 0;
  std::string path;
};

/* The file of world `name` in `dir` (NAME.yaml, NAME.world or NAME.sdf), found without
   reading any other: "" when there is none, or when `name` is not a world name
   ([A-Za-z0-9_.-]). When two exist, `error` says so and "" is returned. */
std::string FindWorldFile(const std::string& dir, const std::string& name, std::string* error);

/* The worlds of a directory: every *.yaml, *.world and *.sdf directly in it, read only
   as far as the name, description and object count (a Gazebo world's meshes are not
   read), sorted by name. Files that cannot be read, and both of two files of one name
   (as FindWorldFile refuses them), are skipped and described in `errors`. A Gazebo
   world's class lists (NAME.classes.yaml, NAME_object_locations.yaml) are not worlds. */
std::vector<WorldEntry> ScanWorlds(const std::string& dir, std::vector<std::string>* errors,
                                   const WorldLoadOptions& options = {});

}  // namespace save::sim
