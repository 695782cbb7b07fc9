#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "sim/sensors/depth_camera.h"
#include "sim/sensors/laser_scanner.h"
#include "sim/truth/ground_truth.h"
#include "sim/world/bullet_world.h"
#include "sim/world/world_loader.h"
#include "sim_test_world.h"

namespace save::sim {
namespace {

class CubeRoomTest : public ::testing::Test {
 protected:
  CubeRoomTest() : dir_("sensors"), world_(LoadWorldFile(testing::WriteCubeRoom(dir_))), scene_(world_) {}
  testing::TempWorldDir dir_;
  WorldSpec world_;
  Scene scene_;
};

TEST_F(CubeRoomTest, ACubeTwoMetresAheadGivesDepthTwoAndItsLabel) {
  const DepthCamera camera(CameraModel{});
  const DepthImage image = camera.Render(scene_, Pose2D{0, 0, 0}, nullptr);
  ASSERT_EQ(image.width, 640);
  // Pixel (319, 239) looks 0.5 px left and up of the axis, at the cube's face x = 2: the
  // depth along the optical axis is exactly 2.
  const size_t centre = 239 * 640 + 319;
  EXPECT_NEAR(image.depth_m[centre], 2.0, 1e-4);
  EXPECT_EQ(image.instance_ids[centre], 7u);
  // The bottom row looks down by atan(239.5 / f) with f = 320 / tan(30 deg) = 554.256 and
  // meets the floor, 0.6 m below, at a depth of 0.6 * f / 239.5 = 1.38854 m: label 0.
  const size_t bottom = 479 * 640 + 319;
  EXPECT_NEAR(image.depth_m[bottom], 0.6 * 554.2562 / 239.5, 1e-4);
  EXPECT_EQ(image.instance_ids[bottom], 0u);
  // The top row passes over the cube (top at z = 1) and meets the far wall's face at
  // x = 4.0: depth 4.0.
  const size_t top = 0 * 640 + 319;
  EXPECT_NEAR(image.depth_m[top], 4.0, 1e-4);
  EXPECT_EQ(image.instance_ids[top], 0u);
  EXPECT_EQ(image.no_return, 0u);   // a closed room: every ray hits something
  EXPECT_EQ(image.point_ids.size(), 640u * 480u);
}

TEST_F(CubeRoomTest, PointsLieOnTheSurfacesAndRaysBeyondRangeAreNoReturns) {
  CameraModel model;
  model.range_max_m = 3.0;   // the far wall (4 m) is out of range now
  const DepthCamera camera(model);
  const DepthImage image = camera.Render(scene_, Pose2D{0, 0, 0}, nullptr);
  EXPECT_GT(image.no_return, 0u);
  EXPECT_TRUE(std::isnan(image.depth_m[0 * 640 + 319]));
  size_t cube_points = 0, misses = 0;
  ASSERT_EQ(image.point_hit.size(), image.point_ids.size());
  for (size_t i = 0; i < image.point_ids.size(); ++i) {
    const Eigen::Vector3f p(image.xyz_W[3 * i], image.xyz_W[3 * i + 1], image.xyz_W[3 * i + 2]);
    const float range = (p - Eigen::Vector3f(0, 0, 0.6f)).norm();
    if (image.point_ids[i] == 7) {
      ++cube_points;
      EXPECT_NEAR(p.x(), 2.0f, 1e-4f);   // on the cube's near face
    }
    if (range > 3.0f / std::cos(0.6f)) {
      EXPECT_NEAR(range, 6.0f, 1e-3f);   // no-return: 2 x range_max
    }
    EXPECT_EQ(image.point_hit[i], range < 5.0f) << i;   // flagged as what it is
    misses += image.point_hit[i] == 0;
  }
  EXPECT_EQ(misses, image.no_return);
  EXPECT_GT(cube_points, 10000u);
}

TEST_F(CubeRoomTest, DepthNoiseIsSeededAndMovesPointsAlongTheirRays) {
  CameraModel model;
  model.depth_noise_stddev_m = 0.01;
  const DepthCamera camera(model);
  std::mt19937_64 rng_a(5), rng_b(5);
  const DepthImage a = camera.Render(scene_, Pose2D{0, 0, 0}, &rng_a);
  const DepthImage b = camera.Render(scene_, Pose2D{0, 0, 0}, &rng_b);
  EXPECT_EQ(a.xyz_W, b.xyz_W);   // same seed, same noise
  const DepthImage clean = DepthCamera(CameraModel{}).Render(scene_, Pose2D{0, 0, 0}, nullptr);
  double sum_sq = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.point_ids.size(); ++i) {
    if (a.point_ids[i] != 7) continue;
    const double dx = a.xyz_W[3 * i] - clean.xyz_W[3 * i];
    sum_sq += dx * dx;
    ++n;
  }
  // Along the centre rays x is almost the depth, so the spread of x is close to 0.01 m.
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.01, 0.002);
}

