// The ontology of typical sizes, as the planner reads it at start-up.
#include <string>

#include "common/yaml_file.h"
#include "server/ontology/ontology.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const save::planner::Ontology ontology = save::planner::Ontology::Parse(save::ParseYamlText(text, "fuzz.yaml"));
    ontology.Find("desk");
  } catch (const save::YamlError&) {
  }
  return 0;
}
