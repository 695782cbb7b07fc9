#include "sim/world/world_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/yaml_file.h"
#include "sim/world/mesh_file.h"
#include "sim/world/sdf_world.h"

namespace save::sim {
namespace {

namespace fs = std::filesystem;

/* A list of exactly n finite numbers. */
std::vector<double> ReadNumbers(const YamlFile& file, const YAML::Node& node, const std::string& what, size_t n,
                                const std::string& shape) {
  if (!node || !node.IsSequence() || node.size() != n) {
    const std::string got = !node ? "nothing" : node.IsSequence() ? std::to_string(node.size()) : "not a list";
    throw YamlError(Where(file, node ? node : YAML::Node()) + ": '" + what + "': expected " + std::to_string(n) +
                    " numbers " + shape + ", got " + got);
  }
  std::vector<double> values;
  for (size_t i = 0; i < n; ++i) values.push_back(AsDouble(file, node[i], what + "[" + std::to_string(i) + "]"));
  return values;
}

Eigen::Vector3d ReadVec3(const YamlFile& file, const YAML::Node& node, const std::string& what) {
  const auto v = ReadNumbers(file, node, what, 3, "[x, y, z]");
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d ReadVec2(const YamlFile& file, const YAML::Node& node, const std::string& what) {
  const auto v = ReadNumbers(file, node, what, 2, "[x, y]");
  return {v[0], v[1]};
}

void RequireOrdered(const YamlFile& file, const YAML::Node& node, const std::string& what, const Eigen::Vector3d& min,
                    const Eigen::Vector3d& max) {
  if ((max.array() <= min.array()).any()) throw YamlError(Where(file, node) + ": '" + what + ".max': must exceed min on every axis");
}

double Positive(const YamlFile& file, const YAML::Node& node, const std::string& key, double fallback,
                const std::string& context) {
  const double value = ReadDouble(file, node, key, fallback);
  if (value <= 0.0) throw YamlError(Where(file, node[key]) + ": '" + context + key + "': must be positive");
  return value;
}

/* A Gazebo world's class list (sim/world/sdf_world.h), which is not a world. */
bool IsClassListFile(const fs::path& path) {
  const std::string name = path.filename().string();
  const auto ends_with = [&](const std::string& tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends_with(".classes.yaml") || ends_with("_object_locations.yaml");
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; });
}

Part ReadPart(const YamlFile& file, const YAML::Node& node, const std::string& what, const fs::path& model_dir) {
  RequireMap(file, node, what);
  if (node.size() != 1) throw YamlError(Where(file, node) + ": '" + what + "': expected exactly one of box, cylinder, mesh");
  Part part;
  if (const YAML::Node box = node["box"]) {
    CheckKeys(file, box, {"min", "max"}, what + ".box");
    part.kind = Part::Kind::kBox;
    part.box_min_M = ReadVec3(file, Require(file, box, "min"), what + ".box.min");
    part.box_max_M = ReadVec3(file, Require(file, box, "max"), what + ".box.max");
    RequireOrdered(file, box, what + ".box", part.box_min_M, part.box_max_M);
  } else if (const YAML::Node cyl = node["cylinder"]) {
    CheckKeys(file, cyl, {"centre", "radius", "z"}, what + ".cylinder");
    part.kind = Part::Kind::kCylinder;
    part.centre_M = ReadVec2(file, Require(file, cyl, "centre"), what + ".cylinder.centre");
    part.radius_m = AsDouble(file, Require(file, cyl, "radius"), what + ".cylinder.radius");
    if (part.radius_m <= 0) throw YamlError(Where(file, cyl["radius"]) + ": '" + what + ".cylinder.radius': must be positive");
    const auto z = ReadNumbers(file, Require(file, cyl, "z"), what + ".cylinder.z", 2, "[z_min, z_max]");
    part.z_min_m = z[0];
    part.z_max_m = z[1];
    if (z[1] <= z[0]) throw YamlError(Where(file, cyl["z"]) + ": '" + what + ".cylinder.z': z_max must exceed z_min");
  } else if (const YAML::Node mesh = node["mesh"]) {
    CheckKeys(file, mesh, {"file", "scale"}, what + ".mesh");
    part.kind = Part::Kind::kMesh;
    const fs::path path = model_dir / ReadString(file, mesh, "file", "");
    const Eigen::Vector3d scale = mesh["scale"] ? ReadVec3(file, mesh["scale"], what + ".mesh.scale") : Eigen::Vector3d::Ones();
    if ((scale.array() == 0.0).any()) {
      throw YamlError(Where(file, mesh["scale"]) + ": '" + what + ".mesh.scale': no axis may be 0");
    }
    try {
      // OBJ through the project's own reader (the worlds' meshes, unchanged); COLLADA,
      // STL and the rest through assimp.
      if (path.extension() == ".obj") {
        TriangleMesh obj = LoadObjFile(path.string());
        for (Eigen::Vector3d& v : obj.vertices) v = v.cwiseProduct(scale);
        part.mesh = std::make_shared<TriangleMesh>(std::move(obj));
      } else {
        part.mesh = std::make_shared<TriangleMesh>(LoadMeshFile(path.string(), scale));
      }
    } catch (const YamlError& e) {
      throw YamlError(Where(file, mesh) + ": '" + what + ".mesh.file': " + e.what());
    }
  } else {
    throw YamlError(Where(file, node) + ": '" + what + "': expected one of box, cylinder, mesh");
  }
  return part;
}

std::shared_ptr<const ModelSpec> LoadModel(const fs::path& dir, const std::string& name) {
  const fs::path path = dir / (name + ".yaml");
  const YamlFile file = LoadYamlFile(path.string());
  CheckKeys(file, file.root, {"model", "class", "box", "parts"}, "model");
  auto model = std::make_shared<ModelSpec>();
  model->name = ReadString(file, file.root, "model", "");
  if (model->name != name) {
    throw YamlError(Where(file, file.root["model"]) + ": 'model': must equal the file name '" + name + "'");
  }
  model->class_name = ReadString(file, file.root, "class", "");
  if (!IsIdentifier(model->class_name)) throw YamlError(Where(file, file.root) + ": 'class': required, [A-Za-z0-9_.-]");
  const YAML::Node box = Require(file, file.root, "box");
  CheckKeys(file, box, {"min", "max"}, "box");
  model->reference_box_M.min = ReadVec3(file, Require(file, box, "min"), "box.min");
  model->reference_box_M.max = ReadVec3(file, Require(file, box, "max"), "box.max");
  RequireOrdered(file, box, "box", model->reference_box_M.min, model->reference_box_M.max);
  const YAML::Node parts = Require(file, file.root, "parts");
  if (!parts.IsSequence() || parts.size() == 0) throw YamlError(Where(file, parts) + ": 'parts': expected a non-empty list");
  for (size_t i = 0; i < parts.size(); ++i) {
    model->parts.push_back(ReadPart(file, parts[i], "parts[" + std::to_string(i) + "]", dir));
  }
  return model;
}

StaticBox SegmentBox(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double thickness, double z_min, double z_max) {
  const Eigen::Vector2d d = to - from;
  StaticBox box;
  const Eigen::Vector2d mid = 0.5 * (from + to);
  box.centre_W = {mid.x(), mid.y(), 0.5 * (z_min + z_max)};
  box.half_extents = {0.5 * d.norm() + 0.5 * thickness, 0.5 * thickness, 0.5 * (z_max - z_min)};
  box.yaw = std::atan2(d.y(), d.x());
  return box;
}

StaticBox AxisBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  StaticBox box;
  box.centre_W = 0.5 * (min + max);
  box.half_extents = 0.5 * (max - min);
  return box;
}

void ReadRobotOverrides(const YamlFile& file, const YAML::Node& node, RobotModel* robot) {
  CheckKeys(file, node, {"footprint_radius_m", "footprint_length_m", "footprint_width_m", "height_m",
                         "max_linear_speed_mps", "max_angular_speed_radps", "max_linear_accel_mps2",
                         "max_angular_accel_radps2", "goal_tolerance_xy_m", "goal_tolerance_yaw_rad"},
            "robot");
  if (node["footprint_radius_m"]) {
    robot->footprint.shape = Footprint::Shape::kCircle;
    robot->footprint.radius_m = Positive(file, node, "footprint_radius_m", 0, "robot.");
  }
  if (node["footprint_length_m"] || node["footprint_width_m"]) {
    robot->footprint.shape = Footprint::Shape::kRectangle;
    robot->footprint.length_m = Positive(file, node, "footprint_length_m", 0, "robot.");
    robot->footprint.width_m = Positive(file, node, "footprint_width_m", 0, "robot.");
  }
  robot->height_m = Positive(file, node, "height_m", robot->height_m, "robot.");
  robot->max_linear_speed_mps = Positive(file, node, "max_linear_speed_mps", robot->max_linear_speed_mps, "robot.");
  robot->max_angular_speed_radps = Positive(file, node, "max_angular_speed_radps", robot->max_angular_speed_radps, "robot.");
  robot->max_linear_accel_mps2 = Positive(file, node, "max_linear_accel_mps2", robot->max_linear_accel_mps2, "robot.");
  robot->max_angular_accel_radps2 = Positive(file, node, "max_angular_accel_radps2", robot->max_angular_accel_radps2, "robot.");
  robot->goal_tolerance_xy_m = Positive(file, node, "goal_tolerance_xy_m", robot->goal_tolerance_xy_m, "robot.");
  robot->goal_tolerance_yaw_rad = Positive(file, node, "goal_tolerance_yaw_rad", robot->goal_tolerance_yaw_rad, "robot.");
}

void ReadCameraOverrides(const YamlFile& file, const YAML::Node& node, CameraModel* camera) {
  CheckKeys(file, node, {"width_px", "height_px", "fov_h_rad", "range_min_m", "range_max_m", "height_m", "pitch_rad",
                         "depth_noise_stddev_m"},
            "camera");
  camera->width_px = static_cast<int>(ReadInt(file, node, "width_px", camera->width_px));
  camera->height_px = static_cast<int>(ReadInt(file, node, "height_px", camera->height_px));
  if (camera->width_px < 8 || camera->width_px > 4096 || camera->height_px < 8 || camera->height_px > 4096) {
    throw YamlError(Where(file, node) + ": 'camera': width_px and height_px must be in [8, 4096]");
  }
  camera->fov_h_rad = Positive(file, node, "fov_h_rad", camera->fov_h_rad, "camera.");
  camera->range_min_m = Positive(file, node, "range_min_m", camera->range_min_m, "camera.");
  camera->range_max_m = Positive(file, node, "range_max_m", camera->range_max_m, "camera.");
  camera->height_m = Positive(file, node, "height_m", camera->height_m, "camera.");
  camera->pitch_rad = ReadDouble(file, node, "pitch_rad", camera->pitch_rad);
  camera->depth_noise_stddev_m = ReadDouble(file, node, "depth_noise_stddev_m", camera->depth_noise_stddev_m);
  if (camera->fov_h_rad >= 3.0 || camera->range_min_m >= camera->range_max_m || std::abs(camera->pitch_rad) > 1.5707 ||
      camera->depth_noise_stddev_m < 0) {
    throw YamlError(Where(file, node) + ": 'camera': needs fov_h_rad < 3, range_min_m < range_max_m, |pitch_rad| <= pi/2, "
                                        "depth_noise_stddev_m >= 0");
  }
}

void ReadLaserOverrides(const YamlFile& file, const YAML::Node& node, LaserModel* laser) {
  CheckKeys(file, node, {"num_beams", "angle_min_rad", "angle_max_rad", "range_min_m", "range_max_m", "height_m"}, "laser");
  laser->num_beams = static_cast<int>(ReadInt(file, node, "num_beams", laser->num_beams));
  laser->angle_min_rad = ReadDouble(file, node, "angle_min_rad", laser->angle_min_rad);
  laser->angle_max_rad = ReadDouble(file, node, "angle_max_rad", laser->angle_max_rad);
  laser->range_min_m = Positive(file, node, "range_min_m", laser->range_min_m, "laser.");
  laser->range_max_m = Positive(file, node, "range_max_m", laser->range_max_m, "laser.");
  laser->height_m = Positive(file, node, "height_m", laser->height_m, "laser.");
  if (laser->num_beams < 1 || laser->num_beams > 8192 || laser->angle_min_rad >= laser->angle_max_rad ||
      laser->range_min_m >= laser->range_max_m) {
    throw YamlError(Where(file, node) + ": 'laser': needs num_beams in [1, 8192], angle_min_rad < angle_max_rad, "
                                        "range_min_m < range_max_m");
  }
}

}  // namespace

