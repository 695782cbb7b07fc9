// A planar pose of the robot base and the angle helpers that go with it.
#pragma once

#include <cmath>

namespace save {

/* Position (x, y) in W, metres, and heading yaw about +z, radians. */
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/* The angle in (-pi, pi] equal to `a` modulo 2 pi. */
inline double WrapAngle(double a) {
  const double two_pi = 2.0 * 3.14159265358979323846;
  a = std::fmod(a, two_pi);
  if (a <= -two_pi / 2) a += two_pi;
  if (a > two_pi / 2) a -= two_pi;
  return a;
}

inline double Distance(const Pose2D& a, const Pose2D& b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace save
