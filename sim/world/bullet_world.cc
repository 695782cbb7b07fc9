#include "sim/world/bullet_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace save::sim {
namespace {

// Collision groups. Every object is in Bullet twice: as a compound of convex primitives
// (kWorldGroup, the floor kFloorGroup) that the robot's body is tested against, and as a
// triangle mesh of the same surfaces (kSurfaceGroup) that rays are cast against. Bullet
// intersects rays with triangles exactly, but with convex shapes only iteratively: its
// default sub-simplex cast stops when the squared distance falls below 1e-4 (up to 1 cm
// short) and its GJK cast is off by up to 2 mm on thin boards; a camera must be exact.
constexpr int kWorldGroup = 1;
constexpr int kFloorGroup = 2;
constexpr int kRobotGroup = 4;
constexpr int kSurfaceGroup = 8;
constexpr int kCylinderSegments = 64;   // a facet deviates from the circle by r (1 - cos(pi / 64)) = 0.0012 r

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

btTransform YawTransform(const Eigen::Vector3d& origin, double yaw) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(ToBt(origin));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), btScalar(yaw)));
  return t;
}

/* Records whether any contact penetrates deeper than the tolerance, and with whom. */
struct PenetrationCallback final : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* self = nullptr;
  btScalar tolerance = btScalar(1e-3);
  int64_t hit = -1;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() < -tolerance) {
      const btCollisionObject* other = a->getCollisionObject() == self ? b->getCollisionObject() : a->getCollisionObject();
      hit = other->getUserIndex();
    }
    return 0;
  }
};

void AddBoxTriangles(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const PlacedPose& pose, btTriangleMesh* mesh) {
  Eigen::Vector3d c[8];
  for (int i = 0; i < 8; ++i) c[i] = pose.ToWorld({i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  // The six faces as corner indices (bit 0 = x, bit 1 = y, bit 2 = z).
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh->addTriangle(ToBt(c[f[0]]), ToBt(c[f[1]]), ToBt(c[f[2]]));
    mesh->addTriangle(ToBt(c[f[0]]), ToBt(c[f[2]]), ToBt(c[f[3]]));
  }
}

void AddCylinderTriangles(const Part& part, const PlacedPose& pose, btTriangleMesh* mesh) {
  const auto at = [&](int k, double z) {
    const double a = 2 * 3.14159265358979323846 * k / kCylinderSegments;
    return ToBt(pose.ToWorld({part.centre_M.x() + part.radius_m * std::cos(a), part.centre_M.y() + part.radius_m * std::sin(a), z}));
  };
  const btVector3 bottom = ToBt(pose.ToWorld({part.centre_M.x(), part.centre_M.y(), part.z_min_m}));
  const btVector3 top = ToBt(pose.ToWorld({part.centre_M.x(), part.centre_M.y(), part.z_max_m}));
  for (int k = 0; k < kCylinderSegments; ++k) {
    mesh->addTriangle(at(k, part.z_min_m), at(k + 1, part.z_min_m), at(k + 1, part.z_max_m));
    mesh->addTriangle(at(k, part.z_min_m), at(k + 1, part.z_max_m), at(k, part.z_max_m));
    mesh->addTriangle(bottom, at(k, part.z_min_m), at(k + 1, part.z_min_m));
    mesh->addTriangle(top, at(k, part.z_max_m), at(k + 1, part.z_max_m));
  }
}

/* Every surface of an object as triangles in W. */
void AddObjectTriangles(const ObjectSpec& object, btTriangleMesh* mesh) {
  for (const Part& part : object.model->parts) {
    switch (part.kind) {
      case Part::Kind::kBox: AddBoxTriangles(part.box_min_M, part.box_max_M, object.pose, mesh); break;
      case Part::Kind::kCylinder: AddCylinderTriangles(part, object.pose, mesh); break;
      case Part::Kind::kMesh:
        for (const auto& tri : part.mesh->triangles) {
          mesh->addTriangle(ToBt(object.pose.ToWorld(part.mesh->vertices[tri[0]])),
                            ToBt(object.pose.ToWorld(part.mesh->vertices[tri[1]])),
                            ToBt(object.pose.ToWorld(part.mesh->vertices[tri[2]])));
        }
        break;
    }
  }
}

void AddStaticBoxTriangles(const StaticBox& box, btTriangleMesh* mesh) {
  AddBoxTriangles(-box.half_extents, box.half_extents, PlacedPose{box.centre_W.x(), box.centre_W.y(), box.centre_W.z(), box.yaw},
                  mesh);
}

}  // namespace