TEST_F(CubeRoomTest, SceneAndBulletAgreeOnEveryPixel) {
  const BulletWorld bullet(world_, RobotModel{});
  const DepthCamera camera(CameraModel{});
  const Pose2D pose{0.3, -0.4, 0.35};
  const DepthImage ours = camera.Render(scene_, pose, nullptr);
  const DepthImage theirs = camera.Render(bullet, pose, nullptr);
  size_t same = 0;
  for (size_t i = 0; i < ours.instance_ids.size(); ++i) {
    const bool both_nan = std::isnan(ours.depth_m[i]) && std::isnan(theirs.depth_m[i]);
    if (ours.instance_ids[i] == theirs.instance_ids[i] && (both_nan || std::abs(ours.depth_m[i] - theirs.depth_m[i]) < 1e-3f)) ++same;
  }
  EXPECT_GE(same, ours.instance_ids.size() * 9999 / 10000);
}

/* The whole scene behind an interface that is not a Scene: the camera cannot cull it. */
class WholeScene final : public RayCaster {
 public:
  explicit WholeScene(const Scene& scene) : scene_(scene) {}
  RayHit Cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) const override { return scene_.Cast(o, d, t_max); }
  bool thread_safe() const override { return true; }

 private:
  const Scene& scene_;
};

/* A model of class crate that is one box, [lo, hi] in its frame. */
std::shared_ptr<ModelSpec> CrateModel(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto model = std::make_shared<ModelSpec>();
  model->name = name;
  model->class_name = "crate";
  Part part;
  part.box_min_M = lo;
  part.box_max_M = hi;
  model->parts.push_back(part);
  return model;
}

/* 120 boxes along +x whose positions and sizes grow by 30 % each, over 13 orders of
   magnitude: the surface-area heuristic splits a few of the largest off per level. The
   hierarchy stays within the walks' 64-node stacks and every box is found. */
