#include <fcl/narrowphase/collision.h>

#include <cmath>

#include "server/reach/reachability.h"

namespace save::planner {

struct FootprintChecker::Impl {
  RobotModel robot;
  std::shared_ptr<fcl::CollisionGeometryd> body;
  double radius = 0.0;
};

FootprintChecker::FootprintChecker(const RobotModel& robot) : impl_(std::make_unique<Impl>()) {
  impl_->robot = robot;
  const double height = robot.height_m - 0.05;   // the band the map can see obstacles in
  if (robot.footprint.shape == Footprint::Shape::kCircle) {
    impl_->body = std::make_shared<fcl::Cylinderd>(robot.footprint.radius_m, height);
  } else {
    impl_->body = std::make_shared<fcl::Boxd>(robot.footprint.length_m, robot.footprint.width_m, height);
  }
  impl_->radius = robot.footprint.CircumscribedRadiusM();
}

FootprintChecker::~FootprintChecker() = default;

bool FootprintChecker::Collides(const SemanticMap& map, const Pose2D& pose, bool unknown_is_obstacle,
                                std::string* what) const {
  const KeyMath& keys = map.keys();
  const double res = map.resolution();
  const double band_lo = 0.05, band_hi = impl_->robot.height_m;
  fcl::Transform3d X_robot = fcl::Transform3d::Identity();
  X_robot.translation() = Eigen::Vector3d(pose.x, pose.y, 0.5 * (band_lo + band_hi));
  X_robot.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const fcl::CollisionObjectd robot(impl_->body, X_robot);
  const auto voxel = std::make_shared<fcl::Boxd>(res, res, res);
  uint16_t x0, x1, y0, y1, z0, z1;
  const double r = impl_->radius + res;
  if (!keys.ToKey(pose.x - r, &x0) || !keys.ToKey(pose.x + r, &x1) || !keys.ToKey(pose.y - r, &y0) ||
      !keys.ToKey(pose.y + r, &y1) || !keys.ToKey(band_lo + 0.5 * res, &z0) || !keys.ToKey(band_hi - kBandTopEpsilonM, &z1)) {
    *what = "outside the map";
    return true;
  }
  fcl::CollisionRequestd request;
  // A voxel whose centre lies farther from the body's axis than the body's circumscribed
  // radius plus half the voxel's diagonal across the floor cannot touch it: FCL is asked
  // about the others only.
  const double reach = impl_->radius + res * std::sqrt(0.5) + 1e-6;   // a touch FCL may call contact stays FCL's
  VoxelStore::Cursor cursor(map.store());   // neighbours share a block: one lookup per block
  // int counters: a uint16 one would wrap at the key range's last key and never stop.
  for (int kz = z0; kz <= z1; ++kz) {
    for (int ky = y0; ky <= y1; ++ky) {
      for (int kx = x0; kx <= x1; ++kx) {
        const VoxelState state = map.StateOf(cursor.Get({uint16_t(kx), uint16_t(ky), uint16_t(kz)}));
        if (state == VoxelState::kFree || (state == VoxelState::kUnknown && !unknown_is_obstacle)) continue;
        if (std::hypot(keys.ToCoord(uint16_t(kx)) - pose.x, keys.ToCoord(uint16_t(ky)) - pose.y) > reach) continue;
        fcl::Transform3d X_voxel = fcl::Transform3d::Identity();
        X_voxel.translation() = Eigen::Vector3d(keys.ToCoord(uint16_t(kx)), keys.ToCoord(uint16_t(ky)), keys.ToCoord(uint16_t(kz)));
        const fcl::CollisionObjectd box(voxel, X_voxel);
        fcl::CollisionResultd result;
        if (fcl::collide(&robot, &box, request, result) > 0) {
          *what = std::string(state == VoxelState::kOccupied ? "an occupied" : "an unknown") + " voxel at (" +
                  std::to_string(keys.ToCoord(uint16_t(kx))).substr(0, 5) + ", " +
                  std::to_string(keys.ToCoord(uint16_t(ky))).substr(0, 5) + ", " +
                  std::to_string(keys.ToCoord(uint16_t(kz))).substr(0, 5) + ")";
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace save::planner
