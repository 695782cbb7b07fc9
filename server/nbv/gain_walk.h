// How a gain metric plugs into the ray walk.
//
// A metric is a small struct with:
//   static constexpr bool kNeedsEntropy;                    // whether InBox reads v.h
//   void InBox(const InBoxVoxel& v, const SemanticMap& map);   // one in-box voxel of a ray
//   void EndRay(const RayOutcome& ray);                     // the ray is over
//   double Result() const;                                  // after the last ray
// and optionally
//   bool RayDone() const;   // true once nothing further along the ray can change its score
//                           // (EndRay then sees the outcome up to the voxel it said so at)
//   static constexpr bool kPassesBesideHits = true;   // an occupied voxel the ray crosses
//                           // beside its hits reaches it as empty space (PassesBesideHits)
// MetricScorer<Metric> runs the part every metric shares (the in-box test, p and H(p),
// the visibility product, where a ray ends) and calls the metric's members directly:
// the metric is chosen once per query, when ComputeGain picks its compute function, so
// the per-voxel loop has no switch and no virtual call. GainMetricOf<Metric> makes
// its GainMetricInfo. gains/unobserved_voxel.cc is the smallest example.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "server/map/ray_keys.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/occlusion_grid.h"

namespace save::planner {
namespace gain_detail {

// A ray whose visibility fell below this ends: all it could add is below 2e-6 (a run of
// unknown voxels halves it each time), far under any gain threshold.
constexpr double kMinVisibility = 1e-6;

inline double Entropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

inline double Probability(float log_odds) {
  return std::isnan(log_odds) ? 0.5 : 1.0 - 1.0 / (1.0 + std::exp(double(log_odds)));
}

}  // namespace gain_detail

/* The part of a metric whose gain is the sum over rays of what each ray's voxels add
   (`ray`): the metric's InBox adds to `ray`. */
struct SumOverRays {
  double ray = 0.0, total = 0.0;
  void EndRay(const RayOutcome&) {
    total += ray;
    ray = 0.0;
  }
  double Result() const { return total; }
};

/* Whether a metric has RayDone(): then a ray's walk ends as soon as it says so. */
template <class M, class = void>
struct EndsRaysEarly : std::false_type {};
template <class M>
struct EndsRaysEarly<M, std::void_t<decltype(std::declval<const M&>().RayDone())>> : std::true_type {};

/* A metric's kPassesBesideHits, false when it has none. */
template <class M, class = void>
struct PassesBesideHitsOf : std::false_type {};
template <class M>
struct PassesBesideHitsOf<M, std::void_t<decltype(M::kPassesBesideHits)>> : std::bool_constant<M::kPassesBesideHits> {};

/* Whether k lies in the box of keys [lo, hi] (inclusive). */
inline bool InKeyBox(const VoxelKey& k, const VoxelKey& lo, const VoxelKey& hi) {
  return k.x >= lo.x && k.x <= hi.x && k.y >= lo.y && k.y <= hi.y && k.z >= lo.z && k.z <= hi.z;
}

/* Whether one of the voxel's 6 neighbours is occupied. */
bool NextToOccupied(const SemanticMap& map, const VoxelKey& k);

template <class Metric>
class MetricScorer final : public RayScorer {
 public:
  static constexpr bool kPassesBesideHits = PassesBesideHitsOf<Metric>::value;

  MetricScorer(const SemanticMap& map, const GainQuery& query)
      : RayScorer(&rays_), map_(map), rays_(map, query), occupied_log_odds_(map.occupied_log_odds()) {}

  // Inlined into the walk (WalkRays calls it through the concrete type): a call per voxel
  // costs more than the visit.
  [[gnu::always_inline]] bool Visit(const VoxelKey& key, float log_odds) override {
    // Outside the target's box only an occupied voxel hides it (NaN, unknown, compares false).
    if (!InKeyBox(key, rays_.box_lo, rays_.box_hi)) return !(log_odds >= occupied_log_odds_);
    return VisitInBox(key, log_odds);
  }

  void EndRay() override {
    metric_.EndRay(outcome_);
    outcome_ = RayOutcome();
    visibility_ = 1.0;
    previous_unknown_ = seen_known_in_box_ = false;
    first_in_box_ = true;
  }

  double Result() const override { return metric_.Result(); }