TEST(SceneHierarchyTest, BoxesOverThirteenOrdersOfMagnitudeAreAllFoundWithinTheStack) {
  WorldSpec world;
  const auto cube = CrateModel("cube", {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
  std::vector<std::pair<double, double>> placed;   // centre x, edge
  for (int i = 0; i < 120; ++i) {
    const double x = std::pow(1.3, i), edge = 0.1 * x;
    auto model = std::make_shared<ModelSpec>(*cube);
    model->parts[0].box_min_M *= edge;
    model->parts[0].box_max_M *= edge;
    ObjectSpec o;
    o.id = static_cast<uint32_t>(i + 1);
    o.name = "box_" + std::to_string(i);
    o.class_name = "crate";
    o.model = model;
    o.pose = {x, 0.0, 0.0, 0.0};
    world.objects.push_back(o);
    placed.emplace_back(x, edge);
  }
  const Scene scene(world);
  EXPECT_GT(scene.depth(), 15);   // deeper than a balanced tree's 7 levels
  EXPECT_LE(scene.depth(), 62);
  for (size_t i = 0; i < placed.size(); ++i) {
    const auto [x, edge] = placed[i];
    // From just before box i along +x: box i first, at a tenth of its edge.
    const Eigen::Vector3f origin(static_cast<float>(x - 0.6 * edge), 0.0f, 0.0f);
    const RayHit hit = scene.Cast(origin, Eigen::Vector3f::UnitX(), static_cast<float>(10.0 * edge));
    ASSERT_TRUE(hit.hit) << i;
    EXPECT_EQ(hit.instance_id, i + 1);
    EXPECT_NEAR(hit.t, 0.1 * edge, 1e-4 * edge) << i;
  }
  // The batch form finds the same hits: rays from the origin along +x, ray i reaching
  // 0.5 + 0.01 i m, so the first ones stop short of box 0's near face at 0.95 m.
  std::vector<Eigen::Vector3f> directions(placed.size(), Eigen::Vector3f::UnitX());
  std::vector<float> t_max(placed.size());
  for (size_t i = 0; i < placed.size(); ++i) t_max[i] = static_cast<float>(0.5 + 0.01 * static_cast<double>(i));
  std::vector<RayHit> batch(placed.size());
  scene.Cast(Eigen::Vector3f::Zero(), directions.data(), t_max.data(), batch.data(), batch.size());
  for (size_t i = 0; i < placed.size(); ++i) {
    const RayHit one = scene.Cast(Eigen::Vector3f::Zero(), directions[i], t_max[i]);
    EXPECT_EQ(batch[i].hit, one.hit) << i;
    EXPECT_EQ(batch[i].t, one.t) << i;
    EXPECT_EQ(batch[i].instance_id, one.instance_id) << i;
  }
  EXPECT_FALSE(batch[0].hit);                     // 0.5 m: short of box 0
  ASSERT_TRUE(batch[50].hit);                     // 1.0 m: past box 0's face at 0.95 m
  EXPECT_EQ(batch[50].instance_id, 1u);
  EXPECT_NEAR(batch[50].t, 0.95, 1e-4);
  // Culling walks the same hierarchy: a pyramid looking along +x keeps every box (and
  // drops the world's empty floor at the origin, behind the camera).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  EXPECT_EQ(scene.num_primitives(), placed.size() + 1);
  EXPECT_EQ(scene.Visible(X_WC, 1.0f, 1.0f, 1e15f).num_primitives(), placed.size());
}

TEST(SceneCullingTest, TheCamerasTilesKeepEveryPixelOfTheWholeSceneAndDropTheRest) {
  const WorldSpec world = LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/apartment_4.yaml");
  const Scene scene(world);
  const WholeScene whole(scene);
  const DepthCamera camera(CameraModel{});
  for (const Pose2D pose : {world.spawn, Pose2D{1.0, 2.5, 1.2}, Pose2D{3.5, 1.0, -2.6}}) {
    const DepthImage culled = camera.Render(scene, pose, nullptr);
    const DepthImage full = camera.Render(whole, pose, nullptr);
    ASSERT_EQ(culled.xyz_W.size(), full.xyz_W.size());
    EXPECT_EQ(culled.instance_ids, full.instance_ids);
    EXPECT_EQ(culled.point_ids, full.point_ids);
    EXPECT_EQ(culled.xyz_W, full.xyz_W);   // bit for bit
  }
  // With depth noise, tiles and threads change nothing either: each image row draws its
  // own stream in pixel order.
  CameraModel noisy_model;
  noisy_model.depth_noise_stddev_m = 0.01;
  const DepthCamera noisy(noisy_model, 2), noisy_alone(noisy_model, 1);
  std::mt19937_64 rng_tiled(9), rng_whole(9), rng_alone(9);
  const DepthImage tiled = noisy.Render(scene, world.spawn, &rng_tiled);
  EXPECT_EQ(tiled.xyz_W, noisy.Render(whole, world.spawn, &rng_whole).xyz_W);
  EXPECT_EQ(tiled.xyz_W, noisy_alone.Render(scene, world.spawn, &rng_alone).xyz_W);
  // Looking along +x from the spawn, a part behind the camera is dropped: the pyramid
  // holds fewer primitives than the world.
  const Eigen::Isometry3d X_WC = camera.CameraPose(world.spawn);
  const float f = static_cast<float>(camera.model().FocalPx());
  const Scene visible = scene.Visible(X_WC, 320.0f / f, 240.0f / f, 5.0f);
  EXPECT_LT(visible.num_primitives(), scene.num_primitives());
  EXPECT_GT(visible.num_primitives(), 0u);
  // A tile's pyramid (the image's top-left 48 x 48 pixels) holds fewer still.
  const Scene tile = scene.Visible(X_WC, Scene::Pyramid{(320.0f - 48.0f) / f, 320.0f / f, (240.0f - 48.0f) / f,
                                                        240.0f / f, 5.0f});
  EXPECT_LT(tile.num_primitives(), visible.num_primitives());
}

TEST(SceneCullingTest, ALargeScenesPrunedTilesKeepEveryPixelOfTheWholeScene) {
  // small_room.world's sphere alone is 4,096 triangles: more than a hierarchy is rebuilt
  // for, so the tiles are the scene's own hierarchy pruned to each pyramid.
  const WorldSpec world = LoadWorldFile(std::string(SAVE_TEST_DATA_DIR) + "/sdf/small_room.world");
  const Scene scene(world);
  ASSERT_GT(scene.num_primitives(), Scene::kMaxRebuiltPrimitives);
  const WholeScene whole(scene);
  const DepthCamera camera(CameraModel{}, 2);
  for (const Pose2D pose : {world.spawn, Pose2D{0.5, -0.3, -1.4}, Pose2D{-1.0, 0.2, 2.0}}) {
    const DepthImage culled = camera.Render(scene, pose, nullptr);
    const DepthImage full = camera.Render(whole, pose, nullptr);
    EXPECT_EQ(culled.instance_ids, full.instance_ids);
    EXPECT_EQ(culled.xyz_W, full.xyz_W);   // bit for bit
  }
  // Facing the ball from 1.3 m, the image's top-left tile holds a part of the scene only,
  // and the pyramid of the whole image not the walls behind the camera.
  const Eigen::Isometry3d X_WC = camera.CameraPose(Pose2D{0.5, 0.5, -1.5707963267948966});
  const float f = static_cast<float>(camera.model().FocalPx());
  const Scene view = scene.Visible(X_WC, 320.0f / f, 240.0f / f, 5.0f);
  EXPECT_LT(view.num_primitives(), scene.num_primitives());
  const Scene tile = scene.Visible(X_WC, Scene::Pyramid{(320.0f - 48.0f) / f, 320.0f / f, (240.0f - 48.0f) / f,
                                                        240.0f / f, 5.0f});
  EXPECT_LT(tile.num_primitives(), view.num_primitives());
  EXPECT_GT(tile.num_primitives(), 0u);
  // A pruned scene answers Visible() for its source: the tile asked for the whole image
  // gives what the scene gives, and its rays hit what the whole scene's rays hit.
  const Scene again = tile.Visible(X_WC, 320.0f / f, 240.0f / f, 5.0f);
  EXPECT_EQ(again.num_primitives(), view.num_primitives());
  const Eigen::Vector3f origin = X_WC.translation().cast<float>();
  for (const Eigen::Vector3f& d_C : {Eigen::Vector3f(1.0f, 0.0f, 0.0f), Eigen::Vector3f(1.0f, 0.4f, -0.3f),
                                    Eigen::Vector3f(1.0f, -0.5f, 0.2f)}) {
    const Eigen::Vector3f d_W = (X_WC.linear().cast<float>() * d_C).normalized();
    const RayHit a = again.Cast(origin, d_W, 5.0f), b = scene.Cast(origin, d_W, 5.0f);
    EXPECT_EQ(a.hit, b.hit);
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.instance_id, b.instance_id);
  }
}

void CheckPacketsAgainstSingleRays();

/* The packet lanes this build and CPU can run, each chosen in turn for the test's body;
   the lanes in use before are chosen again at the end. */
class EachPacketLanes {
 public:
  EachPacketLanes() : before_(CurrentPacketLanes()) {
    lanes_.push_back(PacketLanes::kPortable);
    if (WideLanesAvailable()) lanes_.push_back(PacketLanes::kWide);
  }
  ~EachPacketLanes() { SetPacketLanes(before_); }
  const std::vector<PacketLanes>& lanes() const { return lanes_; }

 private:
  PacketLanes before_;
  std::vector<PacketLanes> lanes_;
};

/* Whether two float arrays hold the same bits (== would take -0 for +0). */
bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

/* The wide lanes exist exactly where the build and the CPU can run them, are the default
   there, and can be set and set back. */
TEST(ScenePacketTest, TheWideLanesAreUsedWhereTheCpuHasAvx2) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  EXPECT_EQ(WideLanesAvailable(), __builtin_cpu_supports("avx2") != 0);
#else
  EXPECT_FALSE(WideLanesAvailable());
#endif
  const PacketLanes best = WideLanesAvailable() ? PacketLanes::kWide : PacketLanes::kPortable;
  EXPECT_EQ(CurrentPacketLanes(), best);
  EXPECT_EQ(SetPacketLanes(PacketLanes::kPortable), PacketLanes::kPortable);
  EXPECT_EQ(CurrentPacketLanes(), PacketLanes::kPortable);
  EXPECT_EQ(SetPacketLanes(PacketLanes::kWide), best);
  EXPECT_EQ(CurrentPacketLanes(), best);
}

