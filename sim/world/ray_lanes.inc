// The lane-generic half of the ray caster: the ray-primitive tests, the hierarchy walk and
// the packet cast. ray_caster.cc includes this file twice, into namespaces of their own:
// once with eight lanes as two halves of four (SSE, NEON), once compiled for AVX2 with one
// vector of eight (SAVE_RAY_LANES_256), and picks one at run time (PacketLanes). It has no
// include guard for that reason, and is part of no other file. Everything in it stays in
// the anonymous namespace below and it includes nothing: a function with external linkage,
// or a header first included here, would be compiled for AVX2 and could be linked into
// the portable code.
#if !defined(SAVE_RAY_LANES_256)
#error "ray_lanes.inc is included by ray_caster.cc only, with SAVE_RAY_LANES_256 defined"
#endif
namespace {

// The ray-primitive tests are written once, for a lane type F: float for one ray, F8 for a
// packet of eight rays from one origin, held as two F4s (the vector extension GCC and clang
// share: SSE on x86-64, NEON on arm64), or in the AVX2 copy as one vector of eight. An
// operation on a packet is the same IEEE operation in each lane (this file is built without
// floating-point contraction), so a ray gets the same numbers in a packet as alone.
using F4 = float __attribute__((vector_size(16)));
using M4 = int32_t __attribute__((vector_size(16)));   // a lane mask: all ones or all zeros
constexpr float kInf = std::numeric_limits<float>::infinity();

inline float Select(bool m, float a, float b) { return m ? a : b; }
inline F4 Select(M4 m, F4 a, F4 b) {
  return reinterpret_cast<F4>((reinterpret_cast<M4>(a) & m) | (reinterpret_cast<M4>(b) & ~m));
}
inline float Abs(float a) { return std::abs(a); }
inline F4 Abs(F4 a) { return reinterpret_cast<F4>(reinterpret_cast<M4>(a) & (M4{} + 0x7fffffff)); }
/* a > b ? a : b, and a < b ? a : b, lane by lane (so b when either is NaN): what SSE's
   maxps and minps compute. */
inline float Max2(float a, float b) { return a > b ? a : b; }
inline float Min2(float a, float b) { return a < b ? a : b; }
inline F4 Max2(F4 a, F4 b) {
#if defined(__SSE__)
  return _mm_max_ps(a, b);
#else
  return Select(a > b, a, b);
#endif
}
inline F4 Min2(F4 a, F4 b) {
#if defined(__SSE__)
  return _mm_min_ps(a, b);
#else
  return Select(a < b, a, b);
#endif
}
inline bool Any(M4 m) {
#if defined(__SSE__)
  return __builtin_ia32_movmskps(reinterpret_cast<F4>(m)) != 0;
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}
inline float Min(F4 a) { return std::min(std::min(a[0], a[1]), std::min(a[2], a[3])); }

constexpr int kLanes = 8;   // rays per packet
#if SAVE_RAY_LANES_256
/* Eight lanes in one 256-bit vector (the AVX2 copy of this file). */
using F8 = float __attribute__((vector_size(32)));
using M8 = int32_t __attribute__((vector_size(32)));
inline F8 Select(M8 m, F8 a, F8 b) {
  return reinterpret_cast<F8>((reinterpret_cast<M8>(a) & m) | (reinterpret_cast<M8>(b) & ~m));
}
inline F8 Abs(F8 a) { return reinterpret_cast<F8>(reinterpret_cast<M8>(a) & (M8{} + 0x7fffffff)); }
// vmaxps and vminps: a > b ? a : b and a < b ? a : b, lane by lane, as maxps and minps.
inline F8 Max2(F8 a, F8 b) { return _mm256_max_ps(a, b); }
inline F8 Min2(F8 a, F8 b) { return _mm256_min_ps(a, b); }
inline bool Any(M8 m) { return _mm256_movemask_ps(reinterpret_cast<F8>(m)) != 0; }
inline float Min(F8 x) { return Min(Min2(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1))); }
inline F8 Broadcast8(float x) { return F8{} + x; }
inline void SetLane(F8& x, int l, float v) { x[l] = v; }
/* The eight lanes from v[0..7], built in registers. */
inline F8 FromLanes(const float* v) { return F8{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]}; }
#else
/* Eight lanes as two F4s: eight rays share one walk of the hierarchy, with the arithmetic
   of two. */
