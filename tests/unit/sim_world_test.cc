#include <gtest/gtest.h>

#include "sim/world/world_loader.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "sim/world/mesh_file.h"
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

/* A world NAME_world of one object of model NAME, its box [0, 0, 0]-[1, 1, 1] and its one
   part `part` (on line 5 of models/NAME.yaml); returns the world file. */
std::string OnePartWorld(const TempWorldDir& dir, const std::string& name, const std::string& part) {
  dir.Write("models/" + name + ".yaml", "model: " + name + "\nclass: plate\nbox: {min: [0, 0, 0], max: [1, 1, 1]}\n" +
                                            "parts:\n  - " + part + "\n");
  return dir.Write(name + "_world.yaml", "name: " + name + "_world\nobjects:\n  - {id: 1, name: p, model: " + name +
                                             ", pose: [0, 0, 0, 0]}\n");
}

TEST(WorldLoaderTest, ReadsObjMeshes) {
  TempWorldDir dir("obj");
  dir.Write("models/tri.obj", "# a unit square as two faces\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const WorldSpec world = LoadWorldFile(OnePartWorld(dir, "tri", "{mesh: {file: tri.obj}}"));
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

/* A COLLADA file of one triangle with corners (0,0,0), (1,0,0) and (0,2,3) as authored,
   in `unit` metres per unit, with `up` as its up axis. */
std::string Collada(double unit, const std::string& up) {
  std::ostringstream dae;
  dae << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" << unit << R"("/><up_axis>)" << up << R"(</up_axis></asset>
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 2 3</float_array>
        <technique_common><accessor source="#pa" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  return dae.str();
}

Aabb3 BoundsOf(const TriangleMesh& mesh) {
  Aabb3 box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.Extend(v);
  return box;
}

TEST(MeshFileTest, ReadsColladaAsGazeboDoesWithItsUnitAndUpAxis) {
  TempWorldDir dir("collada");
  // Z up in metres: as authored, the far corner at (0, 2, 3).
  TriangleMesh mesh = LoadMeshFile(dir.Write("z.dae", Collada(1.0, "Z_UP")));
  ASSERT_EQ(mesh.triangles.size(), 1u);
  Aabb3 box = BoundsOf(mesh);
  EXPECT_NEAR(box.max.x(), 1.0, 1e-6);
  EXPECT_NEAR(box.max.y(), 2.0, 1e-6);
  EXPECT_NEAR(box.max.z(), 3.0, 1e-6);
  // In centimetres, scaled by SDF's <scale> (2, 1, 1) too: (0.02, 0.02, 0.03).
  mesh = LoadMeshFile(dir.Write("cm.dae", Collada(0.01, "Z_UP")), {2.0, 1.0, 1.0});
  box = BoundsOf(mesh);
  EXPECT_NEAR(box.max.x(), 0.02, 1e-8);
  EXPECT_NEAR(box.max.y(), 0.02, 1e-8);
  EXPECT_NEAR(box.max.z(), 0.03, 1e-8);
  // Y up: its y is the world's z and its z points towards -y, so (0, 2, 3) lands at (0, -3, 2).
  mesh = LoadMeshFile(dir.Write("y.dae", Collada(1.0, "Y_UP")));
  box = BoundsOf(mesh);
  EXPECT_NEAR(box.min.y(), -3.0, 1e-6);
  EXPECT_NEAR(box.max.z(), 2.0, 1e-6);
}

TEST(WorldLoaderTest, AModelPartMayBeAColladaMeshWithAScale) {
  TempWorldDir dir("dae_part");
  dir.Write("models/tri.dae", Collada(1.0, "Z_UP"));
  const WorldSpec world = LoadWorldFile(OnePartWorld(dir, "tri", "{mesh: {file: tri.dae, scale: [0.5, 0.5, 0.5]}}"));
  const Part& part = world.objects[0].model->parts[0];
  ASSERT_EQ(part.kind, Part::Kind::kMesh);
  EXPECT_NEAR(part.BoundsM().max.z(), 1.5, 1e-6);   // the corner at z 3, halved
  // A zero scale and a missing mesh say where.
  const std::string flat = OnePartWorld(dir, "flat", "{mesh: {file: tri.dae, scale: [1, 0, 1]}}");
  EXPECT_NE(LoadError(flat).find("flat.yaml:5: 'parts[0].mesh.scale': no axis may be 0"), std::string::npos) << LoadError(flat);
  const std::string gone = OnePartWorld(dir, "gone", "{mesh: {file: gone.stl}}");
  EXPECT_NE(LoadError(gone).find("'parts[0].mesh.file': "), std::string::npos) << LoadError(gone);
  EXPECT_NE(LoadError(gone).find("gone.stl: no such mesh file"), std::string::npos) << LoadError(gone);
}

TEST(MeshFileTest, ReadsStlAndRefusesWhatItCannotRender) {
  TempWorldDir dir("stl");
  // A tetrahedron of four facets.
  std::ostringstream stl;
  stl << "solid t\n";
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : faces) {
    stl << " facet normal 0 0 0\n  outer loop\n";
    for (const int i : f) stl << "   vertex " << v[i][0] << " " << v[i][1] << " " << v[i][2] << "\n";
    stl << "  endloop\n endfacet\n";
  }
  stl << "endsolid t\n";
  const std::string path = dir.Write("t.stl", stl.str());
  const TriangleMesh mesh = LoadMeshFile(path, {0.5, 0.5, 2.0});
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_NEAR(BoundsOf(mesh).max.z(), 2.0, 1e-9);
  EXPECT_NEAR(BoundsOf(mesh).max.x(), 0.5, 1e-9);
  const auto error = [](const std::function<void()>& load) {
    try {
      load();
    } catch (const YamlError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // More triangles than allowed: refused with the count, naming the file.
  std::string e = error([&] { LoadMeshFile(path, Eigen::Vector3d::Ones(), 3); });
  EXPECT_NE(e.find("t.stl: 4 triangles, more than the 3"), std::string::npos) << e;
  e = error([&] { LoadMeshFile(dir.path() + "/missing.dae"); });
  EXPECT_NE(e.find("missing.dae: no such mesh file"), std::string::npos) << e;
  e = error([&] { LoadMeshFile(dir.Write("junk.dae", "not a mesh")); });
  EXPECT_NE(e.find("junk.dae: cannot read the mesh"), std::string::npos) << e;
}

TEST(MeshFileTest, AModelsColladaMeshHasTheBoundsGazeboGivesIt) {
  // The original S-AvE's desk_shared model, when SAVE_GAZEBO_DIR/models or a Gazebo model
  // path holds it; its box as Gazebo reports it: (-0.405, -0.705, 0.002) to (0.405, 0.705, 0.757).
  const char* gazebo = std::getenv("SAVE_GAZEBO_DIR");
  const char* model_path = std::getenv("GAZEBO_MODEL_PATH");
  std::string mesh_path;
  std::stringstream paths((gazebo ? std::string(gazebo) + "/models:" : "") + (model_path ? model_path : ""));
  for (std::string dir; std::getline(paths, dir, ':');) {
    const std::string candidate = dir + "/desk_shared/meshes/model.dae";
    if (!dir.empty() && std::filesystem::exists(candidate)) mesh_path = candidate;
  }
  if (mesh_path.empty()) GTEST_SKIP() << "no desk_shared model in SAVE_GAZEBO_DIR/models or on GAZEBO_MODEL_PATH";
  const Aabb3 box = BoundsOf(LoadMeshFile(mesh_path));
  EXPECT_NEAR(box.min.x(), -0.405, 0.002);
  EXPECT_NEAR(box.min.y(), -0.705, 0.002);
  EXPECT_NEAR(box.min.z(), 0.002, 0.002);
  EXPECT_NEAR(box.max.x(), 0.405, 0.002);
  EXPECT_NEAR(box.max.y(), 0.705, 0.002);
  EXPECT_NEAR(box.max.z(), 0.757, 0.002);
}

}  // namespace
}  // namespace save::sim
