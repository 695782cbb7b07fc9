#include "server/nbv/view_geometry.h"

#include "common/camera_pose.h"

#include <algorithm>
#include <cmath>

namespace save::planner {

double AveRadius(const ObservedObject& object, const AveParams& params) {
  const Eigen::Vector3d half = 0.5 * (object.box_max - object.box_min);
  const double x = half.x() + params.offset_m + params.clearance_m;
  const double y = half.y() + params.offset_m + params.clearance_m;
  return std::hypot(x, y);
}

ViewCircle AveCircle(const ObservedObject& object, const AveParams& params) {
  ViewCircle c;
  c.centre = (0.5 * (object.box_min + object.box_max)).head<2>();
  c.radius_m = AveRadius(object, params);
  c.distance_m = params.clearance_m;
  c.observed_size = object.box_max - object.box_min;
  c.box_min = object.box_min;
  c.box_max = object.box_max;
  return c;
}

ViewCircle SaveCircle(const ObservedObject& object, const TypicalSize* typical, const CameraModel& camera,
                      const Eigen::Vector2d& camera_xy, const AveParams& params, double dmax_m) {
  if (typical == nullptr) {
    ViewCircle c = AveCircle(object, params);
    c.note = "class '" + object.class_name + "' is not in the ontology: AVE radius and centre";
    return c;
  }
  ViewCircle c;
  c.ontology_used = true;
  c.observed_size = object.box_max - object.box_min;
  c.typical_size = {typical->x_m, typical->y_m, typical->z_m};
  // The correction: keep what was seen where it is larger than typical.
  const double planar = std::max({typical->x_m, typical->y_m, c.observed_size.x(), c.observed_size.y()});
  const double top = std::max(typical->z_m, object.box_max.z());   // H
  const double beta = 0.5 * camera.FovVRad();
  const double theta = -camera.pitch_rad;                          // tilt upwards
  // Tilted down by beta or more the camera never sees the top; tilted up by 90 - beta or
  // more the formula has no positive distance. Keep beta + theta inside (3 deg, 86 deg).
  const double angle = std::clamp(beta + theta, 0.05, 1.5);
  if (angle != beta + theta) c.note = "beta + theta clamped to " + std::to_string(angle) + " rad";
  const double t = std::tan(angle);
  const double h_camera = camera.height_m;                         // H'
  const double dmin_top = (top - h_camera) / t;
  const double dmin_bottom = h_camera / t;
  const double dmin = std::max(dmin_top, dmin_bottom);
  c.distance_m = std::min(dmin, dmax_m);                           // d
  c.radius_m = c.distance_m + 0.5 * planar;                        // R
  // R': the same construction from the observed extent alone, at the same distance d, so
  // that R - R' is the extent the observation is missing, not a difference of viewing
  // distances (with AVE's 0.6 m clearance every target moved d - 0.6 m, up to 1.9 m, away
  // from the robot even when fully seen).
  const double r_observed = c.distance_m + 0.5 * std::max(c.observed_size.x(), c.observed_size.y());   // R'
  const Eigen::Vector2d eps = object.centroid.head<2>();
  const Eigen::Vector2d to_eps = eps - camera_xy;
  const double d_prime = to_eps.norm();                            // d'
  const double phi = std::atan2(to_eps.y(), to_eps.x());
  const double l = c.radius_m - r_observed + d_prime;
  c.centre = camera_xy + l * Eigen::Vector2d(std::cos(phi), std::sin(phi));   // delta
  // The box the gain looks into: the corrected extent around delta, from the observed
  // bottom up to the corrected top.
  const double half = 0.5 * planar;
  const Eigen::Vector3d observed_half = 0.5 * c.observed_size;
  c.box_min = {c.centre.x() - std::max(half, observed_half.x()), c.centre.y() - std::max(half, observed_half.y()),
               object.box_min.z()};
  c.box_max = {c.centre.x() + std::max(half, observed_half.x()), c.centre.y() + std::max(half, observed_half.y()),
               std::max(object.box_max.z(), object.box_min.z() + typical->z_m)};
  return c;
}

CandidateView ViewFrom(const Pose2D& base, const CameraModel& camera, double pitch_rad) {
  CandidateView v;
  v.x = base.x;
  v.y = base.y;
  v.yaw = base.yaw;
  v.pitch_rad = pitch_rad;
  v.X_WC = CameraPoseW(base, camera.height_m, pitch_rad);
  return v;
}

std::vector<CandidateView> CandidatesOnCircle(const ViewCircle& circle, int n, const CameraModel& camera,
                                              const std::vector<double>& pitches_rad) {
  std::vector<CandidateView> views;
  for (const double pitch : pitches_rad) {
    for (int i = 0; i < n; ++i) {
      const double angle = 2.0 * kPi * i / n;
      const double x = circle.centre.x() + circle.radius_m * std::cos(angle);
      const double y = circle.centre.y() + circle.radius_m * std::sin(angle);
      views.push_back(ViewFrom({x, y, std::atan2(circle.centre.y() - y, circle.centre.x() - x)}, camera, pitch));
    }
  }
  return views;
}

}  // namespace save::planner