Aabb3 Part::BoundsM() const {
  Aabb3 box;
  switch (kind) {
    case Kind::kBox:
      box.min = box_min_M;
      box.max = box_max_M;
      break;
    case Kind::kCylinder:
      box.min = {centre_M.x() - radius_m, centre_M.y() - radius_m, z_min_m};
      box.max = {centre_M.x() + radius_m, centre_M.y() + radius_m, z_max_m};
      break;
    case Kind::kMesh:
      for (const auto& v : mesh->vertices) box.Extend(v);
      break;
  }
  return box;
}

Eigen::Vector3d PlacedPose::ToWorld(const Eigen::Vector3d& p_M) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * p_M.x() - s * p_M.y(), y + s * p_M.x() + c * p_M.y(), z + p_M.z()};
}

Aabb3 ObjectBoundsW(const ObjectSpec& object) {
  Aabb3 box;
  for (const Part& part : object.model->parts) {
    const Aabb3 b = part.BoundsM();
    for (int corner = 0; corner < 8; ++corner) {
      box.Extend(object.pose.ToWorld({corner & 1 ? b.max.x() : b.min.x(), corner & 2 ? b.max.y() : b.min.y(),
                                      corner & 4 ? b.max.z() : b.min.z()}));
    }
  }
  return box;
}

