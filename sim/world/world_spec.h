// A world as the simulator core sees it once its file (YAML or Gazebo SDF) has been read:
// static boxes (floor and walls, instance id 0), a building's triangles (instance 0) and placed objects made of primitives, each primitive also
// available in the world frame for ray casting, collision and ground truth.
//
// Frames: W is the world (z up, floor at z = 0); M is an object's model frame, placed at
// X_WM = (x, y, z, yaw). Primitives are axis-aligned in their model frame, so in W a box
// is a box rotated about z only and a cylinder stays vertical.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/pose2d.h"
#include "common/robot_models.h"

namespace save::sim {

struct Aabb3 {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb3& other) {
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
  }
  bool empty() const { return (min.array() > max.array()).any(); }
};

/* Triangles of a mesh file (OBJ, COLLADA, STL), in the model frame. */
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/* One primitive of a model, in its model frame M. */
struct Part {
  enum class Kind { kBox, kCylinder, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_min_M = Eigen::Vector3d::Zero();    // kBox
  Eigen::Vector3d box_max_M = Eigen::Vector3d::Zero();
  Eigen::Vector2d centre_M = Eigen::Vector2d::Zero();     // kCylinder: axis along z
  double radius_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
  std::shared_ptr<const TriangleMesh> mesh;               // kMesh

  /* Axis-aligned box of the part in M. */
  Aabb3 BoundsM() const;
};

struct ModelSpec {
  std::string name;
  std::string class_name;
  Aabb3 reference_box_M;         // the model's documented bounding box
  std::vector<Part> parts;
};

/* A planar pose with height: X_WM = translation (x, y, z) * rotation yaw about z. */
struct PlacedPose {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& p_M) const;
};

struct ObjectSpec {
  uint32_t id = 0;               // instance id >= 1
  std::string name;
  std::string class_name;
  std::shared_ptr<const ModelSpec> model;
  PlacedPose pose;
};

/* A static box in W (a wall segment, the floor, a lintel): centre, half extents in its own
   frame, rotated by yaw about z. */
struct StaticBox {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/* The axis-aligned box of an object's parts in W. */
Aabb3 ObjectBoundsW(const ObjectSpec& object);

struct WorldSpec {
  std::string name;
  std::string description;
  std::string source_path;
  Pose2D spawn;
  StaticBox floor;
  std::vector<StaticBox> walls;
  // The building as triangle meshes in W (instance 0, like the walls): a Gazebo world's
  // building model. Empty for the YAML worlds.
  std::vector<std::shared_ptr<const TriangleMesh>> structure;
  std::vector<ObjectSpec> objects;      // by ascending id
  RobotModel robot;                     // world defaults with the file's overrides
  CameraModel camera;
  LaserModel laser;
  // What the reader left out or stood in, one line each (a Gazebo world's decals, its
  // models missing from the class list, stand-in boxes for missing meshes).
  std::vector<std::string> notes;

  const ObjectSpec* FindObject(uint32_t id) const;
  /* The box of everything: floor, walls, the building's triangles and objects. */
  Aabb3 Bounds() const;
};

}  // namespace save::sim
