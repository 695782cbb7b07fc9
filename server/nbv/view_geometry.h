// Where to look at an object from: the circle of candidate views of AVE and of S-AvE
// (Jaramillo et al.), with the paper's symbols (docs/algorithms.md).
//
// AVE: centre c = the observed box's centre; radius R' = sqrt(X'^2 + Y'^2) with
// X' = (observed half-extent in x) + offset + clearance, likewise Y'.
//
// S-AvE, given the typical size (X, Y, Z) of the object's class:
//   - the size is corrected where the observation is smaller than typical: planar extent
//     max(X, Y, observed x, observed y), top H = max(Z, observed top);
//   - beta = alpha_v / 2 (half the real vertical field of view), theta the real camera
//     tilt upwards (= -pitch_rad), H' the real camera height;
//   - Dmin_top = (H - H') / tan(beta + theta), Dmin_bottom = H' / tan(beta + theta),
//     Dmin = max(Dmin_top, Dmin_bottom), d = min(Dmin, Dmax);
//   - R = d + max(X, Y) / 2 (the corrected planar extent);
//   - R' = d + max(observed x, observed y) / 2: the same construction from what was seen;
//   - centre delta = sigma + l [cos phi, sin phi] with sigma the camera's position,
//     phi = atan2(eps.y - sigma.y, eps.x - sigma.x), eps the centroid of the object's points,
//     l = R - R' + d', d' = |eps - sigma| — the centroid moved away from the robot by half
//     the extent the observation is missing (the original only ever moved it towards the
//     robot, its bug 1); a fully seen object keeps its centroid.
// A class the ontology does not know falls back to AVE.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose2d.h"
#include "common/robot_models.h"
#include "server/ontology/ontology.h"

namespace save::planner {

struct ObservedObject {
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();   // the box of its occupied voxels
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // eps
  std::string class_name;
};

struct AveParams {
  double offset_m = 0.1;
  double clearance_m = 0.6;
};

struct ViewCircle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();   // c (AVE) or delta (S-AvE)
  double radius_m = 0.0;                              // R' (AVE) or R (S-AvE)
  double distance_m = 0.0;                            // d (S-AvE), clearance (AVE)
  bool ontology_used = false;
  std::string note;
  Eigen::Vector3d typical_size = Eigen::Vector3d::Zero();    // X, Y, Z
  Eigen::Vector3d observed_size = Eigen::Vector3d::Zero();   // X', Y', Z' (box extents)
  // The target's box for the information gain: the observed box, grown for S-AvE to the
  // corrected size around delta (planar) and up to the corrected top.
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
};

/* R' of the paper. */
double AveRadius(const ObservedObject& object, const AveParams& params);
ViewCircle AveCircle(const ObservedObject& object, const AveParams& params);
/* @param camera_xy sigma. @param typical null = unknown class: AVE, with a note. */
ViewCircle SaveCircle(const ObservedObject& object, const TypicalSize* typical, const CameraModel& camera,
                      const Eigen::Vector2d& camera_xy, const AveParams& params, double dmax_m);

/* One candidate: the base pose and the camera pose there. */
struct CandidateView {
  double x = 0.0, y = 0.0, yaw = 0.0;   // base pose
  double pitch_rad = 0.0;               // camera pitch (positive down)
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/* The view from base pose `base`, the camera at its mount height pitched `pitch_rad`. */
CandidateView ViewFrom(const Pose2D& base, const CameraModel& camera, double pitch_rad);

/* N views on the circle, the first on its +x side, counter-clockwise, each facing the
   centre, the camera at its mount height with `pitches_rad` (one ring per pitch). */
std::vector<CandidateView> CandidatesOnCircle(const ViewCircle& circle, int n, const CameraModel& camera,
                                              const std::vector<double>& pitches_rad);

}  // namespace save::planner
