#include "sim/world/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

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

/* Slab test against [lo, hi]; the entry distance, or +inf when missed within (0, t_max]. */
inline float SlabEntry(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& o,
                       const Eigen::Vector3f& inv, float t_max) {
  float t0 = 0.0f, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    float a = (lo[k] - o[k]) * inv[k];
    float b = (hi[k] - o[k]) * inv[k];
    if (a > b) std::swap(a, b);
    // NaN (0 * inf, origin exactly on a slab plane of a parallel ray) must not reject:
    // the comparisons below are written so that NaN keeps the interval.
    t0 = a > t0 ? a : t0;
    t1 = b < t1 ? b : t1;
  }
  return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
}

/* A box whose yaw is a multiple of 90 degrees: a slab test in W, against the bounds kept
   in a (min) and b (max). */
float IntersectAlignedBox(const ScenePrimitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& inv, float t_max) {
  float t0 = kTMin, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    float a = (p.a[k] - o[k]) * inv[k];
    float b = (p.b[k] - o[k]) * inv[k];
    if (a > b) std::swap(a, b);
    t0 = a > t0 ? a : t0;
    t1 = b < t1 ? b : t1;
  }
  return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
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

float IntersectTriangle(const ScenePrimitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) {
  // Moeller-Trumbore.
  const Eigen::Vector3f pvec = d.cross(p.c);
  const float det = p.b.dot(pvec);
  if (std::abs(det) < 1e-12f) return std::numeric_limits<float>::infinity();
  const float inv = 1.0f / det;
  const Eigen::Vector3f tvec = o - p.a;
  const float u = tvec.dot(pvec) * inv;
  if (u < 0.0f || u > 1.0f) return std::numeric_limits<float>::infinity();
  const Eigen::Vector3f qvec = tvec.cross(p.b);
  const float v = d.dot(qvec) * inv;
  if (v < 0.0f || u + v > 1.0f) return std::numeric_limits<float>::infinity();
  const float t = p.c.dot(qvec) * inv;
  return t >= kTMin && t <= t_max ? t : std::numeric_limits<float>::infinity();
}

inline float Intersect(const ScenePrimitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                       const Eigen::Vector3f& inv, float t_max) {
  switch (p.kind) {
    case ScenePrimitive::Kind::kAlignedBox: return IntersectAlignedBox(p, o, inv, t_max);
    case ScenePrimitive::Kind::kBox: return IntersectBox(p, o, d, t_max);
    case ScenePrimitive::Kind::kCylinder: return IntersectCylinder(p, o, d, t_max);
    case ScenePrimitive::Kind::kTriangle: return IntersectTriangle(p, o, d, t_max);
  }
  return std::numeric_limits<float>::infinity();
}

}  // namespace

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
  std::vector<int> order(all.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  nodes_.clear();
  nodes_.reserve(2 * all.size() + 1);
  if (!all.empty()) Build(order, 0, static_cast<int>(order.size()), lo, hi, 0);
  primitives_.clear();
  primitives_.reserve(all.size());
  for (const int i : order) primitives_.push_back(all[i]);
}

Scene Scene::Visible(const Eigen::Isometry3d& X_WC, float tan_h, float tan_v, float depth_max) const {
  return Visible(X_WC, Pyramid{-tan_h, tan_h, -tan_v, tan_v, depth_max});
}

Scene Scene::Visible(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid) const {
  const Eigen::Isometry3f X_CW = X_WC.inverse().cast<float>();
  // A box is left out when all eight corners lie beyond one face of the pyramid (with a
  // millimetre to spare): then no ray inside the pyramid can reach it. A box is convex, so
  // what holds for its corners holds for everything in it: a node left out leaves out its
  // whole subtree.
  constexpr float kMargin = 1e-3f;
  const auto outside = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    bool all_behind = true, all_far = true, all_left = true, all_right = true, all_up = true, all_down = true;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3f corner_W((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
      const Eigen::Vector3f c = X_CW * corner_W;   // x forward, y left, z up
      all_behind = all_behind && c.x() < -kMargin;
      all_far = all_far && c.x() > pyramid.depth_max + kMargin;
      all_left = all_left && c.y() > c.x() * pyramid.y_hi + kMargin;
      all_right = all_right && c.y() < c.x() * pyramid.y_lo - kMargin;
      all_up = all_up && c.z() > c.x() * pyramid.z_hi + kMargin;
      all_down = all_down && c.z() < c.x() * pyramid.z_lo - kMargin;
    }
    return all_behind || all_far || all_left || all_right || all_up || all_down;
  };
  if (PrunesInVisible()) return Pruned(X_WC, pyramid);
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
  Scene visible;
  visible.large_ = large_;
  visible.BuildFrom(kept);
  return visible;
}

