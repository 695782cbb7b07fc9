// The Gazebo SDF world reader (sim/world/sdf_world.h) on a small world of our own
// (tests/data/sdf/small_room.world), on broken copies of it, and, when SAVE_GAZEBO_DIR
// names a copy of the original S-AvE's published worlds and models (worlds/, models/), on
// those.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "sim/truth/ground_truth.h"
#include "sim/world/bullet_world.h"
#include "sim/world/ray_caster.h"
#include "sim/truth/visibility_oracle.h"
#include "sim/world/sdf_world.h"
#include "sim/world/world_loader.h"
#include "sim/world/world_writer.h"
#include "sim_test_world.h"

namespace save::sim {
namespace {

namespace fs = std::filesystem;
using testing::TempWorldDir;

const std::string kSdfDir = std::string(SAVE_TEST_DATA_DIR) + "/sdf";
const std::string kSmallRoom = kSdfDir + "/small_room.world";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/* small_room.world with `from` replaced by `to`, written to `dir` with the crate model. */
std::string BrokenCopy(const TempWorldDir& dir, const std::string& from, const std::string& to, const std::string& name = "small_room") {
  std::string text = ReadText(kSmallRoom);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  fs::copy(kSdfDir + "/models", dir.path() + "/models", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return dir.Write(name + ".world", text);
}

std::string LoadError(const std::string& path, const WorldLoadOptions& options = {}) {
  try {
    LoadWorldFile(path, options);
  } catch (const YamlError& e) {
    return e.what();
  }
  return "";
}

const ObjectSpec& Named(const WorldSpec& world, const std::string& name) {
  for (const ObjectSpec& o : world.objects) {
    if (o.name == name) return o;
  }
  ADD_FAILURE() << "no object " << name;
  return world.objects.front();
}

TEST(SdfWorldTest, ReadsTheModelsOfASmallWorld) {
  const WorldSpec world = LoadWorldFile(kSmallRoom);
  EXPECT_EQ(world.name, "small_room");
  EXPECT_EQ(world.spawn.x, 0.0);
  EXPECT_EQ(world.spawn.yaw, 0.0);
  // The ground is the floor, the room is the building (named after the file), the rug has
  // no collision: five objects in the file's order.
  ASSERT_EQ(world.objects.size(), 5u);
  const std::vector<std::string> names = {"table_1", "crate", "board", "ball_2", "lamp"};
  const std::vector<std::string> classes = {"table", "crate", "board", "ball", "lamp"};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(world.objects[i].id, i + 1);
    EXPECT_EQ(world.objects[i].name, names[i]);
    EXPECT_EQ(world.objects[i].class_name, classes[i]);
  }
  ASSERT_EQ(world.notes.size(), 1u);
  EXPECT_NE(world.notes[0].find("'rug'"), std::string::npos) << world.notes[0];
  // Four walls, 12 triangles each.
  ASSERT_EQ(world.structure.size(), 1u);
  EXPECT_EQ(world.structure[0]->triangles.size(), 48u);
  // The floor: the walls' outside x -2.1..2.1, y -1.6..1.6, and 0.5 m margin, top at 0.
  EXPECT_NEAR(world.floor.centre_W.x() - world.floor.half_extents.x(), -2.6, 1e-12);
  EXPECT_NEAR(world.floor.centre_W.x() + world.floor.half_extents.x(), 2.6, 1e-12);
  EXPECT_NEAR(world.floor.centre_W.y() - world.floor.half_extents.y(), -2.1, 1e-12);
  EXPECT_NEAR(world.floor.centre_W.y() + world.floor.half_extents.y(), 2.1, 1e-12);
  EXPECT_NEAR(world.floor.centre_W.z() + world.floor.half_extents.z(), 0.0, 1e-12);
  const Aabb3 bounds = world.Bounds();
  EXPECT_NEAR(bounds.max.z(), 2.5, 1e-12);
}

TEST(SdfWorldTest, PosesNestAndTheStateBlockWins) {
  const WorldSpec world = LoadWorldFile(kSmallRoom);
  // table_1 at (1, 0.5) turned by pi/2: its top link 0.7 m up holds a 1.0 x 0.6 x 0.04 box,
  // an axis-aligned box part of the table's frame; its leg is an upright cylinder at the
  // leg link's (0.4, 0.25), 0.7 long around z = 0.35.
  const ObjectSpec& table = Named(world, "table_1");
  EXPECT_NEAR(table.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(table.pose.y, 0.5, 1e-12);
  EXPECT_NEAR(table.pose.yaw, 1.5707963267948966, 1e-12);
  ASSERT_EQ(table.model->parts.size(), 2u);
  const Part& top = table.model->parts[0];
  ASSERT_EQ(top.kind, Part::Kind::kBox);
  EXPECT_NEAR(top.box_min_M.x(), -0.5, 1e-12);
  EXPECT_NEAR(top.box_max_M.y(), 0.3, 1e-12);
  EXPECT_NEAR(top.box_min_M.z(), 0.68, 1e-12);
  EXPECT_NEAR(top.box_max_M.z(), 0.72, 1e-12);
  const Part& leg = table.model->parts[1];
  ASSERT_EQ(leg.kind, Part::Kind::kCylinder);
  EXPECT_NEAR(leg.centre_M.x(), 0.4, 1e-12);
  EXPECT_NEAR(leg.centre_M.y(), 0.25, 1e-12);
  EXPECT_NEAR(leg.radius_m, 0.03, 1e-12);
  EXPECT_NEAR(leg.z_min_m, 0.0, 1e-12);
  EXPECT_NEAR(leg.z_max_m, 0.7, 1e-12);
  // Turned by pi/2 the top spans x 1 -/+ 0.3 and y 0.5 -/+ 0.5 in W.
  const Aabb3 table_box = ObjectBoundsW(table);
  EXPECT_NEAR(table_box.min.x(), 0.7, 1e-9);
  EXPECT_NEAR(table_box.max.y(), 1.0, 1e-9);

  // The crate's pose comes from <state> (-1.2, 0.8, yaw 0.5), not from its <pose>.
  const ObjectSpec& crate = Named(world, "crate");
  EXPECT_NEAR(crate.pose.x, -1.2, 1e-12);
  EXPECT_NEAR(crate.pose.y, 0.8, 1e-12);
  EXPECT_NEAR(crate.pose.yaw, 0.5, 1e-12);
  // Its 0.4 m mesh turned by 0.5 rad: half width 0.2 (cos 0.5 + sin 0.5) = 0.27141 (to
  // assimp's float precision).
  const Aabb3 crate_box = ObjectBoundsW(crate);
  EXPECT_NEAR(crate_box.max.x() - crate.pose.x, 0.2 * (std::cos(0.5) + std::sin(0.5)), 1e-6);
  EXPECT_NEAR(crate_box.max.z(), 0.4, 1e-6);

  // The lamp's shade: a nested model 1 m up, an upright cylinder 0.9..1.1.
  const ObjectSpec& lamp = Named(world, "lamp");
  ASSERT_EQ(lamp.model->parts.size(), 2u);
  EXPECT_EQ(lamp.model->parts[1].kind, Part::Kind::kCylinder);
  EXPECT_NEAR(lamp.model->parts[1].z_min_m, 0.9, 1e-12);
  EXPECT_NEAR(lamp.model->parts[1].z_max_m, 1.1, 1e-12);
  EXPECT_NEAR(lamp.model->parts[0].z_min_m, 0.0, 1e-12);
}

TEST(SdfWorldTest, ATiltedBoxBecomesItsTrianglesAndASphereKeepsItsRadius) {
  const WorldSpec world = LoadWorldFile(kSmallRoom);
  // The board (0.5 x 0.02 x 0.3) leans by 0.3 rad about x; the object keeps position and
  // yaw 0, the tilt goes into the part: its y half extent is 0.01 cos 0.3 + 0.15 sin 0.3,
  // its z half extent 0.01 sin 0.3 + 0.15 cos 0.3, about z = 0.3.
  const ObjectSpec& board = Named(world, "board");
  EXPECT_NEAR(board.pose.z, 0.3, 1e-12);
  EXPECT_NEAR(board.pose.yaw, 0.0, 1e-12);
  ASSERT_EQ(board.model->parts.size(), 1u);
  EXPECT_EQ(board.model->parts[0].kind, Part::Kind::kMesh);
  EXPECT_EQ(board.model->parts[0].mesh->triangles.size(), 12u);
  const Aabb3 b = ObjectBoundsW(board);
  EXPECT_NEAR(b.max.y() - (-1.0), 0.01 * std::cos(0.3) + 0.15 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(b.max.z() - 0.3, 0.01 * std::sin(0.3) + 0.15 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(b.max.x(), 0.25, 1e-12);
  // Every vertex of the ball's tessellation lies on its sphere.
  const ObjectSpec& ball = Named(world, "ball_2");
  for (const Eigen::Vector3d& v : ball.model->parts[0].mesh->vertices) ASSERT_NEAR(v.norm(), 0.1, 1e-12);
}

TEST(SdfWorldTest, TheBuildingIsRenderedCollidedWithAndPartOfTheTruth) {
  const WorldSpec world = LoadWorldFile(kSmallRoom);
  // A ray from the room's centre along +x meets the east wall's inner face at x = 2.
  const Scene scene(world);
  const RayHit hit = scene.Cast(Eigen::Vector3f(0.0f, 0.0f, 1.5f), Eigen::Vector3f(1.0f, 0.0f, 0.0f), 10.0f);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.instance_id, 0u);
  EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
  // A robot whose disc crosses the west wall touches the structure (instance 0); at the
  // centre it touches nothing.
  const BulletWorld bullet(world, world.robot);
  EXPECT_EQ(bullet.FootprintContact(Pose2D{0.0, 0.0, 0.0}), -1);
  EXPECT_EQ(bullet.FootprintContact(Pose2D{-2.0, 0.0, 0.0}), 0);
  // The truth includes the walls' voxels: the east wall's inner face at x = 2 lies on a
  // voxel boundary, so its voxel is the one of x 1.95..2.0 or of 2.0..2.05; the air in the
  // room's middle has none.
  const std::vector<VoxelKey> truth = WorldSurfaceVoxels(world, 0.05);
  const KeyMath keys(0.05);
  const auto in_truth = [&](double x) {
    VoxelKey k;
    EXPECT_TRUE(keys.ToKey(x, 0.01, 1.51, &k));
    return std::binary_search(truth.begin(), truth.end(), k);
  };
  EXPECT_TRUE(in_truth(1.99) || in_truth(2.01));
  EXPECT_FALSE(in_truth(0.0));
}

TEST(SdfWorldTest, AClassListNamesTheObjectsAndTheRestIsStructure) {
  TempWorldDir dir("sdf_classes");
  const std::string path = BrokenCopy(dir, "<world name=\"default\">", "<world name=\"default\">", "office");
  // The original's object_locations.yaml: keys are the instances' names with a common
  // prefix ("office_"), the class is `model`; "ignore_" hides one.
  dir.Write("office_object_locations.yaml",
            "office_table_1: {model: desk, position: [1, 0.5, 0]}\n"
            "office_crate: {model: crate, position: [-1.2, 0.8, 0]}\n"
            "ignore_office_board: {model: board}\n"
            "office_missing_thing: {model: chair}\n");
  const WorldSpec world = LoadWorldFile(path);
  ASSERT_EQ(world.objects.size(), 2u);
  EXPECT_EQ(world.objects[0].name, "office_table_1");
  EXPECT_EQ(world.objects[0].class_name, "desk");
  EXPECT_EQ(world.objects[1].name, "office_crate");
  // Not named: small_room (no longer named after the file), ball_2 and lamp are structure.
  const std::string notes = [&] {
    std::string all;
    for (const std::string& n : world.notes) all += n + "\n";
    return all;
  }();
  EXPECT_NE(notes.find("'board'"), std::string::npos) << notes;
  EXPECT_NE(notes.find("office_missing_thing"), std::string::npos) << notes;
  EXPECT_NE(notes.find("structure (seen, collided with, not scored): small_room, ball_2, lamp"), std::string::npos) << notes;
  EXPECT_EQ(world.structure.size(), 3u);
  // The scan counts the same objects without reading a mesh, and skips the class list.
  std::vector<std::string> errors;
  const std::vector<WorldEntry> entries = ScanWorlds(dir.path(), &errors);
  ASSERT_EQ(entries.size(), 1u) << (errors.empty() ? "" : errors[0]);
  EXPECT_EQ(entries[0].name, "office");
  EXPECT_EQ(entries[0].num_objects, 2u);
  EXPECT_TRUE(errors.empty());
  // A class map turns the classes that come from a model's name into ontology classes.
  WorldLoadOptions options;
  options.class_map = dir.Write("classes.yaml", "models: {desk: writing_desk, crate: box}\n");
  const WorldSpec mapped = LoadWorldFile(path, options);
  EXPECT_EQ(mapped.objects[0].class_name, "writing_desk");
  EXPECT_EQ(mapped.objects[1].class_name, "box");
  EXPECT_EQ(LoadWorldFile(kSmallRoom, options).objects[1].class_name, "box");   // the default rule's crate
  WorldLoadOptions bad;
  bad.class_map = dir.Write("bad_classes.yaml", "crate: box\n");
  EXPECT_NE(LoadError(path, bad).find("bad_classes.yaml:1"), std::string::npos) << LoadError(path, bad);
  // With "*": ignore the models it does not name are left out instead; "structure" keeps
  // one as the building.
  dir.Write("office_object_locations.yaml",
            "office_table_1: desk\n"
            "office_ball_2: ball\n"
            "small_room: structure\n"
            "'*': ignore\n");
  const WorldSpec only = LoadWorldFile(path, options);
  ASSERT_EQ(only.objects.size(), 2u);
  EXPECT_EQ(only.objects[0].class_name, "desk");   // named in the list as it is: no map
  EXPECT_EQ(only.objects[1].name, "office_ball_2");
  EXPECT_EQ(only.structure.size(), 1u);
  EXPECT_EQ(only.structure[0]->triangles.size(), 48u);
  size_t left_out = 0;
  for (const std::string& n : only.notes) left_out += n.find("does not name it ('*': ignore)") != std::string::npos;
  EXPECT_EQ(left_out, 3u);   // crate, board, lamp
}

TEST(SdfWorldTest, AMissingMeshIsAnErrorNamingItOrItsStandInBox) {
  TempWorldDir dir("sdf_missing");
  const std::string path =
      BrokenCopy(dir, "model://crate/meshes/crate.obj</uri></mesh></geometry></visual>", "model://crate/meshes/gone.dae</uri></mesh></geometry></visual>");
  const std::string error = LoadError(path);
  // The file, the line, the model, link and visual, the URI and the file looked for.
  EXPECT_TRUE(std::regex_search(error, std::regex("small_room\\.world:[0-9]+: model 'crate' link 'link' visual 'visual': mesh "
                                                  "'model://crate/meshes/gone\\.dae': the file .*/models/crate/meshes/gone\\.dae is missing")))
      << error;
  EXPECT_NE(error.find("--stand-in-boxes"), std::string::npos) << error;
  // With a box for the crate model, the box stands in, and a note says so.
  WorldLoadOptions options;
  options.stand_in_boxes = dir.Write("boxes.csv", "model,min_x,min_y,min_z,max_x,max_y,max_z,note\ncrate,-0.3,-0.2,0,0.3,0.2,0.5,\n");
  const WorldSpec world = LoadWorldFile(path, options);
  const ObjectSpec& crate = Named(world, "crate");
  ASSERT_EQ(crate.model->parts.size(), 1u);
  EXPECT_EQ(crate.model->parts[0].kind, Part::Kind::kBox);
  EXPECT_NEAR(crate.model->parts[0].box_max_M.x(), 0.3, 1e-12);
  EXPECT_NEAR(crate.model->parts[0].box_max_M.z(), 0.5, 1e-12);
  bool noted = false;
  for (const std::string& n : world.notes) noted |= n.find("stand-in box for the missing mesh") != std::string::npos;
  EXPECT_TRUE(noted);
  // A stand-in file without that model says so.
  options.stand_in_boxes = dir.Write("other.csv", "chair,-0.3,-0.2,0,0.3,0.2,0.5\n");
  EXPECT_NE(LoadError(path, options).find("has no box for 'crate'"), std::string::npos) << LoadError(path, options);
  // A malformed row is refused with its line.
  options.stand_in_boxes = dir.Write("bad.csv", "model,min_x\ncrate,1,2,3\n");
  EXPECT_NE(LoadError(path, options).find("bad.csv:2:"), std::string::npos) << LoadError(path, options);
}

TEST(SdfWorldTest, BadReferencesAndGeometriesAreClearErrors) {
  TempWorldDir dir("sdf_bad");
  // A model no directory of the model path has.
  std::string error = LoadError(BrokenCopy(dir, "model://crate/meshes/crate.obj</uri></mesh></geometry></visual>",
                                           "model://nowhere/meshes/x.dae</uri></mesh></geometry></visual>"));
  EXPECT_NE(error.find("no model 'nowhere' on the model path (searched "), std::string::npos) << error;
  EXPECT_NE(error.find("GAZEBO_MODEL_PATH"), std::string::npos) << error;
  // A URI scheme the reader cannot fetch.
  error = LoadError(BrokenCopy(dir, "model://crate/meshes/crate.obj</uri></mesh></geometry></visual>",
                               "http://example.invalid/x.dae</uri></mesh></geometry></visual>"));
  EXPECT_NE(error.find("only model://, file:// and plain paths are supported"), std::string::npos) << error;
  // A capsule.
  error = LoadError(BrokenCopy(dir, "<visual name=\"visual\"><geometry><sphere><radius>0.1</radius></sphere></geometry></visual>",
                               "<visual name=\"visual\"><geometry><capsule><radius>0.1</radius><length>0.2</length></capsule></geometry></visual>"));
  EXPECT_TRUE(std::regex_search(error, std::regex("small_room\\.world:[0-9]+: model 'ball_2' link 'link' visual 'visual': geometry 'capsule' is not supported")))
      << error;
  // Not XML.
  error = LoadError(dir.Write("small_room.world", "<sdf version='1.6'><world name='w'><model"));
  EXPECT_NE(error.find("small_room.world: not a valid SDF world"), std::string::npos) << error;
  // A model file is not a world.
  error = LoadError(dir.Write("small_room.world", "<?xml version='1.0'?><sdf version='1.6'><model name='m'><link name='l'/></model></sdf>"));
  EXPECT_NE(error.find("no <world>"), std::string::npos) << error;
  // A scaled model in <state>.
  error = LoadError(BrokenCopy(dir, "<scale>1 1 1</scale>", "<scale>2 1 1</scale>"));
  EXPECT_NE(error.find("<state> model 'crate': a scale other than 1 is not supported"), std::string::npos) << error;
  // A missing file.
  EXPECT_NE(LoadError(dir.path() + "/none.world").find("no such world file"), std::string::npos);
}

TEST(SdfWorldTest, StatePosesOfLinksWinAndAModelWithoutOneKeepsItsOwn) {
  TempWorldDir dir("sdf_state");
  // The crate's link saved 0.25 m above its model: its mesh spans z 0.25..0.65.
  std::string path = BrokenCopy(dir, "<link name=\"link\"><pose>-1.2 0.8 0 0 0 0.5</pose></link>",
                                "<link name=\"link\"><pose>-1.2 0.8 0.25 0 0 0.5</pose></link>");
  const WorldSpec lifted_world = LoadWorldFile(path);
  const ObjectSpec& lifted = Named(lifted_world, "crate");
  EXPECT_NEAR(lifted.pose.z, 0.0, 1e-12);
  EXPECT_NEAR(ObjectBoundsW(lifted).min.z(), 0.25, 1e-6);
  EXPECT_NEAR(ObjectBoundsW(lifted).max.z(), 0.65, 1e-6);
  // A <state> model without a <pose> (and its link without one): the model's own pose.
  path = BrokenCopy(dir, "<pose>-1.2 0.8 0 0 0 0.5</pose>\n        <scale>1 1 1</scale>\n        <link name=\"link\"><pose>-1.2 0.8 0 0 0 0.5</pose></link>",
                    "<scale>1 1 1</scale>\n        <link name=\"link\"></link>");
  const WorldSpec own_world = LoadWorldFile(path);
  const ObjectSpec& own = Named(own_world, "crate");
  EXPECT_NEAR(own.pose.x, -1.0, 1e-12);
  EXPECT_NEAR(own.pose.y, -1.0, 1e-12);
  EXPECT_NEAR(own.pose.yaw, 0.0, 1e-12);
}

TEST(SdfWorldTest, AStandInIsTheModelsBoxInTheModelsFrameOnce) {
  TempWorldDir dir("sdf_stand_in");
  // Two missing meshes on a link 0.5 m up, one of them 0.2 m further up: the stand-in is
  // still the model's one box, in the model's frame, z 0..0.4.
  const std::string path = dir.Write("two.world", R"(<?xml version="1.0"?><sdf version="1.6"><world name="default">
    <model name="crate_1"><static>true</static><pose>1 0 0 0 0 0</pose>
      <link name="l"><pose>0 0 0.5 0 0 0</pose>
        <collision name="c"><geometry><box><size>0.1 0.1 0.1</size></box></geometry></collision>
        <visual name="a"><geometry><mesh><uri>model://crate/meshes/a.dae</uri></mesh></geometry></visual>
        <visual name="b"><pose>0 0 0.2 0 0 0</pose><geometry><mesh><uri>model://crate/meshes/b.dae</uri><scale>2 2 2</scale></mesh></geometry></visual>
      </link></model></world></sdf>)");
  fs::create_directories(dir.path() + "/models/crate/meshes");
  WorldLoadOptions options;
  options.stand_in_boxes = dir.Write("boxes.csv", "crate,-0.2,-0.2,0,0.2,0.2,0.4\n");
  const WorldSpec world = LoadWorldFile(path, options);
  ASSERT_EQ(world.objects.size(), 1u);
  const ObjectSpec& crate = world.objects[0];
  ASSERT_EQ(crate.model->parts.size(), 1u);
  EXPECT_EQ(crate.model->parts[0].kind, Part::Kind::kBox);
  EXPECT_NEAR(crate.model->parts[0].box_min_M.z(), 0.0, 1e-12);
  EXPECT_NEAR(crate.model->parts[0].box_max_M.z(), 0.4, 1e-12);
  EXPECT_NEAR(crate.model->parts[0].box_max_M.x(), 0.2, 1e-12);
}

TEST(SdfWorldTest, HostileFilesAreErrorsNotCrashes) {
  TempWorldDir dir("sdf_hostile");
  // A class list whose key is a list.
  const std::string path = BrokenCopy(dir, "<world name=\"default\">", "<world name=\"default\">", "hostile");
  dir.Write("hostile.classes.yaml", "? [a, b]\n: chair\n");
  EXPECT_NE(LoadError(path).find("hostile.classes.yaml:1"), std::string::npos) << LoadError(path);
  std::vector<std::string> errors;
  EXPECT_TRUE(ScanWorlds(dir.path(), &errors).empty());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("an instance name must be a plain name"), std::string::npos) << errors[0];
  fs::remove(dir.path() + "/hostile.classes.yaml");
  // An include of a name too long for the file system, and one that is nowhere.
  const std::string include = dir.Write("inc.world", "<?xml version='1.0'?><sdf version='1.6'><world name='w'><include><uri>model://" +
                                                         std::string(300, 'a') + "</uri></include></world></sdf>");
  EXPECT_NE(LoadError(include), "");
  // An include inside an included model that is nowhere: sdformat only prints it.
  fs::create_directories(dir.path() + "/models/outer");
  dir.Write("models/outer/model.sdf", "<?xml version='1.0'?><sdf version='1.6'><model name='outer'><include><uri>model://nothere</uri>"
                                      "</include><link name='l'><collision name='c'><geometry><box><size>1 1 1</size></box></geometry>"
                                      "</collision></link></model></sdf>");
  dir.Write("models/outer/model.config", "<?xml version='1.0'?><model><name>outer</name><sdf version='1.6'>model.sdf</sdf></model>");
  const std::string nested = dir.Write("nested.world", "<?xml version='1.0'?><sdf version='1.6'><world name='w'><include>"
                                                       "<uri>model://outer</uri></include></world></sdf>");
  EXPECT_NE(LoadError(nested).find("<include> 'model://nothere' is not on the model path"), std::string::npos) << LoadError(nested);
  // A mesh with a vertex that is not a number (it would index out of the ray caster's bins).
  {
    TempWorldDir nan_dir("sdf_nan");
    const std::string world = BrokenCopy(nan_dir, "<world name=\"default\">", "<world name=\"default\">");
    const std::string obj = nan_dir.path() + "/models/crate/meshes/crate.obj";
    std::string text = ReadText(obj);
    text.replace(text.find("v -0.2 -0.2 0.0"), 15, "v nan -0.2 0.0");
    std::ofstream(obj) << text;
    EXPECT_NE(LoadError(world).find("is not finite"), std::string::npos) << LoadError(world);
  }
  // A model 10 km out.
  const std::string far = BrokenCopy(dir, "<pose>0.5 -0.8 0.1 0 0 0</pose>", "<pose>10000 -0.8 0.1 0 0 0</pose>", "far");
  EXPECT_NE(LoadError(far).find("a world must lie within 1000 m"), std::string::npos) << LoadError(far);
}

TEST(SdfWorldTest, TheGroundPlaneIsTheFloorAtZeroAndUnboundedWithoutASize) {
  TempWorldDir dir("sdf_ground");
  // Without <size> the plane is infinite: the floor is the world's extent and margin.
  std::string path = BrokenCopy(dir, "<plane><normal>0 0 1</normal><size>100 100</size></plane></geometry></collision>",
                                "<plane><normal>0 0 1</normal></plane></geometry></collision>");
  path = BrokenCopy(dir, "<plane><normal>0 0 1</normal><size>100 100</size></plane></geometry></visual>",
                    "<plane><normal>0 0 1</normal></plane></geometry></visual>");
  WorldSpec world = LoadWorldFile(path);
  EXPECT_NEAR(world.floor.centre_W.x() + world.floor.half_extents.x(), 2.6, 1e-12);
  // A small plane clips it.
  path = BrokenCopy(dir, "<size>100 100</size></plane></geometry></visual>", "<size>2 2</size></plane></geometry></visual>");
  world = LoadWorldFile(path);
  EXPECT_NEAR(world.floor.centre_W.x() + world.floor.half_extents.x(), 1.0, 1e-12);
  // A plane off z = 0 is refused.
  path = BrokenCopy(dir, "<model name=\"ground_plane\">\n      <static>true</static>", "<model name=\"ground_plane\">\n      <static>true</static><pose>0 0 0.3 0 0 0</pose>");
  EXPECT_NE(LoadError(path).find("the ground plane must lie at z = 0"), std::string::npos) << LoadError(path);
}

TEST(SdfWorldTest, AWorldIsFoundByItsNameAloneAndTwoFilesOfOneNameAreAnError) {
  TempWorldDir dir("sdf_find");
  std::string error;
  const std::string world = dir.Write("office.world", ReadText(kSmallRoom));
  dir.Write("office_object_locations.yaml", "a: b\n");
  EXPECT_EQ(FindWorldFile(dir.path(), "office", &error), world);
  EXPECT_EQ(error, "");
  EXPECT_EQ(FindWorldFile(dir.path(), "office_object_locations", &error), "");   // a class list
  EXPECT_EQ(FindWorldFile(dir.path(), "../office", &error), "");
  EXPECT_EQ(FindWorldFile(dir.path(), "atlantis", &error), "");
  dir.Write("office.yaml", "name: office\n");
  EXPECT_EQ(FindWorldFile(dir.path(), "office", &error), "");
  EXPECT_NE(error.find("two files of world 'office'"), std::string::npos) << error;
  // ListWorlds sees the same: neither file is a world until one is renamed.
  std::vector<std::string> errors;
  EXPECT_TRUE(ScanWorlds(dir.path(), &errors).empty());
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("has the name 'office' too"), std::string::npos) << errors[0];
}

TEST(SdfWorldTest, TheModelPathFindsModelsElsewhere) {
  TempWorldDir dir("sdf_path");
  // The world alone, its models in a directory of their own.
  const std::string path = dir.Write("small_room.world", ReadText(kSmallRoom));
  EXPECT_NE(LoadError(path).find("no model 'crate' on the model path"), std::string::npos);
  WorldLoadOptions options;
  options.model_path = {kSdfDir + "/models"};
  EXPECT_EQ(LoadError(path, options), "");
  // And so does GAZEBO_MODEL_PATH, as Gazebo's users set it.
  const char* saved = std::getenv("GAZEBO_MODEL_PATH");
  const std::string restore = saved ? saved : "";
  ::setenv("GAZEBO_MODEL_PATH", ("/nonexistent:" + kSdfDir + "/models").c_str(), 1);
  EXPECT_EQ(LoadError(path), "");
  if (saved) {
    ::setenv("GAZEBO_MODEL_PATH", restore.c_str(), 1);
  } else {
    ::unsetenv("GAZEBO_MODEL_PATH");
  }
}

TEST(SdfWorldTest, ConvertingToYamlGivesTheSameGeometry) {
  TempWorldDir dir("sdf_convert");
  const WorldSpec world = LoadWorldFile(kSmallRoom);
  const std::string out = dir.path() + "/converted.yaml";
  WriteYamlWorld(world, out);
  // Written once, not over itself.
  try {
    WriteYamlWorld(world, out);
    ADD_FAILURE() << "overwrote " << out;
  } catch (const YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("exists (--force replaces it)"), std::string::npos) << e.what();
  }
  const WorldSpec back = LoadWorldFile(out);
  EXPECT_EQ(back.name, "converted");
  ASSERT_EQ(back.objects.size(), world.objects.size());
  for (size_t i = 0; i < world.objects.size(); ++i) {
    EXPECT_EQ(back.objects[i].name, world.objects[i].name);
    EXPECT_EQ(back.objects[i].class_name, world.objects[i].class_name);
  }
  // Every primitive the camera sees is the same, to the bit.
  const std::vector<ScenePrimitive> a = WorldPrimitives(world), b = WorldPrimitives(back);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].kind, b[i].kind) << i;
    ASSERT_EQ(a[i].instance_id, b[i].instance_id) << i;
    ASSERT_EQ(a[i].a, b[i].a) << i;
    ASSERT_EQ(a[i].b, b[i].b) << i;
    ASSERT_EQ(a[i].c, b[i].c) << i;
  }
  EXPECT_EQ(VisibilityFingerprint(world, 0.05, {}), VisibilityFingerprint(back, 0.05, {}));
  // The building's meshes have a directory of their own; next to a Gazebo world of the
  // same name the YAML world is refused (the simulator could serve only one of them).
  EXPECT_TRUE(fs::is_regular_file(dir.path() + "/converted_models/building/0.obj"));
  dir.Write("clash.world", "");
  try {
    WriteYamlWorld(world, dir.path() + "/clash.yaml");
    ADD_FAILURE() << "wrote beside clash.world";
  } catch (const YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("a world of the same name in the same directory"), std::string::npos) << e.what();
  }
}