/* Packets of eight walk the hierarchy together; each ray must still get exactly what it
   gets alone, whatever its neighbours do: rays in random directions (no two alike), from
   inside and outside the room, in batches that leave short packets; on each kind of
   lanes. */
TEST(ScenePacketTest, EveryRayOfAPacketGetsWhatItGetsAlone) {
  const EachPacketLanes each;
  for (const PacketLanes lanes : each.lanes()) {
    ASSERT_EQ(SetPacketLanes(lanes), lanes);
    SCOPED_TRACE(lanes == PacketLanes::kWide ? "wide lanes" : "portable lanes");
    CheckPacketsAgainstSingleRays();
  }
}

/* The camera's images on either kind of lanes are the same, bit for bit: a room of boxes
   (apartment_4) and one of meshes (small_room's sphere is 4,096 triangles). */
TEST(ScenePacketTest, TheCameraSeesTheSameOnEitherLanes) {
  const EachPacketLanes each;
  if (each.lanes().size() < 2) GTEST_SKIP() << "this build or CPU has no AVX2 lanes";
  const std::pair<std::string, std::vector<Pose2D>> worlds[] = {
      {std::string(SAVE_WORLDS_DIR) + "/apartment_4.yaml", {{0.0, 0.0, 0.0}, {1.0, 2.5, 1.2}, {3.5, 1.0, -2.6}}},
      {std::string(SAVE_TEST_DATA_DIR) + "/sdf/small_room.world", {{0.0, 0.0, 0.0}, {0.5, -0.3, -1.4}, {-1.0, 0.2, 2.0}}}};
  for (const auto& [file, poses] : worlds) {
    const WorldSpec world = LoadWorldFile(file);
    const Scene scene(world);
    const DepthCamera camera(CameraModel{}, 2);
    for (const Pose2D pose : poses) {
      SetPacketLanes(PacketLanes::kPortable);
      const DepthImage portable = camera.Render(scene, pose, nullptr);
      SetPacketLanes(PacketLanes::kWide);
      const DepthImage wide = camera.Render(scene, pose, nullptr);
      EXPECT_EQ(portable.instance_ids, wide.instance_ids) << file;
      EXPECT_TRUE(SameBits(portable.xyz_W, wide.xyz_W)) << file;
      EXPECT_GT(std::count(wide.point_hit.begin(), wide.point_hit.end(), 1), 1000) << file;
    }
  }
}