Scene Scene::Pruned(const Eigen::Isometry3d& X_WC, const Pyramid& pyramid) const {
  // The test of Visible() with its six faces as planes in W: f(p) = n . p + d, linear in
  // p, is smallest over a box at n . centre - |n| . half extents, so one dot product per
  // face decides what eight transformed corners do.
  const Eigen::Isometry3f X_CW = X_WC.inverse().cast<float>();
  const Eigen::Matrix3f R = X_CW.linear();
  const Eigen::Vector3f t = X_CW.translation();
  constexpr float kMargin = 1e-3f;
  // In C, each face's "beyond" side is g(c) > kMargin for g linear in c = R p + t.
  const Eigen::Vector3f faces_C[6] = {{-1, 0, 0},                 // behind: -x
                                      {1, 0, 0},                  // far: x - depth_max
                                      {-pyramid.y_hi, 1, 0},      // left: y - y_hi x
                                      {pyramid.y_lo, -1, 0},      // right: y_lo x - y
                                      {-pyramid.z_hi, 0, 1},      // up: z - z_hi x
                                      {pyramid.z_lo, 0, -1}};     // down: z_lo x - z
  const float offsets_C[6] = {0, -pyramid.depth_max, 0, 0, 0, 0};
  Eigen::Vector3f normal_W[6], abs_W[6];
  float offset_W[6];
  for (int f = 0; f < 6; ++f) {
    normal_W[f] = R.transpose() * faces_C[f];
    abs_W[f] = normal_W[f].cwiseAbs();
    offset_W[f] = faces_C[f].dot(t) + offsets_C[f];
  }
  const auto outside = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    const Eigen::Vector3f centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
    for (int f = 0; f < 6; ++f) {
      if (normal_W[f].dot(centre) - abs_W[f].dot(half) + offset_W[f] > kMargin) return true;
    }
    return false;
  };
  // First the hierarchy restricted to the pyramid, with explicit children: a node whose
  // box is outside goes with its subtree, a leaf keeps the primitives whose boxes are
  // inside, and a node left with one child is that child.
  struct Kept {
    Eigen::Vector3f min, max;
    int left = -1, right = -1;   // children in `kept`; both -1 for a leaf
    int first = 0, count = 0;    // a leaf's primitives in `chosen`
  };
  std::vector<Kept> kept;
  std::vector<int> chosen;
  const std::function<int(int)> keep = [&](int index) -> int {
    const Node& node = nodes_[index];
    if (outside(node.min, node.max)) return -1;
    if (node.count > 0) {
      Kept leaf;
      leaf.min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
      leaf.max = -leaf.min;
      leaf.first = static_cast<int>(chosen.size());
      for (int i = node.first; i < node.first + node.count; ++i) {
        Eigen::Vector3f a, b;
        Bounds(primitives_[i], &a, &b);
        if (outside(a, b)) continue;
        chosen.push_back(i);
        leaf.min = leaf.min.cwiseMin(a);
        leaf.max = leaf.max.cwiseMax(b);
      }
      leaf.count = static_cast<int>(chosen.size()) - leaf.first;
      if (leaf.count == 0) return -1;
      kept.push_back(leaf);
      return static_cast<int>(kept.size()) - 1;
    }
    const int left = keep(index + 1), right = keep(node.first);
    if (left < 0 || right < 0) return left < 0 ? right : left;
    Kept inner;
    inner.min = kept[left].min.cwiseMin(kept[right].min);
    inner.max = kept[left].max.cwiseMax(kept[right].max);
    inner.left = left;
    inner.right = right;
    kept.push_back(inner);
    return static_cast<int>(kept.size()) - 1;
  };
  Scene visible;
  visible.large_ = large_;
  const int root = nodes_.empty() ? -1 : keep(0);
  if (root < 0) return visible;
  // Then laid out as every hierarchy is: a left child follows its parent, the primitives
  // in leaf order.
  visible.nodes_.reserve(kept.size());
  visible.primitives_.reserve(chosen.size());
  const std::function<void(int)> lay = [&](int k) {
    const Kept& node = kept[k];
    const int index = static_cast<int>(visible.nodes_.size());
    visible.nodes_.push_back(Node{node.min, node.max, 0, 0});
    if (node.left < 0) {
      visible.nodes_[index].first = static_cast<int32_t>(visible.primitives_.size());
      visible.nodes_[index].count = node.count;
      for (int i = node.first; i < node.first + node.count; ++i) visible.primitives_.push_back(primitives_[chosen[i]]);
      return;
    }
    lay(node.left);
    visible.nodes_[index].first = static_cast<int32_t>(visible.nodes_.size());
    lay(node.right);
  };
  lay(root);
  return visible;
}