struct M8 {
  M4 a, b;
  int32_t operator[](int l) const { return l < 4 ? a[l] : b[l - 4]; }
};
inline M8 operator&(M8 x, M8 y) { return {x.a & y.a, x.b & y.b}; }
inline M8 operator|(M8 x, M8 y) { return {x.a | y.a, x.b | y.b}; }
inline M8& operator|=(M8& x, M8 y) { return x = x | y; }
inline M8 operator~(M8 x) { return {~x.a, ~x.b}; }
inline M8 operator&(M8 x, int32_t y) { return {x.a & y, x.b & y}; }
inline M8 operator<(M8 x, int32_t y) { return {x.a < y, x.b < y}; }
struct F8 {
  F4 a, b;
  float operator[](int l) const { return l < 4 ? a[l] : b[l - 4]; }
  void Set(int l, float x) {
    if (l < 4) {
      a[l] = x;
    } else {
      b[l - 4] = x;
    }
  }
};
inline F8 operator+(F8 x, F8 y) { return {x.a + y.a, x.b + y.b}; }
inline F8 operator-(F8 x, F8 y) { return {x.a - y.a, x.b - y.b}; }
inline F8 operator*(F8 x, F8 y) { return {x.a * y.a, x.b * y.b}; }
inline F8 operator*(F8 x, float y) { return {x.a * y, x.b * y}; }
inline F8 operator*(float x, F8 y) { return {x * y.a, x * y.b}; }
inline F8 operator/(float x, F8 y) { return {x / y.a, x / y.b}; }
inline M8 operator<(F8 x, F8 y) { return {x.a < y.a, x.b < y.b}; }
inline M8 operator<=(F8 x, F8 y) { return {x.a <= y.a, x.b <= y.b}; }
inline M8 operator==(F8 x, F8 y) { return {x.a == y.a, x.b == y.b}; }
inline M8 operator<(F8 x, float y) { return {x.a < y, x.b < y}; }
inline M8 operator>(F8 x, float y) { return {x.a > y, x.b > y}; }
inline M8 operator>=(F8 x, float y) { return {x.a >= y, x.b >= y}; }
inline F8 Select(M8 m, F8 x, F8 y) { return {Select(m.a, x.a, y.a), Select(m.b, x.b, y.b)}; }
inline F8 Abs(F8 x) { return {Abs(x.a), Abs(x.b)}; }
inline F8 Max2(F8 x, F8 y) { return {Max2(x.a, y.a), Max2(x.b, y.b)}; }
inline F8 Min2(F8 x, F8 y) { return {Min2(x.a, y.a), Min2(x.b, y.b)}; }
inline bool Any(M8 m) { return Any(m.a | m.b); }
inline float Min(F8 x) { return Min(Min2(x.a, x.b)); }
inline F8 Broadcast8(float x) { return F8{F4{} + x, F4{} + x}; }
inline void SetLane(F8& x, int l, float v) { x.Set(l, v); }
inline F8 FromLanes(const float* v) { return F8{F4{v[0], v[1], v[2], v[3]}, F4{v[4], v[5], v[6], v[7]}}; }
#endif
inline bool Any(bool m) { return m; }
inline float Min(float a) { return a; }
inline bool AndNot(bool a, bool b) { return a && !b; }
inline M8 AndNot(M8 a, M8 b) { return a & ~b; }

/* x in every lane. */
template <class F>
inline F Lanes(float x) {
  return Broadcast8(x);
}
template <>
inline float Lanes<float>(float x) {
  return x;
}

/* How far past its best hit so far a ray still opens a box: by 2^-20 of the distance, some
   eight units in the last place, so that the rounding of a box's entry distance does not
   hide a surface in it that is nearer than the best hit; with exact ties going to the
   larger instance id (Cast), which surface a ray finds then does not depend on the order in
   which the boxes are opened, and a ray finds the same alone as in any packet. The limit:
   a primitive whose computed distance falls more than that below its box's (a grazing ray
   on a sliver of a triangle) may still be found in one order and not another, when another
   surface lies within that gap; on 100 poses of each of the worlds (61 M rays of meshes)
   none did. */
inline float Reach(float best_t) { return best_t * (1.0f + 0x1p-20f); }
inline F8 Reach(F8 best_t) { return best_t * (1.0f + 0x1p-20f); }

/* One ray, or a packet of them, from one origin: the directions and their inverses. */
template <class F>
struct Rays {
  using Mask = std::conditional_t<std::is_same_v<F, float>, bool, M8>;
  float o[3];
  F d[3], inv[3];
};

/* Slab test of the rays against [lo, hi] for t in [t_min, t_max]: the entry distance, or
   +inf when missed. NaN (0 * inf: the origin exactly on a slab plane of a ray parallel to
   it) must not reject: the comparisons are written so that NaN keeps the interval. */
