#include "sim/world/world_writer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/yaml_file.h"

namespace save::sim {
namespace {

namespace fs = std::filesystem;

std::string Num(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string Vec(const Eigen::Vector3d& v) { return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]"; }

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw YamlError(path.string() + ": cannot write");
}

std::string ObjText(const TriangleMesh& mesh) {
  std::string text;
  text.reserve(mesh.vertices.size() * 60 + mesh.triangles.size() * 24);
  char line[96];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    text += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    text += line;
  }
  return text;
}

bool SameParts(const ModelSpec& a, const ModelSpec& b) {
  if (a.parts.size() != b.parts.size()) return false;
  for (size_t i = 0; i < a.parts.size(); ++i) {
    const Part& p = a.parts[i];
    const Part& q = b.parts[i];
    if (p.kind != q.kind || p.box_min_M != q.box_min_M || p.box_max_M != q.box_max_M || p.centre_M != q.centre_M ||
        p.radius_m != q.radius_m || p.z_min_m != q.z_min_m || p.z_max_m != q.z_max_m) {
      return false;
    }
    if (p.kind == Part::Kind::kMesh && p.mesh != q.mesh &&
        (p.mesh->vertices != q.mesh->vertices || p.mesh->triangles != q.mesh->triangles)) {
      return false;
    }
  }
  return a.class_name == b.class_name;
}

}  // namespace

