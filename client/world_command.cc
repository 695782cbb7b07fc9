#include <algorithm>
#include <iomanip>
#include <iostream>

#include "client/commands.h"
#include "sim/world/world_flags.h"
#include "common/flags.h"
#include "common/yaml_file.h"
#include "sim/truth/world_compare.h"
#include "sim/world/world_loader.h"
#include "sim/world/world_writer.h"

namespace save::client {
namespace {

size_t Triangles(const sim::ModelSpec& model) {
  size_t n = 0;
  for (const sim::Part& p : model.parts) n += p.kind == sim::Part::Kind::kMesh ? p.mesh->triangles.size() : 0;
  return n;
}

void Show(const sim::WorldSpec& world) {
  std::cout << "world " << world.name << " (" << world.source_path << ")\n" << world.description << "\n";
  size_t building = 0;
  for (const auto& mesh : world.structure) building += mesh->triangles.size();
  const sim::Aabb3 b = world.Bounds();
  std::cout << std::fixed << std::setprecision(3) << "bounds [" << b.min.x() << ", " << b.min.y() << ", " << b.min.z() << "] .. ["
            << b.max.x() << ", " << b.max.y() << ", " << b.max.z() << "]; spawn (" << world.spawn.x << ", " << world.spawn.y
            << ", yaw " << world.spawn.yaw << "); " << world.walls.size() << " wall boxes, " << building
            << " building triangles\n";
  std::cout << "id\tname\tclass\tmodel\tx\ty\tz\tyaw\tparts\ttriangles\tsize_x\tsize_y\tsize_z\n";
  for (const sim::ObjectSpec& o : world.objects) {
    const sim::Aabb3 box = sim::ObjectBoundsW(o);
    const Eigen::Vector3d size = box.max - box.min;
    std::cout << o.id << '\t' << o.name << '\t' << o.class_name << '\t' << o.model->name << '\t' << o.pose.x << '\t' << o.pose.y
              << '\t' << o.pose.z << '\t' << o.pose.yaw << '\t' << o.model->parts.size() << '\t' << Triangles(*o.model) << '\t'
              << size.x() << '\t' << size.y() << '\t' << size.z() << '\n';
  }
  for (const std::string& note : world.notes) std::cout << "note: " << note << "\n";
}

void Compare(const sim::WorldSpec& a, const sim::WorldSpec& b, double resolution) {
  const sim::WorldComparison c = sim::CompareWorlds(a, b, resolution);
  std::cout << "A " << a.source_path << ": " << a.objects.size() << " objects; B " << b.source_path << ": " << b.objects.size()
            << " objects; " << c.matched.size() << " matched by name\n";
  std::cout << "name\tclass_a\tclass_b\ttruth_a\ttruth_b\tfootprint_iou\tcentre_offset_m\n";
  std::vector<double> ious;
  for (const sim::ObjectComparison& r : c.matched) {
    std::cout << r.name << '\t' << r.class_a << '\t' << r.class_b << '\t' << r.truth_a << '\t' << r.truth_b << '\t'
              << std::fixed << std::setprecision(3) << r.footprint_iou << '\t' << r.centre_offset_m << '\n';
    ious.push_back(r.footprint_iou);
  }
  for (const std::string& n : c.only_a) std::cout << "only in A: " << n << "\n";
  for (const std::string& n : c.only_b) std::cout << "only in B: " << n << "\n";
  if (!ious.empty()) {
    std::sort(ious.begin(), ious.end());
    std::cout << "footprint IoU: median " << std::setprecision(3) << ious[ious.size() / 2] << ", min " << ious.front() << "\n";
  }
}

}  // namespace

int RunWorld(int argc, const char* const* argv) {
  sim::WorldOptionFlags world_flags;
  bool force = false;
  double resolution = 0.05;
  FlagParser flags("save world",
                   "Reads a world file, YAML or Gazebo SDF (.world, .sdf), as the simulator does\n"
                   "(docs/worlds.md).\n"
                   "  save world show FILE             its objects, classes, building and notes\n"
                   "  save world convert IN OUT.yaml   writes it as a YAML world, its models and meshes\n"
                   "                                   in OUT_models/ beside it, or says why it cannot\n"
                   "  save world compare A B           their objects side by side, matched by name: class,\n"
                   "                                   truth voxels, footprint IoU, centre offset",
                   "show FILE | convert IN OUT.yaml | compare A B [flags]");
  world_flags.Add(&flags);
  flags.AddBool("force", &force, "convert: replace OUT.yaml and OUT_models/ when they exist");
  flags.AddDouble("resolution", &resolution, "M", "compare: the voxel and floor-cell size (default 0.05, as the planner's)");
  flags.AllowPositional("ARGS");
  flags.SetEpilog("Example: save world convert --model-path ~/gazebo/models office.world office_edit.yaml\n"
                  "Exit codes: 0 success, 1 when the world cannot be read or written, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  const std::vector<std::string>& args = flags.positional();
  if (args.empty()) return flags.UsageError("say show or convert");
  const std::string& verb = args[0];
  if (verb != "show" && verb != "convert" && verb != "compare") {
    return flags.UsageError("unknown subcommand '" + verb + "' (show, convert, compare)");
  }
  if (verb == "show" && args.size() != 2) return flags.UsageError("show takes one world file");
  if (verb == "convert" && args.size() != 3) return flags.UsageError("convert takes a world file and an output .yaml");
  if (verb == "compare" && args.size() != 3) return flags.UsageError("compare takes two world files");
  if (!(resolution >= 0.01 && resolution <= 1.0)) return flags.UsageError("--resolution must be in [0.01, 1]");
  sim::WorldLoadOptions options;
  std::string error;
  if (!world_flags.Parse(&options, &error)) return flags.UsageError(error);
  try {
    const sim::WorldSpec world = sim::LoadWorldFile(args[1], options);
    if (verb == "show") {
      Show(world);
      return 0;
    }
    if (verb == "compare") {
      Compare(world, sim::LoadWorldFile(args[2], options), resolution);
      return 0;
    }
    if (!sim::IsSdfWorldFile(args[1])) return flags.UsageError("convert reads a Gazebo world (.world, .sdf)");
    sim::WriteYamlWorld(world, args[2], force);
    std::cout << "wrote " << args[2] << ": " << world.objects.size() << " objects\n";
    for (const std::string& note : world.notes) std::cout << "note: " << note << "\n";
    return 0;
  } catch (const std::exception& e) {   // YamlError, or what a library throws on a strange file
    std::cerr << "save world: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace save::client
