#include "sim/world/ray_caster.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <type_traits>

// The AVX2 copy of the packet kernels needs GCC's target pragma (clang builds keep the
// portable lanes only).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SAVE_RAY_HAVE_AVX2 1
#include <immintrin.h>
#elif defined(__SSE__)
#define SAVE_RAY_HAVE_AVX2 0
#include <xmmintrin.h>
#else
#define SAVE_RAY_HAVE_AVX2 0
#endif

#include <Eigen/Geometry>

namespace save::sim {
namespace {

constexpr int kMaxLeafSize = 8;   // a leaf may hold more only when its primitives share one centre
constexpr int kMaxStack = 64;     // nodes a hierarchy walk keeps to visit
constexpr int kMedianDepth = 40;  // from this depth on, splits halve the primitives
constexpr float kTMin = 1e-5f;

ScenePrimitive BoxPrimitive(uint32_t id, const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  if (std::abs(s) < 1e-9 || std::abs(c) < 1e-9) {
    // Turned by a multiple of 90 degrees: an axis-aligned box in W.
    const Eigen::Vector3d e(std::abs(c) * half.x() + std::abs(s) * half.y(), std::abs(s) * half.x() + std::abs(c) * half.y(), half.z());
    ScenePrimitive p;
    p.kind = ScenePrimitive::Kind::kAlignedBox;
    p.instance_id = id;
    p.a = (centre - e).cast<float>();
    p.b = (centre + e).cast<float>();
    return p;
  }
  ScenePrimitive p;
  p.kind = ScenePrimitive::Kind::kBox;
  p.instance_id = id;
  p.a = centre.cast<float>();
  p.b = half.cast<float>();
  p.cos_yaw = static_cast<float>(std::cos(yaw));
  p.sin_yaw = static_cast<float>(std::sin(yaw));
  return p;
}

void Bounds(const ScenePrimitive& p, Eigen::Vector3f* lo, Eigen::Vector3f* hi) {
  switch (p.kind) {
    case ScenePrimitive::Kind::kAlignedBox:
      *lo = p.a;
      *hi = p.b;
      break;
    case ScenePrimitive::Kind::kBox: {
      const float ex = std::abs(p.cos_yaw) * p.b.x() + std::abs(p.sin_yaw) * p.b.y();
      const float ey = std::abs(p.sin_yaw) * p.b.x() + std::abs(p.cos_yaw) * p.b.y();
      const Eigen::Vector3f e(ex, ey, p.b.z());
      *lo = p.a - e;
      *hi = p.a + e;
      break;
    }
    case ScenePrimitive::Kind::kCylinder:
      *lo = Eigen::Vector3f(p.a.x() - p.a.z(), p.a.y() - p.a.z(), p.b.x());
      *hi = Eigen::Vector3f(p.a.x() + p.a.z(), p.a.y() + p.a.z(), p.b.y());
      break;
    case ScenePrimitive::Kind::kTriangle: {
      const Eigen::Vector3f v1 = p.a + p.b, v2 = p.a + p.c;
      *lo = p.a.cwiseMin(v1).cwiseMin(v2);
      *hi = p.a.cwiseMax(v1).cwiseMax(v2);
      break;
    }
  }
}

float IntersectBox(const ScenePrimitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) {
  // Into the box frame: translate by -centre, rotate by -yaw about z.
  const Eigen::Vector3f r = o - p.a;
  const Eigen::Vector3f ob(p.cos_yaw * r.x() + p.sin_yaw * r.y(), -p.sin_yaw * r.x() + p.cos_yaw * r.y(), r.z());
  const Eigen::Vector3f db(p.cos_yaw * d.x() + p.sin_yaw * d.y(), -p.sin_yaw * d.x() + p.cos_yaw * d.y(), d.z());
  float t0 = kTMin, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(db[k]) < 1e-12f) {
      if (ob[k] < -p.b[k] || ob[k] > p.b[k]) return std::numeric_limits<float>::infinity();
      continue;
    }
    const float inv = 1.0f / db[k];
    float a = (-p.b[k] - ob[k]) * inv;
    float b = (p.b[k] - ob[k]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0;
}

float IntersectCylinder(const ScenePrimitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) {
  const float cx = p.a.x(), cy = p.a.y(), r = p.a.z(), z0 = p.b.x(), z1 = p.b.y();
  float best = std::numeric_limits<float>::infinity();
  const float ox = o.x() - cx, oy = o.y() - cy;
  const float a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12f) {
    const float b = ox * d.x() + oy * d.y();
    const float c = ox * ox + oy * oy - r * r;
    const float disc = b * b - a * c;
    if (disc >= 0.0f) {
      const float sq = std::sqrt(disc);
      for (const float t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t >= kTMin && t <= t_max) {
          const float z = o.z() + t * d.z();
          if (z >= z0 && z <= z1) {
            best = std::min(best, t);
            break;
          }
        }
      }
    }
  }
  if (std::abs(d.z()) > 1e-12f) {
    for (const float zc : {z0, z1}) {
      const float t = (zc - o.z()) / d.z();
      if (t >= kTMin && t <= t_max && t < best) {
        const float x = ox + t * d.x(), y = oy + t * d.y();
        if (x * x + y * y <= r * r) best = t;
      }
    }
  }
  return best;
}

}  // namespace

