#include "server/model/session_config.h"

namespace save::planner {

bool SessionConfig::IsValid(FieldError* error) const {
  if (!CheckRange("resolution_m", resolution_m, 0.01, 1.0, error) || !sensor_model.IsValid(error)) return false;
  if (sensor_model.max_range_m / resolution_m > 2000.0) {
    *error = {"sensor_model.max_range_m", "max_range_m / resolution_m must be at most 2000 (" +
                                              NumberText(sensor_model.max_range_m) + " m at " +
                                              NumberText(resolution_m) + " m)"};
    return false;
  }
  return true;
}

}  // namespace save::planner
