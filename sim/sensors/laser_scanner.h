// LaserScanner: the planar laser on the robot base, ray cast like the camera.
#pragma once

#include <vector>

#include "common/pose2d.h"
#include "common/robot_models.h"
#include "sim/world/ray_caster.h"

namespace save::sim {

/* Beam i at angle angle_min_rad + i * AngleStepRad() from the base heading, height_m above
   the floor: its range in metres, or +inf without a return in [range_min_m, range_max_m]. */
std::vector<float> ScanLaser(const LaserModel& laser, const RayCaster& caster, const Pose2D& base);

}  // namespace save::sim
