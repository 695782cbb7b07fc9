// BulletWorld: the world as a Bullet btCollisionWorld — one compound shape per object
// with its instance id as user index, the walls and the floor with id 0 — and the robot
// as a kinematic collision object. The simulator uses it to test the robot's footprint
// against the world; its per-ray Cast() (btCollisionWorld::rayTest with a closest-hit
// callback) is the library baseline the camera benchmark and tests compare Scene with.
//
// Not thread-safe: Debian's Bullet is built without BT_THREADSAFE, so one BulletWorld
// must be used by one thread at a time. Bullet's headers
// stay inside bullet_world.cc.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "common/pose2d.h"
#include "sim/world/ray_caster.h"

namespace save::sim {

class BulletWorld final : public RayCaster {
 public:
  /* @param robot its footprint and height give the robot's collision shape: a cylinder
     or a box spanning z in [kFloorClearance, height_m]. */
  BulletWorld(const WorldSpec& world, const RobotModel& robot);
  ~BulletWorld() override;
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  /* Height above the floor where the robot's collision body starts, so that it never
     touches the floor it drives on. */
  static constexpr double kFloorClearance = 0.01;

  RayHit Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const override;
  bool thread_safe() const override { return false; }   // BT_THREADSAFE=0: one world, one thread

  /* What the robot would touch standing at `pose`: -1 when nothing, else the instance id
     of an object it penetrates by more than 1 mm (0 = a wall). */
  int64_t FootprintContact(const Pose2D& pose) const;

  /* Pairs of instance ids (smaller first; 0 = walls) whose collision shapes penetrate
     each other by more than `tolerance_m`. The floor is not considered. */
  std::vector<std::pair<int64_t, int64_t>> Penetrations(double tolerance_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace save::sim