template <class F>
inline F Slab(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Rays<F>& r, F t_min, F t_max) {
  F t0 = t_min, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    const F a = (lo[k] - r.o[k]) * r.inv[k];
    const F b = (hi[k] - r.o[k]) * r.inv[k];
    // near = a > b ? b : a and far = a > b ? a : b: a NaN a or b gives a and b.
    const F near = Min2(b, a), far = Max2(a, b);
    t0 = Max2(near, t0);
    t1 = Min2(far, t1);
  }
  return Select(t0 <= t1, t0, Lanes<F>(kInf));
}

/* Moeller-Trumbore, against the triangle a, a + b, a + c. What depends only on the origin
   and the triangle (tvec = o - a, qvec = tvec x b, c . qvec) is shared by the lanes. The
   dot products add as Eigen's do, x + (y + z), so a ray meets a mesh where it always has. */
template <class F>
inline F Triangle(const ScenePrimitive& p, const Rays<F>& r, F t_max) {
  using Mask = typename Rays<F>::Mask;
  const F* d = r.d;
  const F px = d[1] * p.c.z() - d[2] * p.c.y();   // pvec = d x c
  const F py = d[2] * p.c.x() - d[0] * p.c.z();
  const F pz = d[0] * p.c.y() - d[1] * p.c.x();
  const F det = p.b.x() * px + (p.b.y() * py + p.b.z() * pz);
  const F inv = 1.0f / det;
  const float tx = r.o[0] - p.a.x(), ty = r.o[1] - p.a.y(), tz = r.o[2] - p.a.z();
  const float qx = ty * p.b.z() - tz * p.b.y();
  const float qy = tz * p.b.x() - tx * p.b.z();
  const float qz = tx * p.b.y() - ty * p.b.x();
  const F u = (tx * px + (ty * py + tz * pz)) * inv;
  const F v = (d[0] * qx + (d[1] * qy + d[2] * qz)) * inv;
  const F t = (p.c.x() * qx + (p.c.y() * qy + p.c.z() * qz)) * inv;
  const Mask miss = Mask(Abs(det) < 1e-12f) | Mask(u < 0.0f) | Mask(u > 1.0f) | Mask(v < 0.0f) | Mask(u + v > 1.0f);
  const Mask in_range = Mask(t >= kTMin) & Mask(t <= t_max);
  return Select(AndNot(in_range, miss), t, Lanes<F>(kInf));
}

/* The first hit of the rays on p within (kTMin, t_max], or +inf. */
inline float Intersect(const ScenePrimitive& p, const Rays<float>& r, float t_max) {
  switch (p.kind) {
    case ScenePrimitive::Kind::kAlignedBox: return Slab(p.a, p.b, r, kTMin, t_max);
    case ScenePrimitive::Kind::kBox: return IntersectBox(p, Eigen::Vector3f(r.o[0], r.o[1], r.o[2]), Eigen::Vector3f(r.d[0], r.d[1], r.d[2]), t_max);
    case ScenePrimitive::Kind::kCylinder:
      return IntersectCylinder(p, Eigen::Vector3f(r.o[0], r.o[1], r.o[2]), Eigen::Vector3f(r.d[0], r.d[1], r.d[2]), t_max);
    case ScenePrimitive::Kind::kTriangle: return Triangle(p, r, t_max);
  }
  return kInf;
}

inline F8 Intersect(const ScenePrimitive& p, const Rays<F8>& r, F8 t_max) {
  switch (p.kind) {
    case ScenePrimitive::Kind::kAlignedBox: return Slab(p.a, p.b, r, Lanes<F8>(kTMin), t_max);
    case ScenePrimitive::Kind::kTriangle: return Triangle(p, r, t_max);
    case ScenePrimitive::Kind::kBox:
    case ScenePrimitive::Kind::kCylinder: break;
  }
  // A turned box or a cylinder: one lane at a time.
  F8 t{};
  for (int l = 0; l < kLanes; ++l) {
    Rays<float> one;
    for (int k = 0; k < 3; ++k) {
      one.o[k] = r.o[k];
      one.d[k] = r.d[k][l];
      one.inv[k] = r.inv[k][l];
    }
    SetLane(t, l, Intersect(p, one, t_max[l]));
  }
  return t;
}

/* The walk of both forms of Cast, for one ray or a packet: calls take(t, active lanes,
   instance id) for every primitive it tests, which keeps a lane's hit when t <= *best_t and
   lowers *best_t to it. */
