#include <gtest/gtest.h>

#include "sim/world/world_loader.h"
#include "sim_test_world.h"

namespace save::sim {
namespace {

using testing::TempWorldDir;

std::string LoadError(const std::string& path) {
  try {
    LoadWorldFile(path);
  } catch (const YamlError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldLoaderTest, LoadsWallsObjectsAndModels) {
  TempWorldDir dir("loads");
  const WorldSpec world = LoadWorldFile(testing::WriteCubeRoom(dir));
  EXPECT_EQ(world.name, "cube_room");
  ASSERT_EQ(world.walls.size(), 4u);
  // The south wall: centre line y = -2.075 from x = -2.075 to 4.075, 0.15 thick, extended
  // by 0.075 past each end: half length 3.075 + 0.075 = 3.15.
  EXPECT_NEAR(world.walls[0].half_extents.x(), 3.15, 1e-12);
  EXPECT_NEAR(world.walls[0].half_extents.y(), 0.075, 1e-12);
  EXPECT_NEAR(world.walls[0].centre_W.z(), 1.25, 1e-12);
  ASSERT_EQ(world.objects.size(), 1u);
  EXPECT_EQ(world.objects[0].id, 7u);
  EXPECT_EQ(world.objects[0].class_name, "crate");
  const Aabb3 box = ObjectBoundsW(world.objects[0]);
  EXPECT_NEAR(box.min.x(), 2.0, 1e-12);
  EXPECT_NEAR(box.max.z(), 1.0, 1e-12);
  // No floor given: the walls' extent plus 0.5 m, 5 cm thick under z = 0.
  EXPECT_NEAR(world.floor.centre_W.z(), -0.025, 1e-12);
  EXPECT_NEAR(world.floor.half_extents.x(), 0.5 * (6.15 + 1.0), 1e-9);
}

TEST(WorldLoaderTest, ErrorsNameFileLineAndField) {
  TempWorldDir dir("errors");
  testing::WriteCubeRoom(dir);
  const std::string bad_pose = dir.Write(
      "bad_pose.yaml", "name: bad_pose\nobjects:\n  - {id: 1, name: a, model: cube, pose: [1.0, 2.0, 0.0]}\n");
  EXPECT_EQ(LoadError(bad_pose), bad_pose + ":3: 'objects[0].pose': expected 4 numbers [x, y, z, yaw], got 3");
  const std::string dup = dir.Write("dup.yaml",
                                    "name: dup\nobjects:\n  - {id: 1, name: a, model: cube, pose: [0, 0, 0, 0]}\n"
                                    "  - {id: 1, name: b, model: cube, pose: [0, 0, 0, 0]}\n");
  EXPECT_EQ(LoadError(dup), dup + ":4: 'objects[1].id': 1 is used twice");
  const std::string missing = dir.Write("missing.yaml", "name: missing\nobjects:\n  - {id: 1, name: a, model: nope, pose: [0, 0, 0, 0]}\n");
  EXPECT_NE(LoadError(missing).find(missing + ":3: 'objects[0].model': "), std::string::npos) << LoadError(missing);
  EXPECT_NE(LoadError(missing).find("nope.yaml: cannot open"), std::string::npos);
  const std::string key = dir.Write("key.yaml", "name: key\nwals: {}\n");
  EXPECT_EQ(LoadError(key).rfind(key + ":2: unknown key 'wals' in 'world'", 0), 0u) << LoadError(key);
  const std::string name = dir.Write("other.yaml", "name: something_else\n");
  EXPECT_EQ(LoadError(name), name + ":1: 'name': must equal the file name 'other'");
  dir.Write("models/flat.yaml", "model: flat\nclass: x\nbox: {min: [0, 0, 0], max: [1, 1, 1]}\n"
                                "parts:\n  - {box: {min: [0, 0, 0], max: [1, 1, 0]}}\n");
  const std::string flat = dir.Write("flat_world.yaml", "name: flat_world\nobjects:\n  - {id: 1, name: a, model: flat, pose: [0, 0, 0, 0]}\n");
  EXPECT_NE(LoadError(flat).find("flat.yaml:5: 'parts[0].box.max': must exceed min on every axis"), std::string::npos)
      << LoadError(flat);
}

TEST(WorldLoaderTest, ReadsObjMeshes) {
  TempWorldDir dir("obj");
  dir.Write("models/tri.obj", "# a unit square as two faces\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  dir.Write("models/tri.yaml", "model: tri\nclass: plate\nbox: {min: [0, 0, 0], max: [1, 1, 0.01]}\n"
                               "parts:\n  - {mesh: {file: tri.obj}}\n");
  const WorldSpec world = LoadWorldFile(
      dir.Write("mesh_world.yaml", "name: mesh_world\nobjects:\n  - {id: 1, name: p, model: tri, pose: [0, 0, 0.5, 0]}\n"));
  const Part& part = world.objects[0].model->parts[0];
  ASSERT_EQ(part.kind, Part::Kind::kMesh);
  EXPECT_EQ(part.mesh->triangles.size(), 2u);   // the quad fanned into two triangles
  dir.Write("models/bad.obj", "v 0 0 0\nf 1 2 3\n");
  EXPECT_THROW(LoadObjFile(dir.path() + "/models/bad.obj"), YamlError);
}

TEST(WorldLoaderTest, ScanWorldsListsNamesAndCountsAndReportsBrokenFiles) {
  TempWorldDir dir("scan");
  testing::WriteCubeRoom(dir);
  dir.Write("broken.yaml", "name: [\n");
  std::vector<std::string> errors;
  const auto worlds = ScanWorlds(dir.path(), &errors);
  ASSERT_EQ(worlds.size(), 1u);
  EXPECT_EQ(worlds[0].name, "cube_room");
  EXPECT_EQ(worlds[0].num_objects, 1u);
  EXPECT_EQ(worlds[0].description, "a cube in a room");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("broken.yaml"), std::string::npos);
}

}  // namespace
}  // namespace save::sim
