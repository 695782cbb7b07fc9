#include "sim/world/sdf_world.h"

#include <sdf/sdf.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "common/yaml_file.h"
#include "sim/world/mesh_file.h"

namespace save::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr int kRoundSegments = 64;   // a tessellated cylinder or sphere: as the Bullet world's cylinders

Eigen::Isometry3d ToEigen(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  X.linear() = Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z()).normalized().toRotationMatrix();
  return X;
}

Eigen::Vector3d ToEigen(const ignition::math::Vector3d& v) { return {v.X(), v.Y(), v.Z()}; }

/* "FILE:LINE" of an element (the world file when it has none of its own). */
std::string At(const std::string& world_path, const sdf::ElementPtr& element) {
  std::string file = world_path;
  std::string line;
  if (element) {
    if (!element->FilePath().empty()) file = element->FilePath();
    if (const std::optional<int> n = element->LineNumber(); n) line = ":" + std::to_string(*n);
  }
  return file + line;
}

std::string Sanitized(const std::string& name) {
  std::string out;
  for (const char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  if (out.size() > 64) out.resize(64);
  return out.empty() ? "unnamed" : out;
}

/* The model name without a numeric suffix: office_chair_3 -> office_chair. */
std::string WithoutNumericSuffix(const std::string& name) {
  const size_t cut = name.find_last_of('_');
  if (cut == std::string::npos || cut == 0 || cut + 1 == name.size()) return name;
  const bool digits = std::all_of(name.begin() + static_cast<long>(cut) + 1, name.end(),
                                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  return digits ? name.substr(0, cut) : name;
}

/* The class map: model name -> ontology class. */
std::map<std::string, std::string> ReadClassMap(const std::string& path) {
  std::map<std::string, std::string> map;
  if (path.empty()) return map;
  const YamlFile file = LoadYamlFile(path);
  CheckKeys(file, file.root, {"models"}, "class map");
  const YAML::Node models = Require(file, file.root, "models");
  if (!models.IsMap()) throw YamlError(Where(file, models) + ": 'models': expected a map of model names to classes");
  for (const auto& item : models) {
    if (!item.first.IsScalar()) throw YamlError(Where(file, item.first) + ": 'models': a model name must be a plain name");
    const std::string model = item.first.as<std::string>();
    if (!item.second.IsScalar() || Sanitized(item.second.as<std::string>()) != item.second.as<std::string>()) {
      throw YamlError(Where(file, item.second) + ": 'models." + model + "': the class must be [A-Za-z0-9_.-]");
    }
    map[model] = item.second.as<std::string>();
  }
  return map;
}

/* The class list (docs/worlds.md): instance name -> class, `ignore` or `structure`; the
   entry "*" says what the models it does not name are (default `structure`). */
struct ClassList {
  std::string path;
  std::map<std::string, std::string> classes;
  std::set<std::string> by_model;   // names whose class is their `model` (object_locations.yaml)
  std::string prefix;   // the names' common prefix up to its last '_' ("prof_office_")
  std::string others = "structure";

  bool empty() const { return path.empty(); }

  /* The entry of a Gazebo model name: the name itself, or the prefix and the name, each
     also with "ignore_" before it (the original's way to hide an instance). */
  const std::pair<const std::string, std::string>* Find(const std::string& model) const {
    for (const std::string& key : {model, prefix + model, "ignore_" + model, "ignore_" + prefix + model}) {
      if (const auto it = classes.find(key); it != classes.end()) return &*it;
    }
    return nullptr;
  }
};

ClassList ReadClassList(const std::string& path) {
  ClassList list;
  if (path.empty()) return list;
  list.path = path;
  const YamlFile file = LoadYamlFile(path);
  if (!file.root.IsMap() || file.root.size() == 0) {
    throw YamlError(Where(file, file.root) + ": a class list is a map of instance names to classes");
  }
  std::vector<std::string> names;
  for (const auto& item : file.root) {
    if (!item.first.IsScalar()) throw YamlError(Where(file, item.first) + ": an instance name must be a plain name");
    const std::string name = item.first.as<std::string>();
    std::string cls;
    if (item.second.IsScalar()) {
      cls = item.second.as<std::string>();
    } else if (item.second.IsMap() && item.second["model"] && item.second["model"].IsScalar()) {
      cls = item.second["model"].as<std::string>();   // the original's object_locations.yaml
      list.by_model.insert(name);
    } else {
      throw YamlError(Where(file, item.second) + ": '" + name + "': expected a class, or a map with 'model'");
    }
    if (cls.empty() || Sanitized(cls) != cls) throw YamlError(Where(file, item.second) + ": '" + name + "': the class must be [A-Za-z0-9_.-]");
    if (name == "*") {
      if (cls != "structure" && cls != "ignore") throw YamlError(Where(file, item.second) + ": '*': expected structure or ignore");
      list.others = cls;
      continue;
    }
    if (name.rfind("ignore", 0) == 0) cls = "ignore";
    list.classes[name] = cls;
    if (cls != "ignore" && cls != "structure") names.push_back(name);   // the prefix is the objects' names'
  }
  if (names.size() > 1) {
    std::string common = names.front();
    for (const std::string& n : names) {
      size_t i = 0;
      while (i < common.size() && i < n.size() && common[i] == n[i]) ++i;
      common.resize(i);
    }
    const size_t cut = common.find_last_of('_');
    list.prefix = cut == std::string::npos ? "" : common.substr(0, cut + 1);
  }
  return list;
}

/* The find callback of the load running on this thread, for sdformat's global one. */
const std::function<std::string(const std::string&)>*& CurrentFind() {
  thread_local const std::function<std::string(const std::string&)>* current = nullptr;
  return current;
}

/* model:// and file URIs on the search path. */
class UriResolver {
 public:
  UriResolver(const std::string& world_path, const WorldLoadOptions& options) {
    for (const std::string& dir : options.model_path) Add(dir);
    if (const char* env = std::getenv("GAZEBO_MODEL_PATH"); env != nullptr) {
      std::stringstream dirs(env);
      for (std::string dir; std::getline(dirs, dir, ':');) Add(dir);
    }
    const fs::path here = fs::path(world_path).parent_path();
    Add((here / "models").string());
    Add((here / ".." / "models").string());
  }

  /* The directory of model NAME, or "" when no search directory has it. */
  std::string ModelDir(const std::string& name) const {
    for (const std::string& dir : dirs_) {
      std::error_code ec;
      if (fs::is_directory(fs::path(dir) / name, ec)) return (fs::path(dir) / name).string();
    }
    return "";
  }

  std::string Searched() const {
    std::string out;
    for (const std::string& d : dirs_) out += (out.empty() ? "" : ", ") + d;
    return out.empty() ? "nothing" : out;
  }

  /* For sdformat's <include>: "model://NAME[/rest]" -> a path, "" when unknown. */
  std::string Find(const std::string& uri) const {
    const std::string scheme = "model://";
    std::error_code ec;   // a name too long for the file system is simply not found
    if (uri.rfind(scheme, 0) != 0) return fs::exists(uri, ec) ? uri : "";
    const std::string rest = uri.substr(scheme.size());
    const size_t slash = rest.find('/');
    const std::string dir = ModelDir(rest.substr(0, slash));
    if (dir.empty()) return "";
    return slash == std::string::npos ? dir : (fs::path(dir) / rest.substr(slash + 1)).string();
  }

 private:
  void Add(const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return;
    const std::string canonical = fs::weakly_canonical(dir, ec).string();
    if (std::find(dirs_.begin(), dirs_.end(), canonical) == dirs_.end()) dirs_.push_back(canonical);
  }
  std::vector<std::string> dirs_;
};

/* model,min_x,min_y,min_z,max_x,max_y,max_z[,note] */
std::map<std::string, Aabb3> ReadStandInBoxes(const std::string& path) {
  std::map<std::string, Aabb3> boxes;
  if (path.empty()) return boxes;
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot open the stand-in boxes");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || (number == 1 && line.rfind("model,", 0) == 0)) continue;
    std::stringstream fields(line);
    std::vector<std::string> f;
    for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
    Aabb3 box;
    bool ok = f.size() >= 7 && !f[0].empty();
    for (int i = 0; ok && i < 6; ++i) {
      char* end = nullptr;
      const double v = std::strtod(f[static_cast<size_t>(i) + 1].c_str(), &end);
      ok = end != f[static_cast<size_t>(i) + 1].c_str() && *end == '\0' && std::isfinite(v);
      (i < 3 ? box.min : box.max)[i % 3] = v;
    }
    if (!ok || (box.max.array() <= box.min.array()).any()) {
      throw YamlError(path + ":" + std::to_string(number) + ": expected model,min_x,min_y,min_z,max_x,max_y,max_z with max > min");
    }
    boxes[f[0]] = box;
  }
  return boxes;
}

void AppendBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Isometry3d& X, TriangleMesh* mesh) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i < 8; ++i) mesh->vertices.push_back(X * Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : faces) {
    mesh->triangles.push_back({base + q[0], base + q[1], base + q[2]});
    mesh->triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

void AppendCylinder(double radius, double length, const Eigen::Isometry3d& X, TriangleMesh* mesh) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (int k = 0; k < kRoundSegments; ++k) {
    const double a = 2 * kPi * k / kRoundSegments;
    for (const double z : {-0.5 * length, 0.5 * length}) mesh->vertices.push_back(X * Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), z));
  }
  const int bottom = static_cast<int>(mesh->vertices.size());
  mesh->vertices.push_back(X * Eigen::Vector3d(0, 0, -0.5 * length));
  mesh->vertices.push_back(X * Eigen::Vector3d(0, 0, 0.5 * length));
  for (int k = 0; k < kRoundSegments; ++k) {
    const int a = base + 2 * k, b = base + 2 * ((k + 1) % kRoundSegments);
    mesh->triangles.push_back({a, b, b + 1});
    mesh->triangles.push_back({a, b + 1, a + 1});
    mesh->triangles.push_back({bottom, b, a});
    mesh->triangles.push_back({bottom + 1, a + 1, b + 1});
  }
}