template <class R, class F, class Take>
inline void Walk(const Scene& scene, const R& r, F* best_t, const Take& take) {
  using Mask = typename R::Mask;
  using Node = SceneParts::Node;
  const std::vector<Node>& nodes = SceneParts::Nodes(scene);
  const Scene* const source = SceneParts::Source(scene);
  const Mask all = F{} == F{};
  for (const ScenePrimitive& p : SceneParts::Large(scene)) take(Intersect(p, r, *best_t), all, p.instance_id);
  if (nodes.empty()) return;
  // Each entry: a node and the distance at which each ray enters its box, tested when its
  // parent was visited; a ray whose best hit so far is nearer does not open it. A node of
  // the source scene (under a link) is entered as ~index. The stack holds at most one entry
  // per level: pruning only drops nodes, so a link stands no deeper than its node does in
  // the source, and a walk through it goes no deeper than the source's 62 levels.
  int stack[kMaxStack];
  F stack_t[kMaxStack];
  int top = 0;
  const F t_root = Slab(nodes[0].min, nodes[0].max, r, F{}, Reach(*best_t));
  if (Any(t_root <= Reach(*best_t))) {
    stack[top] = 0;
    stack_t[top++] = t_root;
  }
  while (top > 0) {
    --top;
    const F reach = Reach(*best_t);
    const Mask active = stack_t[top] <= reach;
    if (!Any(active)) continue;
    int index = stack[top];
    const Scene* in = &scene;
    if (index < 0) {
      in = source;
      index = ~index;
    }
    const Node* node = &SceneParts::Nodes(*in)[index];
    if (node->count == SceneParts::kLink) {
      in = source;
      index = node->first;
      node = &SceneParts::Nodes(*in)[index];
    }
    if (node->count > 0) {
      for (int i = node->first; i < node->first + node->count; ++i) {
        const ScenePrimitive& p = SceneParts::Primitives(*in)[i];
        take(Intersect(p, r, *best_t), active, p.instance_id);
      }
      continue;
    }
    // Visit the nearer child first so that its hits prune the farther one.
    const int left = index + 1;
    const int right = node->first;
    const F none = Lanes<F>(kInf);
    const std::vector<Node>& in_nodes = SceneParts::Nodes(*in);
    const F t_left = Select(active, Slab(in_nodes[left].min, in_nodes[left].max, r, F{}, reach), none);
    const F t_right = Select(active, Slab(in_nodes[right].min, in_nodes[right].max, r, F{}, reach), none);
    const bool left_first = Min(t_left) <= Min(t_right);
    const int near = left_first ? left : right, far = left_first ? right : left;
    const F t_near = left_first ? t_left : t_right, t_far = left_first ? t_right : t_left;
    const bool from_source = in != &scene;
    if (Any(t_far <= reach)) {
      stack[top] = from_source ? ~far : far;
      stack_t[top++] = t_far;
    }
    if (Any(t_near <= reach)) {
      stack[top] = from_source ? ~near : near;
      stack_t[top++] = t_near;
    }
  }
}

/* Scene::Cast of n rays from one origin, in packets of kLanes. */
void CastPackets(const Scene& scene, const Eigen::Vector3f& origin, const Eigen::Vector3f* directions,
                 const float* t_max, RayHit* out, size_t n) {
  // Packets of eight neighbouring rays walk the hierarchy together: a node is opened when
  // one of them enters it, and each lane keeps its own nearest hit.
  for (size_t first = 0; first < n; first += kLanes) {
    const size_t lanes = std::min<size_t>(kLanes, n - first);
    Rays<F8> r;
    for (int k = 0; k < 3; ++k) r.o[k] = origin[k];
    // The lanes are gathered into registers whole: set one by one in memory, each vector
    // would be read back before its eight stores could be forwarded to the read. The
    // inverses divide lane by lane, the same IEEE division as one ray's.
    float d[3][kLanes], range[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      // A short packet is filled up with its first ray and no range: a lane that never hits.
      const size_t i = first + (static_cast<size_t>(l) < lanes ? l : 0);
      for (int k = 0; k < 3; ++k) d[k][l] = directions[i][k];
      range[l] = static_cast<size_t>(l) < lanes ? t_max[i] : -1.0f;
    }
    for (int k = 0; k < 3; ++k) {
      r.d[k] = FromLanes(d[k]);
      r.inv[k] = 1.0f / r.d[k];
    }
    F8 best_t = FromLanes(range);
    // Each lane's instance id with its top bit flipped, so that the signed lane compare
    // orders ids as the unsigned ids they are (a lone ray compares uint32).
    M8 hit = {}, id = {};
    Walk(scene, r, &best_t, [&](F8 t, M8 active, uint32_t instance) {
      const int32_t lane_id = static_cast<int32_t>(instance ^ 0x80000000u);
      const M8 take = active & ((t < best_t) | ((t == best_t) & (~hit | (id < lane_id))));
      best_t = Select(take, t, best_t);
      hit |= take;
      id = (id & ~take) | (take & lane_id);
    });
    for (size_t l = 0; l < lanes; ++l) {
      out[first + l] = hit[l] ? RayHit{true, best_t[l], static_cast<uint32_t>(id[l]) ^ 0x80000000u} : RayHit{};
    }
  }
}

}  // namespace