TEST(SdfWorldTest, ModelsOfOneNameAndOtherPartsGetNamesNoModelHas) {
  TempWorldDir dir("sdf_variants");
  // chair (one box), a second chair of other size, and a model really named chair_v2.
  const auto chair = [](double size, const std::string& name) {
    auto spec = std::make_shared<ModelSpec>();
    spec->name = name;
    spec->class_name = "chair";
    Part p;
    p.box_min_M = Eigen::Vector3d::Zero();
    p.box_max_M = Eigen::Vector3d::Constant(size);
    spec->parts.push_back(p);
    spec->reference_box_M.Extend(p.BoundsM());
    return spec;
  };
  WorldSpec world = LoadWorldFile(kSmallRoom);
  world.objects.clear();
  const std::vector<std::pair<std::string, std::shared_ptr<ModelSpec>>> models = {
      {"a", chair(0.5, "chair")}, {"b", chair(0.7, "chair")}, {"c", chair(0.9, "chair_v2")}, {"d", chair(0.5, "chair")}};
  uint32_t id = 1;
  for (const auto& [name, model] : models) {
    ObjectSpec o;
    o.id = id;
    o.name = name;
    o.class_name = "chair";
    o.model = model;
    o.pose = {double(id++), 0.0, 0.0, 0.0};
    world.objects.push_back(o);
  }
  WriteYamlWorld(world, dir.path() + "/chairs.yaml");
  const WorldSpec back = LoadWorldFile(dir.path() + "/chairs.yaml");
  ASSERT_EQ(back.objects.size(), 4u);
  EXPECT_EQ(back.objects[0].model->name, "chair");
  EXPECT_EQ(back.objects[1].model->name, "chair_v3");   // chair_v2 is taken by a model of its own
  EXPECT_EQ(back.objects[2].model->name, "chair_v2");
  EXPECT_EQ(back.objects[3].model->name, "chair");      // the same parts as a's
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(back.objects[i].model->parts[0].box_max_M, world.objects[i].model->parts[0].box_max_M) << i;
}