void CheckPacketsAgainstSingleRays() {
  const WorldSpec world = LoadWorldFile(std::string(SAVE_TEST_DATA_DIR) + "/sdf/small_room.world");
  const Scene scene(world);
  std::mt19937_64 rng(17);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> reach(0.05f, 6.0f);
  size_t hits = 0, objects = 0, rays = 0;
  for (const Eigen::Vector3f& origin : {Eigen::Vector3f(0.0f, 0.0f, 0.6f), Eigen::Vector3f(0.5f, 0.5f, 1.2f),
                                       Eigen::Vector3f(-6.0f, 1.0f, 0.4f)}) {
    for (const size_t n : {1u, 7u, 8u, 9u, 13u, 1000u}) {
      std::vector<Eigen::Vector3f> directions(n);
      std::vector<float> t_max(n);
      for (size_t i = 0; i < n; ++i) {
        directions[i] = Eigen::Vector3f(normal(rng), normal(rng), normal(rng)).normalized();
        t_max[i] = reach(rng);
      }
      std::vector<RayHit> batch(n);
      scene.Cast(origin, directions.data(), t_max.data(), batch.data(), n);
      for (size_t i = 0; i < n; ++i) {
        const RayHit one = scene.Cast(origin, directions[i], t_max[i]);
        ASSERT_EQ(batch[i].hit, one.hit) << n << " " << i;
        ASSERT_EQ(batch[i].t, one.t) << n << " " << i;
        ASSERT_EQ(batch[i].instance_id, one.instance_id) << n << " " << i;
        hits += one.hit;
        objects += one.instance_id != 0;
        ++rays;
      }
    }
  }
  // Rays along the axes (zero components, inverse infinite) and from a point on a box's
  // plane take the same way.
  const Eigen::Vector3f on_plane(0.0f, 0.0f, 0.0f);   // on the floor's top face
  for (const Eigen::Vector3f& origin : {Eigen::Vector3f(0.0f, 0.0f, 0.6f), on_plane}) {
    std::vector<Eigen::Vector3f> axes = {Eigen::Vector3f::UnitX(), -Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
                                         -Eigen::Vector3f::UnitY(), Eigen::Vector3f::UnitZ(), -Eigen::Vector3f::UnitZ(),
                                         Eigen::Vector3f(1.0f, 1.0f, 0.0f).normalized()};
    std::vector<float> t_max(axes.size(), 6.0f);
    std::vector<RayHit> batch(axes.size());
    scene.Cast(origin, axes.data(), t_max.data(), batch.data(), axes.size());
    for (size_t i = 0; i < axes.size(); ++i) {
      const RayHit one = scene.Cast(origin, axes[i], t_max[i]);
      EXPECT_EQ(batch[i].hit, one.hit) << i;
      EXPECT_EQ(batch[i].t, one.t) << i;
      EXPECT_EQ(batch[i].instance_id, one.instance_id) << i;
    }
  }
  // The sample means something: the rays up into the open sky miss, 40 % hit, some of
  // them the objects.
  EXPECT_GT(hits, rays / 3);
  EXPECT_GT(objects, 20u) << objects;
}

