// World files: YAML as the simulator reads it, models from the repository's worlds/models.
#include <string>

#include "common/yaml_file.h"
#include "sim/world/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const save::YamlFile file = save::ParseYamlText(text, std::string(SAVE_WORLDS_DIR) + "/fuzz.yaml");
    save::sim::LoadWorld(file);
  } catch (const save::YamlError&) {
    // The documented failure: a message naming file, line and key.
  }
  return 0;
}
