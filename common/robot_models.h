// The robot, camera and laser models shared by the planner and the simulator, as plain
// values with the original S-AvE system's defaults (docs/api.md lists them, field by field,
// with their units). The gRPC layer fills them from save.v1 messages; the core
// libraries only ever see these structs.
#pragma once

#include <cmath>

namespace save {

constexpr double kPi = 3.14159265358979323846;

/* A pinhole RGB-D camera mounted on the base centre; frame C has x along the optical
   axis, y left, z up. */
struct CameraModel {
  int width_px = 640;
  int height_px = 480;
  double fov_h_rad = kPi / 3.0;        // 60 degrees
  double range_min_m = 0.4;
  double range_max_m = 5.0;
  double height_m = 0.6;               // optical centre above the floor
  double pitch_rad = 0.0;              // positive looks down (right-handed about y)
  double depth_noise_stddev_m = 0.0;   // 0 = noise-free

  /* Focal length in pixels, equal on both axes (square pixels). */
  double FocalPx() const { return 0.5 * width_px / std::tan(0.5 * fov_h_rad); }
  /* Vertical field of view implied by the focal length: 46.83 deg for the defaults. */
  double FovVRad() const { return 2.0 * std::atan(0.5 * height_px / FocalPx()); }
};

/* A planar laser scanner on the base centre. */
struct LaserModel {
  int num_beams = 512;
  double angle_min_rad = -kPi / 2.0;
  double angle_max_rad = kPi / 2.0;
  double range_min_m = 0.2;
  double range_max_m = 15.0;
  double height_m = 0.05;

  double AngleStepRad() const { return num_beams > 1 ? (angle_max_rad - angle_min_rad) / (num_beams - 1) : 0.0; }
};

/* The base's collision outline seen from above, centred on the base, x forward. */
struct Footprint {
  enum class Shape { kCircle, kRectangle };
  Shape shape = Shape::kCircle;
  double radius_m = 0.25;    // kCircle
  double length_m = 0.0;     // kRectangle, along x
  double width_m = 0.0;      // kRectangle, along y

  /* Radius of the smallest circle around the base centre containing the footprint. */
  double CircumscribedRadiusM() const {
    return shape == Shape::kCircle ? radius_m : 0.5 * std::hypot(length_m, width_m);
  }
};

/* The differential-drive base (limits from the original's DWA parameters). */
struct RobotModel {
  Footprint footprint;
  double height_m = 0.7;
  double max_linear_speed_mps = 0.12;
  double max_angular_speed_radps = 2.0;
  double max_linear_accel_mps2 = 1.0;
  double max_angular_accel_radps2 = 2.0;
  double goal_tolerance_xy_m = 0.2;
  double goal_tolerance_yaw_rad = 0.3;
};

}  // namespace save
