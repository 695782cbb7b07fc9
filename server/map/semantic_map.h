// SemanticMap: what one robot has seen. Occupancy per voxel (log-odds, OctoMap's update
// rule), a label per occupied voxel from the instance ids of the points that hit it
// (majority of the evidence), an object registry, and a 2-D navigation grid projected
// from the 3-D map — each updated incrementally by every integrated cloud.
//
// Integration follows octomap::OcTree::insertPointCloud(cloud, origin, max_range,
// lazy_eval=false, discretize=true): the points are deduplicated per voxel, a ray is cast
// from the sensor origin to the centre of each endpoint voxel, the voxels before it are
// updated as free and the endpoint voxel as occupied (occupied wins over free within one
// cloud); points farther than max_range clear their ray up to max_range and mark no
// endpoint. Labels are voted by every point, not by the deduplicated ones. Two options of
// the sensor model go beyond OctoMap (both off by default): endpoint_guard_voxels spares
// a ray's free update near its own endpoint, labelled_prob_miss gives an occupied voxel
// an object owns a gentler miss.
//
// NaN or infinite points are skipped and counted. A point within max_range outside the
// key range rejects the whole cloud before anything changes.
//
// Thread-safety: none; a session holds its map under its own mutex.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "server/model/labelled_cloud.h"
#include "server/model/sensor_model.h"
#include "server/map/frontiers.h"
#include "server/map/nav_grid.h"
#include "server/map/voxel_store.h"

namespace save::planner {

enum class VoxelState { kUnknown, kFree, kOccupied };

/* What the planner knows of one object. */
struct ObjectRecord {
  uint32_t instance_id = 0;
  std::string class_name;
  uint64_t occupied_voxels = 0;          // voxels it owns: occupied with it as majority label
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();   // box of those voxels, voxel extents included
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_sum = Eigen::Vector3d::Zero(); // sum of every point labelled with it
  uint64_t point_count = 0;
  uint32_t captures_seen = 0;
  double first_seen_s = 0.0;
  double last_seen_s = 0.0;

  Eigen::Vector3d Centroid() const { return point_count ? Eigen::Vector3d(point_sum / double(point_count)) : Eigen::Vector3d::Zero(); }
};

/* An axis-aligned box of points in W; empty (lo > hi) until one is added. */
struct HitBox {
  float lo[3] = {1e30f, 1e30f, 1e30f};
  float hi[3] = {-1e30f, -1e30f, -1e30f};
  bool empty() const { return !(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]); }
  /* Grows it to hold the point p (x, y, z). */
  void Add(const float* p) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  /* Grows it to hold the box b. */
  void Add(const HitBox& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
};

/* The evidence of the points that ended in one voxel: the hits of up to kSlots instance
   ids (0 = background; a fifth id replaces the weakest when it outnumbers it), and the
   box of the points themselves, in W. The box says where in the voxel its surface was
   seen: a desk top's underside leaves a flat box at the top's height, an apron a box
   down to the apron's lower edge, and the gain walk of visible-surface lets a ray pass a
   voxel it crosses beside that box (PassesBesideHits, info_gain.h). */
struct LabelVotes {
  static constexpr int kSlots = 4;
  uint32_t ids[kSlots] = {};
  uint32_t counts[kSlots] = {};
  uint32_t total = 0;
  // The box of the hits; empty when none were recorded (a map restored from an export
  // that had no boxes).
  HitBox hits;
  void Add(uint32_t id, uint32_t n);
  /* The id with most hits (ties: the smaller id); 0 when none. */
  uint32_t Majority(uint32_t* votes = nullptr) const;
};

struct IntegrationResult {
  uint64_t points_integrated = 0;
  uint64_t points_skipped = 0;
  uint64_t voxels_changed = 0;           // state (unknown/free/occupied) changes
  std::vector<uint32_t> new_objects;
};

/* A cloud SemanticMap::Prepare checked and turned into voxel updates, not applied yet: it
   holds the integration's scratch until Apply (or its destruction). */
class PreparedCloud {
 public:
  PreparedCloud();
  ~PreparedCloud();
  PreparedCloud(const PreparedCloud&) = delete;
  PreparedCloud& operator=(const PreparedCloud&) = delete;

 private:
  friend class SemanticMap;
  struct State;
  std::unique_ptr<State> state_;
};

class SemanticMap {
 public:
  /* @param nav the band and footprint of the navigation grid. */
  SemanticMap(double resolution_m, const SensorModel& sensor, const NavGridConfig& nav);

  /* Integrates one cloud: Prepare, then Apply. Returns false with `error` set, and changes
     nothing, when a point within range (or the origin, or the end of a ray) lies outside
     the key range, or when a point's instance id has no class in the cloud;
     `bad_point` is the point's index (-1 for the origin or a ray's end). */
  bool Integrate(const LabelledCloud& cloud, IntegrationResult* result, std::string* error, size_t* bad_point);
  /* The first half of Integrate: every check, the deduplication and the ray casting,
     changing nothing. A session logs the cloud between the two halves, so a cloud that
     would fail is never logged. `prepared` is valid until the map changes. */
  bool Prepare(const LabelledCloud& cloud, PreparedCloud* prepared, std::string* error, size_t* bad_point) const;
  /* The second half: applies a cloud Prepare accepted (and consumes `prepared`). */
  void Apply(const LabelledCloud& cloud, PreparedCloud* prepared, IntegrationResult* result);