/* The original S-AvE's published worlds, when SAVE_GAZEBO_DIR holds them. */
std::string GazeboDir() {
  const char* dir = std::getenv("SAVE_GAZEBO_DIR");
  if (dir == nullptr || !fs::is_directory(std::string(dir) + "/worlds") || !fs::is_directory(std::string(dir) + "/models")) return "";
  return dir;
}

TEST(SdfWorldTest, TheOriginalWorldsLoadWithTheirMeshes) {
  const std::string gazebo = GazeboDir();
  if (gazebo.empty()) GTEST_SKIP() << "SAVE_GAZEBO_DIR does not name the original's worlds/ and models/";
  WorldLoadOptions options;
  options.stand_in_boxes = std::string(SAVE_TEST_DATA_DIR) + "/model_bounding_boxes.csv";
  // Objects by the class lists beside the worlds; the buildings as their walls meshes.
  const std::vector<std::pair<std::string, size_t>> worlds = {{"prof_office", 12}, {"rococolab", 32}, {"phd_office", 42}, {"apartment_4", 18}};
  for (const auto& [name, objects] : worlds) {
    const WorldSpec world = LoadWorldFile(gazebo + "/worlds/" + name + ".world", options);
    EXPECT_EQ(world.objects.size(), objects) << name;
    EXPECT_FALSE(world.structure.empty()) << name;
    for (const ObjectSpec& o : world.objects) {
      EXPECT_EQ(o.name.rfind(name + "_", 0), 0u) << o.name;
      EXPECT_FALSE(o.model->parts.empty()) << o.name;
    }
  }
  // prof_office is complete: no stand-in, and its floor is the walls' extent with 0.5 m.
  const WorldSpec prof = LoadWorldFile(gazebo + "/worlds/prof_office.world");
  EXPECT_NEAR(prof.floor.centre_W.x() - prof.floor.half_extents.x(), -1.657, 0.001);
  EXPECT_NEAR(prof.floor.centre_W.y() + prof.floor.half_extents.y(), 1.631, 0.001);
  // The monitor stands where <state> puts it, on the desk, not at its <pose>.
  const ObjectSpec& monitor = Named(prof, "prof_office_monitor_pc");
  EXPECT_NEAR(monitor.pose.x, 5.12563, 1e-5);
  EXPECT_NEAR(monitor.pose.z, 0.773475, 1e-6);
  // Without stand-ins, phd_office names its missing microwave mesh.
  const std::string error = LoadError(gazebo + "/worlds/phd_office.world");
  EXPECT_NE(error.find("model 'microwave'"), std::string::npos) << error;
  EXPECT_NE(error.find("microwave/meshes/model.dae is missing"), std::string::npos) << error;
}

}  // namespace
}  // namespace save::sim