 private:
  [[gnu::always_inline]] bool VisitInBox(const VoxelKey& key, float log_odds) {
    const VoxelState state = map_.StateOf(log_odds);
    static const double kUnknownEntropy = gain_detail::Entropy(0.5);
    double p = 0.5, q = 0.5, h = Metric::kNeedsEntropy ? kUnknownEntropy : 0.0;
    if (!std::isnan(log_odds)) Known(log_odds, &p, &q, &h);
    outcome_.hit_box = true;
    metric_.InBox(InBoxVoxel{key, state, visibility_, p, h, first_in_box_, previous_unknown_, seen_known_in_box_}, map_);
    first_in_box_ = false;
    if (state != VoxelState::kUnknown) seen_known_in_box_ = true;
    if (state == VoxelState::kOccupied) {
      outcome_.ended_occupied = true;
      return false;   // the ray ends on the surface
    }
    previous_unknown_ = state == VoxelState::kUnknown;
    // The ray's outcome is up to date with this voxel: a metric that is done ends it here.
    if constexpr (EndsRaysEarly<Metric>::value) {
      if (metric_.RayDone()) return false;
    }
    visibility_ *= q;   // 1 - p
    // Below this the voxels further along cannot show in any score: the ray ends.
    return visibility_ >= gain_detail::kMinVisibility;
  }

  static constexpr int kMemoBits = 8;
  static constexpr size_t kMemoSize = size_t{1} << kMemoBits;
  struct Memo {
    uint32_t bits = 0x7FC00000u;   // a NaN's: no known voxel's log-odds, so an empty slot
    double p = 0.5, q = 0.5, h = 0.0;   // q = 1 - p, kept to shorten the visibility's chain
  };
  /* p, 1 - p and H(p) of a log-odds, remembered in a small table by the value's bits: a map's
     known voxels take few distinct values (sums of the hit and miss steps, clamped), so
     runs of them cost no exp() or log(), and a ray crossing voxels of a few values in turn
     (the keep-thin map's many small miss steps) keeps them all. The slot is a Fibonacci
     hash of the bits: nearby floats differ in their low bits, which the multiplication
     carries into the top ones. Counted over an S-AvE+ rococolab episode (936 M lookups),
     64 slots indexed by bits ^ bits >> 13 missed 8.7 % of the time, 256 by the hash
     0.06 %, and the episode's gain time fell by a tenth. */
  void Known(float log_odds, double* p, double* q, double* h) {
    uint32_t bits;
    std::memcpy(&bits, &log_odds, sizeof bits);
    Memo& m = memo_[(bits * 2654435761u) >> (32 - kMemoBits)];
    if (m.bits != bits) Fill(&m, bits, log_odds);   // NaN (unknown) never gets here
    *p = m.p;
    *q = m.q;
    *h = m.h;
  }
  /* Out of line, so that the per-voxel path stays small enough to be inlined into the walk. */
  [[gnu::noinline]] static void Fill(Memo* m, uint32_t bits, float log_odds) {
    m->bits = bits;
    m->p = gain_detail::Probability(log_odds);
    m->q = 1.0 - m->p;
    m->h = Metric::kNeedsEntropy ? gain_detail::Entropy(m->p) : 0.0;
  }

  const SemanticMap& map_;
  const GainRays rays_;
  const float occupied_log_odds_;
  // What follows changes with every voxel scored; other threads read the rays above while
  // this thread scores (WalkRays), so it starts on a cache line of its own.
  alignas(64) Metric metric_;
  Memo memo_[kMemoSize];
  // The current ray.
  RayOutcome outcome_;
  double visibility_ = 1.0;
  bool previous_unknown_ = false, first_in_box_ = true, seen_known_in_box_ = false;
};

/* One ray of the fast walk, set up: its DDA, started where the occlusion grid shows the
   stretch before the box clear, and the steps after which it is past the box. */
struct GainRay {
  RayDda dda;
  size_t max_steps = 0;
};

/* The first half of a ray of the fast walk: false when the ray cannot reach the target's
   box (it is not walked at all), else its DDA set up, the skip of its clear start still to
   be applied (SkipRayStart, SkipRayStarts). */
inline bool PrepareRay(const SemanticMap& map, const GainQuery& query, const GainRays& rays, const Eigen::Vector3d& d,
                       GainRay* ray) {
  const Eigen::Vector3d& o = rays.origin;
  const double res = map.resolution();
  const Eigen::Vector3d& lo = rays.box_min_W;
  const Eigen::Vector3d& hi = rays.box_max_W;
  const double range = query.camera.range_max_m;
  // Slab test: a ray that never enters the box (grown by a voxel, since the walked voxels
  // and not the exact ray decide) within range scores nothing.
  double t0 = 0.0, t1 = range;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] - res || o[k] > hi[k] + res) t0 = range + 1.0;
      continue;
    }
    double a = (lo[k] - res - o[k]) / d[k], b = (hi[k] + res - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return false;
  // Voxels entered before the (grown) box less two voxels lie outside the box: when none
  // of them can be occupied either, the walk starts after them.
  // Where only part of that stretch is clear, the walk starts where the clear part ends.
  double skip = 0.0;
  const double cut = t0 - 2.0 * res;
  if (query.occluders != nullptr && cut > 0.0) skip = query.occluders->ClearUntil(o, d, cut);
  // Past the box nothing can score: a DDA step crosses one voxel boundary, so
  // sqrt(3) (t1 - skip) / res + 3 steps take the walk beyond it.
  ray->max_steps = static_cast<size_t>((t1 - skip) / res * 1.7321) + 3;
  const Eigen::Vector3f origin = o.cast<float>();
  const Eigen::Vector3f end = rays.RayEnd(d);
  // Off the key range nothing is visited (the ray still counts as walked).
  StartRayDda(map.keys(), origin.x(), origin.y(), origin.z(), end.x(), end.y(), end.z(), skip, &ray->dda);
  return true;
}