/* Two objects whose faces coincide (a cabinet's door flush with its frame, a crate
   imported twice) meet a ray at exactly the same distance: the larger instance id is
   seen, alone, in a packet, and in any order the walk takes; ids are unsigned, so past
   2^31 too. */
TEST(ScenePacketTest, ASurfaceTwoObjectsShareShowsTheLargerId) {
  const auto crate = CrateModel("crate", {-0.3, -0.3, 0.0}, {0.3, 0.3, 0.6});
  const std::vector<std::pair<std::vector<uint32_t>, uint32_t>> cases = {
      {{5u, 3u, 4u}, 5u}, {{0x80000001u, 7u, 0x7FFFFFFFu}, 0x80000001u}};
  for (const auto& [ids, largest] : cases) {
    WorldSpec world;
    for (const uint32_t id : ids) {
      ObjectSpec o;
      o.id = id;
      o.name = "crate_" + std::to_string(id);
      o.class_name = "crate";
      o.model = crate;
      o.pose = {2.0, 0.0, 0.0, 0.0};
      world.objects.push_back(o);
    }
    const Scene scene(world);
    std::vector<Eigen::Vector3f> directions;
    for (int i = 0; i < 13; ++i) directions.push_back(Eigen::Vector3f(1.0f, 0.02f * (i - 6), -0.01f * i).normalized());
    std::vector<float> t_max(directions.size(), 5.0f);
    const Eigen::Vector3f origin(0.0f, 0.0f, 0.3f);
    const EachPacketLanes each;
    for (const PacketLanes lanes : each.lanes()) {
      SetPacketLanes(lanes);
      std::vector<RayHit> batch(directions.size());
      scene.Cast(origin, directions.data(), t_max.data(), batch.data(), batch.size());
      for (size_t i = 0; i < directions.size(); ++i) {
        const RayHit one = scene.Cast(origin, directions[i], t_max[i]);
        ASSERT_TRUE(one.hit) << i;
        EXPECT_EQ(one.instance_id, largest) << i;
        EXPECT_NEAR(one.t * directions[i].x(), 1.7f, 1e-5f) << i;   // the near face at x = 1.7 m
        EXPECT_EQ(batch[i].instance_id, largest) << i;
        EXPECT_EQ(batch[i].t, one.t) << i;
      }
    }
  }
}

