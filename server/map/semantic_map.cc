#include "server/map/semantic_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include "common/parallel.h"
#include "server/map/key_set.h"
#include "server/map/ray_keys.h"

namespace save::planner {
namespace {

float LogOddsOf(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

uint64_t Mix(uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

uint64_t Bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

uint64_t Bits(double d) {
  uint64_t u;
  std::memcpy(&u, &d, 8);
  return u;
}

/* Per-cloud marks over the key box the cloud's rays can reach: 0 untouched, 1 free,
   2 occupied. A byte per voxel, so rays that pass the same voxels near the sensor cost a
   load and a compare each rather than a hash-set insertion. */
class MarkGrid {
 public:
  void Reset(const VoxelKey& lo, const VoxelKey& hi) {
    lo_ = lo;
    nx_ = hi.x - lo.x + 1;
    ny_ = hi.y - lo.y + 1;
    nz_ = hi.z - lo.z + 1;
    marks_.assign(static_cast<size_t>(nx_) * ny_ * nz_, 0);
  }
  uint8_t& At(const VoxelKey& k) { return marks_[Index(k)]; }
  /* The cell of (x, y, z) in the key box, and what a step along each axis adds to it. */
  int64_t Index(int x, int y, int z) const {
    return (static_cast<int64_t>(z - lo_.z) * ny_ + (y - lo_.y)) * nx_ + (x - lo_.x);
  }
  int64_t Index(const VoxelKey& k) const { return Index(k.x, k.y, k.z); }
  void Strides(int64_t (&stride)[3]) const {
    stride[0] = 1;
    stride[1] = nx_;
    stride[2] = static_cast<int64_t>(nx_) * ny_;
  }
  uint8_t* data() { return marks_.data(); }

 private:
  VoxelKey lo_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint8_t> marks_;
};

struct Scratch {
  KeySet endpoint_keys;
  MarkGrid marks;
  std::vector<VoxelKey> unique_endpoints;
  std::vector<VoxelKey> free_keys;
  std::vector<VoxelKey> free_keys_other;    // the helper thread's share
  KeySet free_set;                          // marks of clouds too wide for the byte grid
  std::vector<VoxelKey> occupied_keys;
  std::vector<Eigen::Vector3f> ends;        // per unique endpoint: where its ray ends
  std::vector<uint8_t> has_endpoint;        // per unique endpoint: within max range
  std::vector<uint32_t> point_slot;         // per point: its unique endpoint, or kNoSlot
  std::vector<uint32_t> slot_id, slot_hits; // per unique endpoint: its first label and that label's hits
  std::vector<Eigen::Vector3d> slot_sum;    // ... and the sum of those points
  std::vector<HitBox> slot_box;             // per unique endpoint: the box of all its points
  std::vector<std::pair<uint32_t, uint32_t>> extra_votes;   // (slot, id) of points whose label differs
};

constexpr uint32_t kNoSlot = ~uint32_t{0};
// The byte grid of one cloud's marks may span at most this many voxels (16 MB per scratch).
constexpr double kMaxMarkGridVoxels = 16.0 * 1024 * 1024;

/* The scratch of one integration, borrowed from a process-wide pool and given back when
   it ends: as many exist as integrations ever ran at once. (Kept per thread they were
   built again on every gRPC thread that happened to take a scan: some 10 MB touched for
   the first time, 50 ms, each.) */
class ScratchLease {
 public:
  ScratchLease() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) {
      scratch_ = std::make_unique<Scratch>();
    } else {
      scratch_ = std::move(free_.back());
      free_.pop_back();
    }
  }
  ~ScratchLease() {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(scratch_));
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& operator*() { return *scratch_; }

 private:
  std::unique_ptr<Scratch> scratch_;
  static inline std::mutex mutex_;
  static inline std::vector<std::unique_ptr<Scratch>> free_;
};

}  // namespace

void LabelVotes::Add(uint32_t id, uint32_t n) {
  total += n;
  int weakest = 0;
  for (int i = 0; i < kSlots; ++i) {
    if (counts[i] > 0 && ids[i] == id) {
      counts[i] += n;
      return;
    }
    if (counts[i] < counts[weakest]) weakest = i;
  }
  for (int i = 0; i < kSlots; ++i) {
    if (counts[i] == 0) {
      ids[i] = id;
      counts[i] = n;
      return;
    }
  }
  if (n > counts[weakest]) {
    ids[weakest] = id;
    counts[weakest] = n;
  }
}

uint32_t LabelVotes::Majority(uint32_t* votes) const {
  uint32_t best_id = 0, best = 0;
  for (int i = 0; i < kSlots; ++i) {
    if (counts[i] > best || (counts[i] == best && best > 0 && ids[i] < best_id)) {
      best = counts[i];
      best_id = ids[i];
    }
  }
  if (votes) *votes = best;
  return best_id;
}

SemanticMap::SemanticMap(double resolution_m, const SensorModel& sensor, const NavGridConfig& nav)
    : math_(resolution_m), sensor_(sensor), nav_(math_, nav) {
  hit_ = LogOddsOf(sensor.prob_hit);
  miss_ = LogOddsOf(sensor.prob_miss);
  labelled_miss_ = LogOddsOf(sensor.LabelledProbMiss());
  clamp_min_ = LogOddsOf(sensor.clamp_min);
  clamp_max_ = LogOddsOf(sensor.clamp_max);
  occupied_thres_ = LogOddsOf(sensor.occupied_threshold);
  free_thres_ = LogOddsOf(sensor.free_threshold);
}

uint32_t SemanticMap::Label(const VoxelKey& key) const {
  const auto it = owner_.find(key.Pack());
  return it == owner_.end() ? 0 : it->second;
}

bool SemanticMap::MarkBump(double x, double y, double yaw) {
  const double ahead = nav_.config().inflation_radius_m + resolution();
  uint16_t kx, ky;
  if (!math_.ToKey(x + ahead * std::cos(yaw), &kx) || !math_.ToKey(y + ahead * std::sin(yaw), &ky)) return false;
  if (nav_.Bumped(kx, ky)) return false;
  nav_.AddBump(kx, ky);
  return true;
}

struct PreparedCloud::State {
  ScratchLease lease;
  VoxelKey origin_key;
  IntegrationResult partial;   // points integrated and skipped
};

PreparedCloud::PreparedCloud() = default;
PreparedCloud::~PreparedCloud() = default;

bool SemanticMap::Integrate(const LabelledCloud& cloud, IntegrationResult* result, std::string* error, size_t* bad_point) {
  PreparedCloud prepared;
  if (!Prepare(cloud, &prepared, error, bad_point)) return false;
  Apply(cloud, &prepared, result);
  return true;
}

namespace {

/* The sensor origin of a cloud, as the rays start from it, and the integration range. */
struct RayFrame {
  float ox, oy, oz;
  double max_range;
  int guard = 0;   // SensorModel::endpoint_guard_voxels
};

/* Whether a free update of `k` is spared because it lies within `guard` voxels of the
   ray's endpoint `end` (SensorModel::endpoint_guard_voxels). */
inline bool Guarded(const VoxelKey& k, const VoxelKey& end, int guard) {
  return std::abs(int(k.x) - int(end.x)) <= guard && std::abs(int(k.y) - int(end.y)) <= guard &&
         std::abs(int(k.z) - int(end.z)) <= guard;
}

/* Step 1: validates the points and deduplicates their endpoints per voxel (changing
   nothing). False with `error` and `bad_point` for a point within range outside the key
   range, or one whose instance id has no class. */
bool DeduplicateEndpoints(const KeyMath& math, const LabelledCloud& cloud, const RayFrame& f, Scratch& s,
                          IntegrationResult* result, std::string* error, size_t* bad_point) {
  const size_t n = cloud.size();
  // Pixels far outnumber their voxels: a 640x480 capture of rococolab's rooms ends in
  // 9,000 distinct voxels (median; 34,000 at most). A table sized for the voxels stays in
  // the cache, and it grows when a cloud needs more.
  s.endpoint_keys.Reset(std::min<size_t>(n, 32768));
  s.unique_endpoints.clear();
  s.point_slot.assign(n, kNoSlot);
  VoxelKey last_key{0, 0, 0};
  uint32_t last_slot = kNoSlot;
  uint32_t last_named_id = 0;
  for (size_t i = 0; i < n; ++i) {
    const float x = cloud.xyz_W[3 * i], y = cloud.xyz_W[3 * i + 1], z = cloud.xyz_W[3 * i + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++result->points_skipped;
      continue;
    }
    VoxelKey k;
    if (!math.ToKey(x, y, z, &k)) {
      last_slot = kNoSlot;
      const float dx = x - f.ox, dy = y - f.oy, dz = z - f.oz;
      if (std::sqrt(double(dx * dx + dy * dy + dz * dz)) <= f.max_range) {
        *error = "point " + std::to_string(i) + " lies outside the map's key range";
        *bad_point = i;
        return false;
      }
      ++result->points_skipped;   // a no-return ray so far out that even its voxel is off the map
      continue;
    }
    // Every object a point names must have a class, or the registry would hold a nameless
    // object that no export could be resumed with. Runs of one id are checked once.
    const uint32_t id = cloud.instance_ids[i];
    if (id != 0 && id != last_named_id) {
      if (cloud.classes.count(id) == 0) {
        *error = "point " + std::to_string(i) + " has instance id " + std::to_string(id) +
                 ", which instance_classes does not name";
        *bad_point = i;
        return false;
      }
      last_named_id = id;
    }
    // Neighbouring pixels mostly fall into the same voxel: check the previous point's
    // voxel before the hash set.
    if (last_slot != kNoSlot && k == last_key) {
      s.point_slot[i] = last_slot;
      continue;
    }
    const uint32_t slot = s.endpoint_keys.Insert(k.Pack(), static_cast<uint32_t>(s.unique_endpoints.size()));
    if (slot == s.unique_endpoints.size()) s.unique_endpoints.push_back(k);
    s.point_slot[i] = slot;
    last_key = k;
    last_slot = slot;
  }
  result->points_integrated = n - result->points_skipped;
  return true;
}

/* Step 2: where each ray ends, the endpoint voxel's centre or max_range along it, and the
   key box of the origin and every end. False with `error` when an end lies outside the
   key range. */
bool FindRayEnds(const KeyMath& math, const RayFrame& f, const VoxelKey& origin_key, Scratch& s, VoxelKey* lo,
                 VoxelKey* hi, std::string* error) {
  const size_t m = s.unique_endpoints.size();
  s.ends.resize(m);
  s.has_endpoint.resize(m);
  *lo = *hi = origin_key;
  for (size_t j = 0; j < m; ++j) {
    const VoxelKey& k = s.unique_endpoints[j];
    const float cx = static_cast<float>(math.ToCoord(k.x)), cy = static_cast<float>(math.ToCoord(k.y)),
                cz = static_cast<float>(math.ToCoord(k.z));
    const float dx = cx - f.ox, dy = cy - f.oy, dz = cz - f.oz;
    const double length = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
    Eigen::Vector3f end(cx, cy, cz);
    s.has_endpoint[j] = length <= f.max_range;
    if (!s.has_endpoint[j]) {
      const float inv = static_cast<float>(length);
      const float range = static_cast<float>(f.max_range);
      end = Eigen::Vector3f(f.ox + dx / inv * range, f.oy + dy / inv * range, f.oz + dz / inv * range);
    }
    s.ends[j] = end;
    VoxelKey ek;
    if (!math.ToKey(end.x(), end.y(), end.z(), &ek)) {
      *error = "a ray ends outside the map's key range";
      return false;
    }
    *lo = {std::min(lo->x, ek.x), std::min(lo->y, ek.y), std::min(lo->z, ek.z)};
    *hi = {std::max(hi->x, ek.x), std::max(hi->y, ek.y), std::max(hi->z, ek.z)};
  }
  return true;
}

/* Step 3, for rays that span more than the byte grid may hold (fine voxels, a long
   range, points far apart): the occupied endpoints and the free voxels in hash sets, on
   one thread. */
void MarkRaysInSets(const KeyMath& math, const RayFrame& f, Scratch& s) {
  const size_t m = s.unique_endpoints.size();
  KeySet& occupied = s.endpoint_keys;   // its endpoint numbering is no longer needed
  occupied.Reset(m);
  for (size_t j = 0; j < m; ++j) {
    if (!s.has_endpoint[j]) continue;
    const uint32_t next = static_cast<uint32_t>(s.occupied_keys.size());
    if (occupied.Insert(s.unique_endpoints[j].Pack(), next) == next) s.occupied_keys.push_back(s.unique_endpoints[j]);
  }
  s.free_set.Reset(m * 16);
  for (size_t j = 0; j < m; ++j) {
    const bool guarded = f.guard > 0 && s.has_endpoint[j];
    const VoxelKey& end = s.unique_endpoints[j];
    ForEachRayKey(math, f.ox, f.oy, f.oz, s.ends[j].x(), s.ends[j].y(), s.ends[j].z(), [&](const VoxelKey& k) {
      if (guarded && Guarded(k, end, f.guard)) return;
      const uint64_t packed = k.Pack();
      const uint32_t next = static_cast<uint32_t>(s.free_keys.size());
      if (!occupied.Contains(packed) && s.free_set.Insert(packed, next) == next) s.free_keys.push_back(k);
    });
  }
}

/* Step 3 in the byte grid over the rays' key box: the occupied endpoints first, then
   every voxel the rays pass as free unless occupied. The rays are split between two
   threads (they only read shared state and claim untouched voxels with an atomic
   exchange, so each free voxel lands in exactly one list); the result does not depend
   on the split. */
void MarkRaysInGrid(const KeyMath& math, const RayFrame& f, const VoxelKey& lo, const VoxelKey& hi, Scratch& s) {
  const size_t m = s.unique_endpoints.size();
  s.marks.Reset(lo, hi);
  for (size_t j = 0; j < m; ++j) {
    if (!s.has_endpoint[j]) continue;
    uint8_t& mark = s.marks.At(s.unique_endpoints[j]);
    if (mark != 2) {
      mark = 2;
      s.occupied_keys.push_back(s.unique_endpoints[j]);
    }
  }
  int64_t stride[3];
  s.marks.Strides(stride);
  uint8_t* const marks = s.marks.data();
  const auto cast_rays = [&](size_t begin, size_t end, std::vector<VoxelKey>* free_keys) {
    for (size_t j = begin; j < end; ++j) {
      const bool guarded = f.guard > 0 && s.has_endpoint[j];
      const VoxelKey& endpoint = s.unique_endpoints[j];
      // ForEachRayKey's walk, the voxel's mark found by an index kept along it. Every voxel
      // it visits lies in the box of its origin and end, inside the grid's key box.
      RayDda r;
      if (!StartRayDda(math, f.ox, f.oy, f.oz, s.ends[j].x(), s.ends[j].y(), s.ends[j].z(), 0.0, &r)) continue;
      WalkRayDdaIndexed(r, stride, s.marks.Index(r.current[0], r.current[1], r.current[2]),
                        [&](const VoxelKey& k, int64_t i) {
                          if (guarded && Guarded(k, endpoint, f.guard)) return;
                          uint8_t& mark = marks[i];
                          // Most voxels near the sensor are claimed already: read before
                          // writing, so the cache lines they share stay shared between the cores.
                          if (mark == 0 && __atomic_exchange_n(&mark, uint8_t{1}, __ATOMIC_RELAXED) == 0) {
                            free_keys->push_back(k);
                          }
                        });
    }
  };
  if (m >= 4096 && ComputeThreads() >= 2) {
    s.free_keys_other.clear();
    std::thread helper(cast_rays, m / 2, m, &s.free_keys_other);
    cast_rays(0, m / 2, &s.free_keys);
    helper.join();
    s.free_keys.insert(s.free_keys.end(), s.free_keys_other.begin(), s.free_keys_other.end());
  } else {
    cast_rays(0, m, &s.free_keys);
  }
}

}  // namespace

bool SemanticMap::Prepare(const LabelledCloud& cloud, PreparedCloud* prepared, std::string* error,
                          size_t* bad_point) const {
  prepared->state_ = std::make_unique<PreparedCloud::State>();
  Scratch& s = *prepared->state_->lease;
  const RayFrame f{static_cast<float>(cloud.p_WS.x()), static_cast<float>(cloud.p_WS.y()),
                   static_cast<float>(cloud.p_WS.z()), sensor_.max_range_m, sensor_.endpoint_guard_voxels};
  VoxelKey& origin_key = prepared->state_->origin_key;
  VoxelKey lo, hi;
  if (!math_.ToKey(f.ox, f.oy, f.oz, &origin_key)) {
    *error = "the sensor origin lies outside the map's key range";
    *bad_point = static_cast<size_t>(-1);
  } else if (!DeduplicateEndpoints(math_, cloud, f, s, &prepared->state_->partial, error, bad_point)) {
    // error and bad_point say which point
  } else if (!FindRayEnds(math_, f, origin_key, s, &lo, &hi, error)) {
    *bad_point = static_cast<size_t>(-1);
  } else {
    s.occupied_keys.clear();
    s.free_keys.clear();
    const double box_voxels = double(hi.x - lo.x + 1) * (hi.y - lo.y + 1) * (hi.z - lo.z + 1);
    if (box_voxels > kMaxMarkGridVoxels) {
      MarkRaysInSets(math_, f, s);
    } else {
      MarkRaysInGrid(math_, f, lo, hi, s);
    }
    return true;
  }
  prepared->state_.reset();
  return false;
}

void SemanticMap::UpdateOccupancy(const std::vector<VoxelKey>& free_keys, const std::vector<VoxelKey>& occupied_keys,
                                  IntegrationResult* result) {
  touched_.clear();
  const auto update = [&](const VoxelKey& k, float delta) {
    float& v = store_.Slot(k);
    const VoxelState before = std::isnan(v) ? VoxelState::kUnknown : State(k);
    if (std::isnan(v)) {
      v = 0.0f;
    } else if ((delta >= 0 && v >= clamp_max_) || (delta <= 0 && v <= clamp_min_)) {
      return;   // already clamped: OctoMap skips the update too
    }
    v += delta;
    v = std::min(std::max(v, clamp_min_), clamp_max_);
    const VoxelState after = State(k);
    if (before != after) {
      ++result->voxels_changed;
      OnStateChange(k, before, after);
    }
  };
  if (labelled_miss_ == miss_) {
    for (const VoxelKey& k : free_keys) update(k, miss_);
  } else {
    // An occupied voxel an object owns takes the gentler miss (SensorModel::
    // labelled_prob_miss); the ownership is looked up only for occupied voxels.
    for (const VoxelKey& k : free_keys) {
      const float v = store_.Get(k);
      update(k, v >= occupied_thres_ && owner_.count(k.Pack()) ? labelled_miss_ : miss_);
    }
  }
  for (const VoxelKey& k : occupied_keys) update(k, hit_);
}

std::map<uint32_t, std::pair<Eigen::Vector3d, uint64_t>> SemanticMap::VoteLabels(const LabelledCloud& cloud,
                                                                                 PreparedCloud::State& state) {
  Scratch& s = *state.lease;
  const size_t n = cloud.size();
  const size_t m = s.unique_endpoints.size();
  // The votes are gathered per endpoint first, so the map's label table is touched once
  // per voxel.
  s.slot_id.assign(m, 0);
  s.slot_hits.assign(m, 0);
  s.slot_sum.assign(m, Eigen::Vector3d::Zero());
  s.slot_box.assign(m, HitBox{});
  s.extra_votes.clear();
  std::map<uint32_t, std::pair<Eigen::Vector3d, uint64_t>> seen;   // per object: point sum and count
  for (size_t i = 0; i < n; ++i) {
    const uint32_t slot = s.point_slot[i];
    if (slot == kNoSlot || !s.has_endpoint[slot]) continue;
    const uint32_t id = cloud.instance_ids[i];
    const Eigen::Vector3d p(cloud.xyz_W[3 * i], cloud.xyz_W[3 * i + 1], cloud.xyz_W[3 * i + 2]);
    s.slot_box[slot].Add(&cloud.xyz_W[3 * i]);
    if (s.slot_hits[slot] == 0 || s.slot_id[slot] == id) {
      s.slot_id[slot] = id;
      ++s.slot_hits[slot];
      s.slot_sum[slot] += p;
    } else {
      s.extra_votes.emplace_back(slot, id);
      if (id != 0) {
        auto& [sum, count] = seen.try_emplace(id, Eigen::Vector3d::Zero(), 0).first->second;
        sum += p;
        ++count;
      }
    }
  }
  for (size_t j = 0; j < m; ++j) {
    if (s.slot_hits[j] == 0) continue;
    LabelVotes& votes = votes_[s.unique_endpoints[j].Pack()];
    votes.Add(s.slot_id[j], s.slot_hits[j]);
    votes.hits.Add(s.slot_box[j]);
    if (s.slot_id[j] != 0) {
      auto& [sum, count] = seen.try_emplace(s.slot_id[j], Eigen::Vector3d::Zero(), 0).first->second;
      sum += s.slot_sum[j];
      count += s.slot_hits[j];
    }
  }
  for (const auto& [slot, id] : s.extra_votes) votes_[s.unique_endpoints[slot].Pack()].Add(id, 1);
  for (const VoxelKey& k : s.occupied_keys) touched_.push_back(k.Pack());
  for (const uint64_t packed : touched_) UpdateOwner(VoxelKey::Unpack(packed));
  return seen;
}

void SemanticMap::UpdateRegistry(const LabelledCloud& cloud,
                                 const std::map<uint32_t, std::pair<Eigen::Vector3d, uint64_t>>& seen,
                                 IntegrationResult* result) {
  for (const auto& [id, stats] : seen) {
    auto [it, inserted] = objects_.try_emplace(id);
    ObjectRecord& o = it->second;
    if (inserted) {
      o.instance_id = id;
      o.first_seen_s = cloud.sim_time_s;
      result->new_objects.push_back(id);
    }
    const auto cls = cloud.classes.find(id);
    if (cls != cloud.classes.end()) o.class_name = cls->second;
    o.point_sum += stats.first;
    o.point_count += stats.second;
    ++o.captures_seen;
    o.first_seen_s = std::min(o.first_seen_s, cloud.sim_time_s);
    o.last_seen_s = std::max(o.last_seen_s, cloud.sim_time_s);
  }
}

void SemanticMap::Apply(const LabelledCloud& cloud, PreparedCloud* prepared, IntegrationResult* result) {
  PreparedCloud::State& state = *prepared->state_;
  *result = state.partial;
  Scratch& s = *state.lease;
  // 4. Occupancy: free voxels first, then the occupied ones (each voxel once per cloud).
  UpdateOccupancy(s.free_keys, s.occupied_keys, result);
  // 5. Labels: every point votes for its voxel when that voxel got an endpoint.
  const auto seen = VoteLabels(cloud, state);
  // 6. The registry: objects appear on first sight.
  UpdateRegistry(cloud, seen, result);
  // 7. The navigation grid over the columns that changed, and the frontiers around them.
  //    (Bumps change no cell's state, so the frontiers need nothing for them.)
  last_changed_cells_ = nav_.Refresh([this](const VoxelKey& k) { return static_cast<uint8_t>(State(k)); });
  frontiers_.Update(nav_, last_changed_cells_);
  ++scans_;
  prepared->state_.reset();
}

void SemanticMap::OnStateChange(const VoxelKey& key, VoxelState before, VoxelState after) {
  nav_.MarkDirty(key.x, key.y);
  // Ownership needs occupancy: only a flip into or out of occupied can change it.
  if (before == VoxelState::kOccupied || after == VoxelState::kOccupied) touched_.push_back(key.Pack());
}

void SemanticMap::UpdateOwner(const VoxelKey& key) {
  const uint64_t packed = key.Pack();
  uint32_t next = 0;
  if (State(key) == VoxelState::kOccupied) {
    const auto v = votes_.find(packed);
    if (v != votes_.end()) next = v->second.Majority();
  }
  const auto it = owner_.find(packed);
  const uint32_t before = it == owner_.end() ? 0 : it->second;
  if (before == next) return;
  if (before != 0) {
    owned_[before].erase(packed);
    owner_.erase(it);
    stale_boxes_.insert(before);
  }
  if (next != 0) {
    owner_[packed] = next;
    owned_[next].insert(packed);
    stale_boxes_.insert(next);
  }
}

const std::map<uint32_t, ObjectRecord>& SemanticMap::objects() const {
  for (const uint32_t id : stale_boxes_) {
    auto it = objects_.find(id);
    if (it == objects_.end()) continue;
    ObjectRecord& o = it->second;
    const auto owned = owned_.find(id);
    o.occupied_voxels = owned == owned_.end() ? 0 : owned->second.size();
    o.box_min = Eigen::Vector3d::Constant(1e300);
    o.box_max = Eigen::Vector3d::Constant(-1e300);
    if (o.occupied_voxels == 0) {
      o.box_min = o.box_max = Eigen::Vector3d::Zero();
      continue;
    }
    const double half = 0.5 * math_.resolution();
    for (const uint64_t packed : owned->second) {
      const VoxelKey k = VoxelKey::Unpack(packed);
      const Eigen::Vector3d c(math_.ToCoord(k.x), math_.ToCoord(k.y), math_.ToCoord(k.z));
      o.box_min = o.box_min.cwiseMin(c - Eigen::Vector3d::Constant(half));
      o.box_max = o.box_max.cwiseMax(c + Eigen::Vector3d::Constant(half));
    }
  }
  stale_boxes_.clear();
  return objects_;
}

std::vector<VoxelKey> SemanticMap::ObjectVoxels(uint32_t instance_id) const {
  std::vector<VoxelKey> keys;
  const auto it = owned_.find(instance_id);
  if (it == owned_.end()) return keys;
  for (const uint64_t packed : it->second) keys.push_back(VoxelKey::Unpack(packed));
  std::sort(keys.begin(), keys.end());
  return keys;
}

uint64_t SemanticMap::Checksum() const {
  uint64_t sum = Mix(Bits(math_.resolution()));
  store_.ForEachKnown([&](const VoxelKey& k, float v) { sum += Mix(k.Pack() * 0x100000001b3ull ^ Bits(v)); });
  for (const auto& [packed, v] : votes_) {
    uint64_t h = Mix(packed ^ 0xabcdefull);
    for (int i = 0; i < LabelVotes::kSlots; ++i) h = Mix(h ^ (uint64_t{v.ids[i]} << 32 | v.counts[i]));
    for (int a = 0; a < 3; ++a) h = Mix(h ^ (Bits(v.hits.lo[a]) << 32 | Bits(v.hits.hi[a])));
    sum += h;
  }
  for (const auto& [id, o] : objects()) {
    uint64_t h = Mix(id);
    for (const uint64_t x : {Bits(o.point_sum.x()), Bits(o.point_sum.y()), Bits(o.point_sum.z()), o.point_count,
                             uint64_t{o.captures_seen}, Bits(o.first_seen_s), Bits(o.last_seen_s), o.occupied_voxels}) {
      h = Mix(h ^ x);
    }
    for (const char c : o.class_name) h = Mix(h ^ static_cast<uint8_t>(c));
    sum += h;
  }
  return Mix(sum ^ scans_);
}

void SemanticMap::CountStates(uint64_t* occupied, uint64_t* free) const {
  *occupied = *free = 0;
  store_.ForEachKnown([&](const VoxelKey& k, float) {
    const VoxelState st = State(k);
    if (st == VoxelState::kOccupied) ++*occupied;
    if (st == VoxelState::kFree) ++*free;
  });
}

size_t SemanticMap::memory_bytes() const {
  return store_.memory_bytes() + votes_.size() * (sizeof(LabelVotes) + 32) + owner_.size() * 48 + nav_.memory_bytes();
}

void SemanticMap::FinishRestore(uint64_t scans_integrated) {
  scans_ = scans_integrated;
  store_.ForEachKnown([&](const VoxelKey& k, float) {
    nav_.MarkDirty(k.x, k.y);
    UpdateOwner(k);
  });
  frontiers_.Update(nav_, nav_.Refresh([this](const VoxelKey& k) { return static_cast<uint8_t>(State(k)); }));
  for (auto& [id, o] : objects_) stale_boxes_.insert(id);
}

}  // namespace save::planner
