// RayCaster: the interface the sensors cast rays through, and Scene, the simulator's own
// implementation: a bounding-volume hierarchy over the world's primitives in W (boxes
// rotated about z, vertical cylinders, triangles) with exact ray-primitive tests, for one
// ray or a packet of eight.
//
// A Scene does not change after construction (or after Visible() filled it) and Cast() is
// const and re-entrant, so any number of threads may cast into one Scene. (Bullet's btCollisionWorld, built without thread
// safety on Debian, may not be shared that way.)
//
//   Scene scene(world);
//   RayHit hit = scene.Cast(origin_W, direction_W, 5.0f);
//   if (hit.hit) ... hit.t is the distance, hit.instance_id the object (0 = wall/floor)
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/world/world_spec.h"

namespace save::sim {

struct RayHit {
  bool hit = false;
  float t = 0.0f;              // distance along the unit direction, metres
  uint32_t instance_id = 0;    // 0 = wall or floor
};

class RayCaster {
 public:
  virtual ~RayCaster() = default;
  /* The first surface along origin + t * direction for t in (0, t_max]; `direction` unit. */
  virtual RayHit Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const = 0;
  /* Whether Cast() may be called from several threads at once. */
  virtual bool thread_safe() const = 0;
};

/* One primitive of the world in W. */
struct ScenePrimitive {
  enum class Kind : uint8_t { kAlignedBox, kBox, kCylinder, kTriangle };
  Kind kind = Kind::kBox;
  uint32_t instance_id = 0;
  // kAlignedBox (yaw a multiple of 90 degrees): a = min, b = max in W.
  // kBox: centre, half extents in the box frame, and the box frame's yaw as cos/sin.
  // kCylinder: a = (centre x, centre y, radius), b = (z_min, z_max, -).
  // kTriangle: a = v0, b = v1 - v0, c = v2 - v0.
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  float cos_yaw = 1.0f, sin_yaw = 0.0f;
};

/* Every primitive of the world in W: the floor and walls (instance id 0) and each part of
   each object, in that order. The single place that places model parts into the world. */
std::vector<ScenePrimitive> WorldPrimitives(const WorldSpec& world);

/* The lanes Scene's packet casts (Cast of n rays, the camera's) run on. kWide: one AVX2
   vector of eight, where the library was built by GCC for x86-64 and the CPU has AVX2;
   kPortable: two halves of four (SSE, NEON). They give the same hits bit for bit (each
   lane runs the same IEEE operations, without contraction); kWide is 1.2x faster on boxes
   and 1.3-1.4x on meshes. The default is the widest available. */
enum class PacketLanes { kPortable = 0, kWide = 1 };
/* Whether this build and this CPU can cast on kWide lanes. */
bool WideLanesAvailable();
/* The lanes packet casts use now. */
PacketLanes CurrentPacketLanes();
/* Chooses the lanes of every packet cast from now on, process-wide (tests and benchmarks
   compare the two); kWide where it is unavailable stays kPortable. Returns the lanes
   chosen. */
PacketLanes SetPacketLanes(PacketLanes lanes);

class Scene final : public RayCaster {
 public:
  explicit Scene(const WorldSpec& world);
  /* An empty scene, which no ray hits: something for Visible() to fill. */
  Scene() = default;
  /* The primitives a pinhole camera at X_WC can hit: those whose box reaches into its
     viewing pyramid (half angles tan_h, tan_v of the optical axis, depth up to depth_max),
     and for a pruned scene (below) a few beside them that no ray in the pyramid can hit.
     Any ray inside the pyramid finds the same surface in it as in the whole scene, with a
     smaller hierarchy to walk. */
  Scene Visible(const Eigen::Isometry3d& X_WC, float tan_h, float tan_v, float depth_max) const&;
  Scene Visible(const Eigen::Isometry3d& X_WC, float tan_h, float tan_v, float depth_max) const&& = delete;
  /* The same for any pyramid of rays from X_WC's origin: in the camera frame (x forward,
     y left, z up) every ray has y/x in [y_lo, y_hi] and z/x in [z_lo, z_hi], x > 0. A
     tile of an image is such a pyramid. */
  struct Pyramid {
    float y_lo, y_hi, z_lo, z_hi, depth_max;
  };
  Scene Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid) const&;
  Scene Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid) const&& = delete;
  /* The same into *out, reusing its storage (a camera's tiles, one after another). */
  void Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid, Scene* out) const&;
  // Not of a temporary: what a large scene's Visible() returns links into it.
  void Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid, Scene* out) const&& = delete;
  /* Up to this many primitives Visible() builds a new hierarchy over what it keeps (a
     room of boxes: a few per tile, the tightest tree); over it, it prunes this scene's own
     hierarchy to the pyramid instead (a room of meshes, 100 k triangles and more, where
     rebuilding cost 6x the casts it saved). A pruned scene links to this scene's subtrees
     wholly inside the pyramid and to its leaves, and nodes whose two children are leaves,
     across the pyramid's faces, under inner nodes of its own (boxed around what they
     keep), so it must not outlive this scene; its own Visible() is this scene's. */
  static constexpr size_t kMaxRebuiltPrimitives = 4096;
  /* Whether Visible() prunes this scene's hierarchy rather than building one. */
  bool PrunesInVisible() const { return primitives_.size() > kMaxRebuiltPrimitives; }
  RayHit Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const override;
  /* n rays from one origin: out[i] = Cast(origin, directions[i], t_max[i]) bit for bit,
     cast in packets of eight neighbours that walk the hierarchy together (an image's rows
     are cast this way). */
  void Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, const float* t_max, RayHit* out,
            size_t n) const;
  bool thread_safe() const override { return true; }
  /* The primitives a ray may be tested against: a pruned scene's own and those of the
     subtrees of its source it links to. */
  size_t num_primitives() const;
  /* Levels of the hierarchy below the root (0 for a single leaf): at most 62, so that the
     walks' stacks of 64 nodes always suffice. */
  int depth() const;

 private:
  struct Node {
    Eigen::Vector3f min, max;
    int32_t first = 0;   // leaf: first primitive index; inner: index of the right child
    int32_t count = 0;   // leaf: number of primitives (> 0); inner: 0; kLink: a link
  };
  // A node of a pruned scene that stands for node `first` of its source and all below it.
  static constexpr int32_t kLink = -1;
  // The walks of both forms of Cast (ray_lanes.inc) read the hierarchy through it.
  friend struct SceneParts;
  /* Visible() of a large scene: this hierarchy pruned to the pyramid, without a rebuild:
     links to this scene's nodes and the inner nodes above them, no primitives of its own. */
  void Prune(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid, Scene* out) const;
  /* The hierarchy over `all` (large_ set by the caller). */
  void BuildFrom(const std::vector<ScenePrimitive>& all);
  /* The subtree over order[begin, end) (lo, hi: each primitive's box), a primitive's test
     costing test_cost visits of an inner node (BuildFrom says which). */
  int Build(std::vector<int>& order, int begin, int end, const std::vector<Eigen::Vector3f>& lo,
            const std::vector<Eigen::Vector3f>& hi, float test_cost, int depth);

  std::vector<ScenePrimitive> primitives_;   // in leaf order
  std::vector<Node> nodes_;                  // nodes_[0] is the root; left child follows its parent
  // Primitives whose bounds span much of the world (the floor): inside the hierarchy
  // their boxes would make every ray descend into their subtree, so they are tested
  // first, for every ray, and their hit prunes the traversal.
  std::vector<ScenePrimitive> large_;
  // A pruned scene's links lead into the scene it was pruned from (nullptr for others).
  const Scene* source_ = nullptr;
};

}  // namespace save::sim
