// The occupancy update model of a planner map (OctoMap's log-odds semantics) and the
// thresholds that classify a voxel as free, unknown or occupied.
#pragma once

namespace save::planner {

struct SensorModel {
  double prob_hit = 0.7;             // endpoint update
  double prob_miss = 0.4;            // traversed-voxel update
  double clamp_min = 0.12;           // OctoMap default 0.1192, the API's 0.12
  double clamp_max = 0.97;
  double occupied_threshold = 0.5;   // p >= this: occupied
  double free_threshold = 0.5;       // p <= this (and below occupied): free; else unknown
  double max_range_m = 5.0;          // rays integrated up to this
};

}  // namespace save::planner
