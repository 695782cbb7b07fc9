// The episode metrics (docs/metrics.md): the object reconstruction index ORI and the
// object detection index ONI, from per-object counts of the simulator's ground-truth
// voxels and of those the planner's map holds occupied (client/episode.cc asks the planner
// with QueryVoxels). No gRPC and no OctoMap here.
//
//   std::vector<ObjectScore> scores = {{id, truth_voxels, perceived_voxels, detected}, ...};
//   const double ori = Ori(scores), oni = Oni(scores);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/voxel_key.h"

namespace save::client {

/* ObjectTruth.keys: packed little-endian uint16 triples. False (and `error`) when the
   length is not a multiple of 6 bytes. */
bool UnpackKeys(const std::string& packed, std::vector<VoxelKey>* keys, std::string* error);

/* One object of the world at the end of (or during) an episode. */
struct ObjectScore {
  uint32_t instance_id = 0;
  uint64_t truth_voxels = 0;       // V_n: its ground-truth surface voxels
  uint64_t perceived_voxels = 0;   // pv(n): those the planner's map holds as occupied
  bool detected = false;           // the planner's map knows the instance id
  // Against the visibility oracle (docs/metrics.md); both 0 when there is none.
  uint64_t visible_voxels = 0;     // A_n: truth voxels some reachable camera pose sees
  uint64_t perceived_visible = 0;  // |pv(n) within A_n|
  uint64_t visible_free = 0;       // of A_n, those the map holds as free: seen through or erased

  /* pv(n) / V_n; 0 for an object without ground-truth voxels. */
  double Reconstruction() const;
  /* |pv(n) within A_n| / A_n; 0 when A_n is empty. */
  double AchievableReconstruction() const;
};

/* ORI = (1/N) * sum over the N objects of pv(n) / V_n; 0 for no objects. */
double Ori(const std::vector<ObjectScore>& objects);
/* ORI achievable = mean over the objects with A_n non-empty of |pv(n) within A_n| / A_n
   (an object no reachable pose sees is left out: nothing could reconstruct it); 0 when
   no object has visible voxels. */
double OriAchievable(const std::vector<ObjectScore>& objects);
/* The ORI a map holding exactly the visible voxels would score, (1/N) * sum over the N
   objects of |A_n| / V_n: the ceiling of what a strategy can reach, but for the few voxels
   a pose between the oracle's samples sees; 0 for no objects (or no oracle). */
double OriBound(const std::vector<ObjectScore>& objects);
/* ONI = objects detected / objects in the world; 0 for no objects. */
double Oni(const std::vector<ObjectScore>& objects);

/* Every key within one voxel (Chebyshev: the 3 x 3 x 3 block) of a key of `keys`, sorted
   and unique; keys past the key range's edge are left out. Three separable passes, one
   per axis, so the cost is a few sorts of the result rather than 27 per key. */
std::vector<VoxelKey> DilateOneVoxel(std::vector<VoxelKey> keys);

/* Map precision = occupied voxels within one voxel of a true surface / occupied voxels;
   1 for a map with no occupied voxel (it claims nothing false). */
double MapPrecision(uint64_t near_surface, uint64_t occupied);

}  // namespace save::client