namespace {
void ExtendByStaticBox(const StaticBox& s, Aabb3* box) {
  const double c = std::abs(std::cos(s.yaw)), n = std::abs(std::sin(s.yaw));
  const Eigen::Vector3d e(c * s.half_extents.x() + n * s.half_extents.y(), n * s.half_extents.x() + c * s.half_extents.y(),
                          s.half_extents.z());
  box->Extend(s.centre_W - e);
  box->Extend(s.centre_W + e);
}
}  // namespace

Aabb3 WorldSpec::Bounds() const {
  Aabb3 box;
  ExtendByStaticBox(floor, &box);
  for (const StaticBox& wall : walls) ExtendByStaticBox(wall, &box);
  for (const auto& building : structure) {
    for (const Eigen::Vector3d& v : building->vertices) box.Extend(v);
  }
  for (const ObjectSpec& object : objects) box.Extend(ObjectBoundsW(object));
  return box;
}

const ObjectSpec* WorldSpec::FindObject(uint32_t id) const {
  for (const ObjectSpec& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

TriangleMesh LoadObjFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot open");
  TriangleMesh mesh;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      double x, y, z;
      if (!(words >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        throw YamlError(path + ":" + std::to_string(line_number) + ": a vertex needs 3 finite numbers");
      }
      mesh.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::vector<int> face;
      for (std::string item; words >> item;) {
        const int index = std::atoi(item.substr(0, item.find('/')).c_str());
        const int resolved = index < 0 ? static_cast<int>(mesh.vertices.size()) + index : index - 1;
        if (index == 0 || resolved < 0 || resolved >= static_cast<int>(mesh.vertices.size())) {
          throw YamlError(path + ":" + std::to_string(line_number) + ": face refers to a missing vertex '" + item + "'");
        }
        face.push_back(resolved);
      }
      if (face.size() < 3) throw YamlError(path + ":" + std::to_string(line_number) + ": a face needs 3 vertices");
      for (size_t i = 1; i + 1 < face.size(); ++i) mesh.triangles.push_back({face[0], face[i], face[i + 1]});
    }
  }
  if (mesh.triangles.empty()) throw YamlError(path + ": no faces");
  return mesh;
}