TEST_F(CubeRoomTest, LaserSeesTheCubeAheadAndTheWallsAround) {
  const std::vector<float> ranges = ScanLaser(LaserModel{}, scene_, Pose2D{0, 0, 0});
  ASSERT_EQ(ranges.size(), 512u);
  // Beam 255 points 0.5 steps right of straight ahead: the cube's face x = 2 at
  // 2 / cos(pi / 511 / 2) = 2.000009 m.
  EXPECT_NEAR(ranges[255], 2.0, 1e-3);
  // Beam 0 points 90 degrees right: the south wall's inner face at y = -2.0.
  EXPECT_NEAR(ranges[0], 2.0, 1e-3);
}

TEST_F(CubeRoomTest, FootprintContactsAreFoundAndTheFloorIgnored) {
  const BulletWorld bullet(world_, RobotModel{});
  EXPECT_EQ(bullet.FootprintContact(Pose2D{0, 0, 0}), -1);
  EXPECT_EQ(bullet.FootprintContact(Pose2D{1.70, 0, 0}), -1);   // the 0.25 m radius reaches x = 1.95 < 2
  EXPECT_EQ(bullet.FootprintContact(Pose2D{1.80, 0, 0}), 7);    // reaches 2.05: into the cube
  EXPECT_EQ(bullet.FootprintContact(Pose2D{-1.9, 0, 0}), 0);    // into the west wall (face at -2.0)
}

/* prof_office S-AvE at 320 px stopped here, short of office chair 3 (a mesh), facing it.
   Bullet's test of the base's cylinder against the chair's triangles said "touching" at
   some yaws and not at others, so every later path "collided" as it began to turn and the
   robot never left. A round base now touches the same at every yaw. */
TEST(FootprintContactTest, ARoundBaseTouchesTheSameWhateverItsYaw) {
  const WorldSpec world = LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml");
  const BulletWorld bullet(world, world.robot);
  const Pose2D stuck{2.66674, -1.39582, 4.52265};
  for (int i = 0; i < 629; ++i) EXPECT_EQ(bullet.FootprintContact({stuck.x, stuck.y, i * 0.01}), -1) << i * 0.01;
  // 3 cm further along its heading it is into the chair (id 8).
  const Pose2D ahead{stuck.x + 0.03 * std::cos(stuck.yaw), stuck.y + 0.03 * std::sin(stuck.yaw), stuck.yaw};
  EXPECT_EQ(bullet.FootprintContact(ahead), 8);
}

