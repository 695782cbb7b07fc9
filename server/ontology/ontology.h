// Ontology: typical object sizes by class (ontology/typical_sizes.yaml), the knowledge
// S-AvE uses to correct an object it has only partly seen.
#pragma once

#include <map>
#include <string>

#include "common/yaml_file.h"

namespace save::planner {

struct TypicalSize {
  double x_m = 0.0;   // the larger planar extent
  double y_m = 0.0;   // the smaller planar extent
  double z_m = 0.0;   // height
};

class Ontology {
 public:
  /* Reads a typical-sizes file; throws YamlError naming file, line and key. */
  static Ontology Load(const std::string& path);
  /* The same from a parsed file. */
  static Ontology Parse(const YamlFile& file);
  /* The class's typical size, or null when the class is not in the ontology. */
  const TypicalSize* Find(const std::string& class_name) const;
  size_t size() const { return sizes_.size(); }
  void Add(const std::string& class_name, const TypicalSize& size) { sizes_[class_name] = size; }

 private:
  std::map<std::string, TypicalSize> sizes_;
};

}  // namespace save::planner