void CheckWorldExtent(const WorldSpec& world) {
  const Aabb3 box = world.Bounds();
  const double reach = std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  const double spawn = std::max(std::abs(world.spawn.x), std::abs(world.spawn.y));
  // A NaN would slip through the bounds' min and max: every pose and vertex is checked
  // itself (a NaN reaching the ray caster's hierarchy would index out of its bins).
  const auto finite_mesh = [](const TriangleMesh& mesh) {
    return std::all_of(mesh.vertices.begin(), mesh.vertices.end(), [](const Eigen::Vector3d& v) { return v.allFinite(); });
  };
  for (const ObjectSpec& o : world.objects) {
    if (!std::isfinite(o.pose.x) || !std::isfinite(o.pose.y) || !std::isfinite(o.pose.z) || !std::isfinite(o.pose.yaw)) {
      throw YamlError(world.source_path + ": object '" + o.name + "': its pose is not finite");
    }
    for (const Part& p : o.model->parts) {
      const bool finite = p.kind == Part::Kind::kMesh ? finite_mesh(*p.mesh)
                                                      : p.box_min_M.allFinite() && p.box_max_M.allFinite() && p.centre_M.allFinite() &&
                                                            std::isfinite(p.radius_m) && std::isfinite(p.z_min_m) && std::isfinite(p.z_max_m);
      if (!finite) throw YamlError(world.source_path + ": object '" + o.name + "': a part is not finite");
    }
  }
  for (const auto& building : world.structure) {
    if (!finite_mesh(*building)) throw YamlError(world.source_path + ": the building has a vertex that is not finite");
  }
  if (!(reach <= kMaxWorldExtentM) || !(spawn <= kMaxWorldExtentM) || !std::isfinite(world.spawn.yaw)) {
    throw YamlError(world.source_path + ": the world reaches " + (std::isfinite(reach) ? std::to_string(reach) + " m" : "a non-finite coordinate") +
                    " from the origin; a world must lie within " + std::to_string(int(kMaxWorldExtentM)) + " m of it");
  }
}