size_t Scene::num_primitives() const { return primitives_.size() + large_.size(); }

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
                 const std::vector<Eigen::Vector3f>& hi, int depth) {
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
  // (area of left box x primitives left) + (area of right box x primitives right) is
  // smallest; stay a leaf when no split beats testing every primitive here.
  constexpr int kBins = 16;
  const auto area = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const Eigen::Vector3f e = (b - a).cwiseMax(0.0f);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  };
  float best_cost = area(box_lo, box_hi) * static_cast<float>(end - begin);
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
      // One extra box test per child is the price of descending.
      const float cost = area(box_lo, box_hi) + area(l_lo, l_hi) * nl + area(r_lo, r_hi) * nr;
      if (cost < best_cost) {
        best_cost = cost;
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
  Build(order, begin, mid, lo, hi, depth + 1);
  const int right = Build(order, mid, end, lo, hi, depth + 1);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

RayHit Scene::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const {
  return CastOne(origin, direction, t_max);
}

void Scene::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, const float* t_max, RayHit* out,
                 size_t n) const {
  for (size_t i = 0; i < n; ++i) out[i] = CastOne(origin, directions[i], t_max[i]);
}

inline RayHit Scene::CastOne(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_max) const {
  RayHit best;
  float best_t = t_max;
  const Eigen::Vector3f inv(1.0f / direction.x(), 1.0f / direction.y(), 1.0f / direction.z());
  for (const ScenePrimitive& p : large_) {
    const float t = Intersect(p, origin, direction, inv, best_t);
    if (t <= best_t) {
      best_t = t;
      best = {true, t, p.instance_id};
    }
  }
  if (nodes_.empty()) return best;
  // Each entry: a node and the distance at which the ray enters its box, tested when its
  // parent was visited; entries beyond the best hit so far are dropped without a test.
  int stack[kMaxStack];
  float stack_t[kMaxStack];
  int top = 0;
  const float t_root = SlabEntry(nodes_[0].min, nodes_[0].max, origin, inv, best_t);
  if (t_root <= best_t) {
    stack[top] = 0;
    stack_t[top++] = t_root;
  }
  while (top > 0) {
    --top;
    if (stack_t[top] > best_t) continue;
    const int index = stack[top];
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const float t = Intersect(primitives_[i], origin, direction, inv, best_t);
        if (t <= best_t) {
          best_t = t;
          best = {true, t, primitives_[i].instance_id};
        }
      }
      continue;
    }
    // Visit the nearer child first so that its hits prune the farther one.
    const int left = index + 1;
    const int right = node.first;
    const float t_left = SlabEntry(nodes_[left].min, nodes_[left].max, origin, inv, best_t);
    const float t_right = SlabEntry(nodes_[right].min, nodes_[right].max, origin, inv, best_t);
    const bool left_first = t_left <= t_right;
    const int near = left_first ? left : right, far = left_first ? right : left;
    const float t_near = left_first ? t_left : t_right, t_far = left_first ? t_right : t_left;
    if (t_far <= best_t) {
      stack[top] = far;
      stack_t[top++] = t_far;
    }
    if (t_near <= best_t) {
      stack[top] = near;
      stack_t[top++] = t_near;
    }
  }
  return best;
}

}  // namespace save::sim