/* What the walks in ray_lanes.inc read of a Scene (a friend of it). */
struct SceneParts {
  using Node = Scene::Node;
  static constexpr int32_t kLink = Scene::kLink;
  static const std::vector<Node>& Nodes(const Scene& s) { return s.nodes_; }
  static const std::vector<ScenePrimitive>& Primitives(const Scene& s) { return s.primitives_; }
  static const std::vector<ScenePrimitive>& Large(const Scene& s) { return s.large_; }
  static const Scene* Source(const Scene& s) { return s.source_; }
};

namespace lanes_portable {
#define SAVE_RAY_LANES_256 0
#include "sim/world/ray_lanes.inc"
#undef SAVE_RAY_LANES_256
}  // namespace lanes_portable

#if SAVE_RAY_HAVE_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
namespace lanes_avx2 {
#define SAVE_RAY_LANES_256 1
#include "sim/world/ray_lanes.inc"
#undef SAVE_RAY_LANES_256
}  // namespace lanes_avx2
#pragma GCC pop_options
#endif

bool WideLanesAvailable() {
#if SAVE_RAY_HAVE_AVX2
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
#else
  return false;
#endif
}

namespace {
// -1 until chosen: the widest lanes available.
std::atomic<int> chosen_lanes{-1};
}  // namespace

PacketLanes CurrentPacketLanes() {
  const int chosen = chosen_lanes.load(std::memory_order_relaxed);
  if (chosen >= 0) return static_cast<PacketLanes>(chosen);
  return WideLanesAvailable() ? PacketLanes::kWide : PacketLanes::kPortable;
}

PacketLanes SetPacketLanes(PacketLanes lanes) {
  if (lanes == PacketLanes::kWide && !WideLanesAvailable()) lanes = PacketLanes::kPortable;
  chosen_lanes.store(static_cast<int>(lanes), std::memory_order_relaxed);
  return lanes;
}

namespace {
ScenePrimitive TrianglePrimitive(uint32_t id, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1, const Eigen::Vector3d& v2) {
  ScenePrimitive p;
  p.kind = ScenePrimitive::Kind::kTriangle;
  p.instance_id = id;
  p.a = v0.cast<float>();
  p.b = (v1 - v0).cast<float>();
  p.c = (v2 - v0).cast<float>();
  return p;
}
}  // namespace

std::vector<ScenePrimitive> WorldPrimitives(const WorldSpec& world) {
  std::vector<ScenePrimitive> out;
  out.push_back(BoxPrimitive(0, world.floor.centre_W, world.floor.half_extents, world.floor.yaw));
  for (const StaticBox& wall : world.walls) out.push_back(BoxPrimitive(0, wall.centre_W, wall.half_extents, wall.yaw));
  for (const auto& mesh : world.structure) {
    for (const auto& tri : mesh->triangles) {
      out.push_back(TrianglePrimitive(0, mesh->vertices[tri[0]], mesh->vertices[tri[1]], mesh->vertices[tri[2]]));
    }
  }
  for (const ObjectSpec& object : world.objects) {
    for (const Part& part : object.model->parts) {
      switch (part.kind) {
        case Part::Kind::kBox: {
          const Eigen::Vector3d centre_M = 0.5 * (part.box_min_M + part.box_max_M);
          out.push_back(BoxPrimitive(object.id, object.pose.ToWorld(centre_M), 0.5 * (part.box_max_M - part.box_min_M),
                                     object.pose.yaw));
          break;
        }
        case Part::Kind::kCylinder: {
          const Eigen::Vector3d c = object.pose.ToWorld({part.centre_M.x(), part.centre_M.y(), 0.0});
          ScenePrimitive p;
          p.kind = ScenePrimitive::Kind::kCylinder;
          p.instance_id = object.id;
          p.a = Eigen::Vector3f(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(part.radius_m));
          p.b = Eigen::Vector3f(static_cast<float>(object.pose.z + part.z_min_m), static_cast<float>(object.pose.z + part.z_max_m), 0.0f);
          out.push_back(p);
          break;
        }
        case Part::Kind::kMesh:
          for (const auto& tri : part.mesh->triangles) {
            out.push_back(TrianglePrimitive(object.id, object.pose.ToWorld(part.mesh->vertices[tri[0]]),
                                            object.pose.ToWorld(part.mesh->vertices[tri[1]]),
                                            object.pose.ToWorld(part.mesh->vertices[tri[2]])));
          }
          break;
      }
    }
  }
  return out;
}