std::string FindWorldFile(const std::string& dir, const std::string& name, std::string* error) {
  error->clear();
  if (!IsIdentifier(name)) return "";   // no '/': the file is in `dir`
  std::vector<std::string> found;
  for (const char* extension : {".yaml", ".world", ".sdf"}) {
    const fs::path candidate = fs::path(dir) / (name + extension);
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && !IsClassListFile(candidate)) found.push_back(candidate.string());
  }
  if (found.size() > 1) {
    *error = "two files of world '" + name + "': " + found[0] + " and " + found[1];
    return "";
  }
  return found.empty() ? "" : found.front();
}

bool IsSdfWorldFile(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  return extension == ".world" || extension == ".sdf";
}

WorldSpec LoadWorldFile(const std::string& path, const WorldLoadOptions& options) {
  if (IsSdfWorldFile(path)) return LoadSdfWorld(path, options);
  return LoadWorld(LoadYamlFile(path));
}

WorldSpec LoadWorld(const YamlFile& file) {
  const std::string& path = file.path;
  const YAML::Node& root = file.root;
  CheckKeys(file, root, {"name", "description", "spawn", "floor", "walls", "models", "objects", "robot", "camera", "laser"},
            "world");
  WorldSpec world;
  world.source_path = path;
  world.name = ReadString(file, root, "name", "");
  const std::string stem = fs::path(path).stem().string();
  if (!IsIdentifier(world.name)) throw YamlError(Where(file, root) + ": 'name': required, [A-Za-z0-9_.-]");
  if (world.name != stem) throw YamlError(Where(file, root["name"]) + ": 'name': must equal the file name '" + stem + "'");
  world.description = ReadString(file, root, "description", "");
  if (const YAML::Node spawn = root["spawn"]) {
    CheckKeys(file, spawn, {"x", "y", "yaw"}, "spawn");
    world.spawn = {ReadDouble(file, spawn, "x", 0), ReadDouble(file, spawn, "y", 0), ReadDouble(file, spawn, "yaw", 0)};
  }

  Aabb3 wall_extent;
  if (const YAML::Node walls = root["walls"]) {
    CheckKeys(file, walls, {"height", "thickness", "segments", "boxes", "meshes"}, "walls");
    const double height = Positive(file, walls, "height", 2.5, "walls.");
    const double thickness = Positive(file, walls, "thickness", 0.15, "walls.");
    if (const YAML::Node segments = walls["segments"]) {
      if (!segments.IsSequence()) throw YamlError(Where(file, segments) + ": 'walls.segments': expected a list");
      for (size_t i = 0; i < segments.size(); ++i) {
        const std::string what = "walls.segments[" + std::to_string(i) + "]";
        const YAML::Node s = segments[i];
        CheckKeys(file, s, {"from", "to", "thickness", "z"}, what);
        const Eigen::Vector2d from = ReadVec2(file, Require(file, s, "from"), what + ".from");
        const Eigen::Vector2d to = ReadVec2(file, Require(file, s, "to"), what + ".to");
        if ((to - from).norm() < 1e-6) throw YamlError(Where(file, s) + ": '" + what + "': from and to must differ");
        const double t = Positive(file, s, "thickness", thickness, what + ".");
        double z_min = 0.0, z_max = height;
        if (s["z"]) {
          const auto z = ReadNumbers(file, s["z"], what + ".z", 2, "[z_min, z_max]");
          z_min = z[0];
          z_max = z[1];
          if (z_max <= z_min) throw YamlError(Where(file, s["z"]) + ": '" + what + ".z': z_max must exceed z_min");
        }
        world.walls.push_back(SegmentBox(from, to, t, z_min, z_max));
        wall_extent.Extend(Eigen::Vector3d(from.x(), from.y(), 0));
        wall_extent.Extend(Eigen::Vector3d(to.x(), to.y(), 0));
      }
    }
    if (const YAML::Node boxes = walls["boxes"]) {
      if (!boxes.IsSequence()) throw YamlError(Where(file, boxes) + ": 'walls.boxes': expected a list");
      for (size_t i = 0; i < boxes.size(); ++i) {
        const std::string what = "walls.boxes[" + std::to_string(i) + "]";
        CheckKeys(file, boxes[i], {"min", "max"}, what);
        const Eigen::Vector3d min = ReadVec3(file, Require(file, boxes[i], "min"), what + ".min");
        const Eigen::Vector3d max = ReadVec3(file, Require(file, boxes[i], "max"), what + ".max");
        RequireOrdered(file, boxes[i], what, min, max);
        world.walls.push_back(AxisBox(min, max));
        wall_extent.Extend(min);
        wall_extent.Extend(max);
      }
    }
    if (const YAML::Node meshes = walls["meshes"]) {
      // A building's triangles in W (what `save world convert` writes for a Gazebo building).
      if (!meshes.IsSequence()) throw YamlError(Where(file, meshes) + ": 'walls.meshes': expected a list of mesh files");
      for (size_t i = 0; i < meshes.size(); ++i) {
        const std::string what = "walls.meshes[" + std::to_string(i) + "]";
        if (!meshes[i].IsScalar()) throw YamlError(Where(file, meshes[i]) + ": '" + what + "': expected a file name");
        const fs::path mesh_path = fs::path(path).parent_path() / meshes[i].as<std::string>();
        try {
          auto mesh = std::make_shared<TriangleMesh>(mesh_path.extension() == ".obj" ? LoadObjFile(mesh_path.string())
                                                                                   : LoadMeshFile(mesh_path.string()));
          for (const Eigen::Vector3d& v : mesh->vertices) wall_extent.Extend(v);
          world.structure.push_back(std::move(mesh));
        } catch (const YamlError& e) {
          throw YamlError(Where(file, meshes[i]) + ": '" + what + "': " + e.what());
        }
      }
    }
  }

  const fs::path models_dir = fs::path(path).parent_path() / ReadString(file, root, "models", "models");
  std::map<std::string, std::shared_ptr<const ModelSpec>> models;
  std::set<uint32_t> ids;
  std::set<std::string> names;
  if (const YAML::Node objects = root["objects"]) {
    if (!objects.IsSequence()) throw YamlError(Where(file, objects) + ": 'objects': expected a list");
    for (size_t i = 0; i < objects.size(); ++i) {
      const std::string what = "objects[" + std::to_string(i) + "]";
      const YAML::Node o = objects[i];
      CheckKeys(file, o, {"id", "name", "model", "pose", "class"}, what);
      ObjectSpec object;
      const int64_t id = ReadInt(file, o, "id", 0);
      if (id < 1 || id > 0xFFFFFFFE) throw YamlError(Where(file, o) + ": '" + what + ".id': required, an integer >= 1");
      object.id = static_cast<uint32_t>(id);
      if (!ids.insert(object.id).second) throw YamlError(Where(file, o["id"]) + ": '" + what + ".id': " + std::to_string(id) + " is used twice");
      object.name = ReadString(file, o, "name", "");
      if (!IsIdentifier(object.name)) throw YamlError(Where(file, o) + ": '" + what + ".name': required, [A-Za-z0-9_.-]");
      if (!names.insert(object.name).second) throw YamlError(Where(file, o["name"]) + ": '" + what + ".name': '" + object.name + "' is used twice");
      const std::string model_name = ReadString(file, o, "model", "");
      if (!IsIdentifier(model_name)) throw YamlError(Where(file, o) + ": '" + what + ".model': required");
      auto found = models.find(model_name);
      if (found == models.end()) {
        try {
          found = models.emplace(model_name, LoadModel(models_dir, model_name)).first;
        } catch (const YamlError& e) {
          throw YamlError(Where(file, o["model"]) + ": '" + what + ".model': " + e.what());
        }
      }
      object.model = found->second;
      const auto pose = ReadNumbers(file, Require(file, o, "pose"), what + ".pose", 4, "[x, y, z, yaw]");
      object.pose = {pose[0], pose[1], pose[2], pose[3]};
      object.class_name = ReadString(file, o, "class", object.model->class_name);
      if (!IsIdentifier(object.class_name)) throw YamlError(Where(file, o["class"]) + ": '" + what + ".class': [A-Za-z0-9_.-]");
      world.objects.push_back(std::move(object));
    }
  }
  std::sort(world.objects.begin(), world.objects.end(), [](const ObjectSpec& a, const ObjectSpec& b) { return a.id < b.id; });

  if (const YAML::Node floor = root["floor"]) {
    CheckKeys(file, floor, {"min", "max"}, "floor");
    const Eigen::Vector2d min = ReadVec2(file, Require(file, floor, "min"), "floor.min");
    const Eigen::Vector2d max = ReadVec2(file, Require(file, floor, "max"), "floor.max");
    if ((max.array() <= min.array()).any()) throw YamlError(Where(file, floor) + ": 'floor.max': must exceed min");
    world.floor = AxisBox({min.x(), min.y(), -0.05}, {max.x(), max.y(), 0.0});
  } else {
    Aabb3 extent = wall_extent;
    for (const ObjectSpec& o : world.objects) extent.Extend(Eigen::Vector3d(o.pose.x, o.pose.y, 0));
    extent.Extend(Eigen::Vector3d(world.spawn.x, world.spawn.y, 0));
    world.floor = AxisBox({extent.min.x() - 0.5, extent.min.y() - 0.5, -0.05}, {extent.max.x() + 0.5, extent.max.y() + 0.5, 0.0});
  }
  if (const YAML::Node robot = root["robot"]) ReadRobotOverrides(file, robot, &world.robot);
  if (const YAML::Node camera = root["camera"]) ReadCameraOverrides(file, camera, &world.camera);
  if (const YAML::Node laser = root["laser"]) ReadLaserOverrides(file, laser, &world.laser);
  CheckWorldExtent(world);
  return world;
}

