// What a planner session is created with, and the counters it reports: plain data the
// decision and the session share.
#pragma once

#include <cstdint>

#include "common/field_error.h"
#include "common/robot_models.h"
#include "server/model/sensor_model.h"

namespace save::planner {

/* What a session is created with; fixed for its lifetime. */
struct SessionConfig {
  double resolution_m = 0.05;
  SensorModel sensor_model;
  RobotModel robot;
  CameraModel camera;

  /* resolution_m in [0.01, 1], a valid sensor model, and rays of at most 2,000 voxels
     (longer ones make one cloud cost minutes, and its marks gigabytes). The robot and
     camera models are checked where they are resolved (common/rpc/validate.h). */
  bool IsValid(FieldError* error) const;
};

/* Counters reported by GetSessionStats. */
struct SessionCounters {
  uint64_t scans_integrated = 0;
  uint64_t points_integrated = 0;
  uint64_t points_skipped = 0;
  uint32_t views_reached = 0;
  uint32_t views_failed = 0;
  uint32_t decisions = 0;
  double path_length_m = 0.0;
  double last_sim_time_s = 0.0;
};

}  // namespace save::planner