Scene::Scene(const WorldSpec& world) {
  std::vector<ScenePrimitive> all;
  Eigen::Vector3f world_lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), world_hi = -world_lo;
  for (const ScenePrimitive& p : WorldPrimitives(world)) {
    Eigen::Vector3f a, b;
    Bounds(p, &a, &b);
    world_lo = world_lo.cwiseMin(a);
    world_hi = world_hi.cwiseMax(b);
  }
  const Eigen::Vector3f world_extent = world_hi - world_lo;
  for (const ScenePrimitive& p : WorldPrimitives(world)) {
    Eigen::Vector3f a, b;
    Bounds(p, &a, &b);
    const Eigen::Vector3f extent = b - a;
    // Spanning more than half the world in both x and y: the floor, a ceiling.
    if (extent.x() > 0.5f * world_extent.x() && extent.y() > 0.5f * world_extent.y()) {
      large_.push_back(p);
      continue;
    }
    all.push_back(p);
  }
  BuildFrom(all);
}

void Scene::BuildFrom(const std::vector<ScenePrimitive>& all) {
  std::vector<Eigen::Vector3f> lo(all.size()), hi(all.size());
  for (size_t i = 0; i < all.size(); ++i) Bounds(all[i], &lo[i], &hi[i]);
  // What a packet's test of one primitive costs, in visits of an inner node (its two
  // children's box tests, the nearer first, the stack): in a hierarchy the tiles are pruned
  // from (a mesh world's 100 k triangles and more, walked through links into a tree out of
  // the cache) a test is half a visit, in a tile's own small tree one. Measured: a half made
  // rococolab.world's capture 5 % faster and left prof_office.world's as it was, and made
  // the box replicas' tiles 5 % slower; a half for triangles only, in a tree of triangles
  // and boxes, made prof_office.world's 30 % slower.
  const float test_cost = all.size() > kMaxRebuiltPrimitives ? 0.5f : 1.0f;
  std::vector<int> order(all.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  nodes_.clear();
  nodes_.reserve(2 * all.size() + 1);
  if (!all.empty()) Build(order, 0, static_cast<int>(order.size()), lo, hi, test_cost, 0);
  primitives_.clear();
  primitives_.reserve(all.size());
  for (const int i : order) primitives_.push_back(all[i]);
}

namespace {

/* Where a box lies against a pyramid of rays from X_WC's origin (Scene::Pyramid). Each of
   the six faces is a plane in W, f(p) = n . p + d, linear in p, so its least and greatest
   over a box are n . centre -/+ |n| . half extents: one dot product per face decides what
   the box's eight corners would. A box beyond one face (by a millimetre to spare) no ray
   inside the pyramid can reach; a box is convex, so what holds for it holds for all in it,
   and a node left out leaves out its whole subtree. */
class PyramidFaces {
 public:
  enum Side { kOutside, kAcross, kInside };
  PyramidFaces(const Eigen::Isometry3d& X_WC, const Scene::Pyramid& pyramid) {
    const Eigen::Isometry3f X_CW = X_WC.inverse().cast<float>();
    const Eigen::Matrix3f R = X_CW.linear();
    const Eigen::Vector3f t = X_CW.translation();
    // In C (x forward, y left, z up), each face's "beyond" side is g(c) > kMargin for g
    // linear in c = R p + t.
    const Eigen::Vector3f faces_C[6] = {{-1, 0, 0},                 // behind: -x
                                        {1, 0, 0},                  // far: x - depth_max
                                        {-pyramid.y_hi, 1, 0},      // left: y - y_hi x
                                        {pyramid.y_lo, -1, 0},      // right: y_lo x - y
                                        {-pyramid.z_hi, 0, 1},      // up: z - z_hi x
                                        {pyramid.z_lo, 0, -1}};     // down: z_lo x - z
    const float offsets_C[6] = {0, -pyramid.depth_max, 0, 0, 0, 0};
    for (int f = 0; f < 6; ++f) {
      normal_W_[f] = R.transpose() * faces_C[f];
      abs_W_[f] = normal_W_[f].cwiseAbs();
      offset_W_[f] = faces_C[f].dot(t) + offsets_C[f];
    }
  }
  /* Beyond one face, within all six, or across. */
  Side Of(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const {
    const Eigen::Vector3f centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
    Side result = kInside;
    for (int f = 0; f < 6; ++f) {
      const float mid = normal_W_[f].dot(centre) + offset_W_[f], reach = abs_W_[f].dot(half);
      if (mid - reach > kMargin) return kOutside;
      if (mid + reach > -kMargin) result = kAcross;
    }
    return result;
  }

 private:
  static constexpr float kMargin = 1e-3f;
  Eigen::Vector3f normal_W_[6], abs_W_[6];
  float offset_W_[6];
};

}  // namespace

Scene Scene::Visible(const Eigen::Isometry3d& X_WC, float tan_h, float tan_v, float depth_max) const& {
  return Visible(X_WC, Pyramid{-tan_h, tan_h, -tan_v, tan_v, depth_max});
}

Scene Scene::Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid) const& {
  Scene visible;
  Visible(X_WC, pyramid, &visible);
  return visible;
}

void Scene::Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid, Scene* out) const& {
  if (source_ != nullptr) {
    // A pruned scene stands for its source within its own pyramid; what another pyramid
    // sees is the source's to say.
    source_->Visible(X_WC, pyramid, out);
    return;
  }
  if (PrunesInVisible()) {
    Prune(X_WC, pyramid, out);
    return;
  }
  const PyramidFaces faces(X_WC, pyramid);
  const auto outside = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    return faces.Of(lo, hi) == PyramidFaces::kOutside;
  };
  std::vector<ScenePrimitive> kept;
  int stack[kMaxStack];
  int top = 0;
  if (!nodes_.empty()) stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (outside(node.min, node.max)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        Eigen::Vector3f a, b;
        Bounds(primitives_[i], &a, &b);
        if (!outside(a, b)) kept.push_back(primitives_[i]);
      }
      continue;
    }
    stack[top++] = node.first;                             // right child
    stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;   // left child, first out
  }
  out->large_ = large_;
  out->source_ = nullptr;
  out->BuildFrom(kept);
}

