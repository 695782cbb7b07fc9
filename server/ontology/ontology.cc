#include "server/ontology/ontology.h"

#include <algorithm>

namespace save::planner {

Ontology Ontology::Load(const std::string& path) { return Parse(LoadYamlFile(path)); }

Ontology Ontology::Parse(const YamlFile& file) {
  CheckKeys(file, file.root, {"classes"}, "ontology");
  const YAML::Node classes = Require(file, file.root, "classes");
  RequireMap(file, classes, "classes");
  Ontology ontology;
  for (const auto& entry : classes) {
    const std::string name = entry.first.Scalar();
    const YAML::Node& size = entry.second;
    CheckKeys(file, size, {"x", "y", "z", "source"}, "classes." + name);
    TypicalSize t;
    t.x_m = AsDouble(file, Require(file, size, "x"), "classes." + name + ".x");
    t.y_m = AsDouble(file, Require(file, size, "y"), "classes." + name + ".y");
    t.z_m = AsDouble(file, Require(file, size, "z"), "classes." + name + ".z");
    if (t.x_m <= 0 || t.y_m <= 0 || t.z_m <= 0) {
      throw YamlError(Where(file, size) + ": 'classes." + name + "': sizes must be positive");
    }
    if (t.y_m > t.x_m) std::swap(t.x_m, t.y_m);
    ontology.sizes_[name] = t;
  }
  return ontology;
}

const TypicalSize* Ontology::Find(const std::string& class_name) const {
  const auto it = sizes_.find(class_name);
  return it == sizes_.end() ? nullptr : &it->second;
}

}  // namespace save::planner
