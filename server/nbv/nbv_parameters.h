// The tunables of a NextBestView decision, their ranges, and the rules they obey.
//
// One table (DecisionParameters) names every tunable as the API's request does
// ("parameters.num_candidates", "frontier.max_reached", "budget.max_sim_time_s"), with
// its range, its default and what it means. The structs validate themselves against it
// (IsValid), so the service, the CLI and code that calls the core directly meet the same
// rules; `save-planner --list-strategies` and docs/api.md show it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/field_error.h"
#include "common/planner_listing.h"
#include "server/explore/frontier_goals.h"
#include "server/nbv/view_geometry.h"

namespace save::planner {

/* Tuning of one decision, defaults filled in. */
struct NbvParameters {
  int num_candidates = 8;
  bool sphere = false;
  int sphere_rings = 3;
  double sphere_max_pitch_rad = 0.5;
  AveParams ave;
  double dmax_m = 2.5;
  int gain_rays_h = 320;
  int gain_rays_v = 240;
  double gain_threshold = 1000.0;
  int views_per_object = 1;
  bool unknown_is_obstacle = false;
  double box_inflation_m = 0.1;
  double coverage_share = 0.005;

  /* Gain rays one object's candidates cost: candidates x rings x rays. */
  double RaysPerObject() const;
  /* Every field in its range, and at most kMaxRaysPerObject rays per object (a
     kTooMuchWork error). */
  bool IsValid(FieldError* error) const;
};

/* 50 M rays (about 25 s on two cores) is far beyond any useful setting and bounds what
   one call can demand. */
inline constexpr double kMaxRaysPerObject = 5e7;

struct Budget {
  double max_sim_time_s = 0.0;   // 0 = none
  uint32_t max_views = 0;
  double max_path_length_m = 0.0;
  bool IsValid(FieldError* error) const;
};

/* FrontierParams (explore/frontier_goals.h) against the table's "frontier." rows. */
bool IsValidFrontier(const FrontierParams& frontier, FieldError* error);

/* One row of the table: field, range, default, meaning. */
using ParameterInfo = ListedTunable;

/* Every tunable of a decision, in the request's order. */
const std::vector<ParameterInfo>& DecisionParameters();
/* The row of `field`, or null. */
const ParameterInfo* FindParameter(const std::string& field);

}  // namespace save::planner