void Scene::Prune(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid, Scene* out) const {
  using Side = PyramidFaces::Side;
  constexpr Side kOutside = PyramidFaces::kOutside, kInside = PyramidFaces::kInside;
  const PyramidFaces faces(X_WC, pyramid);
  const auto side = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) { return faces.Of(lo, hi); };
  // First the hierarchy restricted to the pyramid, with explicit children, in post-order:
  // a node whose box is outside goes with its subtree; a node inside, and a node across a
  // face whose children are leaves (or a leaf itself), becomes a link to itself in this
  // scene, with its subtree unchanged; a node left with one child is that child. Linking
  // the small subtrees across a face whole, rather than copying the primitives of theirs
  // that are not outside, leaves a ray a few more primitives to test and the tile nothing
  // to copy: on the mesh worlds, where most of a tile's nodes cross its faces, 5-10 % off
  // a capture. A primitive outside the pyramid is never hit by a ray inside it, so the
  // hits are the same. The scratch is the thread's own, kept from one tile to the next.
  struct Kept {
    Eigen::Vector3f min, max;
    int left = -1, right = -1;   // children in `kept`; both -1 for a link
    int link = -1;               // a link: the node of this scene it stands for
  };
  struct Pruner {
    const Scene& scene;
    const decltype(side)& side_of;
    std::vector<Kept>& kept;
    int Keep(int index) {
      const Node& node = scene.nodes_[index];
      const Side s = side_of(node.min, node.max);
      if (s == kOutside) return -1;
      const bool small = node.count > 0 || (scene.nodes_[index + 1].count > 0 && scene.nodes_[node.first].count > 0);
      if (s == kInside || small) {
        Kept link;
        link.min = node.min;
        link.max = node.max;
        link.link = index;
        kept.push_back(link);
        return static_cast<int>(kept.size()) - 1;
      }
      const int left = Keep(index + 1), right = Keep(node.first);
      if (left < 0 || right < 0) return left < 0 ? right : left;
      Kept inner;
      inner.min = kept[left].min.cwiseMin(kept[right].min);
      inner.max = kept[left].max.cwiseMax(kept[right].max);
      inner.left = left;
      inner.right = right;
      kept.push_back(inner);
      return static_cast<int>(kept.size()) - 1;
    }
    // Then laid out as every hierarchy is: a left child follows its parent.
    void Lay(int k, Scene* out) const {
      const Kept& node = kept[k];
      const int index = static_cast<int>(out->nodes_.size());
      out->nodes_.push_back(Node{node.min, node.max, 0, 0});
      if (node.link >= 0) {
        out->nodes_[index].first = node.link;
        out->nodes_[index].count = kLink;
        return;
      }
      Lay(node.left, out);
      out->nodes_[index].first = static_cast<int32_t>(out->nodes_.size());
      Lay(node.right, out);
    }
  };
  thread_local std::vector<Kept> kept;
  kept.clear();
  Pruner pruner{*this, side, kept};
  out->large_ = large_;
  out->source_ = this;
  out->nodes_.clear();
  out->primitives_.clear();
  const int root = nodes_.empty() ? -1 : pruner.Keep(0);
  if (root < 0) return;
  out->nodes_.reserve(kept.size());
  pruner.Lay(root, out);
}