std::vector<WorldEntry> ScanWorlds(const std::string& dir, std::vector<std::string>* errors, const WorldLoadOptions& options) {
  std::vector<WorldEntry> entries;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    if (item.is_regular_file() && (item.path().extension() == ".yaml" || IsSdfWorldFile(item.path().string()))) {
      files.push_back(item.path());
    }
  }
  std::sort(files.begin(), files.end());   // the errors in the same order whatever the directory's
  // A Gazebo world's class list (NAME.classes.yaml, NAME_object_locations.yaml) is not a
  // world; two files of one name are neither (as LoadWorld, FindWorldFile, sees them).
  files.erase(std::remove_if(files.begin(), files.end(), [](const fs::path& p) { return IsClassListFile(p); }), files.end());
  std::map<std::string, int> files_of;
  for (const fs::path& file_path : files) ++files_of[file_path.stem().string()];
  for (const fs::path& file_path : files) {
    const std::string stem = file_path.stem().string();
    if (files_of[stem] > 1) {
      errors->push_back(file_path.string() + ": another file in " + dir + " has the name '" + stem +
                        "' too; neither is a world until one is renamed");
      continue;
    }
    try {
      if (IsSdfWorldFile(file_path.string())) {
        entries.push_back(ScanSdfWorld(file_path.string(), options));
        continue;
      }
      const YamlFile file = LoadYamlFile(file_path.string());
      RequireMap(file, file.root, "world");
      WorldEntry entry;
      entry.path = file_path.string();
      entry.name = ReadString(file, file.root, "name", "");
      if (entry.name != stem) throw YamlError(Where(file, file.root) + ": 'name': must equal the file name '" + stem + "'");
      entry.description = ReadString(file, file.root, "description", "");
      const YAML::Node objects = file.root["objects"];
      entry.num_objects = objects && objects.IsSequence() ? static_cast<uint32_t>(objects.size()) : 0;
      entries.push_back(std::move(entry));
    } catch (const YamlError& e) {
      errors->push_back(e.what());
    } catch (const std::exception& e) {   // what sdformat, yaml-cpp or the file system throw
      errors->push_back(file_path.string() + ": " + e.what());
    }
  }
  if (ec) errors->push_back(dir + ": cannot list: " + ec.message());
  std::sort(entries.begin(), entries.end(), [](const WorldEntry& a, const WorldEntry& b) { return a.name < b.name; });
  return entries;
}

}  // namespace save::sim