/* The second half: the prepared ray's voxels (its skip applied) passed to visit(key,
   log_odds) in order until one returns false, the ray leaves the box again, or it is past
   the box. `read(k)` gives a voxel's log-odds. */
template <class Read, class Visit>
void WalkPreparedRay(const GainRays& rays, const GainRay& ray, Read&& read, Visit&& visit) {
  size_t steps = 0;
  bool entered = false;
  WalkRayDda(ray.dda, [&](const VoxelKey& k) {
    if (++steps > ray.max_steps) return false;
    // A ray's voxels cross the box's keys in one run: once out of it again, nothing
    // further along can score (outside the box a voxel only ends the ray).
    const bool in_box = InKeyBox(k, rays.box_lo, rays.box_hi);
    if (!in_box && entered) return false;
    entered = entered || in_box;
    return visit(k, read(k));
  });
}

/* Rays [first, last) of the query, in order: each one that can reach the box is walked
   (visit) and then reported (walked(i)); the rays are set up kGroup at a time and their
   clear starts skipped together (SkipRayStarts), which is where most of a ray's set-up
   time went. Stops early when stop() says so, checked every 4096 rays. Flattened: with
   the set-up in here the compiler left the voxel store's block lookup out of line, a
   call per block a ray enters. */
template <bool kBesideHits, class Visit, class Walked, class Stop>
[[gnu::flatten]] void WalkRayRange(const SemanticMap& map, const GainQuery& query, const GainRays& rays,
                                  VoxelStore::Cursor& cursor, size_t first, size_t last, Visit&& visit,
                                  Walked&& walked, Stop&& stop) {
  constexpr size_t kGroup = 4;
  GainRay group[kGroup];
  for (size_t i = first; i < last; i += kGroup) {
    if (i > first && ((i - first) & 4095) == 0 && stop()) break;
    const size_t n = std::min(kGroup, last - i);
    RayDda* skipping[kGroup] = {};
    bool reaches[kGroup] = {};
    for (size_t j = 0; j < n; ++j) {
      reaches[j] = PrepareRay(map, query, rays, rays.directions[i + j], &group[j]);
      if (reaches[j]) skipping[j] = &group[j].dda;
    }
    SkipRayStarts(skipping);
    for (size_t j = 0; j < n; ++j) {
      if (!reaches[j]) continue;
      if constexpr (kBesideHits) {
        // An occupied voxel the ray crosses beside its hits reaches the metric as empty.
        const Eigen::Vector3d& direction = rays.directions[i + j];
        WalkPreparedRay(
            rays, group[j],
            [&](const VoxelKey& k) { return LogOddsBesideHits(map, rays.origin, direction, k, cursor.Get(k)); }, visit);
      } else {
        WalkPreparedRay(rays, group[j], [&](const VoxelKey& k) { return cursor.Get(k); }, visit);
      }
      walked(i + j);
    }
  }
}

/* The fast walk of a query's rays with one scorer (WalkRayRange). On query.threads > 1
   the rays are walked in chunks on that many threads, each chunk keeping the in-box voxels
   its rays reach (outside the box a voxel only ends a ray, when occupied), and this thread
   scores the kept voxels chunk by chunk in ray order, as soon as the chunks before are
   scored, between the chunks it walks itself. The scorer sees the same voxels in the same
   order as on one thread, so the gain is the same to the bit. */