  const KeyMath& keys() const { return math_; }
  double resolution() const { return math_.resolution(); }
  const SensorModel& sensor() const { return sensor_; }
  VoxelState State(const VoxelKey& key) const { return StateOf(store_.Get(key)); }
  /* Log-odds at or above which a voxel is occupied. */
  float occupied_log_odds() const { return occupied_thres_; }
  /* The state a log-odds value (NaN = unknown) stands for under this map's thresholds. */
  VoxelState StateOf(float log_odds) const {
    if (std::isnan(log_odds)) return VoxelState::kUnknown;
    // As octomap's isNodeOccupied: at or above the threshold's log-odds.
    if (log_odds >= occupied_thres_) return VoxelState::kOccupied;
    if (log_odds <= free_thres_) return VoxelState::kFree;
    return VoxelState::kUnknown;
  }
  /* NaN when unknown. */
  float LogOdds(const VoxelKey& key) const { return store_.Get(key); }
  const VoxelStore& store() const { return store_; }
  const std::map<uint32_t, ObjectRecord>& objects() const;
  /* The voxels an object owns (empty for an unknown id). */
  std::vector<VoxelKey> ObjectVoxels(uint32_t instance_id) const;
  uint32_t Label(const VoxelKey& key) const;
  const std::unordered_map<uint64_t, LabelVotes>& labels() const { return votes_; }
  const NavGrid& nav_grid() const { return nav_; }
  /* The robot at (x, y) facing yaw stopped short of hitting something (a collision it
     reported): the navigation grid blocks around the cell one voxel past the robot's
     radius straight ahead (NavGrid::AddBump), for the rest of the session; the voxels, and
     so the exported map and the scores, stay as they are. False when that cell was bumped
     already or lies off the map. */
  bool MarkBump(double x, double y, double yaw);
  /* The frontier cells of the navigation grid, updated with every cloud. */
  const FrontierTracker& frontiers() const { return frontiers_; }
  /* The navigation cells the latest cloud changed (state or blocked flag). */
  const std::vector<uint32_t>& last_changed_cells() const { return last_changed_cells_; }

  uint64_t scans_integrated() const { return scans_; }
  /* Order-independent hash of every voxel's key and log-odds bits, every label vote and
     hit box, and every object record: equal maps give equal checksums. */
  uint64_t Checksum() const;
  void CountStates(uint64_t* occupied, uint64_t* free) const;
  size_t memory_bytes() const;

  /* Restoring a saved map: voxels and log-odds, label votes, objects. The map must be
     empty; the registry's voxel ownership and the navigation grid are rebuilt. */
  void RestoreVoxel(const VoxelKey& key, float log_odds) { store_.Slot(key) = log_odds; }
  void RestoreVotes(const VoxelKey& key, const LabelVotes& votes) { votes_[key.Pack()] = votes; }
  void RestoreObject(const ObjectRecord& record) { objects_[record.instance_id] = record; }
  /* A bump (MarkBump) in navigation cell (kx, ky), as NavGrid::BumpedCells lists them. */
  void RestoreBump(uint16_t kx, uint16_t ky) { nav_.AddBump(kx, ky); }
  void FinishRestore(uint64_t scans_integrated);

 private:
  // Apply's steps (semantic_map.cc).
  void UpdateOccupancy(const std::vector<VoxelKey>& free_keys, const std::vector<VoxelKey>& occupied_keys,
                       IntegrationResult* result);
  /* Every point votes for its voxel's label; returns per object the sum and count of its
     points that voted. */
  std::map<uint32_t, std::pair<Eigen::Vector3d, uint64_t>> VoteLabels(const LabelledCloud& cloud,
                                                                      PreparedCloud::State& state);
  void UpdateRegistry(const LabelledCloud& cloud, const std::map<uint32_t, std::pair<Eigen::Vector3d, uint64_t>>& seen,
                      IntegrationResult* result);
  void UpdateOwner(const VoxelKey& key);
  void OnStateChange(const VoxelKey& key, VoxelState before, VoxelState after);

  KeyMath math_;
  SensorModel sensor_;
  float hit_, miss_, labelled_miss_, clamp_min_, clamp_max_, occupied_thres_, free_thres_;
  VoxelStore store_;
  std::unordered_map<uint64_t, LabelVotes> votes_;
  std::unordered_map<uint64_t, uint32_t> owner_;                     // voxel -> owning object
  std::unordered_map<uint32_t, std::unordered_set<uint64_t>> owned_;  // object -> its voxels
  mutable std::map<uint32_t, ObjectRecord> objects_;
  mutable std::unordered_set<uint32_t> stale_boxes_;                  // objects whose box must be recomputed
  NavGrid nav_;
  FrontierTracker frontiers_;
  std::vector<uint32_t> last_changed_cells_;
  uint64_t scans_ = 0;
  // Per-cloud scratch, kept to avoid reallocating.
  std::vector<uint64_t> touched_;
};

}  // namespace save::planner