void WriteYamlWorld(const WorldSpec& world, const std::string& out_path, bool overwrite) {
  const fs::path out(out_path);
  if (out.extension() != ".yaml") throw YamlError(out_path + ": the output must be a .yaml file");
  const std::string name = out.stem().string();
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  const std::string models_name = name + "_models";
  const fs::path models = dir / models_name;
  std::error_code ec;
  // save-sim serves a directory's worlds by name: a Gazebo world of this name beside the
  // output would hide it.
  for (const char* extension : {".world", ".sdf"}) {
    const fs::path other = dir / (name + extension);
    if (fs::exists(other, ec)) {
      throw YamlError(out_path + ": " + other.string() + " is a world of the same name in the same directory; "
                      "choose another name for the YAML world");
    }
  }
  if (!overwrite && (fs::exists(out, ec) || fs::exists(models, ec))) {
    throw YamlError(out_path + ": " + (fs::exists(out, ec) ? out_path : models.string()) + " exists (--force replaces it)");
  }
  if (std::abs(world.floor.centre_W.z() + world.floor.half_extents.z()) > 1e-9 || std::abs(world.floor.yaw) > 1e-12) {
    throw YamlError(out_path + ": cannot be written as YAML: its floor's top is at z = " +
                    Num(world.floor.centre_W.z() + world.floor.half_extents.z()) + ", and a YAML world's floor is at z = 0");
  }
  fs::create_directories(models, ec);
  if (ec) throw YamlError(models.string() + ": cannot create: " + ec.message());

  // One model file per distinct model: objects of one Gazebo model share it. A model of
  // the same name with other parts (a Gazebo model scaled or placed differently in two
  // objects) becomes NAME_v2, NAME_v3, ..., names no model has.
  std::map<std::string, std::vector<std::pair<std::shared_ptr<const ModelSpec>, std::string>>> written;
  std::map<const ModelSpec*, std::string> file_of;
  std::set<std::string> taken;
  for (const ObjectSpec& object : world.objects) taken.insert(object.model->name);
  for (const ObjectSpec& object : world.objects) {
    const ModelSpec& spec = *object.model;
    if (file_of.count(&spec)) continue;
    auto& variants = written[spec.name];
    std::string model_name;
    for (const auto& [variant, variant_name] : variants) {
      if (SameParts(*variant, spec)) {
        model_name = variant_name;
        break;
      }
    }
    if (model_name.empty()) {
      model_name = spec.name;
      for (int v = 2; !variants.empty(); ++v) {
        model_name = spec.name + "_v" + std::to_string(v);
        if (taken.insert(model_name).second) break;
      }
      variants.emplace_back(object.model, model_name);
      std::ostringstream text;
      text << "# " << model_name << ".yaml: written by save world convert from " << world.source_path << "\n"
           << "model: " << model_name << "\nclass: " << spec.class_name << "\n";
      Aabb3 box = spec.reference_box_M;
      if (box.empty()) {
        for (const Part& p : spec.parts) box.Extend(p.BoundsM());
      }
      text << "box: {min: " << Vec(box.min) << ", max: " << Vec(box.max) << "}\nparts:\n";
      int mesh_index = 0;
      for (const Part& p : spec.parts) {
        switch (p.kind) {
          case Part::Kind::kBox: text << "  - box: {min: " << Vec(p.box_min_M) << ", max: " << Vec(p.box_max_M) << "}\n"; break;
          case Part::Kind::kCylinder:
            text << "  - cylinder: {centre: [" << Num(p.centre_M.x()) << ", " << Num(p.centre_M.y()) << "], radius: " << Num(p.radius_m)
                 << ", z: [" << Num(p.z_min_m) << ", " << Num(p.z_max_m) << "]}\n";
            break;
          case Part::Kind::kMesh: {
            const std::string file = model_name + "_" + std::to_string(mesh_index++) + ".obj";
            WriteFile(models / file, ObjText(*p.mesh));
            text << "  - mesh: {file: " << file << "}\n";
            break;
          }
        }
      }
      WriteFile(models / (model_name + ".yaml"), text.str());
    }
    file_of[&spec] = model_name;
  }

  std::ostringstream text;
  text << "# " << name << ".yaml: written by save world convert from " << world.source_path << "\n";
  for (const std::string& note : world.notes) text << "# note: " << note << "\n";
  text << "name: " << name << "\n";
  std::string description = world.description;
  for (char& c : description) c = c == '"' ? '\'' : c;
  text << "description: \"" << description << "\"\n";
  text << "spawn: {x: " << Num(world.spawn.x) << ", y: " << Num(world.spawn.y) << ", yaw: " << Num(world.spawn.yaw) << "}\n";
  const Eigen::Vector3d lo = world.floor.centre_W - world.floor.half_extents, hi = world.floor.centre_W + world.floor.half_extents;
  text << "floor: {min: [" << Num(lo.x()) << ", " << Num(lo.y()) << "], max: [" << Num(hi.x()) << ", " << Num(hi.y()) << "]}\n";
  text << "models: " << models_name << "\n";
  if (!world.walls.empty() || !world.structure.empty()) {
    text << "walls:\n";
    if (!world.walls.empty()) {
      text << "  boxes:\n";
      for (const StaticBox& wall : world.walls) {
        if (std::abs(wall.yaw) > 1e-12) {
          throw YamlError(out_path + ": cannot be written as YAML: a wall box turned by " + Num(wall.yaw) +
                          " rad (walls.boxes are axis-aligned)");
        }
        text << "    - {min: " << Vec(wall.centre_W - wall.half_extents) << ", max: " << Vec(wall.centre_W + wall.half_extents) << "}\n";
      }
    }
    if (!world.structure.empty()) {
      text << "  meshes:\n";
      // In a directory of their own: no model's file can be named like them.
      fs::create_directories(models / "building", ec);
      if (ec) throw YamlError((models / "building").string() + ": cannot create: " + ec.message());
      for (size_t i = 0; i < world.structure.size(); ++i) {
        const std::string file = models_name + "/building/" + std::to_string(i) + ".obj";
        WriteFile(dir / file, ObjText(*world.structure[i]));
        text << "    - " << file << "\n";
      }
    }
  }
  text << "objects:\n";
  for (const ObjectSpec& o : world.objects) {
    text << "  - {id: " << o.id << ", name: " << o.name << ", model: " << file_of.at(o.model.get()) << ", pose: ["
         << Num(o.pose.x) << ", " << Num(o.pose.y) << ", " << Num(o.pose.z) << ", " << Num(o.pose.yaw) << "]";
    if (o.class_name != o.model->class_name) text << ", class: " << o.class_name;
    text << "}\n";
  }
  WriteFile(out, text.str());
}

}  // namespace save::sim
