// X_WC: where the robot's camera is for a base pose. Both the simulator (to render) and
// the planner (to place candidate views) use this one definition.
#pragma once

#include <Eigen/Geometry>

#include "common/pose2d.h"

namespace save {

/* The camera frame C (x along the optical axis, y left, z up) for the base at `base`: at
   the base's (x, y), `height_m` above the floor, turned by the base's yaw and pitched by
   `pitch_rad` about C's y axis (positive looks down). */
inline Eigen::Isometry3d CameraPoseW(const Pose2D& base, double height_m, double pitch_rad) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(base.x, base.y, height_m);
  X_WC.linear() =
      (Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  return X_WC;
}

}  // namespace save
