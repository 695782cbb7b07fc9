#include "sim/sensors/laser_scanner.h"

#include <cmath>
#include <limits>

namespace save::sim {

std::vector<float> ScanLaser(const LaserModel& laser, const RayCaster& caster, const Pose2D& base) {
  std::vector<float> ranges(static_cast<size_t>(laser.num_beams), std::numeric_limits<float>::infinity());
  const Eigen::Vector3f origin(static_cast<float>(base.x), static_cast<float>(base.y), static_cast<float>(laser.height_m));
  for (int i = 0; i < laser.num_beams; ++i) {
    const double angle = base.yaw + laser.angle_min_rad + i * laser.AngleStepRad();
    const Eigen::Vector3f direction(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)), 0.0f);
    const RayHit hit = caster.Cast(origin, direction, static_cast<float>(laser.range_max_m));
    if (hit.hit && hit.t >= laser.range_min_m) ranges[i] = hit.t;
  }
  return ranges;
}

}  // namespace save::sim