TEST(GroundTruthTest, KeysAreOctomapsAndCoverTheSurface) {
  testing::TempWorldDir dir("truth");
  dir.Write("models/small.yaml", "model: small\nclass: c\nbox: {min: [0, 0, 0], max: [0.1, 0.1, 0.1]}\n"
                                 "parts:\n  - {box: {min: [0, 0, 0], max: [0.1, 0.1, 0.1]}}\n");
  const WorldSpec world = LoadWorldFile(
      dir.Write("small_world.yaml", "name: small_world\nobjects:\n  - {id: 3, name: s, model: small, pose: [0, 0, 0, 0]}\n"));
  const auto surfaces = SurfaceVoxels(world, 0.05, {});
  ASSERT_EQ(surfaces.size(), 1u);
  // The cube [0, 0.1]^3 at 5 cm touches keys 32768..32770 on each axis (0.1 * 20 = 2):
  // the 3 x 3 x 3 block minus its centre voxel, which no face passes through: 26 keys.
  EXPECT_EQ(surfaces[0].keys.size(), 26u);
  const std::set<VoxelKey> keys(surfaces[0].keys.begin(), surfaces[0].keys.end());
  EXPECT_EQ(keys.count({32769, 32769, 32769}), 0u);
  octomap::OcTree tree(0.05);
  for (const double x : {0.0, 0.05, 0.1}) {
    for (const double y : {0.0, 0.1}) {
      const octomap::OcTreeKey k = tree.coordToKey(octomap::point3d(float(x), float(y), 0.0f));
      EXPECT_EQ(keys.count(VoxelKey{k[0], k[1], k[2]}), 1u) << x << " " << y;
    }
  }
  // Negative coordinates and another resolution, against octomap's own computation.
  for (const double c : {-1.234, -0.05, -0.0001, 0.0499, 3.7}) {
    for (const double res : {0.05, 0.1, 0.02}) {
      octomap::OcTree t(res);
      uint16_t key = 0;
      ASSERT_TRUE(KeyMath(res).ToKey(c, &key));
      EXPECT_EQ(key, t.coordToKey(c)) << c << " at " << res;
    }
  }
  // Beyond the key range (32768 voxels from the origin) there is no key, where a bare
  // cast would wrap around: 1638.4 m at 5 cm is the first coordinate outside.
  uint16_t key = 0;
  EXPECT_TRUE(KeyMath(0.05).ToKey(1638.35, &key));
  EXPECT_EQ(key, 65535);
  EXPECT_FALSE(KeyMath(0.05).ToKey(1638.4, &key));
  EXPECT_FALSE(KeyMath(0.05).ToKey(-1638.45, &key));
  EXPECT_FALSE(KeyMath(0.05).ToKey(std::nan(""), &key));
}

}  // namespace
}  // namespace save::sim

namespace save::sim {
namespace {

TEST(PenetrationTest, OverlappingObjectsAreReportedAndTouchingOnesNot) {
  testing::TempWorldDir dir("penetration");
  testing::WriteCubeRoom(dir);
  const WorldSpec world = LoadWorldFile(dir.Write(
      "overlap.yaml", "name: overlap\nobjects:\n"
                      "  - {id: 1, name: a, model: cube, pose: [2.0, 0.0, 0.0, 0.0]}\n"
                      "  - {id: 2, name: b, model: cube, pose: [2.9, 0.0, 0.0, 0.0]}\n"     // 10 cm into a
                      "  - {id: 3, name: c, model: cube, pose: [2.0, 1.0, 0.0, 0.0]}\n"));  // touches a
  const BulletWorld bullet(world, RobotModel{});
  const auto pairs = bullet.Penetrations(1e-3);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(int64_t{1}, int64_t{2}));
}

}  // namespace
}  // namespace save::sim
