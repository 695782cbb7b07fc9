// The six shipped worlds: they load, hold every object of the reference table at its
// pose, their models fill their reference boxes, nothing interpenetrates, and the robot
// can stand at the spawn.
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "sim/world/bullet_world.h"
#include "sim/world/world_loader.h"

namespace save::sim {
namespace {

struct ReferenceObject {
  std::string world, name, model;
  double x, y, z, yaw;
};

std::vector<ReferenceObject> ReadReference() {
  std::ifstream in(std::string(SAVE_TEST_DATA_DIR) + "/world_objects.csv");
  std::vector<ReferenceObject> rows;
  std::string line;
  std::getline(in, line);   // header
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    ReferenceObject r;
    std::string cell;
    std::getline(fields, r.world, ',');
    std::getline(fields, r.name, ',');
    std::getline(fields, r.model, ',');
    for (double* v : {&r.x, &r.y, &r.z, &r.yaw}) {
      std::getline(fields, cell, ',');
      *v = std::stod(cell);
    }
    rows.push_back(r);
  }
  return rows;
}

WorldSpec Load(const std::string& name) { return LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/" + name + ".yaml"); }

class WorldsTest : public ::testing::TestWithParam<std::pair<std::string, size_t>> {};

TEST_P(WorldsTest, MatchesTheReferenceTable) {
  const auto& [name, count] = GetParam();
  const WorldSpec world = Load(name);
  ASSERT_EQ(world.objects.size(), count);
  std::vector<ReferenceObject> expected;
  for (const auto& r : ReadReference()) {
    if (r.world == name) expected.push_back(r);
  }
  if (name == "unit_room") return;   // not in the table
  ASSERT_EQ(expected.size(), count);
  for (size_t i = 0; i < count; ++i) {
    const ObjectSpec& o = world.objects[i];
    EXPECT_EQ(o.id, i + 1);
    EXPECT_EQ(o.name, expected[i].name);
    EXPECT_EQ(o.model->name, expected[i].model);
    EXPECT_DOUBLE_EQ(o.pose.x, expected[i].x) << o.name;
    EXPECT_DOUBLE_EQ(o.pose.y, expected[i].y) << o.name;
    EXPECT_DOUBLE_EQ(o.pose.z, expected[i].z) << o.name;
    EXPECT_DOUBLE_EQ(o.pose.yaw, expected[i].yaw) << o.name;
    // Plain class names: no environment prefix, no model suffix.
    EXPECT_EQ(o.class_name.find(name), std::string::npos) << o.class_name;
  }
}

TEST_P(WorldsTest, ModelsFillTheirReferenceBoxesWithinTwoCentimetres) {
  const WorldSpec world = Load(GetParam().first);
  for (const ObjectSpec& o : world.objects) {
    Aabb3 parts;
    for (const Part& p : o.model->parts) parts.Extend(p.BoundsM());
    const Aabb3& ref = o.model->reference_box_M;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(parts.min[k], ref.min[k], 0.02) << o.model->name << " axis " << k;
      EXPECT_NEAR(parts.max[k], ref.max[k], 0.02) << o.model->name << " axis " << k;
    }
  }
}

TEST_P(WorldsTest, NothingInterpenetratesAndTheSpawnIsFree) {
  const WorldSpec world = Load(GetParam().first);
  const BulletWorld bullet(world, world.robot);
  for (const auto& [a, b] : bullet.Penetrations(1e-3)) {
    ADD_FAILURE() << GetParam().first << ": " << (a == 0 ? std::string("a wall") : world.FindObject(a)->name)
                  << " penetrates " << world.FindObject(b)->name;
  }
  EXPECT_EQ(bullet.FootprintContact(world.spawn), -1);
  EXPECT_EQ(world.spawn.x, 0.0);
  EXPECT_EQ(world.spawn.y, 0.0);
  EXPECT_EQ(world.spawn.yaw, 0.0);
}

TEST(WorldsReferenceTest, ModelBoxesAreTheReferenceBoxes) {
  std::ifstream in(std::string(SAVE_TEST_DATA_DIR) + "/model_bounding_boxes.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::vector<double>> boxes;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string model, cell;
    std::getline(fields, model, ',');
    std::vector<double> v;
    for (int i = 0; i < 6 && std::getline(fields, cell, ','); ++i) v.push_back(std::stod(cell));
    boxes[model] = v;
  }
  for (const char* world : {"test_apartment_2", "prof_office", "rococolab", "phd_office", "apartment_4"}) {
    for (const ObjectSpec& o : Load(world).objects) {
      const auto& b = boxes.at(o.model->name);
      const Aabb3& ref = o.model->reference_box_M;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(ref.min[k], b[k], 1e-9) << o.model->name;
        EXPECT_NEAR(ref.max[k], b[3 + k], 1e-9) << o.model->name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, WorldsTest,
                         ::testing::Values(std::make_pair(std::string("test_apartment_2"), size_t{7}),
                                           std::make_pair(std::string("prof_office"), size_t{12}),
                                           std::make_pair(std::string("rococolab"), size_t{17}),
                                           std::make_pair(std::string("phd_office"), size_t{18}),
                                           std::make_pair(std::string("apartment_4"), size_t{18}),
                                           std::make_pair(std::string("unit_room"), size_t{3})),
                         [](const auto& test_info) { return test_info.param.first; });

}  // namespace
}  // namespace save::sim
