#include "sim/world/world_flags.h"

#include <filesystem>
#include <sstream>

namespace save::sim {

const char* const kDefaultClassMap = SAVE_DEFAULT_CLASS_MAP;

void WorldOptionFlags::Add(FlagParser* flags) {
  flags->AddString("model-path", &model_path, "DIR[:DIR]",
                   "for Gazebo worlds: directories searched for model:// URIs, before $GAZEBO_MODEL_PATH "
                   "(then the world's models/ and ../models/)");
  flags->AddString("stand-in-boxes", &stand_in_boxes, "FILE",
                   "for Gazebo worlds: a CSV of model boxes (model,min_x,min_y,min_z,max_x,max_y,max_z); a missing "
                   "mesh of model://MODEL/ is replaced by MODEL's box (default: a missing mesh is an error)");
  flags->AddString("class-map", &class_map, "FILE",
                   "for Gazebo worlds: model name -> ontology class, for objects classed by their model "
                   "(default " + std::string(kDefaultClassMap) + "; 'none': the models' own names)");
}

bool WorldOptionFlags::Parse(WorldLoadOptions* options, std::string* error) const {
  namespace fs = std::filesystem;
  options->model_path.clear();
  std::stringstream dirs(model_path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      *error = "--model-path: " + dir + " is not a directory";
      return false;
    }
    options->model_path.push_back(fs::absolute(dir, ec).string());
  }
  options->stand_in_boxes.clear();
  if (!stand_in_boxes.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(stand_in_boxes, ec)) {
      *error = "--stand-in-boxes: " + stand_in_boxes + " is not a file";
      return false;
    }
    options->stand_in_boxes = fs::absolute(stand_in_boxes, ec).string();
  }
  options->class_map.clear();
  if (!class_map.empty() && class_map != "none") {
    std::error_code ec;
    if (fs::is_regular_file(class_map, ec)) {
      options->class_map = fs::absolute(class_map, ec).string();
    } else if (class_map != kDefaultClassMap) {
      *error = "--class-map: " + class_map + " is not a file";
      return false;
    }   // an uninstalled default: the models' own names
  }
  return true;
}

std::vector<std::string> WorldOptionFlags::Args() const {
  std::vector<std::string> args;
  WorldLoadOptions options;
  std::string error;
  if (!Parse(&options, &error)) return args;
  std::string joined;
  for (const std::string& dir : options.model_path) joined += (joined.empty() ? "" : ":") + dir;
  if (!joined.empty()) args.insert(args.end(), {"--model-path", joined});
  if (!options.stand_in_boxes.empty()) args.insert(args.end(), {"--stand-in-boxes", options.stand_in_boxes});
  if (class_map != kDefaultClassMap) args.insert(args.end(), {"--class-map", options.class_map.empty() ? "none" : options.class_map});
  return args;
}

bool SplitWorldPath(const std::string& world, std::string* dir, std::string* name) {
  namespace fs = std::filesystem;
  const fs::path p(world);
  const std::string extension = p.extension().string();
  if (world.find('/') == std::string::npos && extension != ".yaml" && !IsSdfWorldFile(world)) return false;
  std::error_code ec;
  *dir = fs::absolute(p.parent_path().empty() ? fs::path(".") : p.parent_path(), ec).string();
  *name = p.stem().string();
  return true;
}

}  // namespace save::sim