struct BulletWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;       // owned; outlive the objects
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;         // owned; outlive their shapes
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<btCollisionObject*> solids;                      // the convex compounds, walls first
  std::unique_ptr<btCollisionObject> robot;
  double robot_centre_z = 0.0;
  bool robot_round = true;   // a round base: its contacts do not depend on its yaw

  ~Impl() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
    if (robot) world.removeCollisionObject(robot.get());
  }

  btBoxShape* Box(const Eigen::Vector3d& half) {
    auto shape = std::make_unique<btBoxShape>(ToBt(half));
    // Bullet keeps a box's margin inside its extents, so the faces stay where the world
    // file puts them and only the edges round off, by 1 mm instead of the default 4 cm.
    shape->setMargin(btScalar(0.001));
    btBoxShape* raw = shape.get();
    shapes.push_back(std::move(shape));
    return raw;
  }

  void AddObject(btCollisionShape* shape, const btTransform& pose, int id, int group) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape);
    object->setWorldTransform(pose);
    object->setUserIndex(id);
    world.addCollisionObject(object.get(), group, kRobotGroup);
    objects.push_back(std::move(object));
  }

  /* The triangle surface of something, in W, for rays. */
  void AddSurface(std::unique_ptr<btTriangleMesh> mesh, int id) {
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true, true);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setUserIndex(id);
    world.addCollisionObject(object.get(), kSurfaceGroup, kRobotGroup);
    meshes.push_back(std::move(mesh));
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
  }
};

BulletWorld::BulletWorld(const WorldSpec& spec, const RobotModel& robot) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world.setForceUpdateAllAabbs(false);
  m.AddObject(m.Box(spec.floor.half_extents), YawTransform(spec.floor.centre_W, spec.floor.yaw), 0, kFloorGroup);
  auto structure = std::make_unique<btTriangleMesh>();
  AddStaticBoxTriangles(spec.floor, structure.get());
  for (const StaticBox& wall : spec.walls) AddStaticBoxTriangles(wall, structure.get());
  const auto add_building = [&spec](btTriangleMesh* mesh) {
    for (const auto& building : spec.structure) {
      for (const auto& tri : building->triangles) {
        mesh->addTriangle(ToBt(building->vertices[tri[0]]), ToBt(building->vertices[tri[1]]), ToBt(building->vertices[tri[2]]));
      }
    }
  };
  add_building(structure.get());
  m.AddSurface(std::move(structure), 0);
  if (!spec.structure.empty()) {
    // The building's triangles are also what the robot's body is tested against: a static
    // concave mesh, as Gazebo collides with it.
    auto solid = std::make_unique<btTriangleMesh>();
    add_building(solid.get());
    auto shape = std::make_unique<btBvhTriangleMeshShape>(solid.get(), true, true);
    btCollisionShape* raw = shape.get();
    m.meshes.push_back(std::move(solid));
    m.shapes.push_back(std::move(shape));
    m.AddObject(raw, YawTransform(Eigen::Vector3d::Zero(), 0), 0, kWorldGroup);
    m.solids.push_back(m.objects.back().get());
  }
  if (!spec.walls.empty()) {
    auto walls = std::make_unique<btCompoundShape>();
    for (const StaticBox& wall : spec.walls) {
      walls->addChildShape(YawTransform(wall.centre_W, wall.yaw), m.Box(wall.half_extents));
    }
    btCollisionShape* raw = walls.get();
    m.shapes.push_back(std::move(walls));
    m.AddObject(raw, YawTransform(Eigen::Vector3d::Zero(), 0), 0, kWorldGroup);
    m.solids.push_back(m.objects.back().get());
  }
  for (const ObjectSpec& object : spec.objects) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const Part& part : object.model->parts) {
      switch (part.kind) {
        case Part::Kind::kBox:
          compound->addChildShape(YawTransform(0.5 * (part.box_min_M + part.box_max_M), 0),
                                  m.Box(0.5 * (part.box_max_M - part.box_min_M)));
          break;
        case Part::Kind::kCylinder: {
          const double half_height = 0.5 * (part.z_max_m - part.z_min_m);
          auto cylinder = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(part.radius_m), btScalar(part.radius_m),
                                                                       btScalar(half_height)));
          cylinder->setMargin(btScalar(0.001));
          compound->addChildShape(
              YawTransform({part.centre_M.x(), part.centre_M.y(), part.z_min_m + half_height}, 0), cylinder.get());
          m.shapes.push_back(std::move(cylinder));
          break;
        }
        case Part::Kind::kMesh: {
          auto mesh = std::make_unique<btTriangleMesh>();
          for (const auto& tri : part.mesh->triangles) {
            mesh->addTriangle(ToBt(part.mesh->vertices[tri[0]]), ToBt(part.mesh->vertices[tri[1]]),
                              ToBt(part.mesh->vertices[tri[2]]));
          }
          auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true, true);
          compound->addChildShape(YawTransform(Eigen::Vector3d::Zero(), 0), shape.get());
          m.shapes.push_back(std::move(shape));
          m.meshes.push_back(std::move(mesh));
          break;
        }
      }
    }
    btCollisionShape* raw = compound.get();
    m.shapes.push_back(std::move(compound));
    m.AddObject(raw, YawTransform({object.pose.x, object.pose.y, object.pose.z}, object.pose.yaw),
                static_cast<int>(object.id), kWorldGroup);
    m.solids.push_back(m.objects.back().get());
    auto surface = std::make_unique<btTriangleMesh>();
    AddObjectTriangles(object, surface.get());
    m.AddSurface(std::move(surface), static_cast<int>(object.id));
  }

  const double height = robot.height_m - kFloorClearance;
  m.robot_centre_z = kFloorClearance + 0.5 * height;
  std::unique_ptr<btCollisionShape> body;
  m.robot_round = robot.footprint.shape == Footprint::Shape::kCircle;
  if (robot.footprint.shape == Footprint::Shape::kCircle) {
    const auto r = btScalar(robot.footprint.radius_m);
    body = std::make_unique<btCylinderShapeZ>(btVector3(r, r, btScalar(0.5 * height)));
  } else {
    body = std::make_unique<btBoxShape>(
        btVector3(btScalar(0.5 * robot.footprint.length_m), btScalar(0.5 * robot.footprint.width_m), btScalar(0.5 * height)));
  }
  body->setMargin(btScalar(0.005));
  m.robot = std::make_unique<btCollisionObject>();
  m.robot->setCollisionShape(body.get());
  m.robot->setCollisionFlags(m.robot->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  m.robot->setUserIndex(-1);
  m.robot->setWorldTransform(YawTransform({spec.spawn.x, spec.spawn.y, m.robot_centre_z}, spec.spawn.yaw));
  m.shapes.push_back(std::move(body));
  m.world.addCollisionObject(m.robot.get(), kRobotGroup, kWorldGroup);
  m.world.updateAabbs();
}