size_t Scene::num_primitives() const {
  // A pruned scene's links hold their source's subtrees: count what lies under them.
  size_t linked = 0;
  std::vector<int> open;
  for (const Node& node : nodes_) {
    if (node.count != kLink) continue;
    open.push_back(node.first);
    while (!open.empty()) {
      const Node& under = source_->nodes_[open.back()];
      const int index = open.back();
      open.pop_back();
      if (under.count > 0) {
        linked += static_cast<size_t>(under.count);
      } else {
        open.push_back(index + 1);
        open.push_back(under.first);
      }
    }
  }
  return primitives_.size() + large_.size() + linked;
}

int Scene::depth() const {
  int deepest = 0;
  std::vector<std::pair<int, int>> open;   // node, its depth
  if (!nodes_.empty()) open.emplace_back(0, 0);
  while (!open.empty()) {
    const auto [index, d] = open.back();
    open.pop_back();
    deepest = std::max(deepest, d);
    if (nodes_[index].count == 0) {
      open.emplace_back(index + 1, d + 1);
      open.emplace_back(nodes_[index].first, d + 1);
    }
  }
  return deepest;
}

int Scene::Build(std::vector<int>& order, int begin, int end, const std::vector<Eigen::Vector3f>& lo,
                 const std::vector<Eigen::Vector3f>& hi, float test_cost, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3f box_lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f box_hi = -box_lo;
  Eigen::Vector3f c_lo = box_lo, c_hi = box_hi;
  for (int i = begin; i < end; ++i) {
    box_lo = box_lo.cwiseMin(lo[order[i]]);
    box_hi = box_hi.cwiseMax(hi[order[i]]);
    const Eigen::Vector3f c = 0.5f * (lo[order[i]] + hi[order[i]]);
    c_lo = c_lo.cwiseMin(c);
    c_hi = c_hi.cwiseMax(c);
  }
  nodes_[index].min = box_lo;
  nodes_[index].max = box_hi;
  // The walks keep at most depth + 1 nodes on a stack of kMaxStack: from kMedianDepth on
  // the splits halve (20 more levels hold a million primitives), and a node that deep
  // becomes a leaf of whatever it holds.
  if (end - begin == 1 || depth >= kMaxStack - 2) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  // Binned surface-area heuristic: of 16 candidate planes per axis, split where
  // (area of the box: its visit) + test_cost x ((area of left box x primitives left) +
  // (the same on the right)) is smallest; stay a leaf when no split beats testing every
  // primitive here.
  constexpr int kBins = 16;
  const auto area = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const Eigen::Vector3f e = (b - a).cwiseMax(0.0f);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  };
  float best_cost = test_cost * area(box_lo, box_hi) * static_cast<float>(end - begin);
  int best_axis = -1, best_bin = 0;
  for (int axis = 0; axis < 3 && depth < kMedianDepth; ++axis) {
    const float span = c_hi[axis] - c_lo[axis];
    if (span <= 0.0f) continue;
    Eigen::Vector3f bin_lo[kBins], bin_hi[kBins];
    int bin_count[kBins] = {};
    for (int b = 0; b < kBins; ++b) {
      bin_lo[b] = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
      bin_hi[b] = -bin_lo[b];
    }
    for (int i = begin; i < end; ++i) {
      const float c = 0.5f * (lo[order[i]][axis] + hi[order[i]][axis]);
      const int b = std::min(kBins - 1, static_cast<int>(kBins * (c - c_lo[axis]) / span));
      ++bin_count[b];
      bin_lo[b] = bin_lo[b].cwiseMin(lo[order[i]]);
      bin_hi[b] = bin_hi[b].cwiseMax(hi[order[i]]);
    }
    for (int split = 1; split < kBins; ++split) {
      Eigen::Vector3f l_lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), l_hi = -l_lo;
      Eigen::Vector3f r_lo = l_lo, r_hi = l_hi;
      int nl = 0, nr = 0;
      for (int b = 0; b < split; ++b) {
        if (bin_count[b] == 0) continue;
        nl += bin_count[b];
        l_lo = l_lo.cwiseMin(bin_lo[b]);
        l_hi = l_hi.cwiseMax(bin_hi[b]);
      }
      for (int b = split; b < kBins; ++b) {
        if (bin_count[b] == 0) continue;
        nr += bin_count[b];
        r_lo = r_lo.cwiseMin(bin_lo[b]);
        r_hi = r_hi.cwiseMax(bin_hi[b]);
      }
      if (nl == 0 || nr == 0) continue;
      // Descending costs the visit of this node (its two children's box tests). Summed in
      // the order the cost always was, so that at a test_cost of 1 the trees are the same.
      const float split_cost = area(box_lo, box_hi) + test_cost * area(l_lo, l_hi) * nl + test_cost * area(r_lo, r_hi) * nr;
      if (split_cost < best_cost) {
        best_cost = split_cost;
        best_axis = axis;
        best_bin = split;
      }
    }
  }
  if (best_axis < 0 && end - begin <= kMaxLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int mid;
  if (best_axis >= 0) {
    const float span = c_hi[best_axis] - c_lo[best_axis];
    const auto it = std::partition(order.begin() + begin, order.begin() + end, [&](int i) {
      const float c = 0.5f * (lo[i][best_axis] + hi[i][best_axis]);
      return std::min(kBins - 1, static_cast<int>(kBins * (c - c_lo[best_axis]) / span)) < best_bin;
    });
    mid = static_cast<int>(it - order.begin());
  } else {
    // Too many primitives with the same centre for the heuristic, or too deep for it:
    // halve them along the longest axis of their centres.
    mid = (begin + end) / 2;
    const Eigen::Vector3f span = c_hi - c_lo;
    const int axis = span.x() >= span.y() && span.x() >= span.z() ? 0 : (span.y() >= span.z() ? 1 : 2);
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) { return lo[a][axis] + hi[a][axis] < lo[b][axis] + hi[b][axis]; });
  }
  Build(order, begin, mid, lo, hi, test_cost, depth + 1);
  const int right = Build(order, mid, end, lo, hi, test_cost, depth + 1);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

RayHit Scene::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const {
  lanes_portable::Rays<float> r;
  for (int k = 0; k < 3; ++k) {
    r.o[k] = origin[k];
    r.d[k] = direction[k];
    r.inv[k] = 1.0f / direction[k];
  }
  bool hit = false;
  uint32_t id = 0;
  float best_t = t_max;
  lanes_portable::Walk(*this, r, &best_t, [&](float t, bool active, uint32_t instance) {
    // At exactly the best distance the larger instance id wins, whatever came first.
    if (active && (t < best_t || (t == best_t && (!hit || instance > id)))) {
      best_t = t;
      hit = true;
      id = instance;
    }
  });
  return hit ? RayHit{true, best_t, id} : RayHit{};
}

void Scene::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, const float* t_max, RayHit* out,
                 size_t n) const {
  // On the lanes chosen for the process (PacketLanes).
#if SAVE_RAY_HAVE_AVX2
  if (CurrentPacketLanes() == PacketLanes::kWide) {
    lanes_avx2::CastPackets(*this, origin, directions, t_max, out, n);
    return;
  }
#endif
  lanes_portable::CastPackets(*this, origin, directions, t_max, out, n);
}

}  // namespace save::sim
