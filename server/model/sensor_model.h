// The occupancy update model of a planner map (OctoMap's log-odds semantics) and the
// thresholds that classify a voxel as free, unknown or occupied.
#pragma once

#include "common/field_error.h"

namespace save::planner {

struct SensorModel {
  double prob_hit = 0.7;             // endpoint update
  double prob_miss = 0.4;            // traversed-voxel update
  double clamp_min = 0.12;           // OctoMap default 0.1192, the API's 0.12
  double clamp_max = 0.97;
  double occupied_threshold = 0.5;   // p >= this: occupied
  double free_threshold = 0.5;       // p <= this (and below occupied): free; else unknown
  double max_range_m = 5.0;          // rays integrated up to this
  // Beyond OctoMap's model (both off by default, which is OctoMap's):
  int endpoint_guard_voxels = 0;     // free updates spare voxels this close (Chebyshev) to the ray's endpoint
  double labelled_prob_miss = 0.0;   // traversed-voxel update of an occupied object voxel; 0 = prob_miss

  /* The miss probability of an occupied voxel labelled with an object. */
  double LabelledProbMiss() const { return labelled_prob_miss > 0 ? labelled_prob_miss : prob_miss; }

  /* Probabilities strictly inside their halves, free_threshold <= occupied_threshold,
     clamping enclosing [prob_miss, prob_hit], max_range_m in [0.1, 100]. Fields are
     named as CreateSessionRequest's "sensor_model." ones. */
  bool IsValid(FieldError* error) const {
    const std::string f = "sensor_model.";
    if (!CheckOpenRange(f + "prob_hit", prob_hit, 0.5, 1.0, error) ||
        !CheckOpenRange(f + "prob_miss", prob_miss, 0.0, 0.5, error) ||
        !CheckOpenRange(f + "clamp_min", clamp_min, 0.0, 0.5, error) ||
        !CheckOpenRange(f + "clamp_max", clamp_max, 0.5, 1.0, error) ||
        !CheckOpenRange(f + "occupied_threshold", occupied_threshold, 0.0, 1.0, error) ||
        !CheckOpenRange(f + "free_threshold", free_threshold, 0.0, 1.0, error) ||
        !CheckRange(f + "max_range_m", max_range_m, 0.1, 100.0, error) ||
        !CheckRange(f + "endpoint_guard_voxels", endpoint_guard_voxels, 0, 3, error) ||
        (labelled_prob_miss != 0.0 &&
         !CheckOpenRange(f + "labelled_prob_miss", labelled_prob_miss, 0.0, 0.5, error))) {
      return false;
    }
    if (free_threshold > occupied_threshold) {
      *error = {f + "free_threshold", "must not exceed occupied_threshold"};
      return false;
    }
    if (clamp_min > prob_miss || clamp_max < prob_hit) {
      *error = {f + "clamp_min", "clamping must enclose [prob_miss, prob_hit]"};
      return false;
    }
    if (clamp_min > LabelledProbMiss()) {
      *error = {f + "labelled_prob_miss", "must not be below clamp_min"};
      return false;
    }
    return true;
  }
};

}  // namespace save::planner