BulletWorld::~BulletWorld() = default;

RayHit BulletWorld::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const {
  const btVector3 from(origin.x(), origin.y(), origin.z());
  const btVector3 to = from + btVector3(direction.x(), direction.y(), direction.z()) * t_max;
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  callback.m_collisionFilterGroup = kRobotGroup;     // the camera rides on the robot...
  callback.m_collisionFilterMask = kSurfaceGroup;    // ...and sees only the triangle surfaces
  impl_->world.rayTest(from, to, callback);
  RayHit hit;
  if (callback.hasHit()) {
    hit.hit = true;
    hit.t = callback.m_closestHitFraction * t_max;
    hit.instance_id = static_cast<uint32_t>(callback.m_collisionObject->getUserIndex());
  }
  return hit;
}

int64_t BulletWorld::FootprintContact(const Pose2D& pose) const {
  Impl& m = *impl_;
  // A cylinder's contacts cannot depend on its yaw, but Bullet's test against a mesh does,
  // by a millimetre or two right at a surface: a robot stopped short of a chair would then
  // "hit" it by turning in place. A round base is tested at one yaw.
  m.robot->setWorldTransform(YawTransform({pose.x, pose.y, m.robot_centre_z}, m.robot_round ? 0.0 : pose.yaw));
  m.world.updateSingleAabb(m.robot.get());
  PenetrationCallback callback;
  callback.self = m.robot.get();
  callback.m_collisionFilterGroup = kRobotGroup;
  callback.m_collisionFilterMask = kWorldGroup;
  m.world.contactTest(m.robot.get(), callback);
  return callback.hit;
}

std::vector<std::pair<int64_t, int64_t>> BulletWorld::Penetrations(double tolerance_m) const {
  std::vector<std::pair<int64_t, int64_t>> pairs;
  for (btCollisionObject* solid : impl_->solids) {
    for (btCollisionObject* other : impl_->solids) {
      if (other <= solid) continue;
      PenetrationCallback callback;
      callback.self = solid;
      callback.tolerance = btScalar(tolerance_m);
      impl_->world.contactPairTest(solid, other, callback);
      if (callback.hit >= 0) {
        const int64_t a = solid->getUserIndex(), b = other->getUserIndex();
        pairs.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  return pairs;
}

}  // namespace save::sim