template <class Scorer>
double WalkRays(const SemanticMap& map, const GainQuery& query) {
  Scorer scorer(map, query);
  const GainRays& rays = scorer.rays();
  const size_t n = rays.directions.size();
  constexpr size_t kChunkRays = 2048;
  // The threads keep a ray's in-box voxels, 8 bytes each: at most sqrt(3) a box diagonal
  // over the resolution, plus 3 (a DDA step crosses one voxel boundary). Where that could
  // pass 8 M in all (a request of millions of rays, a box metres across) the walk stays on
  // this thread rather than hold so much memory.
  constexpr double kMaxKeptVoxels = 8e6;
  const double kept_per_ray = 1.7321 * (rays.box_max_W - rays.box_min_W).norm() / map.resolution() + 3.0;
  if (query.threads <= 1 || n <= kChunkRays || static_cast<double>(n) * kept_per_ray > kMaxKeptVoxels) {
    VoxelStore::Cursor cursor(map.store());
    WalkRayRange<Scorer::kPassesBesideHits>(
        map, query, rays, cursor, 0, n, [&](const VoxelKey& k, float log_odds) { return scorer.Visit(k, log_odds); },
        [&](size_t) { scorer.EndRay(); }, [&] { return query.stop && query.stop(); });
    return scorer.Result();
  }
  struct Chunk {
    std::vector<std::pair<VoxelKey, float>> voxels;   // the in-box voxels of its rays, in order
    std::vector<uint32_t> ends;                        // per ray: its voxels end here; kNotWalked
  };
  constexpr uint32_t kNotWalked = ~uint32_t{0};
  const float occupied = map.occupied_log_odds();
  const size_t count = (n + kChunkRays - 1) / kChunkRays;
  std::vector<Chunk> chunks(count);
  std::unique_ptr<std::atomic<bool>[]> walked(new std::atomic<bool>[count]);
  for (size_t c = 0; c < count; ++c) walked[c] = false;
  std::atomic<size_t> next{0};
  std::atomic<bool> stopped{false};
  // Walks the next chunk nobody has taken; false when none is left.
  const auto walk_one = [&](VoxelStore::Cursor& cursor) {
    const size_t c = next.fetch_add(1);
    if (c >= count) return false;
    if (query.stop && query.stop()) stopped = true;
    if (stopped.load(std::memory_order_relaxed)) return true;
    // Read once: this thread's stack may share cache lines with what the scoring thread writes.
    const float occupied_here = occupied;
    const VoxelKey lo = rays.box_lo, hi = rays.box_hi;
    // Filled in vectors of this thread's own and moved in at the end: the chunks lie side
    // by side, and threads writing to neighbours would share their cache lines.
    std::vector<std::pair<VoxelKey, float>> voxels;
    std::vector<uint32_t> ends;
    const size_t first = c * kChunkRays, last = std::min(n, first + kChunkRays);
    // Per ray where its voxels end, kNotWalked until it is walked.
    ends.assign(last - first, kNotWalked);
    WalkRayRange<Scorer::kPassesBesideHits>(
        map, query, rays, cursor, first, last,
        [&](const VoxelKey& k, float log_odds) {
          // What Visit() answers outside the box, and every voxel it may score inside.
          if (InKeyBox(k, lo, hi)) voxels.emplace_back(k, log_odds);
          return !(log_odds >= occupied_here);
        },
        [&](size_t i) { ends[i - first] = static_cast<uint32_t>(voxels.size()); }, [] { return false; });
    chunks[c].voxels = std::move(voxels);
    chunks[c].ends = std::move(ends);
    walked[c].store(true, std::memory_order_release);
    return true;
  };
  size_t scored = 0;   // the chunks scored: [0, scored)
  const auto score_walked = [&] {
    for (; scored < count && walked[scored].load(std::memory_order_acquire); ++scored) {
      const Chunk& chunk = chunks[scored];
      size_t from = 0;
      for (const uint32_t end : chunk.ends) {
        if (end == kNotWalked) continue;
        for (size_t v = from; v < end; ++v) {
          if (!scorer.Visit(chunk.voxels[v].first, chunk.voxels[v].second)) break;
        }
        from = end;
        scorer.EndRay();
      }
    }
  };
  // What a helper throws (out of memory) is thrown here once every thread is done; a
  // helper that cannot be started leaves its chunks to the others.
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto fail = [&] {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    stopped = true;
  };
  std::vector<std::thread> helpers;
  helpers.reserve(std::min<size_t>(query.threads, count));
  for (unsigned t = 1; t < std::min<size_t>(query.threads, count); ++t) {
    try {
      helpers.emplace_back([&] {
        try {
          VoxelStore::Cursor cursor(map.store());
          while (walk_one(cursor)) {
          }
        } catch (...) {
          fail();
        }
      });
    } catch (...) {
      break;
    }
  }
  try {
    VoxelStore::Cursor cursor(map.store());
    while (walk_one(cursor)) score_walked();
  } catch (...) {
    fail();
  }
  for (auto& h : helpers) h.join();
  if (failure) std::rethrow_exception(failure);
  score_walked();
  return scorer.Result();   // when stopped, a value that means nothing
}

/* The registry entry of a metric. */
template <class Metric>
GainMetricInfo GainMetricOf(std::string name, std::string description) {
  return {std::move(name), std::move(description), &WalkRays<MetricScorer<Metric>>,
          [](const SemanticMap& map, const GainQuery& query) -> std::unique_ptr<RayScorer> {
            return std::make_unique<MetricScorer<Metric>>(map, query);
          },
          PassesBesideHitsOf<Metric>::value};
}

}  // namespace save::planner