void AppendSphere(double radius, const Eigen::Isometry3d& X, TriangleMesh* mesh) {
  const int rings = kRoundSegments / 2;
  const int base = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i <= rings; ++i) {
    const double polar = kPi * i / rings;
    for (int k = 0; k < kRoundSegments; ++k) {
      const double a = 2 * kPi * k / kRoundSegments;
      mesh->vertices.push_back(X * Eigen::Vector3d(radius * std::sin(polar) * std::cos(a), radius * std::sin(polar) * std::sin(a),
                                                   radius * std::cos(polar)));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int k = 0; k < kRoundSegments; ++k) {
      const int a = base + i * kRoundSegments + k, b = base + i * kRoundSegments + (k + 1) % kRoundSegments;
      mesh->triangles.push_back({a, a + kRoundSegments, b + kRoundSegments});
      mesh->triangles.push_back({a, b + kRoundSegments, b});
    }
  }
}

void AppendMesh(const TriangleMesh& from, const Eigen::Isometry3d& X, TriangleMesh* mesh) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (const Eigen::Vector3d& v : from.vertices) mesh->vertices.push_back(X * v);
  for (const auto& t : from.triangles) mesh->triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

bool IsIdentity(const Eigen::Matrix3d& R) { return (R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9; }

/* A geometry of a model, the frame it is placed in (the model's yaw frame for an object, W
   for the building) and where it is written. */
struct Shape {
  const sdf::Geometry* geometry = nullptr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string where;   // "FILE:LINE: model 'm' link 'l' visual 'v'"
};

class Reader {
 public:
  Reader(const std::string& path, const WorldLoadOptions& options)
      : path_(path), options_(options), resolver_(path, options) {}

  /* Parses the file and sorts its models; reads meshes only with `with_meshes`. */
  WorldSpec Read(bool with_meshes) {
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec)) throw YamlError(path_ + ": no such world file");
    sdf::ParserConfig config;
    // sdformat reports an <include> it cannot find inside an included model only on its
    // console: the URIs the search misses are kept, and are an error. An include inside
    // an included model is looked up through sdformat's process-wide callback, which
    // reaches this reader through a thread-local pointer (loads on other threads have
    // their own).
    std::vector<std::string> unresolved;
    const auto find = [this, &unresolved](const std::string& uri) {
      const std::string found = resolver_.Find(uri);
      if (found.empty()) unresolved.push_back(uri);
      return found;
    };
    config.SetFindCallback(find);
    const std::function<std::string(const std::string&)> nested = find;
    CurrentFind() = &nested;
    static const bool global = [] {   // once per process, before any load's threads race on it
      sdf::Console::Instance()->SetQuiet(true);
      sdf::setFindCallback([](const std::string& uri) {
        const auto* current = CurrentFind();
        return current != nullptr ? (*current)(uri) : std::string();
      });
      return true;
    }();
    (void)global;
    struct Reset {
      ~Reset() { CurrentFind() = nullptr; }
    } reset;
    sdf::Root root;
    const sdf::Errors errors = root.Load(path_, config);
    if (!errors.empty()) {
      std::string text;
      for (const sdf::Error& e : errors) {
        if (!text.empty()) text += "; ";
        text += e.FilePath().value_or(path_) + (e.LineNumber() ? ":" + std::to_string(*e.LineNumber()) : "") + ": " + e.Message();
      }
      throw YamlError(path_ + ": not a valid SDF world: " + text);
    }
    if (!unresolved.empty()) {
      throw YamlError(path_ + ": <include> '" + unresolved.front() + "' is not on the model path (searched " + resolver_.Searched() +
                      "; --model-path or GAZEBO_MODEL_PATH adds directories)");
    }
    if (root.WorldCount() == 0) throw YamlError(path_ + ": no <world> in the file (a model file is not a world)");
    const sdf::World& w = *root.WorldByIndex(0);
    const ClassList classes = ReadClassList(ClassListPath(path_));
    const std::map<std::string, std::string> class_map = ReadClassMap(options_.class_map);
    const auto mapped = [&](const std::string& model_class) {
      const auto it = class_map.find(model_class);
      return it == class_map.end() ? model_class : it->second;
    };
    ReadState(w);
    if (with_meshes) stand_ins_ = ReadStandInBoxes(options_.stand_in_boxes);

    WorldSpec world;
    world.source_path = path_;
    world.name = fs::path(path_).stem().string();
    if (Sanitized(world.name) != world.name) throw YamlError(path_ + ": the file name must be [A-Za-z0-9_.-] (it names the world)");
    world.spawn = {0.0, 0.0, 0.0};
    std::vector<std::pair<const sdf::Model*, Eigen::Isometry3d>> ground, building;
    std::set<std::string> names;
    uint32_t next_id = 1;
    for (uint64_t i = 0; i < w.ModelCount(); ++i) {
      const sdf::Model& model = *w.ModelByIndex(i);
      const Eigen::Isometry3d X_WM = ModelPose(model);
      std::vector<Shape> shapes;
      bool collides = false;
      CollectShapes(model, X_WM, "model '" + model.Name() + "'", StateOf(model), &shapes, &collides);
      const bool all_planes = !shapes.empty() && std::all_of(shapes.begin(), shapes.end(), [](const Shape& s) {
        return s.geometry->Type() == sdf::GeometryType::PLANE;
      });
      if (all_planes) {
        ground.emplace_back(&model, X_WM);
        continue;
      }
      const auto* entry = classes.empty() ? nullptr : classes.Find(model.Name());
      if (entry != nullptr && entry->second == "ignore") {
        world.notes.push_back("left out model '" + model.Name() + "': '" + entry->first + "' is ignored in " + classes.path);
        continue;
      }
      if (shapes.empty() || !collides) {
        world.notes.push_back("left out model '" + model.Name() + "': " +
                              (shapes.empty() ? "it has no geometry" : "it has no collision (a decal the robot drives through)"));
        continue;
      }
      const bool named_building = model.Name() == world.name || (model.Name() == w.Name() && w.Name() != "default");
      if (entry == nullptr && !classes.empty() && !named_building && classes.others == "ignore") {
        world.notes.push_back("left out model '" + model.Name() + "': " + classes.path + " does not name it ('*': ignore)");
        continue;
      }
      const bool is_building = entry != nullptr ? entry->second == "structure" : !classes.empty() || named_building;
      if (is_building) {
        building.emplace_back(&model, X_WM);
        if (with_meshes) {
          auto mesh = std::make_shared<TriangleMesh>();
          stand_in_.reset();
          for (const Shape& s : shapes) AddShapeTriangles(s, mesh.get());
          if (stand_in_) AppendBox(stand_in_->min, stand_in_->max, X_WM, mesh.get());
          if (!mesh->triangles.empty()) world.structure.push_back(std::move(mesh));
        }
        continue;
      }
      ObjectSpec object;
      object.id = next_id++;
      object.name = Sanitized(entry != nullptr ? entry->first : model.Name());
      if (!names.insert(object.name).second) throw YamlError(At(path_, model.Element()) + ": model '" + model.Name() + "': a second object named '" + object.name + "'");
      // A class named in the list is taken as it is; one that comes from a model's name goes
      // through the class map.
      object.class_name = entry == nullptr                      ? mapped(DefaultClass(model.Name(), shapes))
                          : classes.by_model.count(entry->first) ? mapped(entry->second)
                                                                 : entry->second;
      // The object's frame keeps the model's position and yaw; any roll or pitch goes
      // into its parts.
      const Eigen::Matrix3d R = X_WM.linear();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      object.pose = {X_WM.translation().x(), X_WM.translation().y(), X_WM.translation().z(), yaw};
      if (with_meshes) {
        const Eigen::Isometry3d X_PW = (Eigen::Translation3d(X_WM.translation()) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())).inverse();
        auto spec = std::make_shared<ModelSpec>();
        spec->name = Sanitized(MeshModel(shapes).empty() ? WithoutNumericSuffix(model.Name()) : MeshModel(shapes));
        spec->class_name = object.class_name;
        stand_in_.reset();
        for (Shape& s : shapes) {
          s.X = X_PW * s.X;
          AddShapeParts(s, &spec->parts);
        }
        if (stand_in_) {
          // In the model's frame, which is the object's but for a roll or pitch.
          const Eigen::Isometry3d X_PM = X_PW * X_WM;
          Part part;
          if (IsIdentity(X_PM.linear())) {
            part.kind = Part::Kind::kBox;
            part.box_min_M = X_PM.translation() + stand_in_->min;
            part.box_max_M = X_PM.translation() + stand_in_->max;
          } else {
            auto box = std::make_shared<TriangleMesh>();
            AppendBox(stand_in_->min, stand_in_->max, X_PM, box.get());
            part.kind = Part::Kind::kMesh;
            part.mesh = std::move(box);
          }
          spec->parts.push_back(std::move(part));
        }
        for (const Part& p : spec->parts) spec->reference_box_M.Extend(p.BoundsM());
        object.model = std::move(spec);
      }
      world.objects.push_back(std::move(object));
    }
    if (!classes.empty()) {
      std::set<std::string> used;
      for (const ObjectSpec& o : world.objects) used.insert(o.name);
      std::string unmatched;
      for (const auto& [name, cls] : classes.classes) {
        if (cls != "ignore" && cls != "structure" && !used.count(name)) unmatched += (unmatched.empty() ? "" : ", ") + name;
      }
      if (!unmatched.empty()) world.notes.push_back("names in " + classes.path + " with no model in the world: " + unmatched);
      std::string rest;
      for (const auto& [model, X] : building) rest += (rest.empty() ? "" : ", ") + model->Name();
      if (!rest.empty()) world.notes.push_back("structure (seen, collided with, not scored): " + rest);
    }
    world.description = "Gazebo world " + fs::path(path_).filename().string() + ": " + std::to_string(world.objects.size()) +
                        " objects" + (world.structure.empty() && building.empty() ? "" : " in a building");
    if (with_meshes) SetFloor(ground, &world);
    return world;
  }

 private:
  struct StateModel {
    std::optional<Eigen::Isometry3d> pose;            // in W; none: the model's own <pose>
    std::map<std::string, Eigen::Isometry3d> links;   // in W
  };

  void ReadState(const sdf::World& w) {
    const sdf::ElementPtr element = w.Element();
    if (!element || !element->HasElement("state")) return;
    const sdf::ElementPtr state = element->GetElement("state");
    if (!state->HasElement("model")) return;
    for (sdf::ElementPtr m = state->GetElement("model"); m; m = m->GetNextElement("model")) {
      StateModel s;
      const std::string name = m->Get<std::string>("name");
      if (m->HasElement("pose")) s.pose = ToEigen(m->Get<ignition::math::Pose3d>("pose"));
      if (s.pose && !s.pose->matrix().allFinite()) throw YamlError(At(path_, m) + ": <state> model '" + name + "': the pose must be finite");
      if (m->HasElement("scale")) {
        const ignition::math::Vector3d scale = m->Get<ignition::math::Vector3d>("scale");
        if (std::abs(scale.X() - 1) > 1e-9 || std::abs(scale.Y() - 1) > 1e-9 || std::abs(scale.Z() - 1) > 1e-9) {
          throw YamlError(At(path_, m) + ": <state> model '" + name + "': a scale other than 1 is not supported (scale the meshes)");
        }
      }
      if (m->HasElement("link")) {
        for (sdf::ElementPtr l = m->GetElement("link"); l; l = l->GetNextElement("link")) {
          if (l->HasElement("pose")) s.links[l->Get<std::string>("name")] = ToEigen(l->Get<ignition::math::Pose3d>("pose"));
        }
      }
      state_[name] = std::move(s);
    }
  }

  /* The <state> of a top-level model (its links' poses in W), or null. */
  const StateModel* StateOf(const sdf::Model& model) const {
    const auto it = state_.find(model.Name());
    return it == state_.end() ? nullptr : &it->second;
  }

  Eigen::Isometry3d ModelPose(const sdf::Model& model) const {
    if (const auto it = state_.find(model.Name()); it != state_.end() && it->second.pose) return *it->second.pose;
    ignition::math::Pose3d pose;
    const sdf::Errors errors = model.SemanticPose().Resolve(pose);
    if (!errors.empty()) throw YamlError(At(path_, model.Element()) + ": model '" + model.Name() + "': pose: " + errors.front().Message());
    return ToEigen(pose);
  }

  template <typename T>
  Eigen::Isometry3d Resolve(const T& item, const std::string& where) const {
    ignition::math::Pose3d pose;
    const sdf::Errors errors = item.SemanticPose().Resolve(pose);
    if (!errors.empty()) throw YamlError(where + ": pose: " + errors.front().Message());
    return ToEigen(pose);
  }

  /* The model's visuals (a link's collisions where it has no visual: what a camera sees is
     what is rendered), in W, and whether anything in it collides. */
  void CollectShapes(const sdf::Model& model, const Eigen::Isometry3d& X_WM, const std::string& name, const StateModel* state,
                     std::vector<Shape>* out, bool* collides) const {
    for (uint64_t l = 0; l < model.LinkCount(); ++l) {
      const sdf::Link& link = *model.LinkByIndex(l);
      const std::string link_name = name + " link '" + link.Name() + "'";
      Eigen::Isometry3d X_WL = X_WM * Resolve(link, At(path_, link.Element()) + ": " + link_name);
      if (state != nullptr) {
        if (const auto it = state->links.find(link.Name()); it != state->links.end()) X_WL = it->second;
      }
      if (link.CollisionCount() > 0) *collides = true;
      const bool visuals = link.VisualCount() > 0;
      const uint64_t n = visuals ? link.VisualCount() : link.CollisionCount();
      for (uint64_t i = 0; i < n; ++i) {
        Shape s;
        if (visuals) {
          const sdf::Visual& v = *link.VisualByIndex(i);
          s.where = At(path_, v.Element()) + ": " + link_name + " visual '" + v.Name() + "'";
          s.geometry = v.Geom();
          s.X = X_WL * Resolve(v, s.where);
        } else {
          const sdf::Collision& c = *link.CollisionByIndex(i);
          s.where = At(path_, c.Element()) + ": " + link_name + " collision '" + c.Name() + "'";
          s.geometry = c.Geom();
          s.X = X_WL * Resolve(c, s.where);
        }
        if (s.geometry != nullptr && s.geometry->Type() != sdf::GeometryType::EMPTY) out->push_back(std::move(s));
      }
    }
    for (uint64_t m = 0; m < model.ModelCount(); ++m) {
      const sdf::Model& nested = *model.ModelByIndex(m);
      const std::string nested_name = name + " model '" + nested.Name() + "'";
      CollectShapes(nested, X_WM * Resolve(nested, At(path_, nested.Element()) + ": " + nested_name), nested_name, nullptr, out,
                    collides);
    }
  }

  /* "NAME" of the model:// directory every mesh of the shapes comes from, else "". */
  static std::string MeshModel(const std::vector<Shape>& shapes) {
    std::string found;
    for (const Shape& s : shapes) {
      if (s.geometry->Type() != sdf::GeometryType::MESH) return "";
      const std::string uri = s.geometry->MeshShape()->Uri();
      if (uri.rfind("model://", 0) != 0) return "";
      const std::string name = uri.substr(8, uri.find('/', 8) - 8);
      if (!found.empty() && found != name) return "";
      found = name;
    }
    return found;
  }

  /* The default class: the model:// directory of its meshes when the model's name starts
     with it (chair_fancy_1_0 -> chair_fancy_1), else the name without its numeric suffix. */
  static std::string DefaultClass(const std::string& model_name, const std::vector<Shape>& shapes) {
    const std::string dir = MeshModel(shapes);
    if (!dir.empty() && (model_name == dir || model_name.rfind(dir + "_", 0) == 0)) return Sanitized(dir);
    return Sanitized(WithoutNumericSuffix(model_name));
  }

  /* The triangles of a mesh shape (cached by file and scale); a missing one with a
     stand-in sets stand_in_ instead. */
  void MeshTriangles(const Shape& s, TriangleMesh* mesh) {
    const sdf::Mesh& m = *s.geometry->MeshShape();
    if (!m.Submesh().empty()) throw YamlError(s.where + ": mesh '" + m.Uri() + "': <submesh> is not supported");
    const Eigen::Vector3d scale = ToEigen(m.Scale());
    if (!scale.allFinite() || (scale.array() == 0.0).any()) throw YamlError(s.where + ": mesh '" + m.Uri() + "': <scale> must be finite and non-zero");
    std::string uri = m.Uri(), file, model_name;
    if (uri.rfind("model://", 0) == 0) {
      const std::string rest = uri.substr(8);
      const size_t slash = rest.find('/');
      model_name = rest.substr(0, slash);
      const std::string dir = resolver_.ModelDir(model_name);
      if (dir.empty()) {
        throw YamlError(s.where + ": mesh '" + uri + "': no model '" + model_name + "' on the model path (searched " +
                        resolver_.Searched() + "; --model-path or GAZEBO_MODEL_PATH adds directories)");
      }
      file = slash == std::string::npos ? dir : (fs::path(dir) / rest.substr(slash + 1)).string();
    } else if (uri.find("://") != std::string::npos && uri.rfind("file://", 0) != 0) {
      throw YamlError(s.where + ": mesh '" + uri + "': only model://, file:// and plain paths are supported");
    } else {
      // file:// and plain paths, relative ones to the file that names them.
      const std::string named = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
      const std::string base = m.FilePath().empty() ? path_ : m.FilePath();
      file = fs::path(named).is_absolute() ? named : (fs::path(base).parent_path() / named).string();
    }
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      if (const auto box = stand_ins_.find(model_name); !model_name.empty() && box != stand_ins_.end()) {
        // The model's box, in the model's frame, once however many of its meshes are missing.
        if (!stand_in_) stand_in_ = box->second;
        notes_.push_back("stand-in box for the missing mesh " + file + " (" + s.where + ")");
        return;
      }
      throw YamlError(s.where + ": mesh '" + uri + "': the file " + file + " is missing" +
                      (options_.stand_in_boxes.empty() ? " (--stand-in-boxes FILE puts the model's box in its place)"
                                                       : " and " + options_.stand_in_boxes + " has no box for '" + model_name + "'"));
    }
    std::ostringstream key;
    key.precision(17);
    key << file << ' ' << scale.x() << ' ' << scale.y() << ' ' << scale.z();
    auto cached = meshes_.find(key.str());
    if (cached == meshes_.end()) {
      try {
        cached = meshes_.emplace(key.str(), std::make_shared<TriangleMesh>(LoadMeshFile(file, scale))).first;
      } catch (const YamlError& e) {
        throw YamlError(s.where + ": mesh '" + uri + "': " + e.what());
      }
    }
    AppendMesh(*cached->second, s.X, mesh);
  }

  void CheckSize(const Shape& s, const char* what, std::initializer_list<double> sizes) const {
    for (const double v : sizes) {
      if (!(v > 0) || !std::isfinite(v)) throw YamlError(s.where + ": " + what + ": sizes must be positive");
    }
  }

  /* A shape as parts in its frame: an aligned box or an upright cylinder stays a primitive,
     anything else becomes triangles. */
  void AddShapeParts(const Shape& s, std::vector<Part>* parts) {
    const Eigen::Matrix3d R = s.X.linear();
    const Eigen::Vector3d t = s.X.translation();
    switch (s.geometry->Type()) {
      case sdf::GeometryType::BOX: {
        const Eigen::Vector3d size = ToEigen(s.geometry->BoxShape()->Size());
        CheckSize(s, "box", {size.x(), size.y(), size.z()});
        if (IsIdentity(R)) {
          Part part;
          part.kind = Part::Kind::kBox;
          part.box_min_M = t - 0.5 * size;
          part.box_max_M = t + 0.5 * size;
          parts->push_back(std::move(part));
          return;
        }
        break;
      }
      case sdf::GeometryType::CYLINDER: {
        const sdf::Cylinder& c = *s.geometry->CylinderShape();
        CheckSize(s, "cylinder", {c.Radius(), c.Length()});
        if ((R.col(2) - Eigen::Vector3d::UnitZ()).cwiseAbs().maxCoeff() < 1e-9) {
          Part part;
          part.kind = Part::Kind::kCylinder;
          part.centre_M = t.head<2>();
          part.radius_m = c.Radius();
          part.z_min_m = t.z() - 0.5 * c.Length();
          part.z_max_m = t.z() + 0.5 * c.Length();
          parts->push_back(std::move(part));
          return;
        }
        break;
      }
      default: break;
    }
    auto mesh = std::make_shared<TriangleMesh>();
    AddShapeTriangles(s, mesh.get());
    if (mesh->triangles.empty()) return;
    Part part;
    part.kind = Part::Kind::kMesh;
    part.mesh = std::move(mesh);
    parts->push_back(std::move(part));
  }

  /* The shape's triangles, counted against the world's budget. */
  void AddShapeTriangles(const Shape& s, TriangleMesh* mesh) {
    const size_t before = mesh->triangles.size();
    AppendShapeTriangles(s, mesh);
    triangles_ += mesh->triangles.size() - before;
    if (triangles_ > kMaxMeshTriangles) {
      throw YamlError(s.where + ": the world's meshes pass " + std::to_string(kMaxMeshTriangles) +
                      " triangles, more than a world may have");
    }
  }

  void AppendShapeTriangles(const Shape& s, TriangleMesh* mesh) {
    switch (s.geometry->Type()) {
      case sdf::GeometryType::BOX: {
        const Eigen::Vector3d size = ToEigen(s.geometry->BoxShape()->Size());
        CheckSize(s, "box", {size.x(), size.y(), size.z()});
        AppendBox(-0.5 * size, 0.5 * size, s.X, mesh);
        return;
      }
      case sdf::GeometryType::CYLINDER: {
        const sdf::Cylinder& c = *s.geometry->CylinderShape();
        CheckSize(s, "cylinder", {c.Radius(), c.Length()});
        AppendCylinder(c.Radius(), c.Length(), s.X, mesh);
        return;
      }
      case sdf::GeometryType::SPHERE:
        CheckSize(s, "sphere", {s.geometry->SphereShape()->Radius()});
        AppendSphere(s.geometry->SphereShape()->Radius(), s.X, mesh);
        return;
      case sdf::GeometryType::MESH: MeshTriangles(s, mesh); return;
      case sdf::GeometryType::PLANE: throw YamlError(s.where + ": a plane is supported only as a model of planes alone (the ground)");
      case sdf::GeometryType::CAPSULE: throw YamlError(s.where + ": geometry 'capsule' is not supported (box, cylinder, sphere, mesh)");
      case sdf::GeometryType::ELLIPSOID: throw YamlError(s.where + ": geometry 'ellipsoid' is not supported (box, cylinder, sphere, mesh)");
      case sdf::GeometryType::HEIGHTMAP: throw YamlError(s.where + ": geometry 'heightmap' is not supported (box, cylinder, sphere, mesh)");
      default: throw YamlError(s.where + ": this geometry is not supported (box, cylinder, sphere, mesh)");
    }
  }

  /* The floor: the ground plane's height, under everything with a 0.5 m margin (as a YAML
     world without `floor`), no larger than the plane's <size>. */
  void SetFloor(const std::vector<std::pair<const sdf::Model*, Eigen::Isometry3d>>& ground, WorldSpec* world) {
    Aabb3 extent;
    for (const auto& mesh : world->structure) {
      for (const Eigen::Vector3d& v : mesh->vertices) extent.Extend(v);
    }
    for (const ObjectSpec& o : world->objects) extent.Extend(ObjectBoundsW(o));
    extent.Extend(Eigen::Vector3d(world->spawn.x, world->spawn.y, 0));
    Eigen::Vector2d lo = extent.min.head<2>() - Eigen::Vector2d::Constant(0.5), hi = extent.max.head<2>() + Eigen::Vector2d::Constant(0.5);
    if (ground.empty()) {
      world->notes.push_back("no ground plane: a floor at z = 0 under the world");
    } else {
      const auto& [model, X_WM] = ground.front();
      std::vector<Shape> shapes;
      bool collides = false;
      CollectShapes(*model, X_WM, "model '" + model->Name() + "'", StateOf(*model), &shapes, &collides);
      const Shape& s = shapes.front();
      const sdf::Plane& plane = *s.geometry->PlaneShape();
      const Eigen::Vector3d normal = s.X.linear() * ToEigen(plane.Normal()).normalized();
      if (normal.z() < 1.0 - 1e-9) throw YamlError(s.where + ": the ground plane must face up (normal 0 0 1)");
      // The world frame has its floor at z = 0 (the robot, the camera's height, the
      // navigation band all stand on it).
      if (std::abs(s.X.translation().z()) > 1e-6) {
        throw YamlError(s.where + ": the ground plane must lie at z = 0, not " + std::to_string(s.X.translation().z()));
      }
      // A plane without <size> is infinite to Gazebo's physics (sdformat's default is 1 x 1).
      const sdf::ElementPtr element = plane.Element();
      if (element && element->HasElement("size") && element->GetElement("size")->GetExplicitlySetInFile()) {
        const Eigen::Vector2d half(0.5 * plane.Size().X(), 0.5 * plane.Size().Y());
        const Eigen::Vector2d c = s.X.translation().head<2>();
        lo = lo.cwiseMax(c - half);
        hi = hi.cwiseMin(c + half);
        if ((hi.array() <= lo.array()).any()) throw YamlError(s.where + ": the ground plane lies outside the world");
      }
    }
    world->floor.centre_W = {0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), -0.025};
    world->floor.half_extents = {0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y()), 0.025};
    world->floor.yaw = 0.0;
  }

  std::string path_;
  WorldLoadOptions options_;
  UriResolver resolver_;
  std::map<std::string, StateModel> state_;
  std::map<std::string, Aabb3> stand_ins_;
  std::optional<Aabb3> stand_in_;   // the box standing in for the current model's missing meshes
  size_t triangles_ = 0;            // the world's, against kMaxMeshTriangles
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes_;

 public:
  std::vector<std::string> notes_;
};

}  // namespace

std::string ClassListPath(const std::string& world_path) {
  const fs::path p(world_path);
  std::error_code ec;
  for (const std::string& suffix : {std::string(".classes.yaml"), std::string("_object_locations.yaml")}) {
    const fs::path candidate = p.parent_path() / (p.stem().string() + suffix);
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return "";
}

WorldSpec LoadSdfWorld(const std::string& path, const WorldLoadOptions& options) {
  Reader reader(path, options);
  WorldSpec world = reader.Read(true);
  world.notes.insert(world.notes.end(), reader.notes_.begin(), reader.notes_.end());
  CheckWorldExtent(world);
  return world;
}

WorldEntry ScanSdfWorld(const std::string& path, const WorldLoadOptions& options) {
  Reader reader(path, options);
  const WorldSpec world = reader.Read(false);
  return {world.name, world.description, static_cast<uint32_t>(world.objects.size()), path};
}

}  // namespace save::sim
